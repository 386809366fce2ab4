//! Hostile and broken input (issue 14): each crafted file in `tests/fixtures/hostile/` (and a
//! few built here) gives one typed error naming the place, never a panic, a device read, a file
//! outside the head's folder, unbounded memory, or a silently wrong mesh.

use std::path::{Path, PathBuf};

use face::rig::{MuscleLayout, RigConfig, RigError, RigInput};
use face::{Face, HeadParams, ImportError, Landmarks68, Mesh, Place, generate_head, load_gltf, load_head, load_obj};
use glam::Vec3;

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/hostile")
        .join(name)
}

/// A fresh empty folder for this test process and `name`.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("face-hostile-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn place_text(err: &ImportError) -> String {
    match err {
        ImportError::Syntax { place, .. }
        | ImportError::IndexOutOfRange { place, .. }
        | ImportError::Unsupported { place, .. }
        | ImportError::TooLarge { place, .. }
        | ImportError::BufferUri { place, .. } => place.to_string(),
        _ => String::new(),
    }
}

#[test]
fn buffer_uris_outside_the_folder_devices_and_schemes_are_refused_without_reading() {
    for name in [
        "buffer_dev_zero.gltf",
        "buffer_dev_urandom.gltf",
        "buffer_absolute.gltf",
        "buffer_file_scheme.gltf",
        "inner/buffer_parent.gltf",
        "inner/buffer_escaped_parent.gltf",
    ] {
        let err = load_gltf(&fixture(name)).unwrap_err();
        assert!(matches!(err, ImportError::BufferUri { .. }), "{name}: {err:?}");
        let text = err.to_string();
        assert!(text.contains("buffers[0].uri"), "{name}: {text}");
        // Nothing about the target leaks: no size of /etc/passwd or of secret.bin.
        assert!(
            !text.contains("received") && !text.contains("bytes but"),
            "{name}: {text}"
        );
    }
}

#[test]
fn a_link_out_of_the_folder_is_refused_and_a_file_inside_is_read_up_to_its_byte_length() {
    let dir = scratch("links");
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(fixture("triangle.gltf")).unwrap()).unwrap();
    let data_uri = doc["buffers"][0]["uri"].as_str().unwrap();
    let payload = data_uri.split_once(";base64,").unwrap().1;
    // The triangle's bytes, followed by more that byteLength does not cover.
    let bytes = decode(payload);
    let mut long = bytes.clone();
    long.extend_from_slice(&[0xAB; 1000]);
    std::fs::write(dir.join("tri.bin"), &long).unwrap();
    let mut external = doc.clone();
    external["buffers"][0]["uri"] = "tri.bin".into();
    std::fs::write(dir.join("external.gltf"), external.to_string()).unwrap();
    let head = load_gltf(&dir.join("external.gltf")).expect("a buffer beside the file loads");
    assert_eq!(head.mesh.vertex_count(), 3);
    assert_eq!(head.mesh.triangles, vec![[0, 1, 2]]);

    #[cfg(unix)]
    {
        std::os::unix::fs::symlink("/etc/hostname", dir.join("link.bin")).unwrap();
        let mut linked = doc.clone();
        linked["buffers"][0]["uri"] = "link.bin".into();
        std::fs::write(dir.join("linked.gltf"), linked.to_string()).unwrap();
        let err = load_gltf(&dir.join("linked.gltf")).unwrap_err();
        assert!(matches!(err, ImportError::BufferUri { .. }), "{err:?}");
    }
    // A buffer file shorter than byteLength says so, without its size.
    std::fs::write(dir.join("tri.bin"), &bytes[..10]).unwrap();
    let err = load_gltf(&dir.join("external.gltf")).unwrap_err();
    assert!(err.to_string().contains("shorter than"), "{err}");
}

fn decode(b64: &str) -> Vec<u8> {
    let value = |c: u8| match c {
        b'A'..=b'Z' => c - b'A',
        b'a'..=b'z' => c - b'a' + 26,
        b'0'..=b'9' => c - b'0' + 52,
        b'+' => 62,
        _ => 63,
    } as u32;
    let text = b64.trim_end_matches('=').as_bytes();
    let mut out = Vec::new();
    for chunk in text.chunks(4) {
        let mut acc = 0u32;
        for (k, &c) in chunk.iter().enumerate() {
            acc |= value(c) << (18 - 6 * k);
        }
        out.extend_from_slice(&acc.to_be_bytes()[1..chunk.len()]);
    }
    out
}

#[test]
fn malformed_gltf_that_panicked_inside_the_gltf_crate_is_a_typed_error_naming_the_place() {
    for (name, says) in [
        (
            "stride_smaller_than_element.gltf",
            "byteStride 4 is smaller than one element",
        ),
        ("missing_accessor.gltf", "accessor index 7 out of range"),
        ("float_indices.gltf", "SCALAR"),
        ("byte_positions.gltf", "VEC3 of FLOAT"),
        ("indices_overrun_view.gltf", "overrun"),
    ] {
        let err = load_gltf(&fixture(name)).unwrap_err();
        let text = err.to_string();
        assert!(text.contains(says), "{name}: {text}");
        assert!(
            place_text(&err).contains("meshes[0].primitives[0]"),
            "{name}: the place is named: {text}"
        );
    }
    // The control: the same triangle, well formed, loads.
    let head = load_gltf(&fixture("triangle.gltf")).unwrap();
    assert_eq!(head.mesh.triangles, vec![[0, 1, 2]]);
}

#[test]
fn one_mesh_listed_many_times_is_refused_by_the_vertex_limit_before_it_is_read() {
    let dir = scratch("repeated");
    let n = 600usize;
    let mut doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(fixture("triangle.gltf")).unwrap()).unwrap();
    // One accessor of n vertices (the bytes need not be a mesh), listed by 2,000 meshes.
    let len = n * 12;
    doc["buffers"][0] = serde_json::json!({
        "uri": format!("data:application/octet-stream;base64,{}", "A".repeat(len / 3 * 4)),
        "byteLength": len
    });
    doc["bufferViews"] = serde_json::json!([{ "buffer": 0, "byteLength": len }]);
    doc["accessors"] = serde_json::json!([{
        "bufferView": 0, "componentType": 5126, "count": n, "type": "VEC3", "min": [0, 0, 0], "max": [0, 0, 0]
    }]);
    let mesh = serde_json::json!({ "primitives": [{ "attributes": { "POSITION": 0 } }] });
    doc["meshes"] = serde_json::Value::Array(vec![mesh; 2000]);
    let path = dir.join("repeated.gltf");
    std::fs::write(&path, doc.to_string()).unwrap();
    let err = load_gltf(&path).unwrap_err();
    assert!(matches!(err, ImportError::TooLarge { .. }), "{err:?}");
    assert!(err.to_string().contains("1000000 vertices"), "{err}");
}

#[test]
fn glb_headers_that_lie_about_their_lengths_are_syntax_errors() {
    let dir = scratch("glb");
    let mut cases: Vec<(&str, Vec<u8>)> = Vec::new();
    let header = |length: u32| {
        let mut b = b"glTF".to_vec();
        b.extend_from_slice(&2u32.to_le_bytes());
        b.extend_from_slice(&length.to_le_bytes());
        b
    };
    cases.push(("short-length", header(4)));
    let mut past_end = header(40);
    past_end.extend_from_slice(&[0; 8]);
    cases.push(("length-past-end", past_end));
    let mut chunk_past_end = header(28);
    chunk_past_end.extend_from_slice(&1000u32.to_le_bytes());
    chunk_past_end.extend_from_slice(b"JSON");
    chunk_past_end.extend_from_slice(b"{}  ");
    cases.push(("chunk-past-end", chunk_past_end));
    for (name, bytes) in cases {
        let path = dir.join(format!("{name}.glb"));
        std::fs::write(&path, bytes).unwrap();
        let err = load_gltf(&path).unwrap_err();
        assert!(
            matches!(&err, ImportError::Syntax { place: Place::Item(p), .. } if p == "GLB container"),
            "{name}: {err:?}"
        );
    }
}

#[test]
fn a_byte_order_mark_does_not_hide_the_first_vertex_of_an_obj() {
    let mesh = load_obj(&fixture("bom.obj")).unwrap();
    assert_eq!(mesh.vertex_count(), 4);
    assert_eq!(mesh.positions[0], Vec3::ZERO);
    assert_eq!(mesh.triangles, vec![[0, 1, 2], [1, 3, 2]]);
}

#[test]
fn devices_folders_and_pipes_are_never_read_as_meshes() {
    let dir = scratch("special");
    std::fs::create_dir_all(dir.join("folder.obj")).unwrap();
    let err = load_head(&dir.join("folder.obj"), None).unwrap_err();
    assert!(matches!(err, ImportError::NotReadable { .. }), "{err:?}");
    #[cfg(unix)]
    {
        std::os::unix::fs::symlink("/dev/zero", dir.join("zero.glb")).unwrap();
        let err = load_head(&dir.join("zero.glb"), None).unwrap_err();
        assert!(matches!(err, ImportError::NotReadable { .. }), "{err:?}");
        std::os::unix::fs::symlink("/dev/urandom", dir.join("random.obj")).unwrap();
        let err = load_head(&dir.join("random.obj"), None).unwrap_err();
        assert!(matches!(err, ImportError::NotReadable { .. }), "{err:?}");
    }
}

#[test]
fn an_obj_past_the_vertex_limit_is_refused_naming_the_line() {
    let limit = face::import::limits::MAX_VERTICES;
    let text = "v 0 0 0\n".repeat(limit + 1);
    let err = face::parse_obj(text.as_bytes(), Path::new("big.obj")).unwrap_err();
    assert!(
        matches!(&err, ImportError::TooLarge { place: Place::Line(l), .. } if *l == limit + 1),
        "{err:?}"
    );
}

#[test]
fn fractional_and_huge_landmark_ids_are_reported_as_written() {
    let err = face::load_landmarks_json(&fixture("landmarks_fractional.json"), 100).unwrap_err();
    assert!(
        matches!(&err, ImportError::LandmarkNotAnId { found, place: Place::Item(p), .. } if found == "12.5" && p == "landmarks68[12]"),
        "{err:?}"
    );
    let err = face::load_landmarks_json(&fixture("landmarks_huge.json"), 100).unwrap_err();
    let text = err.to_string();
    assert!(
        (text.contains("1e23") || text.contains("1e+23")) && !text.contains("9223372036854775807"),
        "{text}"
    );
    // A 5 MB entry is not echoed whole.
    let dir = scratch("long-entry");
    let path = dir.join("long.json");
    let mut ids: Vec<serde_json::Value> = (0..68).map(serde_json::Value::from).collect();
    ids[5] = "x".repeat(5 << 20).into();
    std::fs::write(&path, serde_json::json!({ "landmarks68": ids }).to_string()).unwrap();
    let text = face::load_landmarks_json(&path, 100).unwrap_err().to_string();
    assert!(
        text.len() < 400 && text.contains("landmarks68[5]"),
        "{} bytes",
        text.len()
    );
}

/// The default head as an OBJ, and a landmark JSON with `ids`.
fn head_files(name: &str, ids: &[u32]) -> (PathBuf, PathBuf) {
    let dir = scratch(name);
    let head = generate_head(&HeadParams::default(), 1500).unwrap();
    let obj = dir.join("head.obj");
    face::save_obj(&head.mesh, &obj).unwrap();
    let lm = dir.join("head.landmarks.json");
    std::fs::write(&lm, serde_json::json!({ "landmarks68": ids }).to_string()).unwrap();
    (obj, lm)
}

#[test]
fn landmarks_on_one_vertex_or_with_sides_swapped_are_refused_with_the_reason() {
    let head = generate_head(&HeadParams::default(), 1500).unwrap();
    let swapped: Vec<u32> = (0..68).map(|i| head.landmarks.0[Landmarks68::mirror(i)]).collect();
    for (name, ids, says) in [
        ("one-vertex", vec![0; 68], "one point"),
        ("swapped", swapped, "swapped"),
    ] {
        let (obj, lm) = head_files(name, &ids);
        // The file reads (the ids are in range); the rig refuses it, saying why.
        let imported = load_head(&obj, Some(&lm)).unwrap();
        let landmarks = imported.landmarks.unwrap();
        let why = landmarks.check_geometry(&imported.mesh.positions).unwrap_err();
        assert!(why.to_string().contains(says), "{name}: {why}");
        let err = rig(&imported.mesh, &landmarks).unwrap_err();
        assert!(
            matches!(&err, RigError::Landmarks(w) if w.to_string().contains(says)),
            "{name}: {err:?}"
        );
    }
    // The true landmarks pass.
    let (obj, lm) = head_files("true", &head.landmarks.0);
    let imported = load_head(&obj, Some(&lm)).unwrap();
    assert!(
        imported
            .landmarks
            .unwrap()
            .check_geometry(&imported.mesh.positions)
            .is_ok()
    );
}

#[test]
fn generated_heads_at_every_supported_resolution_pass_the_landmark_checks() {
    for resolution in [face::MIN_RESOLUTION, 3_000, 20_000] {
        let head = generate_head(&HeadParams::default(), resolution).unwrap();
        head.landmarks
            .check_geometry(&head.mesh.positions)
            .unwrap_or_else(|why| panic!("resolution {resolution}: {why}"));
    }
}

fn rig(mesh: &Mesh, landmarks: &Landmarks68) -> Result<Face, RigError> {
    Face::new(
        RigInput::new(mesh, landmarks),
        &MuscleLayout::default_layout().unwrap(),
        &RigConfig::default(),
        Face::default_solver_config(),
    )
}

#[test]
fn face_new_refuses_bad_meshes_landmarks_and_lids_instead_of_panicking() {
    let head = generate_head(&HeadParams::default(), 1500).unwrap();
    let mut mesh = head.mesh.clone();
    mesh.triangles[10][1] = mesh.vertex_count() as u32 + 5;
    let err = rig(&mesh, &head.landmarks).unwrap_err();
    assert!(
        matches!(&err, RigError::Mesh(why) if why.contains("triangle 10")),
        "{err:?}"
    );

    let mut mesh = head.mesh.clone();
    mesh.positions[3] = Vec3::NAN;
    assert!(matches!(rig(&mesh, &head.landmarks), Err(RigError::Mesh(_))));

    let err = rig(&head.mesh, &Landmarks68([0; 68])).unwrap_err();
    assert!(matches!(err, RigError::Landmarks(_)), "{err:?}");

    let mut lids = head.lids.clone();
    lids[1].upper.push(u32::MAX);
    let mut input = RigInput::generated(&head);
    input.lids = Some(&lids);
    let err = Face::new(
        input,
        &MuscleLayout::default_layout().unwrap(),
        &RigConfig::default(),
        Face::default_solver_config(),
    )
    .unwrap_err();
    assert!(
        matches!(&err, RigError::Hint(why) if why.contains("left upper lid")),
        "{err:?}"
    );
    // build_net alone checks too.
    let err = face::rig::build_net(
        &RigInput::new(&mesh, &head.landmarks),
        &MuscleLayout::default_layout().unwrap(),
        &RigConfig::default(),
    )
    .unwrap_err();
    assert!(matches!(err, RigError::Mesh(_)), "{err:?}");
}

#[test]
fn save_obj_refuses_nan_and_bad_indices_and_writes_nothing() {
    let dir = scratch("save-obj");
    let mut mesh = Mesh::new(vec![Vec3::ZERO, Vec3::X, Vec3::Y], vec![[0, 1, 2]]);
    mesh.positions[1].y = f32::NAN;
    let path = dir.join("nan.obj");
    let err = face::save_obj(&mesh, &path).unwrap_err();
    assert!(matches!(err, face::ExportError::InvalidMesh { .. }), "{err:?}");
    let mut mesh = Mesh::new(vec![Vec3::ZERO, Vec3::X, Vec3::Y], vec![[0, 1, 2]]);
    mesh.triangles.push([0, 1, 7]);
    let err = face::save_obj(&mesh, &dir.join("index.obj")).unwrap_err();
    assert!(err.to_string().contains("triangle 1"), "{err}");
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0, "nothing written");
}

#[test]
fn layout_errors_name_top_level_fields_plainly_and_forces_are_bounded() {
    let layout = face::rig::layout::DEFAULT_LAYOUT_JSON;
    let mut doc: serde_json::Value = serde_json::from_str(layout).unwrap();
    doc["scale"]["reference_cm"] = (-1.0).into();
    let text = MuscleLayout::from_json_str(&doc.to_string(), "bad.json")
        .unwrap_err()
        .to_string();
    assert!(
        text.starts_with("bad.json: scale.reference_cm")
            && !text.contains("18446744073709551615")
            && !text.contains("(-)"),
        "{text}"
    );
    let mut doc: serde_json::Value = serde_json::from_str(layout).unwrap();
    doc["muscles"][0]["max_force"] = 1e38.into();
    let text = MuscleLayout::from_json_str(&doc.to_string(), "force.json")
        .unwrap_err()
        .to_string();
    assert!(text.contains("muscles[0]") && text.contains("max_force"), "{text}");
}

#[test]
fn the_ict_reference_head_passes_the_landmark_checks() {
    let Some(dir) = std::env::var_os("TENSION_FACES_DIR").map(PathBuf::from) else {
        println!("the_ict_reference_head_passes_the_landmark_checks: skipped: TENSION_FACES_DIR is not set");
        return;
    };
    let head = load_head(
        &dir.join("ict-facekit/ict_skin_face_headneck.obj"),
        Some(&dir.join("ict-facekit/landmarks.json")),
    )
    .unwrap();
    let landmarks = head.landmarks.unwrap();
    landmarks.check_geometry(&head.mesh.positions).unwrap();
    face::rig::check::check_input(&RigInput::new(&head.mesh, &landmarks)).unwrap();
}
