//! Malformed and unsupported inputs give typed errors that name the file and the place.

use std::path::{Path, PathBuf};

use face::{ImportError, Place, load_gltf, load_head, load_landmarks_json, load_obj};

/// A fresh path in the temp folder, unique to this test process and `name`.
fn temp(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("face-test-{}-{name}", std::process::id()))
}

fn write(name: &str, text: &str) -> PathBuf {
    let path = temp(name);
    std::fs::write(&path, text).unwrap();
    path
}

const TRIANGLE: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

#[test]
fn nan_vertex_names_its_line() {
    let path = write("nan.obj", "# a comment\nv 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n");
    let err = load_obj(&path).unwrap_err();
    assert!(
        matches!(
            &err,
            ImportError::NonFinite {
                place: Place::Line(3),
                what: "position",
                ..
            }
        ),
        "{err:?}"
    );
    assert!(
        err.to_string().contains("nan.obj") && err.to_string().contains("line 3"),
        "{err}"
    );
}

#[test]
fn face_index_out_of_range_names_its_line() {
    let path = write("range.obj", &format!("{TRIANGLE}f 1 2 3\nf 1 2 9\n"));
    let err = load_obj(&path).unwrap_err();
    assert!(
        matches!(
            err,
            ImportError::IndexOutOfRange {
                place: Place::Line(5),
                index: 9,
                count: 3,
                ..
            }
        ),
        "{err:?}"
    );
}

#[test]
fn file_without_positions_is_an_error() {
    let path = write("empty.obj", "# nothing here\no empty\n");
    assert!(matches!(load_obj(&path), Err(ImportError::NoPositions { .. })));
    let path = write("nofaces.obj", TRIANGLE);
    assert!(matches!(load_obj(&path), Err(ImportError::NoFaces { .. })));
}

#[test]
fn garbage_number_is_a_syntax_error() {
    let path = write("garbage.obj", "v 0 0 zero\n");
    assert!(matches!(
        load_obj(&path),
        Err(ImportError::Syntax {
            place: Place::Line(1),
            ..
        })
    ));
}

#[test]
fn missing_file_is_an_io_error_naming_it() {
    let path = temp("does-not-exist.obj");
    let err = load_obj(&path).unwrap_err();
    assert!(matches!(&err, ImportError::Io { path: p, .. } if p == &path));
    assert!(err.to_string().contains("does-not-exist.obj"));
}

#[test]
fn unknown_extension_is_unsupported() {
    let path = write("head.stl", "solid x\n");
    assert!(matches!(
        load_head(&path, None),
        Err(ImportError::UnsupportedFormat { .. })
    ));
}

fn ids(n: usize) -> String {
    (0..n).map(|i| i.to_string()).collect::<Vec<_>>().join(", ")
}

#[test]
fn landmark_file_with_67_entries_is_a_count_error() {
    let path = write("lm67.json", &format!("{{\"landmarks68\": [{}]}}", ids(67)));
    let err = load_landmarks_json(&path, 100).unwrap_err();
    assert!(matches!(err, ImportError::LandmarkCount { found: 67, .. }), "{err:?}");
}

#[test]
fn landmark_id_out_of_range_names_its_entry() {
    let mut list: Vec<String> = (0..68).map(|i| i.to_string()).collect();
    list[12] = "500".into();
    let path = write("lm-range.json", &format!("{{\"landmarks68\": [{}]}}", list.join(", ")));
    let err = load_landmarks_json(&path, 100).unwrap_err();
    assert!(
        matches!(&err, ImportError::LandmarkOutOfRange { id: 500, vertex_count: 100, place: Place::Item(item), .. } if item == "landmarks68[12]"),
        "{err:?}"
    );
}

#[test]
fn landmark_json_tolerates_unknown_keys_and_reports_syntax_errors() {
    let path = write(
        "lm-extra.json",
        &format!(
            "{{\"source\": \"x\", \"landmarks68\": [{}], \"rigid_vertices\": [1, 2]}}",
            ids(68)
        ),
    );
    let lm = load_landmarks_json(&path, 68).unwrap();
    assert_eq!(lm.0[67], 67);
    let path = write("lm-bad.json", "{\n  \"landmarks68\": [1, 2,,]\n}");
    assert!(matches!(
        load_landmarks_json(&path, 68),
        Err(ImportError::Syntax {
            place: Place::LineColumn(2, _),
            ..
        })
    ));
    let path = write("lm-none.json", "{\"other\": 1}");
    assert!(matches!(
        load_landmarks_json(&path, 68),
        Err(ImportError::MissingLandmarks { .. })
    ));
}

/// A 10 x 10 vertex grid as glTF buffers: positions (f32 x3) then u32 indices.
fn grid_buffer(bad_index: bool) -> (Vec<u8>, usize, usize) {
    grid_buffer_with(bad_index, false)
}

/// As [`grid_buffer`], optionally with a NaN in vertex 7's position.
fn grid_buffer_with(bad_index: bool, nan: bool) -> (Vec<u8>, usize, usize) {
    let mut bytes = Vec::new();
    for j in 0..10 {
        for i in 0..10 {
            let z = if nan && j * 10 + i == 7 { f32::NAN } else { 0.0 };
            for c in [i as f32, j as f32, z] {
                bytes.extend_from_slice(&c.to_le_bytes());
            }
        }
    }
    let positions_len = bytes.len();
    let mut count = 0;
    for j in 0..9u32 {
        for i in 0..9u32 {
            let a = j * 10 + i;
            for v in [a, a + 1, a + 11, a, a + 11, a + 10] {
                bytes.extend_from_slice(&v.to_le_bytes());
                count += 1;
            }
        }
    }
    if bad_index {
        let at = bytes.len() - 4;
        bytes[at..].copy_from_slice(&1000u32.to_le_bytes());
    }
    (bytes, positions_len, count)
}

fn gltf_json(uri: Option<&str>, buffer_len: usize, positions_len: usize, index_count: usize, extras: &str) -> String {
    let uri = uri.map(|u| format!("\"uri\": \"{u}\", ")).unwrap_or_default();
    format!(
        r#"{{"asset": {{"version": "2.0"}},
  "buffers": [{{{uri}"byteLength": {buffer_len}}}],
  "bufferViews": [
    {{"buffer": 0, "byteOffset": 0, "byteLength": {positions_len}}},
    {{"buffer": 0, "byteOffset": {positions_len}, "byteLength": {}}}],
  "accessors": [
    {{"bufferView": 0, "componentType": 5126, "count": 100, "type": "VEC3", "min": [0, 0, 0], "max": [9, 9, 0]}},
    {{"bufferView": 1, "componentType": 5125, "count": {index_count}, "type": "SCALAR"}}],
  "meshes": [{{"primitives": [{{"attributes": {{"POSITION": 0}}, "indices": 1}}]{extras}}}],
  "nodes": [{{"mesh": 0}}],
  "scenes": [{{"nodes": [0]}}]}}"#,
        index_count * 4
    )
}

fn write_gltf(name: &str, bad_index: bool, extras: &str) -> PathBuf {
    write_gltf_with(name, grid_buffer(bad_index), extras, "")
}

/// Writes `buffer` as `name.bin` and a `.gltf` naming it; `node_extras` goes on node 0.
fn write_gltf_with(name: &str, buffer: (Vec<u8>, usize, usize), extras: &str, node_extras: &str) -> PathBuf {
    let (bytes, positions_len, count) = buffer;
    let bin = temp(&format!("{name}.bin"));
    std::fs::write(&bin, &bytes).unwrap();
    let bin_name = bin.file_name().unwrap().to_string_lossy().into_owned();
    let json = gltf_json(Some(&bin_name), bytes.len(), positions_len, count, extras).replace(
        "\"nodes\": [{\"mesh\": 0}]",
        &format!("\"nodes\": [{{\"mesh\": 0{node_extras}}}]"),
    );
    write(&format!("{name}.gltf"), &json)
}

fn write_glb(name: &str, extras: &str) -> PathBuf {
    let (mut bytes, positions_len, count) = grid_buffer(false);
    let buffer_len = bytes.len();
    let mut json = gltf_json(None, buffer_len, positions_len, count, extras).into_bytes();
    while !json.len().is_multiple_of(4) {
        json.push(b' ');
    }
    while !bytes.len().is_multiple_of(4) {
        bytes.push(0);
    }
    let total = 12 + 8 + json.len() + 8 + bytes.len();
    let mut glb = Vec::new();
    glb.extend_from_slice(b"glTF");
    glb.extend_from_slice(&2u32.to_le_bytes());
    glb.extend_from_slice(&(total as u32).to_le_bytes());
    glb.extend_from_slice(&(json.len() as u32).to_le_bytes());
    glb.extend_from_slice(b"JSON");
    glb.extend_from_slice(&json);
    glb.extend_from_slice(&(bytes.len() as u32).to_le_bytes());
    glb.extend_from_slice(b"BIN\0");
    glb.extend_from_slice(&bytes);
    let path = temp(&format!("{name}.glb"));
    std::fs::write(&path, glb).unwrap();
    path
}

fn landmark_extras(n: usize) -> String {
    format!(
        ", \"extras\": {{\"landmarks68\": [{}], \"note\": \"unknown keys are fine\"}}",
        ids(n)
    )
}

#[test]
fn gltf_and_glb_import_with_landmarks_from_extras() {
    for path in [
        write_gltf("grid", false, &landmark_extras(68)),
        write_glb("grid", &landmark_extras(68)),
    ] {
        let head = load_head(&path, None).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert_eq!(head.mesh.vertex_count(), 100);
        assert_eq!(head.mesh.triangle_count(), 162);
        assert_eq!(
            head.mesh.positions[11],
            glam::Vec3::new(1.0, 1.0, 0.0),
            "accessor order kept"
        );
        assert!(head.mesh.normals.iter().all(|n| n.z > 0.99));
        let lm = head.landmarks.expect("landmarks from mesh extras");
        assert_eq!(lm.0[67], 67);
    }
    let plain = write_gltf("plain", false, "");
    assert!(load_gltf(&plain).unwrap().landmarks.is_none());
}

#[test]
fn gltf_errors_name_the_place() {
    let path = write_gltf("badindex", true, "");
    let err = load_gltf(&path).unwrap_err();
    assert!(
        matches!(&err, ImportError::IndexOutOfRange { index: 1000, count: 100, place: Place::Item(item), .. } if item.contains("mesh 0 primitive 0")),
        "{err:?}"
    );
    let path = write_gltf("lm67", false, &landmark_extras(67));
    assert!(matches!(
        load_gltf(&path),
        Err(ImportError::LandmarkCount { found: 67, .. })
    ));
    let path = write("broken.gltf", "{\"asset\": ");
    assert!(matches!(load_gltf(&path), Err(ImportError::Syntax { .. })));
    assert!(matches!(
        load_gltf(Path::new("/nonexistent/x.glb")),
        Err(ImportError::Io { .. })
    ));
}

#[test]
fn gltf_nan_position_names_the_accessor_entry() {
    let path = write_gltf_with("nan", grid_buffer_with(false, true), "", "");
    let err = load_gltf(&path).unwrap_err();
    assert!(
        matches!(&err, ImportError::NonFinite { place: Place::Item(item), .. } if item.ends_with("POSITION[7]")),
        "{err:?}"
    );
}

#[test]
fn gltf_landmarks_may_sit_in_node_extras() {
    let path = write_gltf_with("node-extras", grid_buffer(false), "", &landmark_extras(68));
    let head = load_gltf(&path).unwrap();
    assert_eq!(head.landmarks.expect("node extras").0[5], 5);
}
