//! Exact playback of solved frames in glTF: one absolute morph target per key frame, weighted
//! one-hot at its key, so that a player that interpolates weights linearly (as glTF specifies)
//! shows at every key exactly the solved shape, and between two keys the straight blend of them.
//!
//! Frames that the blend of their neighbouring keys reproduces within a tolerance are left out
//! of the keys (a held apex, a linear stretch), so long steady passages cost nothing.

use glam::Vec3;

use super::gltf::MorphTarget;

/// The frames of one mesh: its rest positions and its positions in every frame (cm).
#[derive(Debug, Clone, Copy)]
pub struct MeshFrames<'a> {
    /// Positions at rest, the mesh the targets are relative to.
    pub rest: &'a [Vec3],
    /// Per frame, one position per vertex of `rest`.
    pub frames: &'a [Vec<Vec3>],
}

/// The morph targets and per-key weights of one mesh for a list of keys.
#[derive(Debug, Clone, Default)]
pub struct MeshPlayback {
    /// One target per key at which the mesh is away from rest (`frame_0012`, ...).
    pub targets: Vec<MorphTarget>,
    /// Per key, one weight per target (1 on the key's own target, 0 elsewhere).
    pub weights: Vec<Vec<f32>>,
}

/// Longest run of frames between two keys that [`key_frames`] tries to bridge (bounds its work).
const MAX_RUN: usize = 48;

/// The frames to keep as keys: the first and the last, and every frame that the straight blend
/// (in time) of the keys around it would miss by more than `tolerance_cm` on any mesh.
///
/// `times_s` holds one strictly increasing time per frame; every mesh has one entry per frame.
pub fn key_frames(times_s: &[f32], meshes: &[MeshFrames], tolerance_cm: f32) -> Vec<usize> {
    let n = times_s.len();
    if n <= 2 {
        return (0..n).collect();
    }
    let bridged = |a: usize, b: usize| -> bool {
        let span = times_s[b] - times_s[a];
        (a + 1..b).all(|i| {
            let s = if span > 0.0 {
                (times_s[i] - times_s[a]) / span
            } else {
                0.0
            };
            meshes.iter().all(|m| {
                let (pa, pb, pi) = (&m.frames[a], &m.frames[b], &m.frames[i]);
                pa.iter()
                    .zip(pb)
                    .zip(pi)
                    .all(|((&x, &y), &p)| (x + (y - x) * s).distance(p) <= tolerance_cm)
            })
        })
    };
    let mut keys = vec![0];
    let mut a = 0;
    while a < n - 1 {
        let mut b = a + 1;
        while b + 1 < n && b + 1 - a <= MAX_RUN && bridged(a, b + 1) {
            b += 1;
        }
        keys.push(b);
        a = b;
    }
    keys
}

/// [`key_frames`] one frame at a time, for animations too long to hold: it keeps the frames
/// since the last key (at most 49) and every key frame, and picks the same keys.
#[derive(Debug, Clone)]
pub struct KeyRecorder {
    tolerance_cm: f32,
    /// Every key so far: (frame index, time, per-mesh positions).
    keys: Vec<(usize, f32, Vec<Vec<Vec3>>)>,
    /// The frames after the last key, in order: (frame index, time, per-mesh positions).
    window: Vec<(usize, f32, Vec<Vec<Vec3>>)>,
    next: usize,
}

impl KeyRecorder {
    /// A recorder that leaves out frames the blend of their neighbouring keys reproduces within
    /// `tolerance_cm`.
    pub fn new(tolerance_cm: f32) -> Self {
        KeyRecorder {
            tolerance_cm,
            keys: Vec::new(),
            window: Vec::new(),
            next: 0,
        }
    }

    /// Whether the straight blend from the last key to `end` reproduces every frame between.
    fn bridged(&self, end: &(usize, f32, Vec<Vec<Vec3>>)) -> bool {
        let Some((_, ta, a)) = self.keys.last() else {
            return true;
        };
        let span = end.1 - ta;
        let inner = &self.window[..self.window.len().saturating_sub(1)];
        inner.iter().all(|(_, t, frame)| {
            let s = if span > 0.0 { (t - ta) / span } else { 0.0 };
            a.iter().zip(&end.2).zip(frame).all(|((pa, pb), pi)| {
                pa.iter()
                    .zip(pb)
                    .zip(pi)
                    .all(|((&x, &y), &p)| (x + (y - x) * s).distance(p) <= self.tolerance_cm)
            })
        })
    }

    /// Adds the next frame: its time (after the previous frame's) and each mesh's positions.
    pub fn push(&mut self, time_s: f32, meshes: Vec<Vec<Vec3>>) {
        let frame = (self.next, time_s, meshes);
        self.next += 1;
        if self.keys.is_empty() {
            self.keys.push(frame);
            return;
        }
        self.window.push(frame);
        let end = self.window.last().cloned();
        let ok = self.window.len() <= MAX_RUN && end.as_ref().is_some_and(|e| self.bridged(e));
        if !ok && self.window.len() >= 2 {
            // The frame before this one becomes a key; the run starts again from it.
            let last = self.window.pop();
            if let Some(key) = self.window.pop() {
                self.keys.push(key);
            }
            self.window.clear();
            self.window.extend(last);
        }
    }

    /// The keys: frame indices, times and per-mesh positions (the last frame is always a key).
    pub fn finish(mut self) -> Vec<(usize, f32, Vec<Vec<Vec3>>)> {
        if let Some(last) = self.window.pop() {
            self.keys.push(last);
        }
        self.keys
    }
}

/// The targets and weights of `mesh` at `keys`: a target for each key whose frame differs from
/// rest by more than `still_cm` somewhere, named `frame_NNNN` after the frame, with the vertices
/// that stay within `still_cm` of rest put at rest.
pub fn mesh_playback(mesh: &MeshFrames, keys: &[usize], still_cm: f32) -> MeshPlayback {
    let mut targets = Vec::new();
    let mut own: Vec<Option<usize>> = Vec::with_capacity(keys.len());
    for &k in keys {
        let frame = &mesh.frames[k];
        let moved = frame.iter().zip(mesh.rest).any(|(p, r)| p.distance(*r) > still_cm);
        if moved {
            own.push(Some(targets.len()));
            // Vertices within `still_cm` of rest are written at rest, so the target's deltas
            // are sparse: only what really moves is stored.
            let positions = frame
                .iter()
                .zip(mesh.rest)
                .map(|(&p, &r)| if p.distance(r) > still_cm { p } else { r })
                .collect();
            targets.push(MorphTarget {
                name: format!("frame_{k:04}"),
                positions,
            });
        } else {
            own.push(None);
        }
    }
    let weights = own
        .iter()
        .map(|o| {
            let mut w = vec![0.0f32; targets.len()];
            if let Some(t) = *o {
                w[t] = 1.0;
            }
            w
        })
        .collect();
    MeshPlayback { targets, weights }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_recorder_picks_the_keys_that_key_frames_picks() {
        let rest = vec![Vec3::ZERO; 1];
        let times: Vec<f32> = (0..120).map(|i| i as f32 / 24.0).collect();
        // A ramp, a hold, a wobble, a long linear stretch (past the longest run).
        let y = |i: usize| match i {
            0..=9 => i as f32,
            10..=29 => 9.0,
            30..=49 => 9.0 + ((i as f32) * 0.7).sin(),
            _ => 9.0 - 0.05 * (i - 50) as f32,
        };
        let frames: Vec<Vec<Vec3>> = (0..120).map(|i| vec![Vec3::Y * y(i)]).collect();
        let mesh = MeshFrames {
            rest: &rest,
            frames: &frames,
        };
        let batch = key_frames(&times, &[mesh], 1e-3);
        let mut rec = KeyRecorder::new(1e-3);
        for (i, f) in frames.iter().enumerate() {
            rec.push(times[i], vec![f.clone()]);
        }
        let online: Vec<usize> = rec.finish().iter().map(|k| k.0).collect();
        assert_eq!(online, batch);
        assert!(batch.len() < 60, "{batch:?}");
    }

    #[test]
    fn a_linear_stretch_needs_only_its_ends_and_a_bend_keeps_its_corner() {
        let rest = vec![Vec3::ZERO; 2];
        let times: Vec<f32> = (0..9).map(|i| i as f32 / 8.0).collect();
        // Up linearly until frame 4, then held.
        let frames: Vec<Vec<Vec3>> = (0..9).map(|i| vec![Vec3::Y * (i.min(4) as f32), Vec3::ZERO]).collect();
        let mesh = MeshFrames {
            rest: &rest,
            frames: &frames,
        };
        assert_eq!(key_frames(&times, &[mesh], 1e-4), vec![0, 4, 8]);
        let play = mesh_playback(&mesh, &[0, 4, 8], 1e-6);
        // Frame 0 is at rest: no target of its own.
        assert_eq!(play.targets.len(), 2);
        assert_eq!(play.weights, vec![vec![0.0, 0.0], vec![1.0, 0.0], vec![0.0, 1.0]]);
    }
}
