//! Helpers of the end-to-end tests: running the `animate` binary in a scratch folder, the GPU
//! skip convention, reading images and landmark files.

#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use image::RgbImage;

/// The workspace's root folder (assets/, .ci/, the other crates).
pub(crate) fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Whether a wgpu adapter exists. Without one, GPU tests print `skipped: no adapter` and pass,
/// unless `TENSION_REQUIRE_GPU=1`, which makes them fail.
pub(crate) fn gpu_available() -> bool {
    static HAVE: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    let have = *HAVE.get_or_init(|| {
        match tension_render::Renderer::new(tension_render::RenderConfig {
            width: 8,
            height: 8,
            msaa: false,
        }) {
            Ok(_) => true,
            Err(tension_render::RenderError::NoAdapter { .. }) => false,
            Err(e) => panic!("renderer: {e}"),
        }
    });
    if !have {
        assert!(
            std::env::var("TENSION_REQUIRE_GPU").as_deref() != Ok("1"),
            "TENSION_REQUIRE_GPU=1 but there is no wgpu adapter (install mesa-vulkan-drivers)"
        );
        println!("skipped: no adapter");
    }
    have
}

/// A fresh empty folder under the target's temp dir.
pub(crate) fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("animate-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Runs `animate` with `args` in `dir`.
pub(crate) fn animate(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_animate"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("run animate")
}

/// Stdout and stderr of a run, for messages.
pub(crate) fn text(out: &Output) -> String {
    format!(
        "status {:?}\nstdout:\n{}\nstderr:\n{}",
        out.status,
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    )
}

/// Every file under `dir`, recursively.
pub(crate) fn files_under(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap().flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.push(p);
            }
        }
    }
    out
}

/// An RGB image.
pub(crate) fn load(path: &Path) -> RgbImage {
    image::open(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .to_rgb8()
}

/// A pixel box `[x0, y0, x1, y1)`.
pub(crate) type Box2 = [u32; 4];

/// The box around some landmarks' pixel positions, enlarged by `pad` and kept in the image.
pub(crate) fn box_around(lm: &[[f32; 2]], ids: &[usize], pad: f32, w: u32, h: u32) -> Box2 {
    let (mut x0, mut y0, mut x1, mut y1) = (f32::MAX, f32::MAX, f32::MIN, f32::MIN);
    for &i in ids {
        let [x, y] = lm[i];
        x0 = x0.min(x);
        y0 = y0.min(y);
        x1 = x1.max(x);
        y1 = y1.max(y);
    }
    let c = |v: f32, hi: u32| v.clamp(0.0, hi as f32) as u32;
    [c(x0 - pad, w), c(y0 - pad, h), c(x1 + pad, w), c(y1 + pad, h)]
}

/// Mean absolute difference per channel (0-255) of two images inside a box.
pub(crate) fn mean_diff(a: &RgbImage, b: &RgbImage, r: Box2) -> f64 {
    assert_eq!(a.dimensions(), b.dimensions());
    let (mut sum, mut n) = (0.0f64, 0usize);
    for y in r[1]..r[3] {
        for x in r[0]..r[2] {
            let (p, q) = (a.get_pixel(x, y), b.get_pixel(x, y));
            for c in 0..3 {
                sum += (p[c] as f64 - q[c] as f64).abs();
            }
            n += 3;
        }
    }
    if n == 0 { 0.0 } else { sum / n as f64 }
}

/// A frame's file name and its 68 landmarks' pixel positions.
pub(crate) type Frame2d = (String, Vec<[f32; 2]>);

/// The landmarks of each frame of a `landmarks2d.json`-style file, with each frame's `file`.
pub(crate) fn read_landmarks(path: &Path) -> (u32, u32, Vec<Frame2d>) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let w = v["width"].as_u64().unwrap() as u32;
    let h = v["height"].as_u64().unwrap() as u32;
    let frames = v["frames"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| {
            let pts = f["landmarks"]
                .as_array()
                .unwrap()
                .iter()
                .map(|p| [p[0].as_f64().unwrap() as f32, p[1].as_f64().unwrap() as f32])
                .collect();
            (f["file"].as_str().unwrap().to_string(), pts)
        })
        .collect();
    (w, h, frames)
}

/// Runs the Khronos glTF Validator (`.ci/gltf-validate.mjs`) on `files` and asserts it found no
/// errors; returns its report, or `None` (with a note) when node or the package is missing, which
/// fails instead under `TENSION_REQUIRE_GLTF_VALIDATOR=1`.
pub(crate) fn khronos_validate(files: &[PathBuf]) -> Option<String> {
    let root = workspace_root();
    let package = root.join(".ci/node/node_modules/gltf-validator");
    let required = std::env::var("TENSION_REQUIRE_GLTF_VALIDATOR").is_ok_and(|v| v == "1");
    let node = Command::new("node")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    if !node || !package.is_dir() {
        assert!(
            !required,
            "TENSION_REQUIRE_GLTF_VALIDATOR=1 but node or .ci/node/node_modules/gltf-validator is missing"
        );
        println!("skipped: gltf-validator not installed");
        return None;
    }
    let out = Command::new("node")
        .arg(root.join(".ci/gltf-validate.mjs"))
        .args(files)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout).into_owned() + &String::from_utf8_lossy(&out.stderr);
    println!("{text}");
    assert!(out.status.success(), "glTF Validator found errors:\n{text}");
    Some(text)
}
