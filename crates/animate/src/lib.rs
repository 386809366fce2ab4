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

pub use tension_render::quiet_headless_vulkan;
