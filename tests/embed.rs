//! The facade end to end, as an engine embeds it: a head, a rigged face, a smile applied in
//! increments, the skin read back; everything through `tension::` alone.

use tension::face::rig::{MuscleLayout, RigConfig, RigInput};
use tension::face::{HeadParams, Landmarks68, generate_head};
use tension::{Face, facs};

#[test]
fn a_smile_through_the_facade_raises_the_mouth_corners() {
    let head = generate_head(&HeadParams::default(), 1500).expect("head");
    let layout = MuscleLayout::default_layout().expect("layout");
    let mut face = Face::new(
        RigInput::generated(&head),
        &layout,
        &RigConfig::default(),
        Face::default_solver_config(),
    )
    .expect("rig");
    let corner = |face: &Face| face.landmark_positions()[Landmarks68::MOUTH_LEFT];
    let before = corner(&face);
    let smile: facs::AuSet = "12E".parse().expect("notation");
    let (muscles, rigid) = face.status_for(&smile);
    face.apply_status(&muscles, &rigid, |_, _| {}).expect("solve");
    let after = corner(&face);
    assert!(after.y > before.y + 0.05, "corner {before} -> {after}");
    assert_eq!(face.skin_positions().len(), head.mesh.positions.len());
}
