//! The interactive muscle-authoring app: paint and tune muscles, try AUs, scrub timelines.
//!
//! A library with a thin binary (`cargo run --release --bin editor`), so the app embeds and its
//! tests drive it through egui's accessibility tree. The face is solved on its own thread
//! ([`poser`]), by the GPU solver on a hardware adapter and the parallel CPU one otherwise, and drawn
//! by `tension-render` into a texture on egui's wgpu device, copied into egui's pass by a paint
//! callback ([`viewport`]); the project (head, layout, AU table, pose, timeline) is one
//! JSON file ([`project`]) whose layout and table are what `animate --layout --table` reads.

pub mod app;
pub mod export;
pub mod landmarks;
pub mod poser;
pub mod project;
pub mod recent;
pub mod timeline;
pub mod viewport;

pub use app::{AUTOSAVE_SECONDS, EDITOR_RESOLUTION, EditorApp, EditorOptions, autosave_path, default_autosave_dir};
pub use project::{HeadChoice, History, PROJECT_FORMAT, Project, ProjectError};
pub use timeline::{TimelineAction, TimelineEditor};
