//! The `fidelity` and `fit` binaries as a user runs them: measures printed and written as JSON,
//! bad flags refused, and a fit that brings a head's amplitude towards its reference shapes.

use std::path::Path;
use std::process::Command;

use face::rig::{Face, MuscleLayout, RigConfig, RigInput};
use face::{Mesh, generate_head, save_obj};

fn json_rows(path: &Path) -> Vec<serde_json::Value> {
    let text = std::fs::read_to_string(path).expect("fidelity wrote its JSON");
    serde_json::from_str::<Vec<serde_json::Value>>(&text).expect("a JSON list of rows")
}

#[test]
fn fidelity_measures_the_default_head_and_writes_json() {
    let dir = tempfile::tempdir().expect("temp dir");
    let json = dir.path().join("m.json");
    // The posed heads go to a folder that does not exist yet: fidelity makes it.
    let objs = dir.path().join("posed").join("heads");
    let out = Command::new(env!("CARGO_BIN_EXE_fidelity"))
        .args(["--aus", "12E,45E", "--resolution", "2000", "--json"])
        .arg(&json)
        .arg("--obj-dir")
        .arg(&objs)
        .output()
        .expect("run fidelity");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "fidelity failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains("fold%") && stdout.contains("12E") && stdout.contains("45E"),
        "{stdout}"
    );
    let rows = json_rows(&json);
    assert_eq!(rows.len(), 2);
    for name in ["12E.obj", "45E.obj"] {
        let posed = face::load_obj(&objs.join(name)).expect("fidelity wrote the posed head");
        assert!(posed.triangles.len() > 1000, "{name}: a whole head");
    }
    let smile = &rows[0]["quality"];
    assert!(
        smile["max_displacement_cm"].as_f64().unwrap_or(0.0) > 0.1,
        "12E moves the skin: {smile}"
    );
    assert_eq!(smile["under_bone"].as_u64(), Some(0));
    for g in rows[1]["quality"]["eye_gap_ratio"].as_array().expect("two eye gaps") {
        assert!(g.as_f64().unwrap_or(1.0) < 0.1, "45E closes the eyes: {g}");
    }
}

#[test]
fn fidelity_refuses_bad_flags_with_one_message() {
    for args in [
        vec!["--region", "0"],
        vec!["--aus", "12Q"],
        vec!["--set", "tissue_shear=-1"],
        vec!["--set", "nonsense=1"],
        vec!["--set", "tissue_min_thickness=1.5"],
        vec!["--tolerance", "0"],
        vec!["--tolerance", "NaN"],
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_fidelity"))
            .args(&args)
            .args(["--resolution", "1000"])
            .output()
            .expect("run fidelity");
        assert!(!out.status.success(), "{args:?} must fail");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("error"), "{args:?}: {err}");
    }
}

#[test]
fn fit_brings_the_amplitude_towards_the_reference() {
    let dir = tempfile::tempdir().expect("temp dir");
    let head = generate_head(&face::HeadParams::default(), 2000).expect("head");
    let mesh_path = dir.path().join("head.obj");
    save_obj(&head.mesh, &mesh_path).expect("save head");
    let lm_path = dir.path().join("head_landmarks.json");
    let ids: Vec<u32> = head.landmarks.0.to_vec();
    std::fs::write(&lm_path, serde_json::json!({ "landmarks68": ids }).to_string()).expect("landmarks");
    // The reference: this very rig's smile, one and a half times as large.
    let imported = face::load_head(&mesh_path, Some(&lm_path)).expect("reload");
    let lm = imported.landmarks.expect("landmarks");
    let mut face = Face::new(
        RigInput::new(&imported.mesh, &lm),
        &MuscleLayout::default_layout().expect("layout"),
        &RigConfig::default(),
        Face::default_solver_config(),
    )
    .expect("rig");
    let rest = face.skin_positions();
    face.pose("12E").expect("smile");
    let big: Vec<glam::Vec3> = rest
        .iter()
        .zip(face.skin_positions())
        .map(|(a, b)| *a + (b - *a) * 1.5)
        .collect();
    let shapes = dir.path().join("shapes");
    std::fs::create_dir(&shapes).expect("shapes dir");
    save_obj(
        &Mesh::new(big, imported.mesh.triangles.clone()),
        &shapes.join("bigSmile.obj"),
    )
    .expect("shape");
    let map = dir.path().join("map.json");
    std::fs::write(&map, r#"{"aus": {"12": ["bigSmile"]}}"#).expect("map");
    let fitted = dir.path().join("fitted.json");
    let report = dir.path().join("report.json");
    let out = Command::new(env!("CARGO_BIN_EXE_fit"))
        .arg("--face")
        .arg(&mesh_path)
        .arg("--landmarks")
        .arg(&lm_path)
        .arg("--shapes")
        .arg(&shapes)
        .arg("--map")
        .arg(&map)
        .args(["--rounds", "1", "--out"])
        .arg(&fitted)
        .arg("--report")
        .arg(&report)
        .output()
        .expect("run fit");
    assert!(
        out.status.success(),
        "fit failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&report).expect("report")).expect("report JSON");
    let before = r["before"][0][2].as_f64().expect("amplitude before");
    let after = r["after"][0][2].as_f64().expect("amplitude after");
    assert!(
        (before - 1.0 / 1.5).abs() < 0.05,
        "the reference is 1.5x the rig's own smile: {before}"
    );
    assert!(
        (after - 1.0).abs() < (before - 1.0).abs(),
        "fit moves the amplitude towards 1: {before} -> {after}"
    );
    // The fitted layout is one animate and fidelity read.
    MuscleLayout::load(&fitted).expect("the fitted layout loads");
}
