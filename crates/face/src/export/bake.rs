//! Baking a simulated face into morph targets for other engines, and the glTF file around them.
//!
//! Targets, in this order:
//!
//! 1. one per action unit of the catalogue that moves the face (the contraction AUs with
//!    muscles, plus 19, 25, 26, 27, 29, 30, 33, 34, 43 and 45) and per side where FACS scores it on
//!    one side: `AU12_L`, `AU12_R` (subject's left and right), or `AU26` for codes scored on
//!    both sides only. Each is the skin after posing from neutral to that AU alone at intensity E (1.0).
//!    A bilateral AU in an animation drives both its `_L` and `_R` targets.
//! 2. one per ARKit-52 blendshape whose action units move the skin, named by its ARKit name
//!    (`mouthSmileLeft`, `browInnerUp`, `jawOpen`, ...), baked from the AUs the facs crate maps it
//!    to at weight 1 (`mouthSmileLeft` is the same shape as `AU12_L`; `browInnerUp` is AU 1 on
//!    both sides posed together). Engines that drive ARKit names (three.js reads
//!    `extras.targetNames` into `morphTargetDictionary`) find them by name; animations written
//!    here leave them at 0 and drive the AU targets.
//!
//!    `jawForward`, `jawLeft` and `jawRight` are solved like the rest: the jaw body glides (AU 29,
//!    30) and the flesh follows; `cheekPuff` is AU 34 on both sides, the air's pressure on the
//!    cheeks solved with the lips pressed. `tongueOut` is AU 19: the jaw drops a little and the
//!    lips part (solved), and the tongue slides out between them.
//! 3. the ARKit shapes the net has nothing for, posed by kinematics (see [`bake_targets`]):
//!    `eyeLook*` (the eyeballs turn; the skin stays); with these every one of the 52 ARKit names
//!    moves the skin or a part (eyeballs, teeth, tongue).
//!
//! Solved targets whose skin moves less than a micrometre (AUs without a muscle in the rig) are
//! left out.

use std::collections::BTreeMap;

use facs::{
    ActionUnit, AuIntensities, AuKind, Blendshape, Laterality, MuscleTable, Side, aus_from_blendshapes, catalogue,
};
use glam::Vec3;
use rayon::prelude::*;

use crate::parts::PartPose;
use crate::rig::{Face, RigError};

/// What a baked target stands for, and so how an animation drives it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TargetDrive {
    /// An action unit on one side (`Some`) or both (`None`, for codes FACS scores bilaterally).
    Au(ActionUnit, Option<Side>),
    /// An ARKit blendshape (left at 0 by the animations written here).
    Arkit(Blendshape),
}

/// One baked morph target: its name, what drives it, and the skin positions when fully on.
#[derive(Clone, Debug)]
pub struct BakedTarget {
    /// The name engines show (`AU12_L`, `AU26`, `mouthSmileLeft`).
    pub name: String,
    /// What it stands for.
    pub drive: TargetDrive,
    /// Skin positions, one per vertex in the mesh's order, cm.
    pub positions: Vec<Vec3>,
    /// Where the pose puts the rigid parts (jaw, gaze, tongue), for their own targets.
    pub parts: PartPose,
}

/// Whether an AU moves the face when posed alone: contraction codes with muscles, tongue show
/// (the jaw drops a little and the lips part to let the tongue out), the lips part,
/// jaw drop, mouth stretch, jaw thrust and sideways (the jaw's glide), cheek blow and puff (air
/// pressure), eyes closed and blink.
pub fn moves_face(au: ActionUnit) -> bool {
    let info = au.info();
    (info.kind == AuKind::Contraction && !info.muscles.is_empty())
        || matches!(info.number, 19 | 25 | 26 | 27 | 29 | 30 | 33 | 34 | 43 | 45)
}

/// The AU targets to bake: `(name, AU, side)`.
pub fn au_target_list() -> Vec<(String, ActionUnit, Option<Side>)> {
    let mut out = Vec::new();
    for info in catalogue() {
        let Some(au) = ActionUnit::new(info.number) else {
            continue;
        };
        if !moves_face(au) {
            continue;
        }
        if info.unilateral {
            out.push((format!("AU{}_L", info.number), au, Some(Side::Left)));
            out.push((format!("AU{}_R", info.number), au, Some(Side::Right)));
        } else {
            out.push((format!("AU{}", info.number), au, None));
        }
    }
    out
}

fn laterality(side: Option<Side>) -> Laterality {
    match side {
        Some(Side::Left) => Laterality::Left,
        Some(Side::Right) => Laterality::Right,
        None => Laterality::Both,
    }
}

/// A canonical key of an intensity set, to bake each distinct pose once.
fn key(i: &AuIntensities) -> String {
    let mut parts: Vec<String> = i
        .iter()
        .filter(|(_, _, v)| *v > 0.0)
        .map(|(au, lat, v)| format!("{}{}:{v:.4}", lat.prefix(), au.number()))
        .collect();
    parts.sort();
    parts.join("+")
}

/// A solved pose: the skin's positions and where it puts the rigid parts.
type SolvedPose = (Vec<Vec3>, PartPose);

/// Bakes every target from `neutral` (a relaxed face, left as it is): the distinct poses are
/// solved in parallel on clones, each by [`Face::settle_status`] (a target is an end, not a
/// frame). `on_done` is called after each solve (for a progress bar).
/// The kinematic ARKit shapes follow the solved ones (see the module docs).
pub fn bake_targets(
    neutral: &Face,
    table: &MuscleTable,
    on_done: &(dyn Fn() + Sync),
) -> Result<Vec<BakedTarget>, RigError> {
    let mut wanted: Vec<(String, TargetDrive, AuIntensities)> = Vec::new();
    for (name, au, side) in au_target_list() {
        let mut i = AuIntensities::new();
        i.set(au, laterality(side), 1.0);
        wanted.push((name, TargetDrive::Au(au, side), i));
    }
    for &b in Blendshape::ALL {
        let i = aus_from_blendshapes([(b, 1.0)]);
        if i.iter().any(|(au, _, v)| v > 0.0 && moves_face(au)) {
            wanted.push((b.name().to_string(), TargetDrive::Arkit(b), i));
        }
    }
    let mut poses: BTreeMap<String, AuIntensities> = BTreeMap::new();
    for (_, _, i) in &wanted {
        poses.entry(key(i)).or_insert_with(|| i.clone());
    }
    let poses: Vec<(String, AuIntensities)> = poses.into_iter().collect();
    let solved: Vec<Result<(String, SolvedPose), RigError>> = poses
        .par_iter()
        .map(|(k, i)| {
            let mut face = neutral.clone();
            let (m, r) = i.to_status(table);
            face.settle_status(&m, &r)?;
            on_done();
            Ok((k.clone(), (face.skin_positions(), PartPose::of(&face))))
        })
        .collect();
    let mut by_key = BTreeMap::new();
    for s in solved {
        let (k, p) = s?;
        by_key.insert(k, p);
    }
    let base = neutral.skin_positions();
    let scale = (neutral.landmark_positions()[36] - neutral.landmark_positions()[45]).length() / 9.6;
    let mut out = Vec::new();
    let rest = PartPose::of(neutral);
    for (name, drive, i) in wanted {
        let (positions, parts) = by_key.get(&key(&i)).cloned().unwrap_or_else(|| (base.clone(), rest));
        let moved = positions
            .iter()
            .zip(&base)
            .map(|(a, b)| (*a - *b).length())
            .fold(0.0f32, f32::max);
        if moved > 1e-4 * scale.max(1e-3) {
            out.push(BakedTarget {
                name,
                drive,
                positions,
                parts,
            });
        }
    }
    let solved: Vec<String> = out.iter().map(|t| t.name.clone()).collect();
    out.extend(
        kinematic_targets(&base, rest)
            .into_iter()
            .filter(|t| !solved.contains(&t.name)),
    );
    Ok(out)
}

/// The ARKit shapes that the tension net has nothing for, posed by kinematics: gaze
/// (`eyeLook*`: the eyeballs turn by [`crate::parts::GAZE_DEG`]), and `tongueOut` as the tongue's
/// slide alone where the solved AU 19 target is missing (a rig whose skin AU 19 does not move).
fn kinematic_targets(base: &[Vec3], rest: PartPose) -> Vec<BakedTarget> {
    let mut out = Vec::new();
    let mut push = |b: Blendshape, positions: Vec<Vec3>, parts: PartPose| {
        out.push(BakedTarget {
            name: b.name().to_string(),
            drive: TargetDrive::Arkit(b),
            positions,
            parts,
        });
    };
    use Blendshape::*;
    for (b, eye, yaw, pitch) in [
        (EyeLookUpRight, 0, 0.0, 1.0),
        (EyeLookDownRight, 0, 0.0, -1.0),
        (EyeLookInRight, 0, 1.0, 0.0),
        (EyeLookOutRight, 0, -1.0, 0.0),
        (EyeLookUpLeft, 1, 0.0, 1.0),
        (EyeLookDownLeft, 1, 0.0, -1.0),
        (EyeLookInLeft, 1, -1.0, 0.0),
        (EyeLookOutLeft, 1, 1.0, 0.0),
    ] {
        let mut parts = rest;
        parts.eye_rotation[eye] = crate::parts::gaze(yaw, pitch, 0.0, eye);
        push(b, base.to_vec(), parts);
    }
    let mut parts = rest;
    parts.tongue_out = 1.0;
    push(TongueOut, base.to_vec(), parts);
    out
}

/// How many distinct poses [`bake_targets`] solves (for sizing a progress bar).
pub fn bake_pose_count() -> usize {
    let mut keys = std::collections::BTreeSet::new();
    for (_, au, side) in au_target_list() {
        let mut i = AuIntensities::new();
        i.set(au, laterality(side), 1.0);
        keys.insert(key(&i));
    }
    for &b in Blendshape::ALL {
        let i = aus_from_blendshapes([(b, 1.0)]);
        if i.iter().any(|(au, _, v)| v > 0.0 && moves_face(au)) {
            keys.insert(key(&i));
        }
    }
    keys.len()
}

/// The weight of each target for AU intensities `i`: an AU target gets its AU's value on its
/// side (both sides' value for a bilateral AU); ARKit targets get 0.
pub fn target_weights(targets: &[BakedTarget], i: &AuIntensities) -> Vec<f32> {
    targets
        .iter()
        .map(|t| match t.drive {
            TargetDrive::Au(au, Some(side)) => i.on_side(au, side),
            TargetDrive::Au(au, None) => i.max_either_side(au),
            TargetDrive::Arkit(_) => 0.0,
        })
        .map(|w| w.clamp(0.0, 1.0))
        .collect()
}
