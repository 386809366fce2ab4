//! What the `animate` binary is made of, kept in a library so that it is tested as a library:
//! [`animation`] (AU ramps and timelines as per-frame intensities, the default face), [`pipeline`]
//! (solve, render and encode overlapped on three threads), [`fig4`] (the paper's Fig. 4 series),
//! [`output`] (a run's outputs checked first, staged, and swapped in whole), [`progress`] (bars,
//! or plain lines where stderr is not a terminal) and [`error`] (the binaries' one-line messages).
//!
//! Drawing a face is `face-render`'s, baking morph targets `face::export`'s and loading a timeline
//! `facs`'s: this crate only adds the command line around them.

pub mod animation;
pub mod error;
pub mod fig4;
pub mod gltf_out;
pub mod output;
pub mod pipeline;
pub mod progress;

pub use error::AnimateError;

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
