//! What `animate --gltf` writes, in its two modes.
//!
//! - [`GltfMode::Exact`] (the default): the solved frames themselves. Each key frame is one
//!   absolute morph target of the skin (and of each moving part: lower teeth, tongue, the
//!   cavity's bowl, the eyeballs), weighted 1 at its key and 0 elsewhere, so a player that
//!   interpolates weights linearly shows at each frame's time exactly the solved frame; frames
//!   that the blend of their neighbours reproduces within [`PLAYBACK_TOLERANCE_CM`] are not keys,
//!   and vertices within [`STILL_CM`] of rest are stored at rest (sparse deltas).
//! - [`GltfMode::Authoring`]: one target per AU and side and per ARKit name, baked from neutral,
//!   and an animation that blends the AU targets linearly by intensity (an approximation of the
//!   solved frames: the physics' masking is not linear).

use std::path::Path;

use face::export::bake::{BakedTarget, target_weights};
use face::export::gltf::{ExtraMesh, GltfExportError, GltfScene, MorphTarget, WeightsAnimation, save};
use face::export::playback::{KeyRecorder, MeshFrames, mesh_playback};
use face::parts::{HeadPart, PartPose};
use face::{Landmarks68, Mesh};
use face_render::FacePose;
use facs::AuIntensities;

/// How far (cm) a frame may be from the blend of its neighbouring keys and still be left out of
/// the keys in [`GltfMode::Exact`]; with [`STILL_CM`] at most 0.006 cm in all, within the
/// 0.01 cm that playback is tested to.
pub const PLAYBACK_TOLERANCE_CM: f32 = 0.004;

/// A vertex that moves less than this (cm) counts as at rest: in exact mode it is written at
/// rest (so deltas are sparse), adding at most this to [`PLAYBACK_TOLERANCE_CM`].
pub const STILL_CM: f32 = 0.002;

/// The two kinds of glTF `animate` writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum GltfMode {
    /// The solved frames, exactly (per-frame targets).
    #[default]
    Exact,
    /// Per-AU and ARKit targets for authoring, with a linear blend as the animation.
    Authoring,
}

/// One mesh beside the skin, owned, with its targets and weights.
#[derive(Clone, Debug)]
pub struct PartContent {
    /// Node and mesh name.
    pub name: String,
    /// The mesh at rest.
    pub mesh: Mesh,
    /// Linear RGB colours.
    pub colors: Option<Vec<[f32; 3]>>,
    /// Its morph targets.
    pub targets: Vec<MorphTarget>,
    /// Per animation key, one weight per target.
    pub weights: Option<Vec<Vec<f32>>>,
}

/// Everything one glTF holds, owned.
#[derive(Clone, Debug)]
pub struct GltfContent {
    /// The skin at rest.
    pub base: Mesh,
    /// Its linear RGB colours.
    pub colors: Option<Vec<[f32; 3]>>,
    /// The skin's morph targets.
    pub targets: Vec<MorphTarget>,
    /// The animation of all weights.
    pub animation: Option<WeightsAnimation>,
    /// The rigid parts.
    pub parts: Vec<PartContent>,
    /// The 68 landmarks.
    pub landmarks: Landmarks68,
}

impl GltfContent {
    /// Writes the content as `.glb` or `.gltf` (by `path`'s extension), atomically.
    pub fn save(&self, path: &Path) -> Result<(), GltfExportError> {
        let extras: Vec<ExtraMesh> = self
            .parts
            .iter()
            .map(|p| ExtraMesh {
                name: &p.name,
                mesh: &p.mesh,
                colors: p.colors.as_deref(),
                targets: &p.targets,
                weights: p.weights.as_deref().filter(|_| self.animation.is_some()),
            })
            .collect();
        let scene = GltfScene {
            mesh: &self.base,
            colors: self.colors.as_deref(),
            targets: &self.targets,
            animation: self.animation.as_ref().filter(|_| self.target_count() > 0),
            extra_meshes: &extras,
            landmarks68: Some(self.landmarks),
        };
        save(&scene, path)
    }

    /// How many morph targets the file holds, over all meshes.
    pub fn target_count(&self) -> usize {
        self.targets.len() + self.parts.iter().map(|p| p.targets.len()).sum::<usize>()
    }
}

/// The still parts (no targets), as an authoring or exact scene starts them.
fn still(part: &HeadPart) -> PartContent {
    PartContent {
        name: part.name.clone(),
        mesh: part.mesh.clone(),
        colors: part.colors.clone(),
        targets: Vec::new(),
        weights: None,
    }
}

/// Records the solved frames of an animation for [`GltfMode::Exact`] as they come (in order):
/// only the frames since the last key and the key frames are kept, so a long timeline costs
/// memory for its keys, not for every frame.
#[derive(Debug)]
pub struct ExactRecorder {
    times_s: Vec<f32>,
    parts: Vec<HeadPart>,
    keys: KeyRecorder,
}

impl ExactRecorder {
    /// A recorder for frames at `times_s` (one per frame) of a head with `parts`.
    pub fn new(times_s: Vec<f32>, parts: Vec<HeadPart>) -> Self {
        ExactRecorder {
            times_s,
            parts,
            keys: KeyRecorder::new(PLAYBACK_TOLERANCE_CM),
        }
    }

    /// Adds frame `index` (frames come in order), posed as `pose`.
    pub fn push(&mut self, index: usize, pose: &FacePose) {
        let time = self.times_s.get(index).copied().unwrap_or(0.0);
        let mut meshes = Vec::with_capacity(1 + self.parts.len());
        meshes.push(pose.skin.clone());
        meshes.extend(self.parts.iter().filter(|p| p.moves()).map(|p| p.placed(&pose.parts)));
        self.keys.push(time, meshes);
    }

    /// The exact playback over `base` (the skin at rest), named `name`.
    pub fn finish(self, base: Mesh, colors: Option<Vec<[f32; 3]>>, landmarks: Landmarks68, name: &str) -> GltfContent {
        let keys = self.keys.finish();
        let indices: Vec<usize> = (0..keys.len()).collect();
        let times: Vec<f32> = keys.iter().map(|k| k.1).collect();
        // Per mesh (skin, then each moving part), its positions at each key.
        let mesh_count = keys.first().map_or(0, |k| k.2.len());
        let mut per_mesh: Vec<Vec<Vec<glam::Vec3>>> = vec![Vec::with_capacity(keys.len()); mesh_count];
        let mut frame_of = Vec::with_capacity(keys.len());
        for (frame, _, meshes) in keys {
            frame_of.push(frame);
            for (m, positions) in meshes.into_iter().enumerate() {
                per_mesh[m].push(positions);
            }
        }
        let play = |rest: &[glam::Vec3], frames: &[Vec<glam::Vec3>]| {
            let mut p = mesh_playback(&MeshFrames { rest, frames }, &indices, STILL_CM);
            // Targets are named after the animation's frame, not the key.
            for t in &mut p.targets {
                if let Some(k) = t.name.strip_prefix("frame_").and_then(|k| k.parse::<usize>().ok()) {
                    t.name = format!("frame_{:04}", frame_of[k]);
                }
            }
            p
        };
        let mut meshes = per_mesh.into_iter();
        let skin = meshes.next().map(|f| play(&base.positions, &f)).unwrap_or_default();
        let mut out_parts = Vec::with_capacity(self.parts.len());
        for part in &self.parts {
            let mut content = still(part);
            if part.moves()
                && let Some(frames) = meshes.next()
            {
                let p = play(&part.mesh.positions, &frames);
                if !p.targets.is_empty() {
                    content.targets = p.targets;
                    content.weights = Some(p.weights);
                }
            }
            out_parts.push(content);
        }
        let animation = WeightsAnimation {
            name: name.to_string(),
            times_s: times,
            weights: skin.weights,
        };
        let animated = !skin.targets.is_empty() || out_parts.iter().any(|p| !p.targets.is_empty());
        GltfContent {
            base,
            colors,
            animation: animated.then_some(animation),
            targets: skin.targets,
            parts: out_parts,
            landmarks,
        }
    }
}

/// The authoring scene: the baked `targets` on the skin and, on each moving part, one target of
/// the same name wherever that pose moves it; with `animation` (name, times, AU intensities per
/// frame) a linear blend of the AU targets.
pub fn authoring(
    base: Mesh,
    colors: Option<Vec<[f32; 3]>>,
    parts: &[HeadPart],
    landmarks: Landmarks68,
    targets: &[BakedTarget],
    animation: Option<(&str, &[f32], &[AuIntensities])>,
) -> GltfContent {
    let weights: Option<Vec<Vec<f32>>> =
        animation.map(|(_, _, frames)| frames.iter().map(|i| target_weights(targets, i)).collect());
    let rest = PartPose::REST;
    let mut out_parts = Vec::with_capacity(parts.len());
    for part in parts {
        let mut content = still(part);
        if part.moves() {
            let at_rest = part.placed(&rest);
            let mut used = Vec::new();
            for (k, t) in targets.iter().enumerate() {
                let positions = part.placed(&t.parts);
                if positions.iter().zip(&at_rest).any(|(a, b)| a.distance(*b) > STILL_CM) {
                    used.push(k);
                    content.targets.push(MorphTarget {
                        name: t.name.clone(),
                        positions,
                    });
                }
            }
            if !used.is_empty() {
                content.weights = weights
                    .as_ref()
                    .map(|w| w.iter().map(|key| used.iter().map(|&k| key[k]).collect()).collect());
            } else {
                content.targets.clear();
            }
        }
        out_parts.push(content);
    }
    // The skin's targets: those that move it (gaze and tongue shapes live on their parts only).
    let on_skin: Vec<usize> = (0..targets.len())
        .filter(|&k| {
            targets[k]
                .positions
                .iter()
                .zip(&base.positions)
                .any(|(a, b)| a.distance(*b) > STILL_CM)
        })
        .collect();
    let morphs: Vec<MorphTarget> = on_skin
        .iter()
        .map(|&k| MorphTarget {
            name: targets[k].name.clone(),
            positions: targets[k].positions.clone(),
        })
        .collect();
    let animation = animation
        .zip(weights)
        .map(|((name, times, _), weights)| WeightsAnimation {
            name: name.to_string(),
            times_s: times.to_vec(),
            weights: weights
                .iter()
                .map(|key| on_skin.iter().map(|&k| key[k]).collect())
                .collect(),
        });
    GltfContent {
        base,
        colors,
        targets: morphs,
        animation: animation.filter(|a| !a.times_s.is_empty()),
        parts: out_parts,
        landmarks,
    }
}
