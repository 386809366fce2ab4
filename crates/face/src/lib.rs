//! A face as assets: the project's generated default head, OBJ/glTF import with the 68
//! iBUG landmarks, and OBJ export; the tension-net rig and FACS driving build on these types.
//!
//! ```
//! let head = face::generate_head(&face::HeadParams::default(), 2_000)?;
//! let tip = head.landmarks.position(face::Landmarks68::NOSE_TIP, &head.mesh.positions);
//! assert!(tip.is_some());
//! # Ok::<(), face::HeadError>(())
//! ```

pub mod color;
pub mod error;
pub mod export;
pub mod fidelity;
pub mod fit;
mod head;
pub mod import;
mod landmarks;
mod mesh;
pub mod parts;
pub mod rig;

pub use error::{ExportError, HeadError, ImportError, LandmarkError, Place};
pub use export::{save_obj, write_obj};
pub use head::{
    Carrier, EyeLids, EyeRegion, Eyeball, GeneratedHead, HeadParams, JawHinge, LipContours, MAX_RESOLUTION,
    MIN_RESOLUTION, MouthInterior, MouthPart, Region, generate_head,
};
pub use import::{ImportedHead, ImportedPart, load_gltf, load_head, load_landmarks_json, load_obj, parse_obj};
pub use landmarks::Landmarks68;
pub use mesh::{Aabb, Mesh, compute_normals};
pub use rig::{Face, FaceFrame, MuscleLayout, RigConfig, RigError, RigInput};
