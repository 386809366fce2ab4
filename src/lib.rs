//! # tension
//!
//! Muscle-driven facial animation after Platt & Badler, "Animating Facial Expressions" (SIGGRAPH 1981):
//! FACS Action Units drive muscles, muscles pull a tension net of skin over bone, and the skin
//! moves by force reflection. This facade re-exports the crates for embedding in other engines:
//!
//! * [`core`] (`tension-core`): the tension net and its solver;
//! * [`facs`]: the FACS vocabulary, notation, timelines and AU-to-muscle tables.

pub use facs;
pub use tension_core as core;
