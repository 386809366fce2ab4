//! How fast one AU change solves on a head: the net's size, then for each AU set the sweeps and
//! the time of the change from neutral in one increment and in the faces' default four.
//!
//! `cargo run --release -p face --example solve_profile -- MESH LANDMARKS [AU,AU,...]`
//! (default AUs: the ICT-FaceKit reference units). With `ACCURACY=1` it measures instead how far
//! the faces' default four increments leave each change from its equilibrium (the change solved in
//! one increment to 1e-6 of the mean arc), in one increment and in four, as a share of the
//! largest displacement, beside the solver's own estimate of it; `REFINE=1` also solves each end
//! state on to the f32 floor and says how far that moved it (a state that moves little but stays
//! far from the reference settled in another equilibrium). `COARSE_EVERY=N` runs the solver with
//! a coarse correction every N sweeps (`SolverConfig::coarse_every`). On the ICT head:
//! `cargo run --release -p face --example solve_profile -- ../shared/faces/ict-facekit/ict_skin_face_headneck.obj ../shared/faces/ict-facekit/landmarks.json`
use face::Face;
use face::rig::{MuscleLayout, RigConfig, RigInput};
use std::time::Instant;

/// Changes a copy of `face` from neutral to `aus` in `increments` increments: sweeps and ms.
fn change(face: &Face, aus: &facs::AuSet, increments: u32) -> Result<(Vec<u32>, f64), face::RigError> {
    change_from(face, aus, increments)
}

/// Changes a copy of `face`, as it is, to `aus` in `increments` increments: sweeps and ms.
fn change_from(face: &Face, aus: &facs::AuSet, increments: u32) -> Result<(Vec<u32>, f64), face::RigError> {
    let (m, r) = face.status_for(aus);
    let mut f = face.clone();
    f.set_increments(increments);
    let t = Instant::now();
    let reports = f.apply_status(&m, &r, |_, _| {})?;
    let ms = t.elapsed().as_secs_f64() * 1e3;
    Ok((reports.iter().map(|r| r.report.sweeps).collect(), ms))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    if args.len() < 3 {
        return Err("usage: solve_profile MESH LANDMARKS [AU,AU,...]".into());
    }
    let imported = face::load_head(std::path::Path::new(&args[1]), Some(std::path::Path::new(&args[2])))?;
    let lm = imported.landmarks.ok_or("the head has no landmarks")?;
    let face = Face::new(
        RigInput::new(&imported.mesh, &lm),
        &MuscleLayout::default_layout()?,
        &RigConfig::default(),
        tension_core::SolverConfig {
            coarse_every: std::env::var("COARSE_EVERY")
                .ok()
                .and_then(|v| v.parse().ok())
                .unwrap_or(0),
            ..Face::default_solver_config()
        },
    )?;
    let net = face.solver().net();
    let free = net.kinds().iter().filter(|k| k.is_free()).count();
    println!(
        "net: {} points ({free} free), {} arcs, mean arc {:.3} cm; {} threads",
        net.point_count(),
        net.arc_count(),
        net.mean_rest_len(),
        rayon::current_num_threads()
    );
    if std::env::var_os("ACCURACY").is_some() {
        let list = args.get(3).map_or("1E,6E,12A,12E,17E,27E", String::as_str);
        for aus in list.split(',') {
            let set = facs::AuSet::parse(aus.trim())?;
            let (m, r) = face.status_for(&set);
            let mut exact = face.clone();
            exact.set_solver_config(tension_core::SolverConfig {
                tolerance: 1e-6,
                max_sweeps: 20_000,
                ..*face.solver().config()
            });
            exact.set_increments(1);
            exact.apply_status(&m, &r, |_, _| {})?;
            let want = exact.skin_positions();
            let rest = face.skin_positions();
            let moved = want
                .iter()
                .zip(&rest)
                .map(|(a, b)| (*a - *b).length())
                .fold(0.0f32, f32::max);
            print!("{aus:6} moved {moved:.3} cm |");
            for increments in [1, 4] {
                let mut f = face.clone();
                f.set_increments(increments);
                let reps = f.apply_status(&m, &r, |_, _| {})?;
                let sweeps: u32 = reps.iter().map(|r| r.report.sweeps).sum();
                let estimate = reps.last().map_or(0.0, |r| r.report.error_estimate_cm);
                let err = f
                    .skin_positions()
                    .iter()
                    .zip(&want)
                    .map(|(a, b)| (*a - *b).length())
                    .fold(0.0f32, f32::max);
                print!(
                    " {increments} increment(s): {sweeps:4} sweeps, error {:5.2} % (estimated {:5.2} %) |",
                    100.0 * err / moved,
                    100.0 * estimate / moved
                );
                if std::env::var_os("REFINE").is_some() {
                    let before = f.skin_positions();
                    let mut g = f.clone();
                    g.set_solver_config(tension_core::SolverConfig {
                        tolerance: 1e-6,
                        max_sweeps: 20_000,
                        ..*face.solver().config()
                    });
                    g.apply_status(&m, &r, |_, _| {})?;
                    let d = |a: &[glam::Vec3], b: &[glam::Vec3]| {
                        a.iter().zip(b).map(|(a, b)| (*a - *b).length()).fold(0.0f32, f32::max)
                    };
                    let after = g.skin_positions();
                    print!(
                        " refined: moved {:.2} %, from the reference {:.2} % |",
                        100.0 * d(&before, &after) / moved,
                        100.0 * d(&after, &want) / moved
                    );
                }
            }
            println!();
        }
        return Ok(());
    }
    let list = args
        .get(3)
        .map_or("1E,4E,6E,9E,12E,15E,17E,20E,27E,45E", String::as_str);
    let (mut one, mut four) = ((0u32, 0.0f64), (0u32, 0.0f64));
    let (mut times, mut steps) = (Vec::new(), Vec::new());
    println!("AUs       1 increment: sweeps, ms | 4 increments: sweeps each, ms | a slider step D -> E: sweeps, ms");
    for aus in list.split(',') {
        let set = facs::AuSet::parse(aus.trim())?;
        let (s1, ms1) = change(&face, &set, 1)?;
        let (s4, ms4) = change(&face, &set, 4)?;
        // A slider step, as an editor poses live: from the pose at D, solved, to E in one increment.
        let at_d = facs::AuSet::parse(&aus.trim().replace('E', "D"))?;
        let mut posed = face.clone();
        let (m, r) = posed.status_for(&at_d);
        posed.set_increments(1);
        posed.apply_status(&m, &r, |_, _| {})?;
        let (sd, msd) = change_from(&posed, &set, 1)?;
        println!(
            "{aus:8} {:5} {ms1:8.1}        | {s4:?} {ms4:7.1} | {:5} {msd:6.1}",
            s1[0], sd[0]
        );
        one = (one.0 + s1[0], one.1 + ms1);
        four = (four.0 + s4.iter().sum::<u32>(), four.1 + ms4);
        times.push(ms1);
        steps.push(msd);
    }
    times.sort_by(f64::total_cmp);
    steps.sort_by(f64::total_cmp);
    println!(
        "a slider step D -> E: median {:.0} ms, at most {:.0} ms",
        steps[steps.len() / 2],
        steps[steps.len() - 1]
    );
    println!(
        "1 increment: {} sweeps, {:.0} ms in all ({:.2} ms a sweep), median {:.0} ms | 4 increments: {} sweeps, {:.0} ms",
        one.0,
        one.1,
        one.1 / f64::from(one.0.max(1)),
        times[times.len() / 2],
        four.0,
        four.1
    );
    Ok(())
}
