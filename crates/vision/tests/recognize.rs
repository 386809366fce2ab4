//! The `recognize` command: its errors, and the loop frames -> AUs -> timeline on the default
//! head (drawn by the renderer `animate` uses, read back by `recognize`, its CSV played as
//! `animate --timeline` plays one); and fitting the rig's head to a subject's neutral.

use std::path::Path;
use std::process::Command;

use face_render::{FaceAssets, FaceRenderer, FaceStyle, View};
use facs::{ActionUnit, AuSet, IntensityScale, Laterality, OpenFaceRecording};
use tension_render::{RenderConfig, RenderError, Renderer};

fn recognize(args: &[&str], stdin: Option<&[u8]>) -> (i32, String, String) {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_recognize"));
    cmd.args(args).env("NODEVICE_SELECT", "1");
    let out = if let Some(input) = stdin {
        use std::io::Write;
        let mut child = cmd
            .stdin(std::process::Stdio::piped())
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .expect("runs");
        child.stdin.take().expect("stdin").write_all(input).expect("writes");
        child.wait_with_output().expect("runs")
    } else {
        cmd.output().expect("runs")
    };
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn bad_input_is_one_clear_message() {
    let dir = tempfile::tempdir().expect("temp dir");
    let missing = dir.path().join("missing.png");
    let (code, _, err) = recognize(&[missing.to_str().expect("utf-8")], None);
    assert_ne!(code, 0);
    assert!(err.contains("missing.png"), "{err}");

    let empty = dir.path().join("empty");
    std::fs::create_dir(&empty).expect("folder");
    let (code, _, err) = recognize(&[empty.to_str().expect("utf-8")], None);
    assert_ne!(code, 0);
    assert!(err.contains("no PNG or JPEG frames"), "{err}");

    let (code, _, err) = recognize(&["--threshold", "2", "x.png"], None);
    assert_ne!(code, 0);
    assert!(err.contains("--threshold"), "{err}");

    let (code, _, err) = recognize(&["-"], Some(b"RIFF\x00\x00\x00\x00WAVE"));
    assert_ne!(code, 0);
    assert!(err.contains("not a YUV4MPEG2 stream"), "{err}");

    let (code, _, err) = recognize(&["-"], Some(b"YUV4MPEG2 W64 H48 F25:1 C420jpeg\nFRAME\n\x10\x10"));
    assert_ne!(code, 0);
    assert!(err.contains("frame 0 is cut short"), "{err}");
}

fn gpu_available() -> bool {
    let config = RenderConfig {
        width: 8,
        height: 8,
        msaa: false,
    };
    let have = match Renderer::new(config) {
        Ok(_) => true,
        Err(RenderError::NoAdapter { .. }) => false,
        Err(e) => panic!("renderer: {e}"),
    };
    if !have {
        assert!(
            std::env::var("TENSION_REQUIRE_GPU").as_deref() != Ok("1"),
            "TENSION_REQUIRE_GPU=1 but there is no wgpu adapter (install mesa-vulkan-drivers)"
        );
        println!("skipped: no adapter");
    }
    have
}

fn save(img: &image::RgbaImage, path: &Path) {
    image::DynamicImage::ImageRgba8(img.clone())
        .to_rgb8()
        .save(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
}

#[test]
fn frames_of_the_default_head_give_back_their_aus_and_a_timeline_that_plays_them() {
    if !gpu_available() {
        return;
    }
    let dir = tempfile::tempdir().expect("temp dir");
    let frames = dir.path().join("frames");
    std::fs::create_dir(&frames).expect("folder");
    let (head, face) = face::rig::default_face(7000).expect("the default head");
    let config = RenderConfig {
        width: 512,
        height: 512,
        msaa: false,
    };
    let mut renderer = FaceRenderer::new(&face, FaceAssets::from_generated(&head), config).expect("renderer");
    // Each frame posed from neutral, as animate draws them.
    let poses = ["", "12C", "12E", "4E", "26E", "R12E"];
    for (i, notation) in poses.iter().enumerate() {
        let mut posed = face.clone();
        if !notation.is_empty() {
            posed.pose(notation).expect("poses");
        }
        let frame = renderer
            .render(&posed, View::Front, FaceStyle::Shaded)
            .expect("renders");
        save(&frame.image, &frames.join(format!("frame_{i:04}.png")));
    }
    // A frame with no face, and one of another size: reported, and the run goes on.
    save(
        &image::RgbaImage::from_pixel(512, 512, image::Rgba([90, 90, 90, 255])),
        &frames.join("frame_0006.png"),
    );
    save(
        &image::RgbaImage::from_pixel(320, 240, image::Rgba([90, 90, 90, 255])),
        &frames.join("frame_0007.png"),
    );

    let csv = dir.path().join("aus.csv");
    let overlay = dir.path().join("overlay");
    let (code, out, err) = recognize(
        &[
            frames.to_str().expect("utf-8"),
            "--csv",
            csv.to_str().expect("utf-8"),
            "--overlay",
            overlay.to_str().expect("utf-8"),
            "--smooth",
            "1",
            "--fps",
            "10",
        ],
        None,
    );
    assert_eq!(code, 0, "{err}");
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), 8, "{out}");
    let notation = |i: usize| -> AuSet {
        let text = lines[i].split_once(": ").expect("NAME: NOTATION").1;
        if text == "neutral" {
            AuSet::new()
        } else {
            AuSet::parse(text).unwrap_or_else(|e| panic!("{text}: {e}"))
        }
    };
    let au = |n: u8| ActionUnit::new(n).expect("an AU");
    assert!(lines[0].starts_with("frame_0000.png: "), "{out}");
    assert!(notation(0).is_empty(), "the neutral against itself: {}", lines[0]);
    for (i, want) in [(1, 12), (2, 12), (3, 4), (4, 26), (5, 12)] {
        assert!(
            notation(i).contains(au(want)),
            "frame {i} ({}) should show {want}: {}",
            poses[i],
            lines[i]
        );
    }
    // One side alone is reported as that side.
    let r12: Vec<_> = notation(5).scores_of(au(12)).copied().collect();
    assert_eq!(r12.len(), 1);
    assert_eq!(r12[0].laterality, Laterality::Right, "{}", lines[5]);
    assert!(lines[6].contains("no face found"), "{}", lines[6]);
    assert!(
        lines[7].contains("320 x 240") && lines[7].contains("512 x 512"),
        "{}",
        lines[7]
    );

    // The CSV: OpenFace's columns with the 68 landmarks, what animate --timeline reads.
    let rec = OpenFaceRecording::load(&csv).expect("the CSV reads back");
    assert_eq!(rec.frames.len(), 8);
    let success: Vec<bool> = rec.frames.iter().map(|f| f.success).collect();
    assert_eq!(success, [true, true, true, true, true, true, false, false]);
    assert_eq!(rec.frames[2].landmarks.len(), 68);
    let r = |f: usize, n: u8| rec.frames[f].intensity.get(&au(n)).copied().unwrap_or(0.0);
    assert!(
        r(2, 12) > r(1, 12) && r(1, 12) > 1.0,
        "AU12_r rises from C to E: {} {}",
        r(1, 12),
        r(2, 12)
    );
    assert!(r(2, 12) >= 3.5, "12E reads D or E: {}", r(2, 12));
    assert!(
        r(0, 12) == 0.0 && r(3, 4) >= 2.5 && r(4, 26) >= 2.5,
        "{} {} {}",
        r(0, 12),
        r(3, 4),
        r(4, 26)
    );
    // Played back as animate --timeline plays it: at frame 2 (0.2 s at 10 fps) the smile is on.
    let scale = IntensityScale::default();
    let timeline = rec.to_timeline(&scale);
    let at = |t: f64, n: u8| timeline.sample(t, &scale).get(au(n), Laterality::Both);
    assert!(at(0.2, 12) >= 0.7, "12 at 0.2 s: {}", at(0.2, 12));
    assert!(
        at(0.0, 12) < 0.05 && at(0.3, 4) >= 0.5,
        "{} {}",
        at(0.0, 12),
        at(0.3, 4)
    );
    // And each frame with a face has its overlay.
    for i in 0..6 {
        assert!(overlay.join(format!("frame_{i:04}.png")).is_file(), "overlay {i}");
    }
}

#[test]
fn the_fitted_head_has_the_subjects_proportions() {
    if !gpu_available() {
        return;
    }
    let models = vision::FaceModels::load().expect("models");
    // The subject: the generated "long" face (narrower jaw and chin, longer nose and lower face).
    let long = face::HeadParams::preset("long").expect("a preset");
    let subject =
        vision::Neutral::new(&vision::neutral_landmarks(&long, 3000, &models).expect("drawn")).expect("a neutral");
    let fit = vision::fit_head(&subject, &models, 3000, 3, |_, _| {}).expect("fits");
    assert!(
        fit.error[1] < 0.4 * fit.error[0],
        "the landmarks come closer: {:.4} -> {:.4} eye widths",
        fit.error[0],
        fit.error[1]
    );
    let avg = face::HeadParams::default();
    // What the front view shows most plainly moves towards the subject.
    for (name, a, f, t) in [
        (
            "lower face height",
            avg.lower_face_height,
            fit.params.lower_face_height,
            long.lower_face_height,
        ),
        ("chin width", avg.chin_width, fit.params.chin_width, long.chin_width),
        ("nose length", avg.nose_length, fit.params.nose_length, long.nose_length),
    ] {
        assert!((f - t).abs() < (a - t).abs(), "{name}: {a} -> {f}, the subject's {t}");
    }
}
