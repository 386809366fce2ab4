//! A painted insertion: a linear muscle pulls the skin points painted for it, with their weights,
//! on both sides (the mirrored entry takes the mirror images), on the mesh it was painted on.

use face::rig::{MuscleLayout, PaintedInsertion, RigConfig, RigInput};
use face::{Face, HeadParams};
use facs::{Muscle, MuscleStatus, RigidStatus, Side};
use glam::Vec3;

const RESOLUTION: usize = 2_000;

/// The generated head rigged with `layout`.
fn rig(head: &face::GeneratedHead, layout: &MuscleLayout) -> Face {
    Face::new(
        RigInput::generated(head),
        layout,
        &RigConfig::default(),
        Face::default_solver_config(),
    )
    .expect("rig")
}

/// A copy of `face` with the zygomaticus major fully contracted on both sides.
fn smiling(face: &Face) -> Face {
    let mut f = face.clone();
    let mut m = MuscleStatus::new();
    for side in Side::BOTH {
        m.set(Muscle::ZygomaticusMajor, side, 1.0);
    }
    f.apply_status(&m, &RigidStatus::default(), |_, _| {}).expect("pose");
    f
}

fn smile_moves(face: &Face, points: &[usize]) -> Vec<f32> {
    let rest = face.skin_positions();
    let posed = smiling(face).skin_positions();
    points.iter().map(|&i| (posed[i] - rest[i]).length()).collect()
}

#[test]
fn a_painted_insertion_pulls_the_painted_skin_on_both_sides() {
    let head = face::generate_head(&HeadParams::default(), RESOLUTION).expect("head");
    let pos = &head.mesh.positions;
    let lm: Vec<Vec3> = head.landmarks.0.iter().map(|&i| pos[i as usize]).collect();
    // A patch on the right temple, beside the brow's outer end: far from where the zygomaticus
    // inserts (the mouth corner), so only a painting makes it pull there.
    let centre = lm[17] + Vec3::new(-0.3, 0.8, 0.0);
    let nearest = |p: Vec3| {
        (0..pos.len())
            .filter(|&i| pos[i].z > lm[0].z)
            .min_by(|&a, &b| (pos[a] - p).length_squared().total_cmp(&(pos[b] - p).length_squared()))
            .expect("a vertex")
    };
    let c = nearest(centre);
    let patch: Vec<(u32, f32)> = (0..pos.len())
        .filter(|&i| (pos[i] - pos[c]).length() < 1.0)
        .map(|i| (i as u32, 1.0 - 0.5 * (pos[i] - pos[c]).length()))
        .collect();
    assert!(patch.len() >= 5, "a patch of {} points", patch.len());
    let mid_x = (27..31).map(|k| lm[k].x).sum::<f32>() / 4.0;
    let c_left = nearest(Vec3::new(2.0 * mid_x - pos[c].x, pos[c].y, pos[c].z));

    let mut layout = MuscleLayout::default_layout().expect("layout");
    let plain = rig(&head, &layout);
    let zyg = layout
        .muscles
        .iter()
        .position(|e| e.muscle == Muscle::ZygomaticusMajor)
        .expect("zygomaticus");
    layout.muscles[zyg].painted = Some(PaintedInsertion {
        vertex_count: pos.len(),
        weights: patch.clone(),
    });
    let painted = rig(&head, &layout);
    let before = smile_moves(&plain, &[c, c_left]);
    let after = smile_moves(&painted, &[c, c_left]);
    assert!(
        after[0] > 2.0 * before[0] && after[0] > 0.05,
        "the painted patch is pulled: {} cm (unpainted {} cm)",
        after[0],
        before[0]
    );
    assert!(
        after[1] > 2.0 * before[1] && (after[1] - after[0]).abs() < 0.3 * after[0],
        "and its mirror image on the left: {} cm (right {} cm)",
        after[1],
        after[0]
    );

    // On a mesh of another vertex count the painting does not apply: the anatomical heads do.
    let other = face::generate_head(&HeadParams::default(), RESOLUTION * 2).expect("head");
    let f = rig(&other, &layout);
    assert!(f.vertex_count() != pos.len());

    // A bad weight is refused with its place.
    layout.muscles[zyg].painted = Some(PaintedInsertion {
        vertex_count: pos.len(),
        weights: vec![(0, 0.5), (1, 1.5)],
    });
    let text = layout.to_json_string();
    let err = MuscleLayout::from_json_str(&text, "painted.json").expect_err("a weight past 1");
    assert!(err.to_string().contains("painted.weights[1]"), "{err}");
}

#[test]
fn an_entry_on_one_side_acts_on_that_side_only() {
    let head = face::generate_head(&HeadParams::default(), RESOLUTION).expect("head");
    let mut layout = MuscleLayout::default_layout().expect("layout");
    for e in layout
        .muscles
        .iter_mut()
        .filter(|e| e.muscle == Muscle::ZygomaticusMajor)
    {
        e.side = Some(face::rig::EntrySide::Right);
    }
    let face = rig(&head, &layout);
    let rest = face.landmark_positions();
    let lm = smiling(&face).landmark_positions();
    let (right, left) = ((lm[48] - rest[48]).length(), (lm[54] - rest[54]).length());
    assert!(right > 0.2, "the right corner is pulled {right} cm");
    assert!(left < 0.25 * right, "the left one, with no zygomaticus, {left} cm");
    // A midline muscle cannot be given a side.
    let mut bad = MuscleLayout::default_layout().expect("layout");
    let p = bad.muscles.iter().position(|e| e.midline).expect("a midline entry");
    bad.muscles[p].side = Some(face::rig::EntrySide::Left);
    let err = MuscleLayout::from_json_str(&bad.to_json_string(), "side.json").expect_err("refused");
    assert!(err.to_string().contains("no side"), "{err}");
}
