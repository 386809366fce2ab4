//! Writing faces out: OBJ (vertex order preserved), glTF with morph targets and animation, and
//! the baking of a simulated face into those morph targets ([`bake`]), and exact playback of
//! solved frames as per-frame targets ([`playback`]).

pub mod bake;
pub mod gltf;
mod obj;
pub mod playback;

pub use self::gltf::{
    ExtraMesh, GltfExportError, GltfScene, MorphTarget, WeightsAnimation, save_glb, save_gltf, write_glb,
};
pub use bake::{BakedTarget, TargetDrive, bake_pose_count, bake_targets, target_weights};
pub use obj::{save_obj, write_obj};
