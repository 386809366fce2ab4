//! Fuzz targets of the face loaders (OBJ, glTF, GLB, landmarks JSON, muscle layout): seeds from
//! the hostile fixtures and the generated head, mutated for a fixed budget (the engine is
//! `facs/tests/support/mutate.rs`); every input loads within the size limits or gives a typed
//! error of bounded length, never a panic.

#[path = "../../facs/tests/support/mutate.rs"]
mod mutate;

use std::path::{Path, PathBuf};

use face::import::limits;
use face::rig::MuscleLayout;
use mutate::{budget, fuzz};

fn fixture(name: &str) -> Vec<u8> {
    std::fs::read(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("tests/fixtures/hostile")
            .join(name),
    )
    .unwrap()
}

/// A folder for one target's input files.
fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("fuzz-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn small_head_obj() -> Vec<u8> {
    let head = face::generate_head(&face::HeadParams::default(), face::MIN_RESOLUTION).unwrap();
    let mut bytes = Vec::new();
    face::write_obj(&head.mesh, &mut bytes).unwrap();
    bytes
}

#[test]
fn fuzz_obj() {
    let seeds = vec![
        fixture("bom.obj"),
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvn 0 0 1\nf 1/1/1 2/2/1 3/1/1\nf -3 -2 -1\n".to_vec(),
        small_head_obj(),
    ];
    fuzz(
        "obj",
        &seeds,
        budget(1_500),
        limits::MAX_VERTICES,
        |bytes| match face::parse_obj(bytes, Path::new("fuzz.obj")) {
            Ok(mesh) => {
                mesh.validate()
                    .map_err(|e| format!("an OBJ loaded into an invalid mesh: {e}"))?;
                Ok(mesh.vertex_count())
            }
            Err(e) => Err(e.to_string()),
        },
    );
}

/// The glTF fixtures that reach the accessor reader (not only the buffer checks).
fn gltf_seeds() -> Vec<Vec<u8>> {
    [
        "triangle.gltf",
        "stride_smaller_than_element.gltf",
        "float_indices.gltf",
        "indices_overrun_view.gltf",
        "missing_accessor.gltf",
        "byte_positions.gltf",
        "buffer_absolute.gltf",
    ]
    .iter()
    .map(|n| fixture(n))
    .collect()
}

fn load_checked(path: &Path) -> Result<usize, String> {
    match face::load_gltf(path) {
        Ok(head) => {
            head.mesh
                .validate()
                .map_err(|e| format!("a glTF loaded into an invalid mesh: {e}"))?;
            Ok(head.mesh.vertex_count())
        }
        Err(e) => Err(e.to_string()),
    }
}

#[test]
fn fuzz_gltf() {
    let dir = scratch("gltf");
    // A relative buffer file beside the input, so mutated URIs can reach it.
    std::fs::write(dir.join("tri.bin"), [0u8; 64]).unwrap();
    let path = dir.join("input.gltf");
    fuzz("gltf", &gltf_seeds(), budget(3_000), limits::MAX_VERTICES, |bytes| {
        std::fs::write(&path, bytes).unwrap();
        load_checked(&path)
    });
}

/// `json` as a GLB whose BIN chunk holds the first buffer's data URI bytes.
fn glb_from(json: &[u8]) -> Vec<u8> {
    let mut doc: serde_json::Value = serde_json::from_slice(json).unwrap();
    let uri = doc["buffers"][0]["uri"].as_str().unwrap_or("").to_string();
    doc["buffers"][0].as_object_mut().unwrap().remove("uri");
    container(&serde_json::to_vec(&doc).unwrap(), decode_data_uri(&uri))
}

/// A GLB of a JSON chunk and a BIN chunk, lengths and padding right.
fn container(json: &[u8], mut bin: Vec<u8>) -> Vec<u8> {
    let mut json = json.to_vec();
    while !json.len().is_multiple_of(4) {
        json.push(b' ');
    }
    while !bin.len().is_multiple_of(4) {
        bin.push(0);
    }
    let total = 12 + 8 + json.len() + 8 + bin.len();
    let mut out = b"glTF".to_vec();
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(json.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&json);
    out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(&bin);
    out
}

fn decode_data_uri(uri: &str) -> Vec<u8> {
    let b64 = uri.split_once(";base64,").map_or("", |p| p.1);
    let value = |c: u8| match c {
        b'A'..=b'Z' => c - b'A',
        b'a'..=b'z' => c - b'a' + 26,
        b'0'..=b'9' => c - b'0' + 52,
        b'+' => 62,
        _ => 63,
    } as u32;
    let mut out = Vec::new();
    for chunk in b64.trim_end_matches('=').as_bytes().chunks(4) {
        let mut acc = 0u32;
        for (k, &c) in chunk.iter().enumerate() {
            acc |= value(c) << (18 - 6 * k);
        }
        out.extend_from_slice(&acc.to_be_bytes()[1..chunk.len()]);
    }
    out
}

#[test]
fn fuzz_glb() {
    let dir = scratch("glb");
    let path = dir.join("input.glb");
    // The seed GLB loads: the container is right, the mutations do the damage.
    std::fs::write(&path, glb_from(&fixture("triangle.gltf"))).unwrap();
    assert_eq!(load_checked(&path), Ok(3));
    // Mutated JSON documents wrapped in a well-formed container (the deep checks), and
    // mutated containers (the chunk checks).
    let mut seeds = gltf_seeds();
    seeds.truncate(6);
    seeds.extend(gltf_seeds().iter().take(2).map(|j| glb_from(j)));
    fuzz("glb", &seeds, budget(2_000), limits::MAX_VERTICES, |bytes| {
        let glb = if bytes.starts_with(b"glTF") {
            bytes.to_vec()
        } else {
            wrap_glb(bytes)
        };
        std::fs::write(&path, glb).unwrap();
        load_checked(&path)
    });
}

/// `json` (any bytes) as the JSON chunk of a GLB whose BIN chunk is the triangle's buffer.
fn wrap_glb(json: &[u8]) -> Vec<u8> {
    let triangle: serde_json::Value = serde_json::from_slice(&fixture("triangle.gltf")).unwrap();
    container(json, decode_data_uri(triangle["buffers"][0]["uri"].as_str().unwrap()))
}

#[test]
fn fuzz_landmarks_json() {
    let dir = scratch("landmarks");
    let ids: Vec<u32> = (0..68).collect();
    let seeds = vec![
        serde_json::json!({ "landmarks68": ids, "source": "fuzz" })
            .to_string()
            .into_bytes(),
        fixture("landmarks_fractional.json"),
        fixture("landmarks_huge.json"),
    ];
    let path = dir.join("input.json");
    fuzz("landmarks", &seeds, budget(3_000), 68, |bytes| {
        std::fs::write(&path, bytes).unwrap();
        match face::load_landmarks_json(&path, 100) {
            Ok(lm) => {
                assert!(
                    lm.0.iter().all(|&id| id < 100),
                    "an id past the vertex count was accepted"
                );
                Ok(lm.0.len())
            }
            Err(e) => Err(e.to_string()),
        }
    });
}

#[test]
fn fuzz_muscle_layout() {
    let seeds = vec![face::rig::layout::DEFAULT_LAYOUT_JSON.as_bytes().to_vec()];
    // Every layout that reads is also rigged (the net built, not solved) on a small head: a
    // layout that passes validation must not panic the rig either.
    let head = face::generate_head(&face::HeadParams::default(), face::MIN_RESOLUTION).unwrap();
    let input = face::rig::RigInput::generated(&head);
    let config = face::rig::RigConfig::default();
    fuzz(
        "layout",
        &seeds,
        budget(1_500),
        face::rig::layout::MAX_ENTRIES,
        |bytes| {
            let text = String::from_utf8_lossy(bytes);
            let layout = MuscleLayout::from_json_str(&text, "fuzz.json").map_err(|e| e.to_string())?;
            face::rig::build_net(&input, &layout, &config).map_err(|e| e.to_string())?;
            Ok(layout.muscles.len())
        },
    );
}
