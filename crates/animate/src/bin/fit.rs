//! `fit`: fits a muscle layout and AU table to reference shapes by analysis by synthesis.
//!
//! Takes a head with landmarks and a folder of reference shapes (`<name>.obj` in the head's vertex
//! order) with an AU map (`map.json`'s format), or ARKit-named shapes (`mouthSmileLeft.obj`, ...)
//! mapped through facs's ARKit table when no map is given. By default it searches each muscle's
//! insertion and origin (so its fibre direction), spread, head radius and force, and the AU table's
//! magnitudes ([`face::fit::fit_layout`]); `--forces-only` scales only the forces, in a few rounds.
//! It writes the fitted layout and table (for `animate --layout --table` and `fidelity`) and
//! reports cosine and amplitude before and after.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use clap::Parser;

use face::fidelity::{self, FitReport, Region};
use face::fit::{FitOptions, fit_layout};
use face::rig::{MuscleLayout, RigConfig, RigInput};
use face::{Face, load_head};

/// Fits a muscle layout and AU table to reference shapes.
#[derive(Parser, Debug)]
#[command(name = "fit", version)]
struct Args {
    /// The head (`.obj/.gltf/.glb`).
    #[arg(long, value_name = "MESH")]
    face: PathBuf,
    /// Its 68-landmark JSON.
    #[arg(long, value_name = "FILE")]
    landmarks: Option<PathBuf>,
    /// Folder of reference shapes.
    #[arg(long, value_name = "DIR")]
    shapes: PathBuf,
    /// AU -> shapes map; without it the folder's ARKit-named shapes are used.
    #[arg(long, value_name = "MAP.json")]
    map: Option<PathBuf>,
    /// The layout to start from (default: the shipped one).
    #[arg(long, value_name = "FILE")]
    layout: Option<PathBuf>,
    /// Measure only vertices 0..N (ICT-FaceKit's face region: 9409).
    #[arg(long, value_name = "N")]
    region: Option<usize>,
    /// The AU table to start from (facs JSON; default: the built-in one).
    #[arg(long, value_name = "FILE")]
    table: Option<PathBuf>,
    /// Passes of the search over every knob (or rounds, with `--forces-only`).
    #[arg(long, default_value_t = 2, value_parser = clap::value_parser!(u32).range(1..=10))]
    rounds: u32,
    /// Fit only each muscle's peak force (fast: a few poses per round).
    #[arg(long)]
    forces_only: bool,
    /// Farthest a muscle's insertion or centre may move, cm (its origin 1.5x this).
    #[arg(long, default_value_t = 1.0, value_name = "CM")]
    max_offset_cm: f32,
    /// Search on every reference, not only the bilateral ones.
    #[arg(long)]
    all_references: bool,
    /// Where to write the fitted layout.
    #[arg(long, value_name = "FILE")]
    out: PathBuf,
    /// Where to write the fitted AU table (the rows the fit changed).
    #[arg(long, value_name = "FILE")]
    table_out: Option<PathBuf>,
    /// Also write the report as JSON.
    #[arg(long, value_name = "FILE")]
    report: Option<PathBuf>,
}

fn main() -> ExitCode {
    animate::quiet_headless_vulkan();
    let args = Args::parse();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("fit: error: {}", animate::error::one_line(e.as_ref()));
            ExitCode::FAILURE
        }
    }
}

fn run(args: &Args) -> Result<()> {
    let mut layout = match &args.layout {
        Some(l) => MuscleLayout::load(l).with_context(|| format!("muscle layout {}", l.display()))?,
        None => MuscleLayout::default_layout()?,
    };
    let head = load_head(&args.face, args.landmarks.as_deref())?;
    let Some(lm) = head.landmarks else {
        bail!(
            "{} has no 68 landmarks: give them with --landmarks FILE",
            args.face.display()
        );
    };
    let n = head.mesh.positions.len();
    let region = match args.region {
        Some(k) if k == 0 || k > n => bail!("--region {k}: the head has {n} vertices"),
        Some(k) => Region::first(k, n),
        None => Region::all(n),
    };
    let references = match &args.map {
        Some(map) => fidelity::load_references(&args.shapes, map, &head.mesh.positions)?,
        None => fidelity::load_arkit_references(&args.shapes, &head.mesh.positions)?,
    };
    if references.is_empty() {
        bail!(
            "{}: no reference shapes (give --map, or name the OBJs after ARKit blendshapes)",
            args.shapes.display()
        );
    }
    let rig = |layout: &MuscleLayout| {
        Face::new(
            RigInput::new(&head.mesh, &lm),
            layout,
            &RigConfig::default(),
            Face::default_solver_config(),
        )
    };
    if !(args.max_offset_cm.is_finite() && (0.0..=5.0).contains(&args.max_offset_cm)) {
        bail!("--max-offset-cm {}: must be in [0, 5]", args.max_offset_cm);
    }
    let mut table = match &args.table {
        Some(t) => facs::MuscleTable::load(t).map_err(|e| anyhow::anyhow!("AU table {}: {e}", t.display()))?,
        None => facs::MuscleTable::default(),
    };
    let start_table = table.clone();
    let (report, moved) = if args.forces_only {
        let mut rig_t = |l: &MuscleLayout| {
            rig(l).map(|mut f| {
                f.set_table(table.clone());
                f
            })
        };
        let report = fidelity::fit_forces(
            &mut layout,
            &references,
            &region,
            args.rounds as usize,
            &mut rig_t,
            |line| eprintln!("fit: {line}"),
        )?;
        (report, Vec::new())
    } else {
        let options = FitOptions {
            passes: args.rounds as usize,
            max_offset_cm: args.max_offset_cm,
            bilateral_only: !args.all_references,
            ..FitOptions::default()
        };
        let fit = fit_layout(&mut layout, &mut table, &references, &region, &options, rig, |line| {
            eprintln!("fit: {line}")
        })?;
        eprintln!("fit: {} faces rigged and posed", fit.evaluations);
        (fit.report, fit.moved)
    };
    println!(
        "{:<16} {:>10} {:>10} {:>10} {:>10}",
        "reference", "cos before", "amp before", "cos after", "amp after"
    );
    for (b, a) in report.before.iter().zip(&report.after) {
        println!("{:<16} {:>10.3} {:>10.3} {:>10.3} {:>10.3}", b.0, b.1, b.2, a.1, a.2);
    }
    let (cb, ab) = FitReport::means(&report.before);
    let (ca, aa) = FitReport::means(&report.after);
    println!("mean             {cb:>10.3} {ab:>10.3} {ca:>10.3} {aa:>10.3}");
    for (m, f) in &report.factors {
        println!("force x {f:.3}  {m}");
    }
    for (what, from, to) in &moved {
        println!("{what:<48} {from:>8.3} -> {to:.3}");
    }
    animate::pipeline::write_atomic(&args.out, layout.to_json_string().as_bytes())
        .with_context(|| format!("writing {}", args.out.display()))?;
    if let Some(path) = &args.table_out {
        animate::pipeline::write_atomic(path, table_changes(&start_table, &table).as_bytes())
            .with_context(|| format!("writing {}", path.display()))?;
    }
    if let Some(path) = &args.report {
        animate::pipeline::write_atomic(path, serde_json::to_string_pretty(&report)?.as_bytes())
            .with_context(|| format!("writing {}", path.display()))?;
    }
    Ok(())
}

/// The rows of `fitted` that differ from `start`, as a facs table override file.
fn table_changes(start: &facs::MuscleTable, fitted: &facs::MuscleTable) -> String {
    let mut aus = serde_json::Map::new();
    for (au, row) in fitted.rows() {
        if start.row(au) != row {
            // Weights rounded to 1e-3 (f32 widened to f64 would print 0.45 as 0.4500000178813934).
            let row: Vec<serde_json::Value> = row
                .iter()
                .map(|w| {
                    let mut v = serde_json::to_value(w).unwrap_or_default();
                    v["weight"] = serde_json::json!((w.weight as f64 * 1.0e3).round() / 1.0e3);
                    v
                })
                .collect();
            aus.insert(au.number().to_string(), serde_json::Value::Array(row));
        }
    }
    let doc = serde_json::json!({ "combine": fitted.combine_rule(), "aus": aus });
    serde_json::to_string_pretty(&doc).unwrap_or_default()
}
