//! Facts about the generated default head: landmark geometry in iBUG order, mesh validity,
//! the eye and mouth openings, presets, resolution, and the rig hints.

// Landmark numbers are the domain's indices: loops over them read as the iBUG ranges.
#![allow(clippy::needless_range_loop)]

use std::collections::HashMap;
use std::sync::OnceLock;

use face::{GeneratedHead, HeadError, HeadParams, Landmarks68, Region, generate_head};
use glam::Vec3;

fn head() -> &'static GeneratedHead {
    static HEAD: OnceLock<GeneratedHead> = OnceLock::new();
    HEAD.get_or_init(|| generate_head(&HeadParams::default(), 8_000).expect("default head"))
}

fn lm(head: &GeneratedHead) -> [Vec3; 68] {
    head.landmarks
        .positions(&head.mesh.positions)
        .expect("landmarks in range")
}

#[test]
fn landmarks_follow_ibug_sides_and_order() {
    let h = head();
    let p = lm(h);
    for i in 36..42 {
        assert!(p[i].x < 0.0, "right eye landmark {i} must have x < 0: {}", p[i]);
    }
    for i in 42..48 {
        assert!(p[i].x > 0.0, "left eye landmark {i} must have x > 0: {}", p[i]);
    }
    for i in 17..22 {
        assert!(p[i].x < 0.0 && p[i + 5].x > 0.0, "brows {i}, {}", i + 5);
    }
    assert!(p[0].x < -5.0 && p[16].x > 5.0, "jaw line ends at the sides");
    for i in 0..8 {
        assert!(
            p[i].y > p[i + 1].y && p[16 - i].y > p[15 - i].y,
            "jaw line runs down to the chin, {i}"
        );
    }
    for i in 3..8 {
        assert!(
            p[i].x < p[i + 1].x && p[16 - i].x > p[15 - i].x,
            "jaw line runs right to left, {i}"
        );
    }
    for i in 27..30 {
        assert!(p[i].y > p[i + 1].y, "nose bridge runs down, {i}");
    }
    assert!(p[31].x < p[32].x && p[32].x < p[33].x && p[33].x < p[34].x && p[34].x < p[35].x);
    assert!(
        p[37].y > p[41].y && p[38].y > p[40].y,
        "right upper lid above the lower"
    );
    assert!(p[43].y > p[47].y && p[44].y > p[46].y, "left upper lid above the lower");
    assert!(
        p[51].y > p[62].y && p[62].y > p[66].y && p[66].y > p[57].y,
        "lips stack"
    );
}

#[test]
fn eye_and_mouth_corners_sit_at_the_chosen_widths() {
    let h = head();
    let p = lm(h);
    let params = HeadParams::default();
    let biocular = p[45].x - p[36].x;
    let intercanthal = p[42].x - p[39].x;
    let mouth = p[54].x - p[48].x;
    assert!((biocular - params.biocular_width).abs() < 0.02, "biocular {biocular}");
    assert!(
        (intercanthal - params.intercanthal_width).abs() < 0.02,
        "intercanthal {intercanthal}"
    );
    assert!((mouth - params.mouth_width).abs() < 0.02, "mouth width {mouth}");
    for i in [36, 39, 42, 45] {
        assert!(p[i].y.abs() < 1e-3, "canthus {i} on the eye line");
    }
    let fissure = p[37].y.max(p[38].y) - p[41].y.min(p[40].y);
    assert!((0.6..1.2).contains(&fissure), "palpebral fissure {fissure}");
}

#[test]
fn nose_tip_is_most_forward_chin_lowest_brows_above_eyes() {
    let p = lm(head());
    for i in 0..68 {
        if i != 30 {
            assert!(p[30].z > p[i].z, "nose tip must be in front of landmark {i}");
        }
        if i != 8 {
            assert!(p[8].y < p[i].y, "chin must be below landmark {i}");
        }
    }
    let eye_top = (36..48).map(|i| p[i].y).fold(f32::MIN, f32::max);
    for i in 17..27 {
        assert!(p[i].y > eye_top + 0.5, "brow {i} above the eyes");
    }
    let n_sn = p[27].y - p[33].y;
    assert!((n_sn - 5.0).abs() < 0.3, "n-sn {n_sn}");
}

#[test]
fn head_is_left_right_symmetric() {
    let h = head();
    let p = lm(h);
    for i in 0..68 {
        let m = p[Landmarks68::mirror(i)];
        let d = (p[i] - Vec3::new(-m.x, m.y, m.z)).length();
        assert!(
            d < 1e-3,
            "landmark {i} mirrors {} within 1e-3 cm (off by {d})",
            Landmarks68::mirror(i)
        );
    }
    let bb = h.mesh.bounding_box().unwrap();
    assert!((bb.min.x + bb.max.x).abs() < 1e-3);
}

#[test]
fn skin_is_a_valid_outward_manifold() {
    let h = head();
    let mesh = &h.mesh;
    mesh.validate().unwrap();
    for t in 0..mesh.triangle_count() {
        assert!(mesh.triangle_area(t) > 1e-6, "triangle {t} is degenerate");
    }
    let mut directed: HashMap<(u32, u32), u32> = HashMap::new();
    for tri in &mesh.triangles {
        for k in 0..3 {
            *directed.entry((tri[k], tri[(k + 1) % 3])).or_default() += 1;
        }
    }
    assert!(
        directed.values().all(|&n| n == 1),
        "each directed edge once: consistent winding, manifold"
    );
    let volume = mesh.signed_volume();
    assert!(volume > 2000.0 && volume < 6000.0, "head volume {volume} cm^3");
    let tip = h.landmarks.0[Landmarks68::NOSE_TIP] as usize;
    assert!(
        mesh.normals[tip].z > 0.8,
        "nose tip normal points +z: {}",
        mesh.normals[tip]
    );
    let size = mesh.bounding_box().unwrap().size();
    assert!((16.0..20.0).contains(&size.x), "width across the ears {}", size.x);
    assert!((18.0..23.0).contains(&size.z), "head depth {}", size.z);
    let skull_width = mesh
        .positions
        .iter()
        .zip(&h.regions)
        .filter(|(_, r)| **r != Region::Ear)
        .map(|(p, _)| p.x.abs())
        .fold(0.0f32, f32::max)
        * 2.0;
    assert!(
        (skull_width - HeadParams::default().head_width).abs() < 0.8,
        "head width {skull_width}"
    );
}

#[test]
fn openings_at_the_eyes_mouth_and_neck() {
    let h = head();
    let loops = h.mesh.boundary_loops();
    assert_eq!(loops.len(), 4, "two eyes, the mouth and the neck cut");
    let lm = &h.landmarks.0;
    let find = |v: u32| loops.iter().position(|l| l.contains(&v));
    let right = find(lm[36]).expect("right eye opening");
    assert_eq!(find(lm[39]), Some(right));
    assert!([37, 38, 40, 41].iter().all(|&i| find(lm[i]) == Some(right)));
    let left = find(lm[42]).expect("left eye opening");
    assert_eq!(find(lm[45]), Some(left));
    let mouth = find(lm[48]).expect("mouth opening");
    assert_eq!(find(lm[54]), Some(mouth));
    assert!((61..68).filter(|&i| i != 64).all(|i| find(lm[i]) == Some(mouth)));
    assert_ne!(right, left);
    let neck = (0..4).find(|i| ![right, left, mouth].contains(i)).unwrap();
    let ys: Vec<f32> = loops[neck].iter().map(|&v| h.mesh.positions[v as usize].y).collect();
    let (lo, hi) = ys.iter().fold((f32::MAX, f32::MIN), |(a, b), &y| (a.min(y), b.max(y)));
    assert!(
        hi - lo < 0.05 && hi < lm_y(h, 8) - 3.0,
        "neck cut is level, below the chin"
    );
    // The lid and lip loops name exactly the boundary of each opening.
    let mut lids: Vec<u32> = h.lids[0].upper.iter().chain(&h.lids[0].lower).copied().collect();
    lids.sort_unstable();
    lids.dedup();
    let mut ring = loops[right].clone();
    ring.sort_unstable();
    assert_eq!(lids, ring);
    let mut inner = h.lips.inner.clone();
    inner.sort_unstable();
    let mut ring = loops[mouth].clone();
    ring.sort_unstable();
    assert_eq!(inner, ring);
    assert_eq!(h.lips.outer.len(), h.lips.inner.len());
}

/// Triangles whose normal points against the mean normal of their corners: folds in the surface.
fn folded_triangles(h: &GeneratedHead) -> usize {
    let m = &h.mesh;
    m.triangles
        .iter()
        .filter(|t| {
            let [a, b, c] = t.map(|v| m.positions[v as usize]);
            let face = (b - a).cross(c - a);
            let corners: Vec3 = t.iter().map(|&v| m.normals[v as usize]).sum();
            face.dot(corners) <= 0.0
        })
        .count()
}

#[test]
fn surface_has_no_folds() {
    assert_eq!(folded_triangles(head()), 0);
}

fn lm_y(h: &GeneratedHead, i: usize) -> f32 {
    h.landmarks.position(i, &h.mesh.positions).unwrap().y
}

#[test]
fn skin_stays_outside_the_eyeballs() {
    let h = head();
    for (k, eye) in h.eyes.iter().enumerate() {
        let expected_x = if k == 0 { -3.2 } else { 3.2 };
        assert!((eye.centre.x - expected_x).abs() < 1e-4);
        assert!((eye.radius - 1.2).abs() < 1e-6);
        let inside = h
            .mesh
            .positions
            .iter()
            .filter(|p| p.distance(eye.centre) < eye.radius)
            .count();
        assert_eq!(inside, 0, "eye {k}: skin vertices inside the eyeball");
        eye.mesh.validate().unwrap();
        assert!(eye.regions.contains(&face::EyeRegion::Iris) && eye.regions.contains(&face::EyeRegion::Pupil));
        // The eyeball shows through the opening: the cornea is behind the lids' front but in
        // front of the eye corners.
        let cornea = eye.centre.z + eye.radius;
        let corner = h.mesh.positions[h.landmarks.0[if k == 0 { 36 } else { 45 }] as usize];
        assert!(cornea > corner.z, "cornea in front of the outer corner");
    }
}

#[test]
fn presets_differ_but_share_topology() {
    let heads: Vec<(&str, GeneratedHead)> = HeadParams::presets()
        .into_iter()
        .map(|(name, p)| (name, generate_head(&p, 2_000).unwrap()))
        .collect();
    for (name, h) in &heads[1..] {
        assert!(h.mesh.triangles == heads[0].1.mesh.triangles, "{name} topology");
        let moved = h
            .mesh
            .positions
            .iter()
            .zip(&heads[0].1.mesh.positions)
            .filter(|(a, b)| a.distance(**b) > 0.1)
            .count();
        assert!(moved > h.mesh.vertex_count() / 2, "{name} differs from average");
        h.mesh.validate().unwrap();
        assert_eq!(h.mesh.boundary_loops().len(), 4, "{name} openings");
    }
    for (name, h) in &heads {
        // Only the mouth corners double as inner corners (48 = 60, 54 = 64).
        let mut ids = h.landmarks.0.to_vec();
        ids.sort_unstable();
        ids.dedup();
        assert_eq!(ids.len(), 66, "{name}: distinct landmarks at 2k");
    }
}

#[test]
fn resolution_scales_the_vertex_count() {
    for target in [2_000usize, 100_000] {
        let h = generate_head(&HeadParams::default(), target).unwrap();
        let n = h.mesh.vertex_count() as f32;
        assert!((n / target as f32 - 1.0).abs() < 0.1, "{target} -> {n}");
        assert_eq!(h.regions.len(), h.mesh.vertex_count());
        assert_eq!(h.colors.len(), h.mesh.vertex_count());
        assert_eq!(h.jaw_weights.len(), h.mesh.vertex_count());
        assert_eq!(h.tissue_depth_cm.len(), h.mesh.vertex_count());
        assert_eq!(h.mesh.boundary_loops().len(), 4);
        assert_eq!(folded_triangles(&h), 0, "{target}: folds");
        let ear_front = h
            .mesh
            .positions
            .iter()
            .zip(&h.regions)
            .filter(|(_, r)| **r == Region::Ear)
            .map(|(p, _)| p.z)
            .fold(f32::MIN, f32::max);
        assert!(
            h.jaw_hinge.left.z > ear_front + 0.3,
            "{target}: hinge in front of the ear"
        );
    }
}

#[test]
fn invalid_parameters_and_resolutions_are_typed_errors() {
    let nan = HeadParams {
        nose_length: f32::NAN,
        ..HeadParams::default()
    };
    assert!(matches!(
        generate_head(&nan, 2_000),
        Err(HeadError::InvalidParam {
            name: "nose_length",
            ..
        })
    ));
    let negative = HeadParams {
        head_width: -15.0,
        ..HeadParams::default()
    };
    assert!(matches!(
        generate_head(&negative, 2_000),
        Err(HeadError::InvalidParam { name: "head_width", .. })
    ));
    assert!(matches!(
        generate_head(&HeadParams::default(), 10),
        Err(HeadError::Resolution { requested: 10, .. })
    ));
    let crossed = HeadParams {
        intercanthal_width: 4.5,
        biocular_width: 7.5,
        ..HeadParams::default()
    };
    assert!(matches!(
        generate_head(&crossed, 2_000),
        Err(HeadError::Inconsistent(_))
    ));
}

#[test]
fn regions_and_colours_mark_the_features() {
    let h = head();
    let at = |i: usize| h.regions[h.landmarks.0[i] as usize];
    assert_eq!(at(30), Region::Nose);
    assert_eq!(at(51), Region::UpperLip);
    assert_eq!(at(57), Region::LowerLip);
    assert_eq!(at(19), Region::Brow);
    assert_eq!(at(24), Region::Brow);
    assert_eq!(at(37), Region::UpperLid);
    assert_eq!(at(41), Region::LowerLid);
    for r in [
        Region::Scalp,
        Region::Forehead,
        Region::Cheek,
        Region::Chin,
        Region::Jaw,
        Region::Neck,
    ] {
        assert!(h.regions.contains(&r), "{r:?} present");
    }
    let color = |i: usize| h.colors[h.landmarks.0[i] as usize];
    let redness = |c: [f32; 3]| c[0] / c[1];
    let cheek = h.colors[h.regions.iter().position(|&r| r == Region::Cheek).unwrap()];
    assert!(redness(color(57)) > redness(cheek) * 1.2, "lower lip redder than cheek");
    let brightness = |c: [f32; 3]| c.iter().sum::<f32>();
    assert!(
        brightness(color(19)) < 0.6 * brightness(cheek),
        "brow darker than cheek: {} vs {}",
        brightness(color(19)),
        brightness(cheek)
    );
}

#[test]
fn jaw_weights_follow_the_mandible() {
    let h = head();
    let w = |i: usize| h.jaw_weights[h.landmarks.0[i] as usize];
    for i in [8, 57, 66, 56, 58] {
        assert!(w(i) > 0.95, "landmark {i} moves with the jaw: {}", w(i));
    }
    for i in [62, 51, 33, 30, 27, 36, 45] {
        assert!(w(i) < 0.05, "landmark {i} stays with the skull: {}", w(i));
    }
    assert!(h.jaw_weights.iter().all(|w| (0.0..=1.0).contains(w)));
    let hinge = h.jaw_hinge;
    assert!(hinge.axis().x > 0.99, "hinge axis runs right to left");
    let span = hinge.left.x - hinge.right.x;
    assert!((8.0..12.0).contains(&span), "intercondylar distance {span}");
    let p = lm(h);
    assert!((hinge.left.y - p[16].y).abs() < 0.6 && hinge.left.z < p[16].z);
}

#[test]
fn tissue_depth_is_thin_on_the_bridge_and_thick_on_cheeks_and_lips() {
    let h = head();
    let d = |i: usize| h.tissue_depth_cm[h.landmarks.0[i] as usize];
    let rhinion = d(29);
    assert!(rhinion < 0.5, "nose bridge {rhinion}");
    for i in [51, 57, 33] {
        assert!(d(i) > 0.8, "landmark {i}: {}", d(i));
        assert!(d(i) > 2.0 * rhinion);
    }
    assert!(h.tissue_depth_cm.iter().all(|&t| t > 0.1 && t < 2.5));
}
