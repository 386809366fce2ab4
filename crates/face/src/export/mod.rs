//! Writing faces out: OBJ now (vertex order preserved); glTF with morph targets comes later.

mod obj;

pub use obj::{save_obj, write_obj};
