//! The glTF that `animate --gltf` writes, read the way a player reads it: with the gltf crate,
//! weights sampled at each frame's time by the file's own samplers, morph deltas added to the
//! base as glTF specifies. Exact playback matches the solved frames (the OBJs); colours are
//! linear; the mouth interior fills the opening of an open jaw and moves with it. Every file is
//! checked by the Khronos validator.

mod common;

use std::path::{Path, PathBuf};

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
    let Some(text) = khronos_validate(files) else { return };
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
            "--aus",
            "6+12E",
            "--frames",
            "14",
            "--size",
            "48x48",
            "--resolution",
            "2500",
            "--out",
            "f",
            "--obj-dir",
            "objs",
            "--gltf",
            "face.glb",
            "-q",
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
        let moved = solved
            .iter()
            .zip(&rest)
            .map(|(a, b)| a.distance(*b))
            .fold(0.0f32, f32::max);
        largest_motion = largest_motion.max(moved);
    }
    // The smile really moves the face, so matching is not trivially met.
    assert!(largest_motion > 0.3, "the smile moves at most {largest_motion} cm");
    validate_clean(&[dir.join("face.glb")]);
}

#[test]
fn without_a_mode_the_gltf_is_the_exact_playback() {
    if !gpu_available() {
        return;
    }
    let dir = scratch("modes");
    let out = animate(
        &dir,
        &[
            "--aus",
            "12E",
            "--frames",
            "4",
            "--size",
            "32x32",
            "--resolution",
            "2000",
            "--out",
            "f",
            "--gltf",
            "e.glb",
            "-q",
        ],
    );
    assert!(out.status.success(), "{}", text(&out));
    let exact = Gltf::open(&dir.join("e.glb"));
    let names: Vec<String> = exact.target_names().into_iter().map(|(_, n)| n).collect();
    assert!(
        !names.is_empty() && names.iter().all(|n| n.starts_with("frame_")),
        "{names:?}"
    );

    // Gaze alone moves the eyeballs and not the skin: the file animates the eyeballs.
    let out = animate(
        &dir,
        &[
            "--aus",
            "61E+63E",
            "--frames",
            "3",
            "--size",
            "32x32",
            "--resolution",
            "2000",
            "--out",
            "g",
            "--gltf",
            "g.glb",
            "-q",
        ],
    );
    assert!(out.status.success(), "{}", text(&out));
    let g = Gltf::open(&dir.join("g.glb"));
    let last = 2.0 / 24.0;
    for eye in ["eye_left", "eye_right"] {
        // Vertex 0 is the eyeball's front pole (the pupil), the last its back pole: the pupil
        // turns to the subject's left (+x) and up, the back pole the other way (a turn about
        // the centre), and the diameter between them stays.
        let (rest, turned) = (g.positions_at(eye, 0.0), g.positions_at(eye, last));
        let back = rest.len() - 1;
        let (front, behind) = (turned[0] - rest[0], turned[back] - rest[back]);
        assert!(front.x > 0.2 && front.y > 0.2, "{eye}: the pupil moved {front}");
        assert!((front + behind).length() < 1e-3, "{eye}: front {front}, back {behind}");
        let diameter = |p: &[Vec3]| p[0].distance(p[back]);
        assert!(
            (diameter(&turned) - diameter(&rest)).abs() < 1e-3,
            "{eye} keeps its size"
        );
    }
    validate_clean(&[dir.join("e.glb"), dir.join("g.glb")]);
}

/// A mesh node posed at one time: its name, positions (cm) and triangles.
type Posed = (String, Vec<Vec3>, Vec<[u32; 3]>);

/// The first mesh a ray from `origin` along `dir` meets, as a player that culls back faces
/// shows it (glTF materials are single-sided by default): (node name, distance).
fn first_hit(meshes: &[Posed], origin: Vec3, dir: Vec3) -> Option<(String, f32)> {
    let mut best: Option<(String, f32)> = None;
    for (name, p, tris) in meshes {
        for t in tris {
            let (a, b, c) = (p[t[0] as usize], p[t[1] as usize], p[t[2] as usize]);
            // Moller-Trumbore, both sides.
            let (e1, e2) = (b - a, c - a);
            let h = dir.cross(e2);
            let det = e1.dot(h);
            // Counter-clockwise seen from the ray's origin (front-facing) only.
            if det < 1e-9 {
                continue;
            }
            let s = origin - a;
            let u = s.dot(h) / det;
            let q = s.cross(e1);
            let v = dir.dot(q) / det;
            let d = e2.dot(q) / det;
            if u < 0.0 || v < 0.0 || u + v > 1.0 || d <= 0.0 {
                continue;
            }
            if best.as_ref().is_none_or(|(_, bd)| d < *bd) {
                best = Some((name.clone(), d));
            }
        }
    }
    best
}

/// Whether `p` is inside the polygon `poly` (xy).
fn inside(poly: &[glam::Vec2], p: glam::Vec2) -> bool {
    let mut inside = false;
    for k in 0..poly.len() {
        let (a, b) = (poly[k], poly[(k + 1) % poly.len()]);
        if (a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x) {
            inside = !inside;
        }
    }
    inside
}

#[test]
fn an_open_jaw_shows_the_mouth_interior_and_the_lower_teeth_move_with_it() {
    if !gpu_available() {
        return;
    }
    // The coarsest head and the default one.
    for resolution in [1000, 7000] {
        open_jaw_at(resolution);
    }
}

/// The checks of [`an_open_jaw_shows_the_mouth_interior_and_the_lower_teeth_move_with_it`] on
/// the default head at `resolution` vertices.
fn open_jaw_at(resolution: usize) {
    let res = resolution.to_string();
    let dir = scratch(&format!("mouth-{resolution}"));
    let out = animate(
        &dir,
        &[
            "--aus",
            "27E",
            "--frames",
            "6",
            "--size",
            "48x48",
            "--resolution",
            &res,
            "--out",
            "f",
            "--gltf",
            "face.glb",
            "-q",
        ],
    );
    assert!(out.status.success(), "{}", text(&out));
    let g = Gltf::open(&dir.join("face.glb"));
    let last = 5.0 / 24.0;
    let triangles = g.meshes();
    let names: Vec<&str> = triangles.iter().map(|(n, _)| n.as_str()).collect();
    for part in ["cavity_upper", "cavity_lower", "teeth_upper", "teeth_lower", "tongue"] {
        assert!(names.contains(&part), "no {part} in {names:?}");
    }
    let meshes: Vec<Posed> = triangles
        .iter()
        .map(|(n, t)| (n.clone(), g.positions_at(n, last), t.clone()))
        .collect();

    // The mouth opening in the front view: the inner lip line of the same head (same topology).
    let head = face::generate_head(&face::HeadParams::default(), resolution).unwrap();
    let skin = &meshes.iter().find(|m| m.0 == "head").unwrap().1;
    let lip: Vec<glam::Vec2> = head.lips.inner.iter().map(|&v| skin[v as usize].truncate()).collect();
    let centre = lip.iter().copied().sum::<glam::Vec2>() / lip.len() as f32;
    let (lo, hi) = lip.iter().fold((glam::Vec2::MAX, glam::Vec2::MIN), |(lo, hi), p| {
        (lo.min(*p), hi.max(*p))
    });
    assert!(hi.y - lo.y > 1.5, "27E opens the lips {} cm", hi.y - lo.y);
    let (mut rays, mut interior) = (0, 0);
    let mut missed = Vec::new();
    for i in 0..=30 {
        for j in 0..=30 {
            let p = glam::Vec2::new(
                lo.x + (hi.x - lo.x) * i as f32 / 30.0,
                lo.y + (hi.y - lo.y) * j as f32 / 30.0,
            );
            // Well inside the opening (the lips' own edges may overhang it a little).
            if !inside(&lip, centre + (p - centre) / 0.85) {
                continue;
            }
            rays += 1;
            match first_hit(&meshes, p.extend(40.0), -Vec3::Z) {
                Some((name, _)) if name.starts_with("cavity") || name.starts_with("teeth") || name == "tongue" => {
                    interior += 1
                }
                other => missed.push((p, other.map(|o| o.0))),
            }
        }
    }
    assert!(rays > 50, "{rays} rays");
    assert!(
        missed.is_empty(),
        "{} of {rays} rays through the opening miss the mouth interior: {:?}",
        missed.len(),
        &missed[..missed.len().min(8)]
    );
    assert_eq!(interior, rays);

    // Nowhere else does the interior show, open or at rest: rays over the face outside the lips
    // meet the skin (or an eyeball) first, so neither teeth nor cavity poke through chin or cheeks.
    let outer: Vec<glam::Vec2> = head.lips.outer.iter().map(|&v| skin[v as usize].truncate()).collect();
    let oc = outer.iter().copied().sum::<glam::Vec2>() / outer.len() as f32;
    let lm = |i: usize| skin[head.landmarks.0[i] as usize];
    let (x0, x1, y0, y1) = (lm(2).x + 0.8, lm(14).x - 0.8, lm(8).y + 0.6, lm(27).y);
    let mut poked = Vec::new();
    let at_rest: Vec<Posed> = triangles
        .iter()
        .map(|(n, t)| (n.clone(), g.positions_at(n, 0.0), t.clone()))
        .collect();
    for (meshes, i) in [&meshes, &at_rest]
        .into_iter()
        .flat_map(|m| (0..=24).map(move |i| (m, i)))
    {
        for j in 0..=24 {
            let p = glam::Vec2::new(x0 + (x1 - x0) * i as f32 / 24.0, y0 + (y1 - y0) * j as f32 / 24.0);
            if inside(&outer, oc + (p - oc) / 1.15) {
                continue;
            }
            // A part pokes through where the ray meets it before the skin that faces the ray. (Below
            // the jaw line's corners a ray may miss the head altogether; where no skin faces it at
            // all, it passes through the mouth's own opening, whose corners on the coarsest head
            // reach past the scaled lip outline.)
            let skin: Vec<Posed> = meshes.iter().filter(|(n, _, _)| n == "head").cloned().collect();
            let face = first_hit(&skin, p.extend(40.0), -Vec3::Z).map(|(_, d)| d);
            match (first_hit(meshes, p.extend(40.0), -Vec3::Z), face) {
                (Some((name, d)), Some(front)) if name != "head" && !name.starts_with("eye") && d < front => {
                    poked.push((p, name))
                }
                _ => {}
            }
        }
    }
    assert!(
        poked.is_empty(),
        "at {resolution} vertices the interior shows outside the lips: {:?}",
        &poked[..poked.len().min(8)]
    );

    // The lower teeth ride the jaw down; the upper teeth stay on the skull.
    let centroid = |name: &str, t: f32| {
        let p = g.positions_at(name, t);
        p.iter().copied().sum::<Vec3>() / p.len() as f32
    };
    let lower = centroid("teeth_lower", last) - centroid("teeth_lower", 0.0);
    let upper = centroid("teeth_upper", last) - centroid("teeth_upper", 0.0);
    assert!(lower.y < -1.0, "the lower teeth move {lower} with the open jaw");
    assert!(upper.length() < 1e-4, "the upper teeth move {upper}");
    // They keep their distance to the chin (landmark 8), which the jaw carries too.
    let chin_id = head.landmarks.0[8] as usize;
    let gap = |t: f32| (g.positions_at("head", t)[chin_id] - centroid("teeth_lower", t)).length();
    assert!(
        (gap(last) - gap(0.0)).abs() < 0.5,
        "lower teeth to chin {} cm at rest, {} cm open",
        gap(0.0),
        gap(last)
    );
    validate_clean(&[dir.join("face.glb")]);
}

#[test]
fn the_gltf_colours_are_the_heads_linear_vertex_colours() {
    if !gpu_available() {
        return;
    }
    let dir = scratch("colours");
    let out = animate(
        &dir,
        &[
            "--aus",
            "1E",
            "--frames",
            "2",
            "--size",
            "32x32",
            "--resolution",
            "2500",
            "--out",
            "f",
            "--gltf",
            "c.glb",
            "-q",
        ],
    );
    assert!(out.status.success(), "{}", text(&out));
    let g = Gltf::open(&dir.join("c.glb"));
    let node = g.node("head");
    let prim = node.mesh().unwrap().primitives().next().unwrap();
    let r = prim.reader(|b| Some(&g.buffers[b.index()]));
    let colors: Vec<[f32; 3]> = r.read_colors(0).unwrap().into_rgb_f32().collect();
    let head = face::generate_head(&face::HeadParams::default(), 2500).unwrap();
    assert_eq!(
        colors, head.colors,
        "COLOR_0 is the head's colours as the renderer draws them"
    );
    // Linear values: the darkest hair is below 0.03 (its sRGB design value is about 0.13).
    let darkest = colors.iter().map(|c| c[0]).fold(1.0f32, f32::min);
    assert!(darkest < 0.03, "darkest red channel {darkest}: not linear");
    // And the skin's base colour is the linear value of the head's sRGB skin tone.
    let skin = face::color::srgb_to_linear(face::HeadParams::default().skin_color);
    let forehead = colors[head.landmarks.0[27] as usize];
    for c in 0..3 {
        assert!(
            (forehead[c] - skin[c]).abs() < 0.08,
            "nasion {forehead:?} vs skin {skin:?}"
        );
    }
    validate_clean(&[dir.join("c.glb")]);
}

#[test]
fn the_authoring_glb_has_per_au_targets_and_all_52_arkit_names_each_moving_something() {
    if !gpu_available() {
        return;
    }
    let dir = scratch("arkit");
    let out = animate(
        &dir,
        &[
            "--aus",
            "12E",
            "--frames",
            "2",
            "--size",
            "32x32",
            "--resolution",
            "2000",
            "--out",
            "f",
            "--gltf",
            "arkit.glb",
            "--gltf-mode",
            "authoring",
            "-q",
        ],
    );
    assert!(out.status.success(), "{}", text(&out));
    let g = Gltf::open(&dir.join("arkit.glb"));
    // The largest delta (cm) of every (mesh, target name), and the deltas themselves (m).
    let mut moves: Vec<(String, String, f32)> = Vec::new();
    let mut deltas: std::collections::BTreeMap<(String, String), Vec<Vec3>> = Default::default();
    for node in g.doc.nodes() {
        let Some(mesh) = node.mesh() else { continue };
        let Some(extras) = mesh.extras() else { continue };
        let v: serde_json::Value = serde_json::from_str(extras.get()).unwrap();
        let names: Vec<String> = v["targetNames"]
            .as_array()
            .into_iter()
            .flatten()
            .map(|n| n.as_str().unwrap().to_string())
            .collect();
        let prim = mesh.primitives().next().unwrap();
        let reader = prim.reader(|b| Some(&g.buffers[b.index()]));
        for (name, (pos, _, _)) in names.iter().zip(reader.read_morph_targets()) {
            let d: Vec<Vec3> = pos.unwrap().map(Vec3::from).collect();
            let largest = d.iter().map(|d| d.length() * 100.0).fold(0.0f32, f32::max);
            let node = node.name().unwrap_or("").to_string();
            moves.push((node.clone(), name.clone(), largest));
            deltas.insert((node, name.clone()), d);
        }
    }
    for b in facs::Blendshape::ALL {
        let on: Vec<&(String, String, f32)> = moves.iter().filter(|m| m.1 == b.name()).collect();
        assert!(!on.is_empty(), "no morph target named {}", b.name());
        let most = on.iter().map(|m| m.2).fold(0.0f32, f32::max);
        assert!(
            most > 0.05,
            "{} moves nothing ({most} cm at most on {:?})",
            b.name(),
            on
        );
    }
    assert_eq!(facs::Blendshape::ALL.len(), 52);
    // Gaze turns the eyeballs, the tongue shows on the tongue, the jaw slides carry the teeth.
    let on = |mesh: &str, name: &str| moves.iter().any(|m| m.0 == mesh && m.1 == name && m.2 > 0.05);
    assert!(on("eye_left", "eyeLookUpLeft") && !on("eye_right", "eyeLookUpLeft"));
    assert!(on("eye_right", "eyeLookInRight"));
    assert!(on("tongue", "tongueOut"));
    assert!(on("teeth_lower", "jawForward") && on("head", "jawForward"));
    assert!(on("teeth_lower", "jawOpen") && !on("teeth_upper", "jawOpen"));
    assert!(on("head", "cheekPuff"));
    // The jaw's and the cheeks' shapes are solves, not stand-ins: jawForward is the AU 29 pose
    // (its target the same as AU29's), jawLeft and jawRight carry the lower teeth to opposite
    // sides alike, and the air in cheekPuff moves the skin, not the teeth.
    let delta = |mesh: &str, name: &str| deltas[&(mesh.to_string(), name.to_string())].clone();
    let worst = delta("head", "jawForward")
        .iter()
        .zip(delta("head", "AU29"))
        .map(|(a, b)| (*a - b).length())
        .fold(0.0f32, f32::max);
    assert!(worst < 1.0e-7, "jawForward is AU 29's solve: {worst} m apart");
    let mean = |d: Vec<Vec3>| d.iter().sum::<Vec3>() / d.len().max(1) as f32;
    let (left, right) = (
        mean(delta("teeth_lower", "jawLeft")),
        mean(delta("teeth_lower", "jawRight")),
    );
    assert!(
        left.x > 0.004 && right.x < -0.004,
        "the lower teeth go left and right: {left} {right} m"
    );
    assert!(
        (left.x + right.x).abs() < 1.0e-4 && (left.z - right.z).abs() < 1.0e-4,
        "{left} vs {right}"
    );
    let chin_forward = delta("head", "jawForward").iter().map(|d| d.z).fold(0.0f32, f32::max);
    assert!(
        chin_forward > 0.005,
        "jawForward brings the skin forward: {chin_forward} m"
    );
    assert!(!on("teeth_lower", "cheekPuff") && !on("teeth_upper", "cheekPuff"));
    // And the per-AU targets of authoring.
    assert!(on("head", "AU12_L") && on("head", "AU12_R") && on("teeth_lower", "AU27"));
    validate_clean(&[dir.join("arkit.glb")]);
}

#[test]
fn an_exported_head_imports_back_with_its_colours_and_parts() {
    if !gpu_available() {
        return;
    }
    let dir = scratch("reimport");
    let args = ["--frames", "2", "--size", "32x32", "--aus", "12E", "-q"];
    let first = ["--resolution", "2000", "--out", "a", "--gltf", "first.glb"];
    let out = animate(&dir, &[&args[..], &first[..]].concat());
    assert!(out.status.success(), "{}", text(&out));
    // The exported head as the input: the skin is the landmarked mesh, the rest are parts.
    let second = ["--face", "first.glb", "--out", "b", "--gltf", "second.glb"];
    let out = animate(&dir, &[&args[..], &second[..]].concat());
    assert!(out.status.success(), "{}", text(&out));
    let (a, b) = (Gltf::open(&dir.join("first.glb")), Gltf::open(&dir.join("second.glb")));
    let colours = |g: &Gltf, node: &str| -> (usize, Vec<[f32; 3]>) {
        let prim = g.node(node).mesh().unwrap().primitives().next().unwrap();
        let r = prim.reader(|buf| Some(&g.buffers[buf.index()]));
        (
            r.read_positions().unwrap().count(),
            r.read_colors(0).unwrap().into_rgb_f32().collect(),
        )
    };
    for node in ["head", "eye_right", "eye_left", "teeth_upper", "teeth_lower", "tongue"] {
        let (n_a, c_a) = colours(&a, node);
        let (n_b, c_b) = colours(&b, node);
        assert_eq!(n_a, n_b, "{node}: vertex count");
        assert_eq!(c_a, c_b, "{node}: colours survive the round trip");
    }
    // The parts are at rest in the second file where the first put them at rest.
    let rest = |g: &Gltf| g.positions_at("teeth_lower", 0.0);
    for (p, q) in rest(&a).iter().zip(rest(&b)) {
        assert!(p.distance(q) < 1e-4, "teeth moved in the round trip: {p} vs {q}");
    }
    validate_clean(&[dir.join("first.glb"), dir.join("second.glb")]);
}
