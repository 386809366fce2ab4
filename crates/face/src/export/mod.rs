//! Writing faces out: OBJ now (vertex order preserved); glTF with morph targets comes later.

pub mod gltf;
mod obj;

pub use self::gltf::{GltfExportError, GltfScene, MorphTarget, WeightsAnimation, save_glb, save_gltf, write_glb};
pub use obj::{save_obj, write_obj};
