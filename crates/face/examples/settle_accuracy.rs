//! How accurate and how fast [`face::Face::settle_status`] is against the four-increment
//! `apply_status`, on the default head: for every other AU target the authoring bake solves, the
//! largest point error of each against a reference (one increment solved to 2e-6, relative to the
//! largest displacement) and the sweeps each takes:
//! `cargo run --release -p face --example settle_accuracy`.

use face::Face;
use face::export::bake::au_target_list;
use facs::{AuIntensities, Laterality, MuscleStatus, MuscleTable, RigidStatus, Side};
use glam::Vec3;

/// Solves `face`'s clone to a status at `tolerance`: settled, or in `increments` frames.
fn solve(face: &Face, m: &MuscleStatus, r: &RigidStatus, tolerance: f32, increments: Option<u32>) -> (Vec<Vec3>, u32) {
    let mut f = face.clone();
    f.set_solver_config(tension_core::SolverConfig {
        tolerance,
        max_sweeps: 3000,
        ..*f.solver().config()
    });
    let sweeps = match increments {
        None => f.settle_status(m, r).expect("settles").sweeps,
        Some(n) => {
            f.set_increments(n);
            let reports = f.apply_status(m, r, |_, _| {}).expect("solves");
            reports.iter().map(|i| i.report.sweeps).sum()
        }
    };
    (f.skin_positions(), sweeps)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let (_, face) = face::rig::default_face(7000)?;
    let tolerance = face.solver().config().tolerance;
    let base = face.skin_positions();
    let table = MuscleTable::default();
    let (mut worst, mut sweeps, mut count) = ([0.0f32; 2], [0u32; 2], 0);
    println!("target    largest move cm | settled: sweeps, error | 4 increments: sweeps, error");
    for (name, au, side) in au_target_list().into_iter().step_by(2) {
        let mut i = AuIntensities::new();
        let lat = match side {
            Some(Side::Left) => Laterality::Left,
            Some(Side::Right) => Laterality::Right,
            None => Laterality::Both,
        };
        i.set(au, lat, 1.0);
        let (m, r) = i.to_status(&table);
        let (reference, _) = solve(&face, &m, &r, 2e-6, Some(1));
        let moved = reference
            .iter()
            .zip(&base)
            .map(|(a, b)| (*a - *b).length())
            .fold(0.0f32, f32::max);
        if moved < 1e-3 {
            continue;
        }
        let error = |p: &[Vec3]| {
            p.iter()
                .zip(&reference)
                .map(|(a, b)| (*a - *b).length())
                .fold(0.0f32, f32::max)
                / moved
        };
        let (settled, s_sweeps) = solve(&face, &m, &r, tolerance, None);
        let (stepped, f_sweeps) = solve(&face, &m, &r, tolerance, Some(4));
        let errors = [error(&settled), error(&stepped)];
        println!(
            "{name:8} {moved:8.3}        | {s_sweeps:5} {:6.1} %     | {f_sweeps:5} {:6.1} %",
            100.0 * errors[0],
            100.0 * errors[1]
        );
        for k in 0..2 {
            worst[k] = worst[k].max(errors[k]);
        }
        sweeps[0] += s_sweeps;
        sweeps[1] += f_sweeps;
        count += 1;
    }
    println!(
        "{count} targets: settled {:.0} sweeps a target, worst {:.1} %; 4 increments {:.0}, worst {:.1} %",
        f64::from(sweeps[0]) / f64::from(count.max(1)),
        100.0 * worst[0],
        f64::from(sweeps[1]) / f64::from(count.max(1)),
        100.0 * worst[1]
    );
    Ok(())
}
