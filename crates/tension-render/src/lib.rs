//! Drawing a deforming face with wgpu, offscreen: shaded skin, the arc-lines view (the paper's
//! vector display), muscles and landmarks as overlays, camera presets, PNG output, CPU picking.
//!
//! Inputs are borrowed plain slices ([`MeshInput`], [`LineInput`], [`PointInput`] in a
//! [`Scene`]), so nothing here depends on the face crate. World coordinates follow the project:
//! right-handed, +y up, +z out of the face, +x the subject's left, centimetres. See [`camera`]
//! for the view conventions and the pixel frame.
//!
//! ```no_run
//! use tension_render::{Camera, MeshInput, RenderConfig, Renderer, Scene, Style};
//! # let (positions, triangles) = (vec![glam::Vec3::ZERO; 3], vec![[0u32, 1, 2]]);
//! let scene = Scene::new().with_mesh(MeshInput::new(&positions, &triangles));
//! let mut renderer = Renderer::new(RenderConfig { width: 256, height: 256, msaa: true })?;
//! println!("drawing on {}", renderer.adapter_summary());
//! let camera = Camera::profile(scene.bounds().unwrap());
//! let image = renderer.render(&scene, &camera, Style::Shaded)?;
//! # Ok::<(), tension_render::RenderError>(())
//! ```

mod bounds;
mod buffers;
pub mod camera;
mod color;
mod context;
mod error;
mod gpu_types;
mod normals;
mod pick;
mod png;
mod renderer;
mod scene;

pub use bounds::Bounds;
pub use camera::{Camera, DEFAULT_FOV_Y_DEG, Projection};
pub use color::{linear_to_srgb, srgb_to_linear};
pub use error::RenderError;
pub use normals::compute_vertex_normals;
pub use pick::{PickHit, Ray, pick_triangle};
pub use png::save_png_atomic;
pub use renderer::{RenderConfig, Renderer, SHADERS};
pub use scene::{DEFAULT_SKIN, Layer, LineGeometry, LineInput, MeshInput, Overlays, PointInput, Scene, Style};

/// The README's example compiles as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;

/// The wgpu this crate is built against, for [`Renderer::with_device`] callers.
pub use wgpu;

/// Keeps a run without a desktop session quiet: call first in `main`, before any thread starts.
///
/// Mesa's Vulkan device-select layer asks the Wayland compositor which GPU drives the display,
/// and libwayland prints `XDG_RUNTIME_DIR is invalid or not set in the environment` for every
/// Vulkan instance when there is no session (a server, CI, a container): ten lines per run. Where
/// `XDG_RUNTIME_DIR` is unset there is no compositor to ask, and `tension-gpu`'s adapter policy
/// picks the adapter itself, so this turns the layer off (`NODEVICE_SELECT=1`) for the process,
/// unless the user has set `NODEVICE_SELECT` or `MESA_VK_DEVICE_SELECT` themselves.
pub fn quiet_headless_vulkan() {
    let session = std::env::var_os("XDG_RUNTIME_DIR").is_some_and(|d| !d.is_empty());
    let chosen = std::env::var_os("NODEVICE_SELECT").is_some() || std::env::var_os("MESA_VK_DEVICE_SELECT").is_some();
    if !session && !chosen {
        // SAFETY: called first in `main`, before this process starts any thread, so nothing reads
        // the environment concurrently.
        unsafe { std::env::set_var("NODEVICE_SELECT", "1") };
    }
}
