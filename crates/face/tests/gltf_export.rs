//! glTF export: what is written reads back (with the `gltf` crate and our own importer) as the
//! morph targets, animation, colours and landmarks given; the Khronos glTF Validator finds no
//! errors; and bad input is a typed error that writes nothing.

use std::path::{Path, PathBuf};
use std::process::Command;

use face::export::gltf::{
    ExtraMesh, GltfExportError, GltfScene, MorphTarget, WeightsAnimation, glb_bytes, save, save_glb, save_gltf,
    write_glb,
};
use face::{HeadParams, Landmarks68, Mesh, compute_normals, generate_head, load_gltf};
use glam::{Vec2, Vec3};

/// A gently curved `nx` × `ny` grid in the xy plane (cm), with uvs: a stand-in for a face.
fn grid(nx: u32, ny: u32) -> Mesh {
    let mut positions = Vec::new();
    let mut uvs = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            let (u, v) = (i as f32 / (nx - 1) as f32, j as f32 / (ny - 1) as f32);
            let (x, y) = (u * 10.0 - 5.0, v * 12.0 - 6.0);
            positions.push(Vec3::new(x, y, 2.0 - 0.05 * (x * x + 0.5 * y * y)));
            uvs.push(Vec2::new(u, v));
        }
    }
    let mut triangles = Vec::new();
    for j in 0..ny - 1 {
        for i in 0..nx - 1 {
            let a = j * nx + i;
            let (b, c, d) = (a + 1, a + nx, a + nx + 1);
            triangles.push([a, b, d]);
            triangles.push([a, d, c]);
        }
    }
    let mut mesh = Mesh::new(positions, triangles);
    mesh.uvs = Some(uvs);
    mesh
}

/// Three targets on `mesh`: the lower half drops and moves back, the top rises, one side bulges.
fn targets(mesh: &Mesh) -> Vec<MorphTarget> {
    let shape = |name: &str, f: &dyn Fn(Vec3) -> Vec3| MorphTarget {
        name: name.into(),
        positions: mesh.positions.iter().map(|&p| p + f(p)).collect(),
    };
    vec![
        shape("jawOpen", &|p| {
            if p.y < 0.0 {
                Vec3::new(0.0, 0.3 * p.y, -0.1 * p.y.abs())
            } else {
                Vec3::ZERO
            }
        }),
        shape("browInnerUp", &|p| Vec3::new(0.0, (p.y - 2.0).max(0.0) * 0.2, 0.0)),
        shape("cheekPuff_L", &|p| {
            Vec3::new(
                0.0,
                0.0,
                (1.0 - (p - Vec3::new(3.0, -1.0, 0.0)).length() / 3.0).max(0.0),
            )
        }),
    ]
}

fn animation() -> WeightsAnimation {
    WeightsAnimation {
        name: "talk".into(),
        times_s: vec![0.0, 0.25, 0.5, 1.25],
        weights: vec![
            vec![0.0, 0.0, 0.0],
            vec![1.0, 0.25, 0.0],
            vec![0.5, 1.0, 0.75],
            vec![0.0, 0.0, 1.0],
        ],
    }
}

fn colors(mesh: &Mesh) -> Vec<[f32; 3]> {
    mesh.positions
        .iter()
        .map(|p| [0.8, 0.55 + 0.02 * p.y.clamp(-6.0, 6.0), 0.45])
        .collect()
}

fn landmarks(mesh: &Mesh) -> Landmarks68 {
    let n = mesh.vertex_count() as u32;
    Landmarks68(std::array::from_fn(|i| (i as u32 * 7) % n))
}

/// A tetrahedron as an extra (static) mesh.
fn eye() -> Mesh {
    let c = Vec3::new(2.0, 1.0, 1.5);
    Mesh::new(
        vec![c, c + Vec3::X * 0.5, c + Vec3::Y * 0.5, c + Vec3::Z * 0.5],
        vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
    )
}

/// A fresh, empty directory for one test's files.
fn scratch(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("face-gltf-{test}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn files_in(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

fn extras(extras: &gltf::json::Extras) -> serde_json::Value {
    serde_json::from_str(extras.as_ref().expect("extras present").get()).unwrap()
}

fn assert_close(a: Vec3, b: Vec3, what: &str) {
    assert!((a - b).abs().max_element() <= 1e-6, "{what}: {a} vs {b}");
}

#[test]
fn glb_reads_back_with_targets_animation_colours_and_landmarks() {
    let mesh = grid(9, 7);
    let targets = targets(&mesh);
    let animation = animation();
    let colors = colors(&mesh);
    let eye = eye();
    let extra = [ExtraMesh::new("eye_right", &eye, None)];
    let scene = GltfScene {
        mesh: &mesh,
        colors: Some(&colors),
        targets: &targets,
        animation: Some(&animation),
        extra_meshes: &extra,
        landmarks68: Some(landmarks(&mesh)),
    };
    let mut bytes = Vec::new();
    write_glb(&scene, &mut bytes).unwrap();

    // GLB framing: header, 4-byte aligned chunks, JSON padded with spaces.
    let word = |at: usize| u32::from_le_bytes(bytes[at..at + 4].try_into().unwrap());
    assert_eq!(&bytes[..4], b"glTF");
    assert_eq!(word(4), 2);
    assert_eq!(word(8) as usize, bytes.len());
    let json_len = word(12) as usize;
    assert_eq!(word(16), 0x4E4F_534A);
    assert_eq!(json_len % 4, 0);
    let json = &bytes[20..20 + json_len];
    assert!(json.ends_with(b"}") || json.ends_with(b" "));
    let bin_at = 20 + json_len;
    assert_eq!(word(bin_at + 4), 0x004E_4942);
    assert_eq!(word(bin_at) as usize % 4, 0);
    assert_eq!(bin_at + 8 + word(bin_at) as usize, bytes.len());

    let document = gltf::Gltf::from_slice(&bytes).unwrap();
    assert_eq!(document.as_json().asset.generator.as_deref(), Some("tension"));
    for view in document.views() {
        assert_eq!(view.offset() % 4, 0, "buffer view {} offset", view.index());
        assert_eq!(view.stride(), None, "buffer view {} stride", view.index());
    }

    let (document, buffers, _) = gltf::import_slice(&bytes).unwrap();
    assert_eq!(document.meshes().count(), 2);
    assert_eq!(document.nodes().count(), 2);
    let head = document.meshes().next().unwrap();
    assert_eq!(head.name(), Some("head"));
    assert_eq!(head.weights(), Some(&[0.0f32, 0.0, 0.0][..]));
    let head_extras = extras(head.extras());
    let names: Vec<&str> = targets.iter().map(|t| t.name.as_str()).collect();
    assert_eq!(head_extras["targetNames"], serde_json::json!(names));
    assert_eq!(
        head_extras["landmarks68"],
        serde_json::json!(landmarks(&mesh).0.to_vec())
    );

    let primitive = head.primitives().next().unwrap();
    assert_eq!(primitive.morph_targets().count(), 3);
    for target in primitive.morph_targets() {
        let position = target.positions().expect("POSITION delta");
        assert!(
            position.min().is_some() && position.max().is_some(),
            "morph POSITION needs min/max"
        );
        assert!(target.normals().is_some(), "NORMAL delta");
    }
    let position = primitive.get(&gltf::Semantic::Positions).unwrap();
    assert!(position.min().is_some() && position.max().is_some());
    assert_eq!(primitive.indices().unwrap().data_type(), gltf::accessor::DataType::U16);

    let reader = primitive.reader(|b| buffers.get(b.index()).map(|d| &d.0[..]));
    // glTF's unit is the metre: the mesh's centimetres are written x 0.01.
    let read_positions: Vec<Vec3> = reader.read_positions().unwrap().map(Vec3::from).collect();
    let metres: Vec<Vec3> = mesh.positions.iter().map(|p| *p * 0.01).collect();
    assert_eq!(read_positions, metres);
    let read_indices: Vec<u32> = reader.read_indices().unwrap().into_u32().collect();
    assert_eq!(
        read_indices,
        mesh.triangles.iter().flatten().copied().collect::<Vec<_>>()
    );
    let read_colors: Vec<[f32; 3]> = reader.read_colors(0).unwrap().into_rgb_f32().collect();
    assert_eq!(read_colors, colors);
    let read_uvs: Vec<Vec2> = reader.read_tex_coords(0).unwrap().into_f32().map(Vec2::from).collect();
    assert_eq!(Some(read_uvs), mesh.uvs);

    let mut base_normals = vec![Vec3::Z; mesh.vertex_count()];
    compute_normals(&mesh.positions, &mesh.triangles, &mut base_normals);
    let mut target_normals = base_normals.clone();
    let mut read_targets = 0;
    for (target, (positions, normals, tangents)) in targets.iter().zip(reader.read_morph_targets()) {
        read_targets += 1;
        assert!(tangents.is_none());
        let deltas: Vec<Vec3> = positions.unwrap().map(Vec3::from).collect();
        assert_eq!(deltas.len(), mesh.vertex_count());
        for (v, delta) in deltas.iter().enumerate() {
            assert_close(
                *delta,
                (target.positions[v] - mesh.positions[v]) * 0.01,
                &format!("{} POSITION[{v}]", target.name),
            );
        }
        compute_normals(&target.positions, &mesh.triangles, &mut target_normals);
        let normal_deltas: Vec<Vec3> = normals.unwrap().map(Vec3::from).collect();
        for (v, delta) in normal_deltas.iter().enumerate() {
            // Turns below 1e-4 are written as none (so the deltas stay sparse).
            let expected = target_normals[v] - base_normals[v];
            let expected = if expected.length() < 1e-4 { Vec3::ZERO } else { expected };
            assert_close(*delta, expected, &format!("{} NORMAL[{v}]", target.name));
        }
    }
    assert_eq!(read_targets, 3);
    // The jaw target really moves something.
    assert!(
        targets[0]
            .positions
            .iter()
            .zip(&mesh.positions)
            .any(|(t, b)| t.distance(*b) > 0.5)
    );

    let animations: Vec<_> = document.animations().collect();
    assert_eq!(animations.len(), 1);
    assert_eq!(animations[0].name(), Some("talk"));
    let channels: Vec<_> = animations[0].channels().collect();
    assert_eq!(channels.len(), 1);
    let channel = &channels[0];
    assert_eq!(channel.target().node().index(), 0);
    assert_eq!(
        channel.target().property(),
        gltf::animation::Property::MorphTargetWeights
    );
    assert_eq!(
        channel.sampler().interpolation(),
        gltf::animation::Interpolation::Linear
    );
    let input = channel.sampler().input();
    assert_eq!(
        (input.count(), input.min().is_some(), input.max().is_some()),
        (4, true, true)
    );
    assert_eq!(channel.sampler().output().count(), 4 * 3);
    let reader = channel.reader(|b| buffers.get(b.index()).map(|d| &d.0[..]));
    let times: Vec<f32> = reader.read_inputs().unwrap().collect();
    assert_eq!(times, animation.times_s);
    let Some(gltf::animation::util::ReadOutputs::MorphTargetWeights(weights)) = reader.read_outputs() else {
        panic!("output is not morph target weights");
    };
    let weights: Vec<f32> = weights.into_f32().collect();
    assert_eq!(weights, animation.weights.concat());

    let eye_mesh = document.meshes().nth(1).unwrap();
    assert_eq!(eye_mesh.name(), Some("eye_right"));
    assert_eq!(eye_mesh.primitives().next().unwrap().morph_targets().count(), 0);
}

#[test]
fn saved_glb_and_gltf_round_trip_through_our_importer() {
    let dir = scratch("roundtrip");
    let mesh = grid(6, 5);
    let targets = targets(&mesh);
    let scene = GltfScene {
        targets: &targets,
        landmarks68: Some(landmarks(&mesh)),
        ..GltfScene::new(&mesh)
    };
    for name in ["head.glb", "head.gltf", "HEAD.GLB"] {
        let path = dir.join(name);
        save(&scene, &path).unwrap();
        let head = load_gltf(&path).unwrap();
        // Written in metres, read back into centimetres.
        for (a, b) in head.mesh.positions.iter().zip(&mesh.positions) {
            assert!(
                a.distance(*b) <= 1e-6 * b.length().max(1.0),
                "{name}: position {a} vs {b}"
            );
        }
        assert_eq!(head.mesh.positions.len(), mesh.positions.len(), "{name}");
        assert_eq!(head.mesh.triangles, mesh.triangles, "{name}");
        assert_eq!(head.mesh.uvs, mesh.uvs, "{name}");
        for (a, b) in head.mesh.normals.iter().zip(&mesh.normals) {
            assert!(a.distance(*b) < 1e-5, "{name}: normal {a} vs {b}");
        }
        assert_eq!(head.landmarks, Some(landmarks(&mesh)), "{name}");
        let (document, _, _) = gltf::import(&path).unwrap();
        let primitive = document.meshes().next().unwrap().primitives().next().unwrap();
        assert_eq!(primitive.morph_targets().count(), targets.len(), "{name}");
    }
    // The .gltf is JSON with the buffer inline, the .glb starts with the magic.
    let text = std::fs::read_to_string(dir.join("head.gltf")).unwrap();
    assert!(text.contains("data:application/octet-stream;base64,"));
    assert_eq!(&std::fs::read(dir.join("head.glb")).unwrap()[..4], b"glTF");
    // Saving replaced files in place and left no temporary behind.
    save_glb(&scene, &dir.join("head.glb")).unwrap();
    assert_eq!(files_in(&dir), ["HEAD.GLB", "head.glb", "head.gltf"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn large_meshes_use_u32_indices() {
    let mesh = grid(260, 253); // 65 780 vertices: ids past u16
    let bytes = glb_bytes(&GltfScene::new(&mesh)).unwrap();
    let (document, buffers, _) = gltf::import_slice(&bytes).unwrap();
    let primitive = document.meshes().next().unwrap().primitives().next().unwrap();
    assert_eq!(primitive.indices().unwrap().data_type(), gltf::accessor::DataType::U32);
    let reader = primitive.reader(|b| buffers.get(b.index()).map(|d| &d.0[..]));
    let ids: Vec<u32> = reader.read_indices().unwrap().into_u32().collect();
    assert_eq!(ids, mesh.triangles.concat());
}

/// Runs `.ci/gltf-validate.mjs` on `files`; `None` when node or the package is missing and the
/// validator is not required (`TENSION_REQUIRE_GLTF_VALIDATOR=1` makes that a failure).
fn khronos_validate(files: &[PathBuf]) -> Option<String> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let script = root.join(".ci/gltf-validate.mjs");
    let package = root.join(".ci/node/node_modules/gltf-validator");
    let required = std::env::var("TENSION_REQUIRE_GLTF_VALIDATOR").is_ok_and(|v| v == "1");
    let node = Command::new("node")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    if !node || !package.is_dir() {
        assert!(
            !required,
            "TENSION_REQUIRE_GLTF_VALIDATOR=1 but {} (install: npm install --prefix .ci/node --no-save gltf-validator)",
            if node {
                "the gltf-validator package is not in .ci/node/node_modules"
            } else {
                "node is not on PATH"
            }
        );
        println!("skipped: gltf-validator not installed");
        return None;
    }
    let output = Command::new("node")
        .arg(&script)
        .arg("--all")
        .args(files)
        .output()
        .expect("run node");
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    );
    println!("{text}");
    assert!(output.status.success(), "glTF Validator found errors:\n{text}");
    Some(text)
}

#[test]
fn khronos_validator_finds_no_errors() {
    let dir = scratch("khronos");
    let mut files = Vec::new();

    // The test scene, as GLB and as .gltf.
    let mesh = grid(9, 7);
    let targets = targets(&mesh);
    let animation = animation();
    let colors = colors(&mesh);
    let eye = eye();
    let extra = [ExtraMesh::new("eye_right", &eye, None)];
    let scene = GltfScene {
        mesh: &mesh,
        colors: Some(&colors),
        targets: &targets,
        animation: Some(&animation),
        extra_meshes: &extra,
        landmarks68: Some(landmarks(&mesh)),
    };
    for name in ["grid.glb", "grid.gltf"] {
        save(&scene, &dir.join(name)).unwrap();
        files.push(dir.join(name));
    }

    // The generated head with its eyeballs, colours, landmarks and a jaw-drop target.
    let head = generate_head(&HeadParams::default(), 2_000).unwrap();
    let jaw = MorphTarget {
        name: "jawDrop".into(),
        positions: head
            .mesh
            .positions
            .iter()
            .zip(&head.jaw_weights)
            .map(|(&p, &w)| p - Vec3::new(0.0, 1.5 * w, 0.3 * w))
            .collect(),
    };
    let drop = WeightsAnimation {
        name: "drop".into(),
        times_s: vec![0.0, 1.0],
        weights: vec![vec![0.0], vec![1.0]],
    };
    let [right, left] = &head.eyes;
    let eyes = [
        ExtraMesh::new("eye_right", &right.mesh, Some(&right.colors[..])),
        ExtraMesh::new("eye_left", &left.mesh, Some(&left.colors[..])),
    ];
    let targets = [jaw];
    let scene = GltfScene {
        mesh: &head.mesh,
        colors: Some(&head.colors),
        targets: &targets,
        animation: Some(&drop),
        extra_meshes: &eyes,
        landmarks68: Some(head.landmarks),
    };
    save_glb(&scene, &dir.join("head.glb")).unwrap();
    files.push(dir.join("head.glb"));

    // A mesh with u32 indices.
    let large = grid(260, 253);
    save_glb(&GltfScene::new(&large), &dir.join("large.glb")).unwrap();
    files.push(dir.join("large.glb"));

    if let Some(report) = khronos_validate(&files) {
        for file in &files {
            let line = report
                .lines()
                .find(|l| l.starts_with(&*file.to_string_lossy()))
                .expect("summary line");
            assert!(line.contains(": 0 errors, 0 warnings,"), "{line}");
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Asserts that `scene` fails with an error matching `expected` and writes nothing, to a
/// writer or to a path.
fn assert_rejected(scene: &GltfScene, expected: impl Fn(&GltfExportError) -> bool, test: &str) {
    let mut out = Vec::new();
    let error = write_glb(scene, &mut out).expect_err(test);
    assert!(expected(&error), "{test}: unexpected error {error:?}");
    assert!(out.is_empty(), "{test}: bytes written on error");
    let message = error.to_string();
    assert!(!message.is_empty());
    let dir = scratch(test);
    for name in ["out.glb", "out.gltf"] {
        let error = save(scene, &dir.join(name)).expect_err(test);
        assert!(expected(&error), "{test}: unexpected error {error:?}");
    }
    assert!(files_in(&dir).is_empty(), "{test}: files left: {:?}", files_in(&dir));
    std::fs::remove_dir_all(&dir).unwrap();
    println!("{test}: {message}");
}

#[test]
fn bad_input_is_a_typed_error_and_writes_nothing() {
    let mesh = grid(5, 4);
    let n = mesh.vertex_count();
    let good_targets = targets(&mesh);
    let good_animation = animation();

    let mut short = good_targets.clone();
    short[1].positions.pop();
    assert_rejected(
        &GltfScene {
            targets: &short,
            ..GltfScene::new(&mesh)
        },
        |e| {
            matches!(e, GltfExportError::TargetVertexCount { target: 1, name, found, expected }
            if name == "browInnerUp" && *found == n - 1 && *expected == n)
        },
        "target-vertex-count",
    );

    let mut nan = good_targets.clone();
    nan[2].positions[5].y = f32::NAN;
    assert_rejected(
        &GltfScene {
            targets: &nan,
            ..GltfScene::new(&mesh)
        },
        |e| {
            matches!(
                e,
                GltfExportError::TargetNonFinite {
                    target: 2,
                    vertex: 5,
                    ..
                }
            )
        },
        "target-nan",
    );

    let mut times = good_animation.clone();
    times.times_s[2] = times.times_s[1];
    assert_rejected(
        &GltfScene {
            targets: &good_targets,
            animation: Some(&times),
            ..GltfScene::new(&mesh)
        },
        |e| matches!(e, GltfExportError::TimesNotIncreasing { key: 2, .. }),
        "times-not-increasing",
    );

    let mut negative = good_animation.clone();
    negative.times_s[0] = -0.5;
    assert_rejected(
        &GltfScene {
            targets: &good_targets,
            animation: Some(&negative),
            ..GltfScene::new(&mesh)
        },
        |e| matches!(e, GltfExportError::NegativeTime { key: 0, .. }),
        "negative-time",
    );

    let mut inf_time = good_animation.clone();
    inf_time.times_s[3] = f32::INFINITY;
    assert_rejected(
        &GltfScene {
            targets: &good_targets,
            animation: Some(&inf_time),
            ..GltfScene::new(&mesh)
        },
        |e| matches!(e, GltfExportError::TimeNonFinite { key: 3, .. }),
        "time-infinite",
    );

    let mut weights = good_animation.clone();
    weights.weights[1].pop();
    assert_rejected(
        &GltfScene {
            targets: &good_targets,
            animation: Some(&weights),
            ..GltfScene::new(&mesh)
        },
        |e| {
            matches!(
                e,
                GltfExportError::KeyWeightCount {
                    key: 1,
                    found: 2,
                    expected: 3,
                    ..
                }
            )
        },
        "weights-length",
    );

    let mut nan_weight = good_animation.clone();
    nan_weight.weights[3][1] = f32::NAN;
    assert_rejected(
        &GltfScene {
            targets: &good_targets,
            animation: Some(&nan_weight),
            ..GltfScene::new(&mesh)
        },
        |e| matches!(e, GltfExportError::WeightNonFinite { key: 3, target: 1, .. }),
        "weight-nan",
    );

    let mut keys = good_animation.clone();
    keys.weights.pop();
    assert_rejected(
        &GltfScene {
            targets: &good_targets,
            animation: Some(&keys),
            ..GltfScene::new(&mesh)
        },
        |e| {
            matches!(
                e,
                GltfExportError::KeyCountMismatch {
                    times: 4,
                    weights: 3,
                    ..
                }
            )
        },
        "key-count",
    );

    assert_rejected(
        &GltfScene {
            animation: Some(&good_animation),
            ..GltfScene::new(&mesh)
        },
        |e| matches!(e, GltfExportError::AnimationWithoutTargets { .. }),
        "animation-without-targets",
    );

    let mut bad_index = mesh.clone();
    bad_index.triangles[3][1] = n as u32;
    assert_rejected(
        &GltfScene::new(&bad_index),
        |e| matches!(e, GltfExportError::IndexOutOfRange { triangle: 3, index, .. } if *index == n as u32),
        "index-out-of-range",
    );

    let mut nan_position = mesh.clone();
    nan_position.positions[2].x = f32::NAN;
    assert_rejected(
        &GltfScene::new(&nan_position),
        |e| {
            matches!(
                e,
                GltfExportError::NonFinite {
                    attribute: "position",
                    vertex: 2,
                    ..
                }
            )
        },
        "position-nan",
    );

    let few_colors = vec![[0.5; 3]; n - 2];
    assert_rejected(
        &GltfScene {
            colors: Some(&few_colors),
            ..GltfScene::new(&mesh)
        },
        |e| {
            matches!(
                e,
                GltfExportError::AttributeCount {
                    attribute: "colours",
                    ..
                }
            )
        },
        "colour-count",
    );

    let mut landmarks = landmarks(&mesh);
    landmarks.0[40] = n as u32 + 3;
    assert_rejected(
        &GltfScene {
            landmarks68: Some(landmarks),
            ..GltfScene::new(&mesh)
        },
        |e| matches!(e, GltfExportError::LandmarkOutOfRange { landmark: 40, .. }),
        "landmark-out-of-range",
    );

    let mut eye_nan = eye();
    eye_nan.normals[1] = Vec3::splat(f32::NAN);
    let extra = [ExtraMesh::new("eye_left", &eye_nan, None)];
    assert_rejected(
        &GltfScene {
            extra_meshes: &extra,
            ..GltfScene::new(&mesh)
        },
        |e| matches!(e, GltfExportError::NonFinite { mesh, attribute: "normal", vertex: 1 } if mesh == "eye_left"),
        "extra-normal-nan",
    );

    assert_rejected(
        &GltfScene::new(&Mesh::default()),
        |e| matches!(e, GltfExportError::EmptyMesh { .. }),
        "empty-mesh",
    );

    let dir = scratch("extension");
    let error = save(&GltfScene::new(&mesh), &dir.join("head.obj")).unwrap_err();
    assert!(
        matches!(error, GltfExportError::UnsupportedExtension { .. }),
        "{error:?}"
    );
    assert!(save_gltf(&GltfScene::new(&mesh), &dir.join("missing/head.gltf")).is_err());
    assert!(files_in(&dir).is_empty());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn reimport_reads_the_skin_alone_with_its_colours_and_each_other_mesh_as_a_part() {
    let dir = scratch("reimport");
    let mesh = grid(9, 7);
    let colors = colors(&mesh);
    let eye = eye();
    let mut teeth = eye.clone();
    for p in &mut teeth.positions {
        *p += Vec3::new(-4.0, -3.0, 0.5);
    }
    let tooth_colors = vec![[0.8, 0.78, 0.7]; teeth.vertex_count()];
    let extra = [
        ExtraMesh::new("eye_right", &eye, None),
        ExtraMesh::new("teeth_upper", &teeth, Some(&tooth_colors)),
    ];
    let scene = GltfScene {
        mesh: &mesh,
        colors: Some(&colors),
        extra_meshes: &extra,
        landmarks68: Some(landmarks(&mesh)),
        ..GltfScene::new(&mesh)
    };
    let path = dir.join("head.glb");
    save(&scene, &path).unwrap();
    let head = load_gltf(&path).unwrap();
    // The skin alone: the eyeball and teeth are not merged into it.
    assert_eq!(head.mesh.vertex_count(), mesh.vertex_count());
    assert_eq!(head.mesh.triangles, mesh.triangles);
    assert_eq!(head.landmarks, Some(landmarks(&mesh)));
    assert_eq!(
        head.colors.as_deref(),
        Some(&colors[..]),
        "COLOR_0 read back as written (linear)"
    );
    let names: Vec<&str> = head.parts.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["eye_right", "teeth_upper"]);
    let teeth_read = &head.parts[1];
    assert_eq!(teeth_read.mesh.triangles, teeth.triangles);
    for (a, b) in teeth_read.mesh.positions.iter().zip(&teeth.positions) {
        assert!(a.distance(*b) < 1e-5, "teeth vertex {a} vs {b}");
    }
    assert_eq!(teeth_read.colors.as_deref(), Some(&tooth_colors[..]));
    assert_eq!(head.parts[0].colors, None);
    if let Some(report) = khronos_validate(std::slice::from_ref(&path)) {
        assert!(report.contains(": 0 errors, 0 warnings,"), "{report}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
