//! `animate` against hostile and careless input (issue 14): frame limits decided before any
//! work, output paths checked before any work, a run's set swapped in whole, stale temporary
//! files removed, inputs never overwritten, and one clear line per error.

mod common;

use std::path::{Path, PathBuf};

use common::*;

fn hostile(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/hostile")
        .join(name)
}

fn stderr(out: &std::process::Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Runs `animate` in a fresh folder with `args`; expects a failure whose stderr is exactly one
/// line (no driver noise, no panic) containing `says`, and no file written.
fn refused(name: &str, setup: impl Fn(&Path), args: &[&str], says: &str) -> String {
    let dir = scratch(name);
    setup(&dir);
    let before = files_under(&dir);
    let out = animate(&dir, args);
    assert!(!out.status.success(), "{name}: {}", text(&out));
    assert_eq!(
        out.status.code(),
        Some(1),
        "{name}: an error, not a panic: {}",
        text(&out)
    );
    let err = stderr(&out);
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 1, "{name}: one line on stderr:\n{err}");
    assert!(
        lines[0].starts_with("animate: error: ") && lines[0].contains(says),
        "{name}: should say `{says}`:\n{err}"
    );
    let mut after = files_under(&dir);
    let mut before = before;
    after.sort();
    before.sort();
    assert_eq!(after, before, "{name}: no file written or removed");
    err
}

fn nothing(_: &Path) {}

#[test]
fn a_timeline_past_the_frame_limit_is_refused_before_any_work() {
    for (name, file) in [
        ("offset-1e9", "offset_1e9.timeline.json"),
        ("offset-1e308", "offset_1e308.timeline.json"),
        ("openface-late", "openface_late.csv"),
    ] {
        let path = hostile(file);
        let err = refused(
            name,
            nothing,
            &["--timeline", path.to_str().unwrap(), "--out", "o"],
            "100000",
        );
        assert!(err.contains("--frames"), "{err}");
        assert!(!err.contains("no frames"), "{err}");
    }
}

#[test]
fn output_paths_are_checked_before_any_work() {
    let make = |names: &'static [&'static str]| {
        move |dir: &Path| {
            for n in names {
                if let Some(folder) = n.strip_suffix('/') {
                    std::fs::create_dir_all(dir.join(folder)).unwrap();
                } else {
                    std::fs::write(dir.join(n), "keep me\n").unwrap();
                }
            }
        }
    };
    refused(
        "sheet-folder",
        make(&["sheetdir/"]),
        &["--aus", "12", "--sheet", "sheetdir", "--out", "o"],
        "is a folder",
    );
    refused(
        "gltf-missing-folder",
        nothing,
        &["--aus", "12", "--gltf", "missing/face.glb", "--out", "o"],
        "does not exist",
    );
    refused(
        "csv-is-input",
        make(&["rec.csv"]),
        &["--timeline", "rec.csv", "--muscles-csv", "rec.csv", "--out", "o"],
        "refusing to overwrite an input",
    );
    refused(
        "gltf-is-input",
        make(&["head.glb"]),
        &[
            "--face",
            "head.glb",
            "--aus",
            "12",
            "--gltf",
            "./head.glb",
            "--out",
            "o",
        ],
        "refusing to overwrite an input",
    );
    refused(
        "out-holds-user-files",
        make(&["o/", "o/notes.txt"]),
        &["--aus", "12", "--out", "o"],
        "notes.txt",
    );
    refused(
        "out-holds-input",
        make(&["o/"]),
        &["--timeline", "o/t.json", "--out", "o"],
        "t.json",
    );
    refused(
        "out-is-a-file",
        make(&["o"]),
        &["--aus", "12", "--out", "o"],
        "not a folder",
    );
}

#[test]
fn bad_numbers_and_layouts_are_refused_before_any_work() {
    // A flag's value is refused by the argument parser (its own usage message, exit 2).
    let dir = scratch("tiny-fps");
    let out = animate(&dir, &["--aus", "12", "--fps", "1e-300", "--gltf", "f.glb"]);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out));
    assert!(
        stderr(&out).contains("1e-300") && stderr(&out).contains("[0.01, 1000]"),
        "{}",
        text(&out)
    );
    assert!(files_under(&dir).is_empty());
    let layout = hostile("layout_force_overflow.json");
    refused(
        "force-overflow",
        nothing,
        &["--aus", "12", "--layout", layout.to_str().unwrap(), "--out", "o"],
        "max_force",
    );
    let layout = hostile("layout_bad_scale.json");
    let err = refused(
        "layout-top-level",
        nothing,
        &["--aus", "12", "--layout", layout.to_str().unwrap(), "--out", "o"],
        "scale.reference_cm",
    );
    assert!(!err.contains("18446744073709551615") && !err.contains("(-)"), "{err}");
}

#[test]
fn messages_say_each_cause_once_and_clip_long_input() {
    let err = refused(
        "missing-layout",
        nothing,
        &["--aus", "12", "--layout", "nope.json"],
        "nope.json",
    );
    assert_eq!(err.matches("No such file").count(), 1, "{err}");
    let err = refused("missing-timeline", nothing, &["--timeline", "nope.json"], "nope.json");
    assert_eq!(err.matches("No such file").count(), 1, "{err}");
    let err = refused(
        "missing-face",
        nothing,
        &["--face", "nope.obj", "--aus", "12", "-q"],
        "nope.obj",
    );
    assert_eq!(err.matches("No such file").count(), 1, "{err}");
    let long = vec!["12"; 10_000].join("+");
    let err = refused("long-notation", nothing, &["--aus", &long], "notation");
    assert!(err.len() < 400, "{} bytes echoed", err.len());
    let bad_term = format!("12+{}", "x".repeat(3000));
    let err = refused("long-term", nothing, &["--aus", &bad_term], "--aus");
    assert!(err.len() < 400, "{} bytes echoed", err.len());
}

#[test]
fn hostile_meshes_are_refused_with_one_line() {
    for (name, file, says) in [
        ("dev-zero", "buffer_dev_zero.gltf", "buffer URI refused"),
        ("passwd", "buffer_absolute.gltf", "buffer URI refused"),
        ("stride", "stride_smaller_than_element.gltf", "byteStride"),
        ("missing-accessor", "missing_accessor.gltf", "accessor index 7"),
        ("float-indices", "float_indices.gltf", "indices"),
        ("overrun", "indices_overrun_view.gltf", "overrun"),
    ] {
        let path = crate_fixture(file);
        refused(
            name,
            nothing,
            &["--face", path.to_str().unwrap(), "--aus", "12", "--out", "o", "-q"],
            says,
        );
    }
}

fn crate_fixture(name: &str) -> PathBuf {
    workspace_root().join("crates/face/tests/fixtures/hostile").join(name)
}

fn frames_in(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn a_second_run_replaces_the_whole_set_and_stale_temporary_files_go() {
    if !gpu_available() {
        return;
    }
    let dir = scratch("second-run");
    let run = |frames: &str| {
        let out = animate(
            &dir,
            &[
                "--aus",
                "12",
                "--frames",
                frames,
                "--size",
                "48x48",
                "--resolution",
                "1500",
                "--out",
                "o",
                "-q",
            ],
        );
        assert!(out.status.success(), "{}", text(&out));
    };
    run("4");
    // What a kill -9 leaves: a temporary frame and a staging folder of a process that is gone.
    std::fs::write(dir.join("o/.frame_0102.png.tmp4077"), "half").unwrap();
    std::fs::create_dir_all(dir.join(".o.animate-staging-4000000000")).unwrap();
    run("2");
    assert_eq!(
        frames_in(&dir.join("o")),
        ["frame_0000.png", "frame_0001.png", "landmarks2d.json"],
        "only the second run's set"
    );
    assert_eq!(read_landmarks(&dir.join("o/landmarks2d.json")).2.len(), 2);
    let beside: Vec<String> = frames_in(&dir);
    assert_eq!(beside, ["o"], "no staging folders left: {beside:?}");
}

#[test]
fn a_run_that_fails_after_writing_leaves_the_previous_set_untouched() {
    use animate::output::OutputSet;
    let dir = scratch("late-failure");
    let out = dir.join("o");
    std::fs::create_dir_all(&out).unwrap();
    for name in ["frame_0000.png", "frame_0001.png", "landmarks2d.json"] {
        std::fs::write(out.join(name), format!("first run: {name}")).unwrap();
    }
    std::fs::write(dir.join("face.glb"), "first run's glTF").unwrap();
    let snapshot = |d: &Path| -> Vec<(PathBuf, Vec<u8>)> {
        let mut all: Vec<_> = files_under(d)
            .into_iter()
            .map(|p| (p.clone(), std::fs::read(&p).unwrap()))
            .collect();
        all.sort();
        all
    };
    let before = snapshot(&dir);
    {
        // A second run writes five frames and part of a glTF, then fails (is dropped).
        let mut set = OutputSet::new(&[]);
        let staged = set.dir("--out", &out).unwrap();
        let gltf = set.file("--gltf", &dir.join("face.glb")).unwrap();
        set.create().unwrap();
        for i in 0..5 {
            std::fs::write(staged.join(format!("frame_{i:04}.png")), "second run").unwrap();
        }
        std::fs::write(&gltf, "half a glTF").unwrap();
    }
    assert_eq!(
        snapshot(&dir),
        before,
        "the first run's set, byte for byte, and nothing else"
    );

    // The same run committed replaces the set whole.
    let mut set = OutputSet::new(&[]);
    let staged = set.dir("--out", &out).unwrap();
    let gltf = set.file("--gltf", &dir.join("face.glb")).unwrap();
    set.create().unwrap();
    std::fs::write(staged.join("frame_0000.png"), "second run").unwrap();
    std::fs::write(&gltf, "second run's glTF").unwrap();
    set.commit().unwrap();
    assert_eq!(frames_in(&out), ["frame_0000.png"]);
    assert_eq!(
        std::fs::read_to_string(dir.join("face.glb")).unwrap(),
        "second run's glTF"
    );
    assert_eq!(frames_in(&dir), ["face.glb", "o"], "no temporary files left");
}

#[test]
fn an_imported_head_reports_loading_and_rigging_as_plain_lines() {
    if !gpu_available() {
        return;
    }
    let dir = scratch("progress");
    let head = face::generate_head(&face::HeadParams::default(), 1500).unwrap();
    face::save_obj(&head.mesh, &dir.join("head.obj")).unwrap();
    std::fs::write(
        dir.join("head.json"),
        serde_json::json!({ "landmarks68": head.landmarks.0.to_vec() }).to_string(),
    )
    .unwrap();
    let out = animate(
        &dir,
        &[
            "--face",
            "head.obj",
            "--landmarks",
            "head.json",
            "--aus",
            "12",
            "--frames",
            "2",
            "--size",
            "48x48",
            "--out",
            "o",
        ],
    );
    assert!(out.status.success(), "{}", text(&out));
    let err = stderr(&out);
    for line in ["loading head.obj", "loaded 1", "rigging", "rigged in"] {
        assert!(err.contains(line), "stderr lacks `{line}`:\n{err}");
    }
    assert!(
        !err.contains('\u{1b}'),
        "no terminal escapes when stderr is not a terminal:\n{err}"
    );
}

#[test]
fn landmarks_that_are_no_face_are_refused_before_the_gpu_is_probed() {
    let head = face::generate_head(&face::HeadParams::default(), 1500).unwrap();
    let swapped: Vec<u32> = (0..68)
        .map(|i| head.landmarks.0[face::Landmarks68::mirror(i)])
        .collect();
    for (name, ids, says) in [
        ("swapped", swapped, "swapped"),
        ("one-vertex", vec![7; 68], "one point"),
    ] {
        let setup = |dir: &Path| {
            face::save_obj(&head.mesh, &dir.join("head.obj")).unwrap();
            std::fs::write(
                dir.join("head.json"),
                serde_json::json!({ "landmarks68": ids }).to_string(),
            )
            .unwrap();
        };
        refused(
            name,
            setup,
            &[
                "--face",
                "head.obj",
                "--landmarks",
                "head.json",
                "--aus",
                "12",
                "--out",
                "o",
                "-q",
            ],
            says,
        );
    }
}

#[test]
fn stale_temporary_files_beside_an_output_file_are_removed_and_live_ones_kept() {
    use animate::output::OutputSet;
    let dir = scratch("stale-files");
    let dead = 4_000_000_000u32;
    let live = std::process::id();
    for name in [
        format!(".sheet.png.animate-{dead}.png"),
        format!("..sheet.png.animate-{dead}.png.tmp{dead}"),
        format!(".sheet.png.animate-{live}.png.keep"),
        "sheet.png.notes".to_string(),
    ] {
        std::fs::write(dir.join(name), "x").unwrap();
    }
    let mut set = OutputSet::new(&[]);
    set.file("--sheet", &dir.join("sheet.png")).unwrap();
    drop(set);
    let mut left = frames_in(&dir);
    left.sort();
    assert_eq!(
        left,
        [
            format!(".sheet.png.animate-{live}.png.keep"),
            "sheet.png.notes".to_string()
        ]
    );
}
