//! Import of the shared reference heads (ICT FaceKit, MediaPipe canonical face) from the folder
//! named by `TENSION_FACES_DIR`. Unset: the tests say they skipped. Set but files missing: fail.

use std::path::PathBuf;

use face::{Landmarks68, load_head, load_obj};

fn faces_dir(test: &str) -> Option<PathBuf> {
    match std::env::var_os("TENSION_FACES_DIR") {
        Some(dir) => Some(PathBuf::from(dir)),
        None => {
            println!("{test}: skipped: TENSION_FACES_DIR is not set");
            None
        }
    }
}

#[test]
fn ict_head_imports_with_its_68_landmarks() {
    let Some(dir) = faces_dir("ict_head_imports_with_its_68_landmarks") else {
        return;
    };
    let obj = dir.join("ict-facekit/ict_skin_face_headneck.obj");
    let json = dir.join("ict-facekit/landmarks.json");
    let head = load_head(&obj, Some(&json)).unwrap_or_else(|e| panic!("{e}"));
    let mesh = &head.mesh;
    assert_eq!(mesh.vertex_count(), 11_248);
    assert_eq!(mesh.triangle_count(), 2 * 11_144, "11,144 quads, each split in two");
    mesh.validate().unwrap();
    let landmarks = head.landmarks.expect("landmarks from the JSON");
    assert_eq!(landmarks.0[0], 1225, "first id as in landmarks.json");
    assert_eq!(landmarks.0[51], 0, "upper lip id as in landmarks.json");
    let p = landmarks.positions(&mesh.positions).unwrap();
    let centre = |range: std::ops::Range<usize>| {
        let n = range.len() as f32;
        range.map(|i| p[i]).sum::<glam::Vec3>() / n
    };
    let right = centre(Landmarks68::RIGHT_EYE);
    let left = centre(Landmarks68::LEFT_EYE);
    assert!((right.x + 3.17).abs() < 0.35, "right eye centre x {}", right.x);
    assert!((left.x - 3.17).abs() < 0.35, "left eye centre x {}", left.x);
    assert!(p[30].z > p[27].z && p[8].y < p[51].y, "nose forward, chin down");
    let mut holes: Vec<usize> = mesh.boundary_loops().iter().map(Vec::len).collect();
    holes.sort_unstable();
    assert_eq!(holes, vec![42, 42, 54, 74], "eyes, neck cut and mouth");
    let tip = landmarks.0[30] as usize;
    assert!(
        mesh.normals[tip].z > 0.5,
        "nose tip normal faces +z: {}",
        mesh.normals[tip]
    );
}

#[test]
fn mediapipe_canonical_face_imports() {
    let Some(dir) = faces_dir("mediapipe_canonical_face_imports") else {
        return;
    };
    let obj = dir.join("mediapipe-canonical/canonical_face_model.obj");
    let mesh = load_obj(&obj).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(mesh.vertex_count(), 468);
    assert_eq!(mesh.triangle_count(), 898);
    mesh.validate().unwrap();
    assert!(mesh.uvs.is_some(), "the canonical face has uvs");
    assert_eq!(mesh.boundary_loops().len(), 1, "one boundary: the face oval");
    let head = load_head(&obj, None).unwrap();
    assert!(head.landmarks.is_none());
}
