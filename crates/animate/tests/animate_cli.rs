//! `animate` with options: frames and `landmarks2d.json` from an AU ramp and a timeline, the
//! muscle CSV and OBJs, the glTF (read back with the gltf crate, and the Khronos validator where
//! installed), and bad input: a message, a non-zero exit and no output file.

mod common;

use std::process::Command;

use common::*;

#[test]
fn an_au_ramp_writes_frames_landmarks_csv_objs_and_a_sheet() {
    if !gpu_available() {
        return;
    }
    let dir = scratch("ramp");
    let out = animate(
        &dir,
        &[
            "--aus",
            "R12E",
            "--frames",
            "4",
            "--size",
            "128x128",
            "--out",
            "frames",
            "--sheet",
            "sheet.png",
            "--muscles-csv",
            "m.csv",
            "--obj-dir",
            "objs",
            "--show-landmarks",
            "-q",
        ],
    );
    assert!(out.status.success(), "{}", text(&out));
    let frames = dir.join("frames");
    for i in 0..4 {
        let f = load(&frames.join(format!("frame_{i:04}.png")));
        assert_eq!(f.dimensions(), (128, 128));
        assert!(dir.join(format!("objs/frame_{i:04}.obj")).is_file());
    }
    assert!(!frames.join("frame_0004.png").exists());
    let (w, h, lms) = read_landmarks(&frames.join("landmarks2d.json"));
    assert_eq!((w, h), (128, 128));
    assert_eq!(lms.len(), 4);
    for (file, lm) in &lms {
        assert!(frames.join(file).is_file(), "{file}");
        assert_eq!(lm.len(), 68);
        for p in lm {
            assert!(
                p[0] > 0.0 && p[0] < 128.0 && p[1] > 0.0 && p[1] < 128.0,
                "{p:?} outside the image"
            );
        }
    }
    // The right lip corner (48, on the image's left) moves between the first and last frame.
    let moved = |i: usize| {
        let (a, b) = (lms[0].1[i], lms[3].1[i]);
        (a[0] - b[0]).abs() + (a[1] - b[1]).abs()
    };
    assert!(moved(48) > 0.3, "the right lip corner moves: {}", moved(48));
    assert!(
        moved(54) < moved(48) / 4.0,
        "the left corner stays: {} vs {}",
        moved(54),
        moved(48)
    );
    assert!(load(&dir.join("sheet.png")).width() > 128);

    let csv = std::fs::read_to_string(dir.join("m.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 5, "header and 4 frames");
    let header: Vec<&str> = lines[0].split(',').collect();
    assert_eq!(&header[..2], ["frame", "time_s"]);
    assert!(header.contains(&"zygomaticus_major_right") && header.contains(&"jaw_open"));
    let col = header.iter().position(|h| *h == "zygomaticus_major_right").unwrap();
    let left = header.iter().position(|h| *h == "zygomaticus_major_left").unwrap();
    let value = |row: usize, c: usize| lines[row].split(',').nth(c).unwrap().parse::<f32>().unwrap();
    assert_eq!(value(1, col), 0.0);
    assert!(value(4, col) > 0.5 && value(4, left) == 0.0);
    for l in &lines[1..] {
        assert_eq!(l.split(',').count(), header.len());
    }
    // OBJs keep the mesh's vertex count.
    let obj = std::fs::read_to_string(dir.join("objs/frame_0003.obj")).unwrap();
    assert!(obj.lines().filter(|l| l.starts_with("v ")).count() > 1000);
}

#[test]
fn a_timeline_file_plays_json_and_openface_csv() {
    if !gpu_available() {
        return;
    }
    let root = &workspace_root();
    let dir = scratch("timeline");
    let json = root.join("assets/facs/smile_then_cheek.timeline.json");
    let out = animate(
        &dir,
        &[
            "--timeline",
            json.to_str().unwrap(),
            "--fps",
            "4",
            "--frames",
            "3",
            "--size",
            "96x96",
            "--out",
            "tl",
            "-q",
        ],
    );
    assert!(out.status.success(), "{}", text(&out));
    assert_eq!(read_landmarks(&dir.join("tl/landmarks2d.json")).2.len(), 3);
    let csv = root.join("assets/facs/openface_layout_example.csv");
    let out = animate(
        &dir,
        &[
            "--timeline",
            csv.to_str().unwrap(),
            "--fps",
            "10",
            "--frames",
            "2",
            "--size",
            "96x96",
            "--out",
            "of",
            "-q",
        ],
    );
    assert!(out.status.success(), "{}", text(&out));
    assert_eq!(read_landmarks(&dir.join("of/landmarks2d.json")).2.len(), 2);
}

#[test]
fn the_gltf_has_a_target_per_au_and_side_and_arkit_names() {
    if !gpu_available() {
        return;
    }
    let dir = scratch("gltf");
    let out = animate(
        &dir,
        &[
            "--aus",
            "1+2+R12E",
            "--frames",
            "3",
            "--size",
            "64x64",
            "--resolution",
            "2500",
            "--out",
            "f",
            "--gltf",
            "face.glb",
            "--gltf-mode",
            "authoring",
            "-q",
        ],
    );
    assert!(out.status.success(), "{}", text(&out));
    let path = dir.join("face.glb");
    let (doc, buffers, _) = gltf::import(&path).expect("the glTF loads back");
    let mesh = doc.meshes().next().unwrap();
    let names: Vec<String> = mesh
        .extras()
        .as_ref()
        .map(|e| serde_json::from_str::<serde_json::Value>(e.get()).unwrap())
        .and_then(|v| v["targetNames"].as_array().cloned())
        .unwrap()
        .iter()
        .map(|n| n.as_str().unwrap().to_string())
        .collect();
    let prim = mesh.primitives().next().unwrap();
    assert_eq!(prim.morph_targets().count(), names.len());
    for want in [
        "AU1_L",
        "AU1_R",
        "AU2_L",
        "AU4_R",
        "AU6_L",
        "AU12_L",
        "AU12_R",
        "AU26",
        "AU27",
        "mouthSmileLeft",
        "browInnerUp",
        "jawOpen",
        "eyeBlinkRight",
    ] {
        assert!(names.iter().any(|n| n == want), "no target {want} in {names:?}");
    }
    // Non-zero deltas where expected, and AU12_L moves the subject's left (+x) more than the right.
    let reader = prim.reader(|b| Some(&buffers[b.index()]));
    let base: Vec<[f32; 3]> = reader.read_positions().unwrap().collect();
    // In metres, glTF's unit: the default head is about 0.29 m tall, not 29.
    let (lo, hi) = base.iter().fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), p| {
        (lo.min(p[1]), hi.max(p[1]))
    });
    assert!(
        (0.2..0.4).contains(&(hi - lo)),
        "the head is {} m tall in the glTF",
        hi - lo
    );
    for (k, (pos, _, _)) in reader.read_morph_targets().enumerate() {
        let d: Vec<[f32; 3]> = pos.unwrap().collect();
        let max = d
            .iter()
            .map(|v| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt())
            .fold(0.0f32, f32::max);
        assert!(max > 1e-5, "target {} does not move (largest delta {max} m)", names[k]);
        if names[k] == "AU12_L" {
            let side = |s: f32| -> f32 {
                d.iter()
                    .zip(&base)
                    .filter(|(_, b)| b[0] * s > 0.01)
                    .map(|(v, _)| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt())
                    .sum()
            };
            assert!(
                side(1.0) > 10.0 * side(-1.0),
                "AU12_L acts on the left: {} vs {}",
                side(1.0),
                side(-1.0)
            );
        }
    }
    // The animation drives the targets over the frames.
    let anim = doc.animations().next().expect("an animation");
    let channel = anim.channels().next().unwrap();
    let r = channel.reader(|b| Some(&buffers[b.index()]));
    let times: Vec<f32> = r.read_inputs().unwrap().collect();
    assert_eq!(times.len(), 3);
    khronos_validate(&[path]);
}

/// Runs `animate` with `args`, expects a failure with a message containing `says`, and no file written.
fn fails(name: &str, args: &[&str], says: &str) {
    let dir = scratch(name);
    let out = animate(&dir, args);
    assert!(!out.status.success(), "{}", text(&out));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.to_lowercase().contains(&says.to_lowercase()),
        "message should say `{says}`:\n{err}"
    );
    assert!(
        !err.contains("panicked") && !err.contains("RUST_BACKTRACE"),
        "no panic:\n{err}"
    );
    let left = files_under(&dir);
    assert!(left.is_empty(), "files left: {left:?}");
}

#[test]
fn bad_input_exits_non_zero_with_a_message_and_writes_nothing() {
    fails("unknown-au", &["--aus", "3", "--gltf", "x.glb"], "3");
    fails("bad-flag", &["--frobnicate"], "--frobnicate");
    fails(
        "missing-timeline",
        &["--timeline", "nope.json", "--out", "o"],
        "nope.json",
    );
    fails("missing-mesh", &["--face", "nope.obj", "--aus", "12"], "nope.obj");
    fails("zero-size", &["--size", "0x0"], "0x0");
    fails("bad-size", &["--size", "big"], "big");
    fails("obj-without-animation", &["--obj-dir", "objs"], "--aus");
    fails("bad-gltf-name", &["--aus", "12", "--gltf", "face.fbx"], ".glb");
}

#[test]
fn help_lists_the_options() {
    let dir = scratch("help");
    let out = animate(&dir, &["--help"]);
    assert!(out.status.success());
    let help = String::from_utf8_lossy(&out.stdout);
    for flag in [
        "--face",
        "--landmarks",
        "--layout",
        "--aus",
        "--timeline",
        "--frames",
        "--fps",
        "--increments",
        "--size",
        "--view",
        "--style",
        "--out",
        "--sheet",
        "--gltf",
        "--obj-dir",
        "--muscles-csv",
        "--backend",
    ] {
        assert!(help.contains(flag), "--help lacks {flag}");
    }
}

#[test]
fn an_imported_head_animates_from_obj_with_landmarks_json() {
    if !gpu_available() {
        return;
    }
    let dir = scratch("imported");
    let head = face::generate_head(&face::HeadParams::default(), 1500).unwrap();
    let mesh = dir.join("head.obj");
    face::save_obj(&head.mesh, &mesh).unwrap();
    let lm = dir.join("head.landmarks.json");
    std::fs::write(
        &lm,
        serde_json::json!({ "landmarks68": head.landmarks.0.to_vec() }).to_string(),
    )
    .unwrap();
    let (m, l) = (mesh.to_str().unwrap(), lm.to_str().unwrap());
    let out = animate(
        &dir,
        &[
            "--face",
            m,
            "--landmarks",
            l,
            "--aus",
            "4E",
            "--frames",
            "2",
            "--size",
            "64x64",
            "--out",
            "f",
            "--style",
            "arcs",
            "-q",
        ],
    );
    assert!(out.status.success(), "{}", text(&out));
    assert_eq!(read_landmarks(&dir.join("f/landmarks2d.json")).2.len(), 2);
    // Without landmarks an OBJ cannot be rigged: a message, and nothing written.
    let out = animate(&dir, &["--face", m, "--aus", "4E", "--out", "g"]);
    assert!(!out.status.success());
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("--landmarks"),
        "{}",
        text(&out)
    );
    assert!(!dir.join("g").exists());
}

#[test]
fn the_gpu_solver_backend_agrees_with_the_cpu() {
    if !gpu_available() {
        return;
    }
    let dir = scratch("backends");
    let mut frames = Vec::new();
    for backend in ["cpu", "gpu"] {
        let out = animate(
            &dir,
            &[
                "--backend",
                backend,
                "--aus",
                "12E",
                "--frames",
                "2",
                "--size",
                "64x64",
                "--resolution",
                "1500",
                "--out",
                backend,
                "-q",
            ],
        );
        assert!(out.status.success(), "{}", text(&out));
        frames.push(read_landmarks(&dir.join(backend).join("landmarks2d.json")).2);
    }
    for (c, g) in frames[0][1].1.iter().zip(&frames[1][1].1) {
        assert!(
            (c[0] - g[0]).abs() < 0.5 && (c[1] - g[1]).abs() < 0.5,
            "cpu {c:?} vs gpu {g:?}"
        );
    }
}

#[test]
fn a_run_without_a_desktop_session_prints_no_wayland_noise() {
    if !gpu_available() {
        return;
    }
    let dir = scratch("headless");
    let out = Command::new(env!("CARGO_BIN_EXE_animate"))
        .args([
            "--aus", "12E", "--frames", "1", "--size", "64x64", "--out", "frames", "-q",
        ])
        .env_remove("XDG_RUNTIME_DIR")
        .env_remove("NODEVICE_SELECT")
        .env_remove("MESA_VK_DEVICE_SELECT")
        .current_dir(&dir)
        .output()
        .expect("run animate");
    assert!(out.status.success(), "{}", text(&out));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        !stderr.contains("XDG_RUNTIME_DIR"),
        "a headless run printed the Wayland probe's complaint:\n{stderr}"
    );
    assert!(dir.join("frames/frame_0000.png").is_file());
}

#[test]
fn openface_presence_gates_intensity_unless_ignore_presence_is_given() {
    if !gpu_available() {
        return;
    }
    let dir = scratch("presence");
    // OpenFace scores AU 12 at 3 in every frame but says it is absent in every frame.
    let mut csv = String::from("frame, face_id, timestamp, confidence, success, AU12_r, AU12_c\n");
    for k in 0..4 {
        csv.push_str(&format!("{}, 0, {:.3}, 0.98, 1, 3.00, 0.00\n", k + 1, k as f32 * 0.1));
    }
    std::fs::write(dir.join("absent.csv"), csv).unwrap();
    let smile_peak = |extra: &[&str], name: &str| {
        let mut args = vec!["--timeline", "absent.csv", "--fps", "10", "--size", "64x64", "--out"];
        let out_dir = format!("frames_{name}");
        let csv_name = format!("{name}.csv");
        args.extend([out_dir.as_str(), "--muscles-csv", csv_name.as_str(), "-q"]);
        args.extend(extra);
        let out = animate(&dir, &args);
        assert!(out.status.success(), "{}", text(&out));
        let csv = std::fs::read_to_string(dir.join(&csv_name)).unwrap();
        let mut lines = csv.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let col = header.iter().position(|h| *h == "zygomaticus_major_right").unwrap();
        lines
            .map(|l| l.split(',').nth(col).unwrap().parse::<f32>().unwrap())
            .fold(0.0f32, f32::max)
    };
    let gated = smile_peak(&[], "gated");
    let ignored = smile_peak(&["--ignore-presence"], "ignored");
    assert_eq!(gated, 0.0, "AU12_c = 0 means no smile, whatever AU12_r says");
    assert!(
        ignored > 0.2,
        "--ignore-presence plays AU12_r: zygomaticus at {ignored}"
    );
}
