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
