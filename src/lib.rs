//! # tension
//!
//! Muscle-driven facial animation after Platt & Badler, "Animating Facial Expressions" (SIGGRAPH 1981):
//! FACS Action Units drive muscles, muscles pull a tension net of skin over bone, and the skin
//! moves by force reflection. This facade re-exports the crates for embedding in other engines:
//!
//! * [`core`] (`tension-core`): the tension net and its solver;
//! * [`facs`]: the FACS vocabulary, notation, timelines and AU-to-muscle tables;
//! * [`face`]: heads (generated or imported), the rig and [`Face`], OBJ and glTF export;
//! * [`render`] (`tension-render`): drawing offscreen with wgpu.
//!
//! and adds what the `animate` binary is made of, for the vision and editor crates to reuse:
//! [`render_face`] (drawing a [`Face`]), [`pipeline`] (solve, render and encode overlapped on
//! three threads), [`animation`] (AU ramps and timelines as per-frame intensities), [`fig4`] (the
//! paper's Fig. 4 series), [`bake`] (morph targets and the glTF for other engines), [`sheet`]
//! (labelled contact sheets), [`font`] (the built-in bitmap font of the labels), [`output`] (a
//! run's outputs checked first, staged, and swapped in whole) and [`progress`] (bars, or plain
//! lines where stderr is not a terminal).

pub use facs;
pub use tension_core as core;

pub use face;
pub use face::Face;
pub use render;

pub mod animation;
pub mod bake;
pub mod error;
pub mod fig4;
pub mod font;
pub mod output;
pub mod pipeline;
pub mod progress;
pub mod render_face;
pub mod sheet;

pub use error::AnimateError;
pub use render_face::{FaceAssets, FacePose, FaceRenderer, FaceStyle, RenderedFrame, View};
