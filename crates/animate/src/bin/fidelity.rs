//! `fidelity`: how skin-like a head's expressions are, AU by AU.
//!
//! For every AU the face can show (alone, at E) and the combinations of `face::fidelity::COMBINATIONS`
//! it prints folded triangles, roughness, largest edge strain, arcs past their limit, points under
//! bone, the eye gaps, solve time and sweeps; with `--shapes DIR --map MAP.json` also the cosine and
//! amplitude ratio against reference shapes, and their means. With no flags it measures the
//! generated default head.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use clap::Parser;

use face::fidelity::{self, AuMeasure, Measurer, Reference, Region};
use face::rig::{MuscleLayout, RigConfig, RigInput};
use face::{Face, generate_head};
use facs::AuSet;

/// Measures skin quality and fidelity of a head's expressions.
#[derive(Parser, Debug)]
#[command(name = "fidelity", version)]
struct Args {
    /// The head: `default` (generated) or an `.obj/.gltf/.glb` with `--landmarks`.
    #[arg(long, default_value = "default", value_name = "MESH")]
    face: String,
    /// The 68-landmark JSON of an imported head.
    #[arg(long, value_name = "FILE")]
    landmarks: Option<PathBuf>,
    /// A muscle layout instead of the shipped one.
    #[arg(long, value_name = "FILE")]
    layout: Option<PathBuf>,
    /// An AU-to-muscle table (facs JSON) instead of the shipped one.
    #[arg(long, value_name = "FILE")]
    table: Option<PathBuf>,
    /// Folder of reference shapes (`<name>.obj`, the head's vertex order).
    #[arg(long, value_name = "DIR", requires = "map")]
    shapes: Option<PathBuf>,
    /// AU -> shapes map (`{"aus": {"12": ["mouthSmile_L", "mouthSmile_R"]}}`).
    #[arg(long, value_name = "MAP.json", requires = "shapes")]
    map: Option<PathBuf>,
    /// AU sets to measure, comma-separated (default: every AU the face shows, and the combinations).
    #[arg(long, value_name = "LIST")]
    aus: Option<String>,
    /// Measure only vertices 0..N (ICT-FaceKit's face region: 9409). Default: every vertex.
    #[arg(long, value_name = "N")]
    region: Option<usize>,
    /// Vertex count of the default head.
    #[arg(long, value_name = "N", default_value_t = animate::animation::DEFAULT_RESOLUTION)]
    resolution: usize,
    /// Override a rig parameter, `NAME=VALUE` (repeatable; names: see `face::rig::RigConfig::PARAMETERS`).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    set: Vec<String>,
    /// Solver tolerance: converged when the largest move is below this fraction of the mean arc
    /// length (default: the face's, 1e-4).
    #[arg(long, value_name = "FRACTION")]
    tolerance: Option<f32>,
    /// Also write each posed head as `<DIR>/<AUs>.obj` (the head's vertex order).
    #[arg(long, value_name = "DIR")]
    obj_dir: Option<PathBuf>,
    /// Also write every measure as JSON.
    #[arg(long, value_name = "OUT")]
    json: Option<PathBuf>,
}

fn main() -> ExitCode {
    animate::quiet_headless_vulkan();
    let args = Args::parse();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("fidelity: error: {}", animate::error::one_line(e.as_ref()));
            ExitCode::FAILURE
        }
    }
}

fn rig(args: &Args) -> Result<(Face, Vec<glam::Vec3>)> {
    let layout = match &args.layout {
        Some(l) => MuscleLayout::load(l).with_context(|| format!("muscle layout {}", l.display()))?,
        None => MuscleLayout::default_layout()?,
    };
    let mut solver = Face::default_solver_config();
    if let Some(t) = args.tolerance {
        if !(t.is_finite() && t > 0.0 && t < 1.0) {
            bail!("--tolerance must be in (0, 1), got {t}");
        }
        solver.tolerance = t;
    }
    let mut config = RigConfig::default();
    for kv in &args.set {
        let (k, v) = kv
            .split_once('=')
            .ok_or_else(|| anyhow::anyhow!("--set {kv}: expected NAME=VALUE"))?;
        let v: f32 = v
            .trim()
            .parse()
            .map_err(|_| anyhow::anyhow!("--set {kv}: `{v}` is not a number"))?;
        config
            .set(k.trim(), v)
            .map_err(|e| anyhow::anyhow!("--set {kv}: {e}"))?;
    }
    let mut face = if args.face == "default" {
        if args.landmarks.is_some() {
            bail!("--landmarks is for an imported head (--face MESH); the default head knows its own");
        }
        let head = generate_head(&face::HeadParams::default(), args.resolution)?;
        Face::new(RigInput::generated(&head), &layout, &config, solver)?
    } else {
        let path = std::path::Path::new(&args.face);
        let imported = face::load_head(path, args.landmarks.as_deref())?;
        let Some(lm) = imported.landmarks else {
            bail!(
                "{} has no 68 landmarks: give them with --landmarks FILE",
                path.display()
            );
        };
        Face::new(RigInput::new(&imported.mesh, &lm), &layout, &config, solver)
            .with_context(|| format!("rigging {}", path.display()))?
    };
    if let Some(t) = &args.table {
        let text = std::fs::read_to_string(t).with_context(|| format!("AU table {}", t.display()))?;
        let table =
            facs::MuscleTable::from_json_str(&text).map_err(|e| anyhow::anyhow!("AU table {}: {e}", t.display()))?;
        face.set_table(table);
    }
    let rest = face.skin_positions();
    Ok((face, rest))
}

fn run(args: &Args) -> Result<()> {
    let (face, rest) = rig(args)?;
    let n = face.vertex_count();
    let region = match args.region {
        Some(k) if k == 0 || k > n => bail!("--region {k}: the head has {n} vertices"),
        Some(k) => Region::first(k, n),
        None => Region::all(n),
    };
    let references: Vec<Reference> = match (&args.shapes, &args.map) {
        (Some(dir), Some(map)) => fidelity::load_references(dir, map, &rest)?,
        _ => Vec::new(),
    };
    let sets: Vec<AuSet> = match &args.aus {
        Some(list) => list
            .split(',')
            .map(|t| AuSet::parse(t.trim()).map_err(|e| anyhow::anyhow!("--aus: {e}")))
            .collect::<Result<_>>()?,
        None if !references.is_empty() => references.iter().map(|r| r.aus.clone()).collect(),
        None => fidelity::single_aus(&face)
            .iter()
            .map(String::as_str)
            .chain(fidelity::COMBINATIONS.iter().copied())
            .map(|t| AuSet::parse(t).map_err(|e| anyhow::anyhow!("{t}: {e}")))
            .collect::<Result<_>>()?,
    };
    let measurer = Measurer::new(face, region);
    if let Some(dir) = &args.obj_dir {
        std::fs::create_dir_all(dir).with_context(|| format!("creating the folder {}", dir.display()))?;
    }
    println!(
        "{:<16} {:>7} {:>6} {:>7} {:>5} {:>5} {:>11} {:>8} {:>6} {:>6} {:>6}",
        "AUs", "fold%", "rough", "strain", "limit", "under", "eye gap R/L", "solve ms", "sweeps", "cos", "amp"
    );
    let mut rows: Vec<AuMeasure> = Vec::new();
    for set in &sets {
        let reference = references
            .iter()
            .find(|r| &r.aus == set)
            .map(|r| r.displacement.as_slice());
        let m = measurer.measure(set, reference)?;
        if let Some(dir) = &args.obj_dir {
            let (face, ..) = measurer.pose(set)?;
            let mesh = face::Mesh::new(face.skin_positions(), face.triangles().to_vec());
            let name = set.to_string().replace('+', "_");
            face::save_obj(&mesh, &dir.join(format!("{name}.obj")))
                .with_context(|| format!("writing {}", dir.display()))?;
        }
        let q = &m.quality;
        let opt = |v: Option<f32>| v.map_or("-".to_string(), |v| format!("{v:.3}"));
        println!(
            "{:<16} {:>7.3} {:>6.3} {:>7.3} {:>5} {:>5} {:>5.2}/{:<5.2} {:>8.1} {:>6} {:>6} {:>6}{}",
            m.aus,
            q.folded_pct,
            q.roughness,
            q.max_edge_strain,
            q.arcs_past_limit,
            q.under_bone,
            q.eye_gap_ratio[0],
            q.eye_gap_ratio[1],
            m.solve_ms,
            m.sweeps,
            opt(m.cosine),
            opt(m.amplitude),
            if m.converged {
                String::new()
            } else {
                "  (not converged)".into()
            } + &if std::env::var_os("FIDELITY_DEBUG").is_some() {
                format!("  worst edge {:?} max d {:.2}", q.worst_edge, q.max_displacement_cm)
            } else {
                String::new()
            }
        );
        rows.push(m);
    }
    let scored: Vec<&AuMeasure> = rows.iter().filter(|m| m.cosine.is_some()).collect();
    if !scored.is_empty() {
        let mean = |f: &dyn Fn(&AuMeasure) -> f32| scored.iter().map(|m| f(m)).sum::<f32>() / scored.len() as f32;
        println!(
            "mean over {} references: cosine {:.3}, amplitude ratio {:.3}",
            scored.len(),
            mean(&|m| m.cosine.unwrap_or(0.0)),
            mean(&|m| m.amplitude.unwrap_or(0.0))
        );
    }
    let worst = |f: &dyn Fn(&AuMeasure) -> f32| rows.iter().map(f).fold(0.0f32, f32::max);
    println!(
        "worst: folded {:.3} %, roughness {:.3}, edge strain {:.3}; slowest solve {:.1} ms",
        worst(&|m| m.quality.folded_pct),
        worst(&|m| m.quality.roughness),
        worst(&|m| m.quality.max_edge_strain),
        rows.iter().map(|m| m.solve_ms).fold(0.0, f64::max)
    );
    if let Some(out) = &args.json {
        let text = serde_json::to_string_pretty(&rows)?;
        animate::pipeline::write_atomic(out, text.as_bytes()).with_context(|| format!("writing {}", out.display()))?;
    }
    Ok(())
}
