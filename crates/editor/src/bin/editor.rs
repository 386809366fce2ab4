//! `editor`: the muscle-authoring window. `editor [PROJECT.json]` opens a project, or a new one on
//! the default head.

use std::path::PathBuf;
use std::process::ExitCode;

use editor::{EditorApp, EditorOptions};

fn main() -> ExitCode {
    let mut options = EditorOptions::default();
    let mut args = std::env::args_os().skip(1);
    while let Some(a) = args.next() {
        let s = a.to_string_lossy();
        match s.as_ref() {
            "-h" | "--help" => {
                println!(
                    "usage: editor [--resolution N] [--timeline FILE] [--playhead S] [--screenshot PNG] [PROJECT.json]"
                );
                println!(
                    "  --resolution N    vertex count of the default head (default {})",
                    editor::EDITOR_RESOLUTION
                );
                println!("  --timeline FILE   import a facs JSON timeline or an OpenFace CSV at start");
                println!("  --playhead S      start with the playhead at S seconds (the face posed there)");
                println!("  --screenshot PNG  save the window once the face is drawn, then close");
                return ExitCode::SUCCESS;
            }
            "--resolution" => match args.next().and_then(|v| v.to_string_lossy().parse::<usize>().ok()) {
                Some(n) if (face::MIN_RESOLUTION..=face::MAX_RESOLUTION).contains(&n) => options.resolution = Some(n),
                _ => {
                    eprintln!(
                        "editor: error: --resolution needs a vertex count {}-{}",
                        face::MIN_RESOLUTION,
                        face::MAX_RESOLUTION
                    );
                    return ExitCode::FAILURE;
                }
            },
            "--screenshot" => match args.next() {
                Some(p) => options.screenshot = Some(PathBuf::from(p)),
                None => {
                    eprintln!("editor: error: --screenshot needs a file name (PNG)");
                    return ExitCode::FAILURE;
                }
            },
            "--timeline" => match args.next() {
                Some(p) => options.timeline = Some(PathBuf::from(p)),
                None => {
                    eprintln!("editor: error: --timeline needs a file (facs JSON timeline or OpenFace CSV)");
                    return ExitCode::FAILURE;
                }
            },
            "--playhead" => match args.next().and_then(|v| v.to_string_lossy().parse::<f64>().ok()) {
                Some(t) if t.is_finite() && t >= 0.0 => options.playhead = Some(t),
                _ => {
                    eprintln!("editor: error: --playhead needs a time in seconds, at least 0");
                    return ExitCode::FAILURE;
                }
            },
            _ if s.starts_with('-') => {
                eprintln!(
                    "editor: error: unknown option {s} (usage: editor [--resolution N] [--timeline FILE] [--playhead S] [--screenshot PNG] [PROJECT.json])"
                );
                return ExitCode::FAILURE;
            }
            _ => options.project = Some(PathBuf::from(a)),
        }
    }
    let native = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("tension editor")
            .with_inner_size([1280.0, 800.0]),
        renderer: eframe::Renderer::Wgpu,
        ..Default::default()
    };
    match eframe::run_native(
        "tension editor",
        native,
        Box::new(move |cc| Ok(Box::new(EditorApp::new(cc, options)))),
    ) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("editor: error: {e}");
            ExitCode::FAILURE
        }
    }
}
