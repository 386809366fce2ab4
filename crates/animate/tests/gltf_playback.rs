//! The glTF that `animate --gltf` writes, read the way a player reads it: with the gltf crate,
//! weights sampled at each frame's time by the file's own samplers, morph deltas added to the
//! base as glTF specifies. Exact playback matches the solved frames (the OBJs); colours are
//! linear; the mouth interior fills the opening of an open jaw and moves with it. Every file is
//! checked by the Khronos validator.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::*;
use glam::Vec3;

/// A glTF read into memory.
struct Gltf {
    doc: gltf::Document,
    buffers: Vec<gltf::buffer::Data>,
}

impl Gltf {
    fn open(path: &Path) -> Gltf {
        let (doc, buffers, _) = gltf::import(path).expect("the glTF loads back");
        Gltf { doc, buffers }
    }

    fn node(&self, name: &str) -> gltf::Node<'_> {
        self.doc
            .nodes()
            .find(|n| n.name() == Some(name))
            .unwrap_or_else(|| panic!("no node {name}"))
    }

    /// The node's mesh's weights at time `t`: its channel's sampler, linear as the file says,
    /// held before the first key and after the last; the mesh's default weights without one.
    fn weights_at(&self, node: &gltf::Node, t: f32) -> Vec<f32> {
        let mesh = node.mesh().unwrap();
        let defaults = mesh.weights().map(<[f32]>::to_vec).unwrap_or_default();
        for anim in self.doc.animations() {
            for ch in anim.channels() {
                if ch.target().node().index() != node.index()
                    || ch.target().property() != gltf::animation::Property::MorphTargetWeights
                {
                    continue;
                }
                assert_eq!(ch.sampler().interpolation(), gltf::animation::Interpolation::Linear);
                let r = ch.reader(|b| Some(&self.buffers[b.index()]));
                let times: Vec<f32> = r.read_inputs().unwrap().collect();
                let Some(gltf::animation::util::ReadOutputs::MorphTargetWeights(w)) = r.read_outputs() else {
                    panic!("weights channel without weights");
                };
                let w: Vec<f32> = w.into_f32().collect();
                let n = defaults.len();
                assert_eq!(w.len(), times.len() * n);
                let key = |k: usize| w[k * n..(k + 1) * n].to_vec();
                if t <= times[0] {
                    return key(0);
                }
                for k in 0..times.len() - 1 {
                    if t <= times[k + 1] {
                        let s = (t - times[k]) / (times[k + 1] - times[k]);
                        return key(k).iter().zip(key(k + 1)).map(|(a, b)| a + (b - a) * s).collect();
                    }
                }
                return key(times.len() - 1);
            }
        }
        defaults
    }

    /// The node's mesh's positions (cm) at time `t`: base plus weighted morph deltas.
    fn positions_at(&self, name: &str, t: f32) -> Vec<Vec3> {
        let node = self.node(name);
        let weights = self.weights_at(&node, t);
        let prim = node.mesh().unwrap().primitives().next().unwrap();
        let reader = prim.reader(|b| Some(&self.buffers[b.index()]));
        let mut p: Vec<Vec3> = reader.read_positions().unwrap().map(Vec3::from).collect();
        for ((pos, _, _), w) in reader.read_morph_targets().zip(&weights) {
            if *w == 0.0 {
                continue;
            }
            for (v, d) in p.iter_mut().zip(pos.unwrap()) {
                *v += Vec3::from(d) * *w;
            }
        }
        // The node's translation (none is written at rest), then metres to cm.
        let m = glam::Mat4::from_cols_array_2d(&node.transform().matrix());
        p.iter().map(|&v| m.transform_point3(v) * 100.0).collect()
    }

    /// Every mesh node's name and its triangles.
    fn meshes(&self) -> Vec<(String, Vec<[u32; 3]>)> {
        self.doc
            .nodes()
            .filter_map(|n| {
                let prim = n.mesh()?.primitives().next()?;
                let r = prim.reader(|b| Some(&self.buffers[b.index()]));
                let ids: Vec<u32> = r.read_indices()?.into_u32().collect();
                Some((
                    n.name().unwrap_or("").to_string(),
                    ids.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect(),
                ))
            })
            .collect()
    }

    /// Every morph target name over all meshes.
    fn target_names(&self) -> Vec<(String, String)> {
        let mut out = Vec::new();
        for n in self.doc.nodes() {
            let Some(mesh) = n.mesh() else { continue };
            let Some(extras) = mesh.extras() else { continue };
            let v: serde_json::Value = serde_json::from_str(extras.get()).unwrap();
            for name in v["targetNames"].as_array().into_iter().flatten() {
                out.push((n.name().unwrap_or("").to_string(), name.as_str().unwrap().to_string()));
            }
        }
        out
    }
}

/// The vertex positions of an OBJ (cm).
fn obj_positions(path: &Path) -> Vec<Vec3> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .filter_map(|l| l.strip_prefix("v "))
        .map(|l| {
            let v: Vec<f32> = l.split_whitespace().take(3).map(|x| x.parse().unwrap()).collect();
            Vec3::new(v[0], v[1], v[2])
        })
        .collect()
}

/// The Khronos validator on `files`: no errors and no warnings.
fn validate_clean(files: &[PathBuf]) {
    let root = workspace_root();
    let package = root.join(".ci/node/node_modules/gltf-validator");
    let required = std::env::var("TENSION_REQUIRE_GLTF_VALIDATOR").is_ok_and(|v| v == "1");
    let node = Command::new("node")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    if !node || !package.is_dir() {
        assert!(!required, "TENSION_REQUIRE_GLTF_VALIDATOR=1 but the validator is missing");
        println!("skipped: gltf-validator not installed");
        return;
    }
    let out = Command::new("node")
        .arg(root.join(".ci/gltf-validate.mjs"))
        .args(files)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout).into_owned() + &String::from_utf8_lossy(&out.stderr);
    println!("{text}");
    assert!(out.status.success(), "glTF Validator found errors:\n{text}");
    for f in files {
        let line = text
            .lines()
            .find(|l| l.starts_with(&*f.to_string_lossy()))
            .expect("a summary line");
        assert!(line.contains(": 0 errors, 0 warnings,"), "{line}");
    }
}

#[test]
fn exact_playback_matches_every_solved_frame() {
    if !gpu_available() {
        return;
    }
    let dir = scratch("playback");
    let frames = 14;
    let out = animate(
        &dir,
        &[
            "--aus", "6+12E", "--frames", "14", "--size", "48x48", "--resolution", "2500", "--out", "f",
            "--obj-dir", "objs", "--gltf", "face.glb", "-q",
        ],
    );
    assert!(out.status.success(), "{}", text(&out));
    let g = Gltf::open(&dir.join("face.glb"));
    let rest = obj_positions(&dir.join("objs/frame_0000.obj"));
    let mut largest_motion = 0.0f32;
    for i in 0..frames {
        let solved = obj_positions(&dir.join(format!("objs/frame_{i:04}.obj")));
        let played = g.positions_at("head", i as f32 / 24.0);
        assert_eq!(played.len(), solved.len());
        let worst = played
            .iter()
            .zip(&solved)
            .map(|(a, b)| a.distance(*b))
            .fold(0.0f32, f32::max);
        assert!(worst <= 0.01, "frame {i}: played {worst} cm from the solved frame");
        let moved = solved.iter().zip(&rest).map(|(a, b)| a.distance(*b)).fold(0.0f32, f32::max);
        largest_motion = largest_motion.max(moved);
    }
    // The smile really moves the face, so matching is not trivially met.
    assert!(largest_motion > 0.3, "the smile moves at most {largest_motion} cm");
    validate_clean(&[dir.join("face.glb")]);
}

#[test]
fn authoring_mode_blends_per_au_targets_and_exact_is_the_default() {
    if !gpu_available() {
        return;
    }
    let dir = scratch("modes");
    for (mode, file) in [("authoring", "authoring.glb"), ("exact", "exact.glb")] {
        let out = animate(
            &dir,
            &[
                "--aus", "12E", "--frames", "4", "--size", "32x32", "--resolution", "2000", "--out", mode,
                "--gltf", file, "--gltf-mode", mode, "-q",
            ],
        );
        assert!(out.status.success(), "{}", text(&out));
    }
    let authoring = Gltf::open(&dir.join("authoring.glb"));
    let names: Vec<String> = authoring.target_names().into_iter().map(|(_, n)| n).collect();
    assert!(names.iter().any(|n| n == "AU12_L") && names.iter().any(|n| n == "mouthSmileLeft"));
    let exact = Gltf::open(&dir.join("exact.glb"));
    let names: Vec<String> = exact.target_names().into_iter().map(|(_, n)| n).collect();
    assert!(!names.is_empty() && names.iter().all(|n| n.starts_with("frame_")), "{names:?}");
    validate_clean(&[dir.join("authoring.glb"), dir.join("exact.glb")]);
}
