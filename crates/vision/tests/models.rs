//! MediaPipe's face models run in pure Rust as Google's own interpreter runs them: on the same
//! input, every output within 1e-3 of LiteRT's (`tools/litert_reference.py` wrote them), and bad
//! input is a typed error.

use vision::{ANCHORS, DETECTOR_SIDE, FaceModels, MESH_POINTS, MESH_SIDE, VisionError};

/// The pseudo-random image of `tools/litert_reference.py`: values in [0, 1).
fn lcg_image(side: usize) -> Vec<f32> {
    let mut x: u32 = 12345;
    (0..side * side * 3)
        .map(|_| {
            x = x.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            ((x >> 8) as f64 / f64::from(1u32 << 24)) as f32
        })
        .collect()
}

fn reference(name: &str) -> Vec<f32> {
    let path = format!("{}/tests/data/{name}.bin", env!("CARGO_MANIFEST_DIR"));
    let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    bytes
        .chunks_exact(4)
        .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
        .collect()
}

/// Largest difference and largest reference magnitude.
fn compare(got: &[f32], want: &[f32]) -> (f32, f32) {
    assert_eq!(got.len(), want.len());
    let err = got.iter().zip(want).map(|(a, b)| (a - b).abs()).fold(0.0, f32::max);
    (err, want.iter().map(|v| v.abs()).fold(0.0, f32::max))
}

#[test]
fn the_detector_matches_litert() {
    let models = FaceModels::load().expect("the bundled models load");
    let image: Vec<f32> = lcg_image(DETECTOR_SIDE).iter().map(|v| 2.0 * v - 1.0).collect();
    let raw = models.detect(&image).expect("detector runs");
    assert_eq!(raw.regressors.len(), ANCHORS);
    let flat: Vec<f32> = raw.regressors.iter().flatten().copied().collect();
    let (err, scale) = compare(&flat, &reference("detector_out0"));
    assert!(
        scale > 10.0 && err < 1e-3,
        "regressors: max difference {err} (largest {scale})"
    );
    let (err, scale) = compare(&raw.scores, &reference("detector_out1"));
    assert!(
        scale > 1.0 && err < 1e-3,
        "scores: max difference {err} (largest {scale})"
    );
}

#[test]
fn the_face_mesh_matches_litert() {
    let models = FaceModels::load().expect("the bundled models load");
    let raw = models.mesh(&lcg_image(MESH_SIDE)).expect("face mesh runs");
    assert_eq!(raw.points.len(), MESH_POINTS);
    let flat: Vec<f32> = raw.points.iter().flatten().copied().collect();
    let (err, scale) = compare(&flat, &reference("mesh_out0"));
    assert!(
        scale > 10.0 && err < 1e-3,
        "landmarks: max difference {err} (largest {scale})"
    );
    let want = reference("mesh_out1")[0];
    assert!((raw.score - want).abs() < 1e-3, "score {} against {want}", raw.score);
}

#[test]
fn bad_input_is_a_typed_error() {
    let models = FaceModels::load().expect("the bundled models load");
    match models.detect(&[0.0; 10]) {
        Err(VisionError::InputSize { got: 10, expected, .. }) => assert_eq!(expected, 128 * 128 * 3),
        other => panic!("a short input: {other:?}"),
    }
    let mut image = vec![0.5f32; MESH_SIDE * MESH_SIDE * 3];
    image[7] = f32::NAN;
    match models.mesh(&image) {
        Err(VisionError::NotFinite { index: 7, .. }) => {}
        other => panic!("a NaN: {other:?}"),
    }
    let message = models.detect(&[0.0; 10]).expect_err("short").to_string();
    assert!(message.contains("128 x 128"), "{message}");
}

#[test]
fn anchors_are_the_detectors_grid() {
    let a = vision::anchors();
    assert_eq!(a.len(), ANCHORS);
    // The first two share the top-left cell of the 16 x 16 grid; the last six the bottom-right
    // cell of the 8 x 8 grid.
    assert_eq!(a[0], [0.5 / 16.0, 0.5 / 16.0]);
    assert_eq!(a[1], a[0]);
    assert_eq!(a[ANCHORS - 1], [7.5 / 8.0, 7.5 / 8.0]);
    assert!(a.iter().all(|c| c.iter().all(|v| (0.0..1.0).contains(v))));
}

/// The astronaut photograph (`tools/fetch_test_images.py`), 512 x 512, scaled to `side` as RGB.
fn astronaut(side: u32) -> Vec<u8> {
    let path = format!("{}/tests/data/astronaut.png", env!("CARGO_MANIFEST_DIR"));
    let img = image::open(&path).unwrap_or_else(|e| panic!("{path}: {e}")).to_rgb8();
    image::imageops::resize(&img, side, side, image::imageops::FilterType::Triangle).into_raw()
}

#[test]
fn the_detector_finds_the_astronauts_face() {
    let models = FaceModels::load().expect("the bundled models load");
    let rgb: Vec<f32> = astronaut(DETECTOR_SIDE as u32)
        .iter()
        .map(|&c| f32::from(c) / 127.5 - 1.0)
        .collect();
    let faces = models.detect(&rgb).expect("detector runs").faces(0.5);
    assert_eq!(faces.len(), 1, "one face: {faces:?}");
    let face = faces[0];
    assert!(face.score > 0.8, "a clear face: {}", face.score);
    // Checked by hand on the 512 x 512 photograph (pixels): the subject's right eye, left eye,
    // nose tip and mouth centre.
    let by_hand = [[203.0, 101.0], [247.0, 108.0], [222.0, 125.0], [219.0, 146.0]];
    for (k, want) in by_hand.iter().enumerate() {
        let got = face.keypoints[k].map(|v| v * 512.0);
        let off = ((got[0] - want[0]).powi(2) + (got[1] - want[1]).powi(2)).sqrt();
        assert!(off < 8.0, "keypoint {k} at {got:?}, by hand {want:?}: {off:.1} px off");
        for (axis, v) in want.iter().enumerate() {
            let (lo, hi) = (
                face.centre[axis] - 0.5 * face.size[axis],
                face.centre[axis] + 0.5 * face.size[axis],
            );
            assert!(
                (lo * 512.0..hi * 512.0).contains(v),
                "keypoint {k} inside the box {face:?}"
            );
        }
    }
}

#[test]
fn the_face_mesh_finds_the_astronauts_features() {
    let models = FaceModels::load().expect("the bundled models load");
    let rgb: Vec<f32> = astronaut(DETECTOR_SIDE as u32)
        .iter()
        .map(|&c| f32::from(c) / 127.5 - 1.0)
        .collect();
    let face = models.detect(&rgb).expect("detector runs").faces(0.5)[0];
    let crop = vision::FaceCrop::around(&face, 512, 512);
    let full = astronaut(512);
    let mesh = models
        .mesh(&crop.sample(&full, 512, 512).expect("crop"))
        .expect("face mesh runs");
    assert!(mesh.score > 0.0, "the mesh sees a face: logit {}", mesh.score);
    let pts = mesh.in_image(&crop);
    // Checked by hand on the 512 x 512 photograph (pixels): the corners of the subject's right eye
    // (outer, inner), of the left eye (inner, outer), and of the mouth (right, left).
    let by_hand = [
        (33, [195.0, 101.0]),
        (133, [214.0, 104.0]),
        (362, [237.0, 105.0]),
        (263, [257.0, 104.0]),
        (61, [202.0, 139.0]),
        (291, [246.0, 143.0]),
    ];
    for (k, want) in by_hand {
        let got = pts[k];
        let off = ((got[0] - want[0]).powi(2) + (got[1] - want[1]).powi(2)).sqrt();
        assert!(off < 5.0, "landmark {k} at {got:?}, by hand {want:?}: {off:.1} px off");
    }
}

/// `rgb` (`side` square) turned by `angle` radians about its centre (clockwise on screen),
/// bilinear, black outside; and where a point of the original lands.
fn turned(rgb: &[u8], side: u32, angle: f32) -> (Vec<u8>, impl Fn([f32; 2]) -> [f32; 2] + use<>) {
    let n = side as usize;
    let c = side as f32 / 2.0;
    let (sin, cos) = angle.sin_cos();
    let at = |x: isize, y: isize, k: usize| -> f32 {
        if x < 0 || y < 0 || x as usize >= n || y as usize >= n {
            0.0
        } else {
            f32::from(rgb[(y as usize * n + x as usize) * 3 + k])
        }
    };
    let mut out = vec![0u8; n * n * 3];
    for y in 0..n {
        for x in 0..n {
            // The source of output pixel (x, y): turned back by the angle.
            let (dx, dy) = (x as f32 + 0.5 - c, y as f32 + 0.5 - c);
            let (sx, sy) = (c + dx * cos + dy * sin - 0.5, c - dx * sin + dy * cos - 0.5);
            let (x0, y0) = (sx.floor(), sy.floor());
            let (tx, ty) = (sx - x0, sy - y0);
            let (x0, y0) = (x0 as isize, y0 as isize);
            for k in 0..3 {
                let top = at(x0, y0, k) * (1.0 - tx) + at(x0 + 1, y0, k) * tx;
                let bottom = at(x0, y0 + 1, k) * (1.0 - tx) + at(x0 + 1, y0 + 1, k) * tx;
                out[(y * n + x) * 3 + k] = (top * (1.0 - ty) + bottom * ty).round() as u8;
            }
        }
    }
    let to = move |p: [f32; 2]| {
        let (dx, dy) = (p[0] - c, p[1] - c);
        [c + dx * cos - dy * sin, c + dx * sin + dy * cos]
    };
    (out, to)
}

#[test]
fn the_crop_follows_a_turned_head() {
    let models = FaceModels::load().expect("the bundled models load");
    let (full, to) = turned(&astronaut(512), 512, 25f32.to_radians());
    let small = image::imageops::resize(
        &image::RgbImage::from_raw(512, 512, full.clone()).expect("image"),
        DETECTOR_SIDE as u32,
        DETECTOR_SIDE as u32,
        image::imageops::FilterType::Triangle,
    );
    let rgb: Vec<f32> = small.iter().map(|&c| f32::from(c) / 127.5 - 1.0).collect();
    let faces = models.detect(&rgb).expect("detector runs").faces(0.5);
    assert_eq!(faces.len(), 1, "one face: {faces:?}");
    let crop = vision::FaceCrop::around(&faces[0], 512, 512);
    assert!(
        (crop.angle.to_degrees() - 25.0).abs() < 6.0,
        "the crop turns with the head: {} degrees",
        crop.angle.to_degrees()
    );
    let mesh = models
        .mesh(&crop.sample(&full, 512, 512).expect("crop"))
        .expect("face mesh runs");
    let pts = mesh.in_image(&crop);
    // The hand-marked eye and mouth corners of the upright photograph, turned with it.
    for (k, upright) in [
        (33, [195.0, 101.0]),
        (263, [257.0, 104.0]),
        (61, [202.0, 139.0]),
        (291, [246.0, 143.0]),
    ] {
        let want = to(upright);
        let got = pts[k];
        let off = ((got[0] - want[0]).powi(2) + (got[1] - want[1]).powi(2)).sqrt();
        assert!(
            off < 6.0,
            "landmark {k} at {got:?}, the turned hand mark {want:?}: {off:.1} px off"
        );
    }
}
