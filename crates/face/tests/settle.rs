//! `Face::settle_status`, the bake's way to a pose where only the end matters: it lands as close
//! to the pose's equilibrium as the four increments of `apply_status` do, in fewer sweeps, and
//! leaves the face as `apply_status` would (its status, its solver settings).

use face::{Face, MuscleLayout, RigConfig, RigInput, generate_head};
use facs::AuSet;
use glam::Vec3;

fn default_face(resolution: usize) -> Face {
    let head = generate_head(&face::HeadParams::default(), resolution).expect("default head");
    let layout = MuscleLayout::default_layout().expect("shipped layout");
    Face::new(
        RigInput::generated(&head),
        &layout,
        &RigConfig::default(),
        Face::default_solver_config(),
    )
    .expect("rig")
}

fn largest_gap(a: &[Vec3], b: &[Vec3]) -> f32 {
    a.iter().zip(b).map(|(p, q)| (*p - *q).length()).fold(0.0, f32::max)
}

#[test]
fn settling_lands_at_the_equilibrium_in_fewer_sweeps_than_four_increments() {
    let neutral = default_face(2_000);
    let config = neutral.solver().config().clone();
    let base = neutral.skin_positions();
    for notation in ["R12E", "L4E", "26E", "R20E"] {
        let (m, r) = neutral.status_for(&AuSet::parse(notation).expect("notation"));
        // The equilibrium, as near as f32 gets in one increment.
        let mut reference = neutral.clone();
        reference.set_solver_config(tension_core::SolverConfig {
            tolerance: 2e-6,
            max_sweeps: 5_000,
            ..config.clone()
        });
        reference.set_increments(1);
        reference.apply_status(&m, &r, |_, _| {}).expect("reference");
        let exact = reference.skin_positions();
        let moved = largest_gap(&exact, &base);
        assert!(moved > 0.1, "{notation} moves the skin {moved} cm");

        let mut settled = neutral.clone();
        let report = settled.settle_status(&m, &r).expect("settles");
        let mut stepped = neutral.clone();
        let steps = stepped.apply_status(&m, &r, |_, _| {}).expect("four increments");
        let stepped_sweeps: u32 = steps.iter().map(|i| i.report.sweeps).sum();

        let settled_error = largest_gap(&settled.skin_positions(), &exact) / moved;
        let stepped_error = largest_gap(&stepped.skin_positions(), &exact) / moved;
        eprintln!(
            "{notation}: settled {:.1} % in {} sweeps, four increments {:.1} % in {stepped_sweeps}",
            100.0 * settled_error,
            report.sweeps,
            100.0 * stepped_error
        );
        assert!(report.converged, "{notation}: the last increment converges");
        assert!(
            settled_error <= 0.08 && settled_error <= stepped_error + 0.01,
            "{notation}: settled {:.1} % off the equilibrium, four increments {:.1} %",
            100.0 * settled_error,
            100.0 * stepped_error
        );
        assert!(
            report.sweeps < stepped_sweeps,
            "{notation}: settling took {} sweeps, four increments {stepped_sweeps}",
            report.sweeps
        );
        // The face ends in the pose's status with its own solver settings.
        assert_eq!(settled.muscle_status(), stepped.muscle_status(), "{notation}");
        assert_eq!(settled.rigid_status(), stepped.rigid_status(), "{notation}");
        assert_eq!(settled.solver().config().tolerance, config.tolerance, "{notation}");
    }
}
