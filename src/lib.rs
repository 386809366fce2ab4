//! # tension
//!
//! Muscle-driven facial animation after Platt & Badler, "Animating Facial Expressions" (SIGGRAPH 1981):
//! FACS Action Units drive muscles, muscles pull a tension net of skin over bone, and the skin
//! moves by force reflection. This facade only re-exports the library crates, for embedding in
//! other engines (no command line, no progress bars: those are the `animate` crate's):
//!
//! * [`core`] (`tension-core`): the tension net and its solver;
//! * [`facs`]: the FACS vocabulary, notation, timelines and AU-to-muscle tables;
//! * [`face`]: heads (generated or imported), the rig and [`Face`], OBJ and glTF export, baking;
//! * [`render`] (`tension-render`): drawing offscreen with wgpu;
//! * [`face_render`]: a [`Face`] to pixels (camera presets, styles, contact sheets).
//!
//! ```
//! use tension::facs::{AuSet, IntensityScale, MuscleTable};
//! let set: AuSet = "12E".parse()?;
//! let (muscles, _rigid) = set.to_status(&MuscleTable::default(), &IntensityScale::default());
//! assert!(muscles.get(tension::facs::Muscle::ZygomaticusMajor, tension::facs::Side::Left) > 0.0);
//! # Ok::<(), tension::facs::NotationError>(())
//! ```

pub use face;
pub use face::Face;
pub use face_render;
pub use facs;
pub use tension_core as core;
pub use tension_render as render;
