//! The real window under Xvfb: `editor --screenshot` opens it on a virtual X display, draws the
//! default head through eframe's wgpu renderer (lavapipe in CI), saves the window and closes; the
//! picture must hold a drawn face, not a blank or an error frame. It opens with a timeline
//! imported (unsaved edits, which a screenshot run closes over without asking).

mod common;

use std::process::Command;

fn have(tool: &str) -> bool {
    Command::new("sh")
        .args(["-c", &format!("command -v {tool}")])
        .output()
        .is_ok_and(|o| o.status.success())
}

#[test]
fn the_window_under_xvfb_shows_the_face() {
    if !have("xvfb-run") {
        assert!(
            std::env::var_os("TENSION_REQUIRE_GPU").is_none(),
            "TENSION_REQUIRE_GPU is set but xvfb-run is missing (apt-get install xvfb xauth)"
        );
        eprintln!("skipped: xvfb-run is not installed");
        return;
    }
    let dir = tempfile::tempdir().expect("temp dir");
    let shot = dir.path().join("window.png");
    let timeline =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/facs/smile_then_cheek.timeline.json");
    // A window that does not close is a failure, not a hang.
    let out = Command::new("timeout")
        .args(["300", "xvfb-run", "-a", "-s", "-screen 0 1280x800x24"])
        .arg(env!("CARGO_BIN_EXE_editor"))
        .args(["--resolution", "2000", "--playhead", "1.2", "--timeline"])
        .arg(&timeline)
        .arg("--screenshot")
        .arg(&shot)
        // X11 only: no Wayland compositor on a virtual display.
        .env_remove("WAYLAND_DISPLAY")
        .env("WINIT_UNIX_BACKEND", "x11")
        // Untitled autosaves (none in a run this short) stay out of the home folder.
        .env("TENSION_EDITOR_AUTOSAVE_DIR", dir.path())
        .output()
        .expect("run xvfb-run");
    let log = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.status.success(), "editor under Xvfb failed: {log}");
    let img = image::open(&shot).expect("the screenshot is a PNG").to_rgba8();
    assert!(
        img.width() >= 640 && img.height() >= 400,
        "window {}x{}",
        img.width(),
        img.height()
    );
    // The viewport sits between the side panels: its middle holds lit skin.
    let (skin, total) = common::skin_in_middle(&img);
    assert!(
        skin * 3 > total,
        "{skin} of {total} pixels of the window's middle are skin: {log}"
    );
    // The panels are the theme's panel colour (the window is cleared to it; the panels are not
    // filled): dark grey, not black or an undrawn frame.
    let left: Vec<u8> = (300..700)
        .step_by(20)
        .map(|y| img.get_pixel(img.width() / 50, y).0[0])
        .collect();
    let background = left.iter().filter(|&&v| (18..=40).contains(&v)).count();
    assert!(
        background * 4 >= left.len() * 3,
        "the left panel's background (beside its few widgets) is the panel colour: {left:?}"
    );
}
