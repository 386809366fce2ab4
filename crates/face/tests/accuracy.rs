//! The solver's stopping rule on real rigs: a change posed as `animate` poses it (four increments,
//! the default solver) ends near its equilibrium: the same change in the same increments, each
//! solved down to the f32 floor of the residual (the path matters: on the default head 6E solved
//! in one increment settles 10 % away from where four or sixteen increments agree). The rule's
//! error is an estimate (see `SolverConfig::accuracy`); what it leaves is asserted within
//! [`SLACK`] of the 1 % it aims at. On the default head, and on the ICT scan head when
//! `TENSION_FACES_DIR` is set.

use face::rig::{Face, MuscleLayout, RigConfig, RigInput};
use glam::Vec3;
use tension_core::{DEFAULT_ACCURACY, SolverConfig};

/// How far past the accuracy the error left may be: the estimate reads the residual through the
/// iteration's contraction rate, which it knows only approximately (measured: at most 1.06 % left
/// for a 1 % aim on these heads).
const SLACK: f32 = 1.25;

/// The largest distance of a skin point from where it is at equilibrium for `aus`, as a share of
/// the largest skin displacement there, after `increments` increments of the face's own solver.
fn error_share(face: &Face, aus: &str, increments: u32) -> (f32, f32) {
    let set = facs::AuSet::parse(aus).expect("notation");
    let (m, r) = face.status_for(&set);
    let mut exact = face.clone();
    exact.set_solver_config(SolverConfig {
        // Just above the f32 floor of the residual (about 2e-6 of the mean arc on these nets).
        tolerance: 4.0e-6,
        accuracy: 0.0,
        max_sweeps: 8_000,
        ..*face.solver().config()
    });
    exact.set_increments(increments);
    exact.apply_status(&m, &r, |_, _| {}).expect("reference solve");
    let want = exact.skin_positions();
    let moved = want
        .iter()
        .zip(face.skin_positions())
        .map(|(a, b)| (*a - b).length())
        .fold(0.0f32, f32::max);
    let mut posed = face.clone();
    posed.set_increments(increments);
    posed.apply_status(&m, &r, |_, _| {}).expect("solve");
    let err = posed
        .skin_positions()
        .iter()
        .zip(&want)
        .map(|(a, b): (&Vec3, &Vec3)| (*a - *b).length())
        .fold(0.0f32, f32::max);
    (err / moved, moved)
}

fn check(face: &Face, head: &str, aus: &[&str]) {
    for aus in aus {
        let (share, moved) = error_share(face, aus, 4);
        assert!(moved > 0.05, "{head} {aus}: the pose moves the skin ({moved} cm)");
        assert!(
            share <= SLACK * DEFAULT_ACCURACY,
            "{head} {aus}: animate's frame is {:.2} % of the displacement ({moved:.3} cm) from equilibrium",
            100.0 * share
        );
    }
}

#[test]
fn the_default_heads_frames_end_near_equilibrium_within_the_accuracy() {
    let (_, face) = face::rig::default_face(4000).expect("default face");
    check(&face, "default head", &["6E", "12A", "17E", "45E"]);
}

#[test]
fn the_ict_heads_frames_end_near_equilibrium_within_the_accuracy() {
    let Some(dir) = std::env::var_os("TENSION_FACES_DIR") else {
        eprintln!("skipped: TENSION_FACES_DIR is not set (the ICT head lives in the shared faces folder)");
        return;
    };
    let dir = std::path::PathBuf::from(dir).join("ict-facekit");
    let mesh = face::load_obj(&dir.join("ict_skin_face_headneck.obj")).expect("ICT head");
    let lm = face::load_landmarks_json(&dir.join("landmarks.json"), mesh.positions.len()).expect("landmarks");
    let face = Face::new(
        RigInput::new(&mesh, &lm),
        &MuscleLayout::default_layout().expect("layout"),
        &RigConfig::default(),
        Face::default_solver_config(),
    )
    .expect("rig ICT");
    check(&face, "ICT head", &["6E", "12A", "17E", "45E"]);
}
