//! The Facial Action Coding System for tension: the AU catalogue, intensities, notation,
//! timelines, AU-to-muscle tables, EMFACS and ARKit mappings, and OpenFace CSV.
//!
//! This crate is the AU parser of Platt & Badler (1981): from a list of action units to the
//! muscle status of the face. It knows nothing about meshes or physics.
//!
//! The path through it: notation ([`AuSet`]), a [`Timeline`] or an OpenFace CSV
//! ([`OpenFaceRecording`]) gives [`AuIntensities`]; a [`MuscleTable`] turns those into a
//! [`MuscleStatus`] (one activation per muscle and side) and a [`RigidStatus`] (jaw, head, eyes,
//! lids, air). [`IntensityScale`] maps letters A-E to activations; [`Emotion`] and [`Blendshape`]
//! map EMFACS prototypes and ARKit blendshapes. The crate README documents the file formats.
//!
//! ```
//! use facs::{AuSet, IntensityScale, Muscle, MuscleTable, Side};
//!
//! let set: AuSet = "R1+2B+4C+L12E".parse()?;
//! assert_eq!(set.to_string(), "R1+2B+4C+L12E");
//! let (muscles, rigid) = set.to_status(&MuscleTable::default(), &IntensityScale::default());
//! assert_eq!(muscles.get(Muscle::ZygomaticusMajor, Side::Left), 1.0);
//! assert_eq!(muscles.get(Muscle::ZygomaticusMajor, Side::Right), 0.0);
//! assert_eq!(rigid.jaw_open, 0.0);
//! # Ok::<(), facs::NotationError>(())
//! ```

mod arkit;
mod catalogue;
mod emotion;
mod error;
mod intensities;
mod intensity;
mod json;
mod load;
mod muscle;
mod notation;
mod openface;
mod rigid;
pub mod rules;
mod status;
mod table;
mod timeline;

pub use arkit::{Blendshape, aus_from_blendshapes, blendshapes_from_aus};
pub use catalogue::{ActionUnit, AuInfo, AuKind, Region, catalogue};
pub use emotion::{Emotion, emotion_prototype};
pub use error::{JsonError, LoadError, NotationError, OpenFaceError, StatusError, TimelineError, UnknownName};
pub use error::{clip, clip_words, one_line};
pub use intensities::AuIntensities;
pub use intensity::{Intensity, IntensityScale, PerLetter};
pub use load::{MAX_TIMELINE_FILE_BYTES, load_timeline, load_timeline_with};
pub use muscle::{Laterality, Muscle, Side};
pub use notation::{AuScore, AuSet, MAX_NOTATION_BYTES};
pub use openface::{
    MAX_COLUMNS, OPENFACE_INTENSITY_AUS, OPENFACE_LANDMARKS, OPENFACE_PRESENCE_AUS, OpenFaceFrame, OpenFaceRecording,
    Presence,
};
pub use rigid::{JAW_DROP_GAPE, LID_CLOSURE, TONGUE_GAPE, rigid_status};
pub use status::{Channel, MuscleStatus, PerSide, RigidStatus, muscle_status_csv_header};
pub use table::{CombineRule, MuscleTable, MuscleWeight, WeightSide};
pub use timeline::{Ease, Event, Peak, Timeline, Track};

/// The README's examples compile and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
