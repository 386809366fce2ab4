//! glTF 2.0 export for other engines: the skin with morph targets (position and normal deltas),
//! a `weights` animation that plays them, vertex colours, extra meshes such as the eyeballs and
//! the mouth interior (with morph targets of their own), and the 68 landmarks in the mesh's extras.
//!
//! Layout of the written document:
//!
//! - one scene; node 0 holds the skin (mesh 0, named `head`), then one node per extra mesh
//!   (eyeballs, teeth, tongue, mouth cavity), named as the mesh;
//! - positions and their morph deltas are in metres, glTF's unit (the meshes given are in this
//!   crate's centimetres and are scaled by [`METRES_PER_CM`]), so a head is 0.29 m tall in
//!   Blender or three.js;
//! - every mesh has one triangle primitive with `POSITION`, `NORMAL`, `TEXCOORD_0` (when the
//!   mesh has uvs, written as stored) and `COLOR_0` (float `VEC3`, linear RGB as glTF defines
//!   it, when colours are given); its morph targets hold `POSITION` deltas (target − base) and
//!   `NORMAL` deltas (area-weighted normals of the target minus those of the base, zero below
//!   1e-4), stored as
//!   sparse accessors (only the vertices that change) where fewer than half change; its default
//!   `weights` are zeros, and its `extras` hold `{"targetNames": [...]}` (the names as three.js,
//!   Blender and Babylon read them); the skin's also `"landmarks68": [...]` (as
//!   [`crate::load_gltf`] reads them back);
//! - indices are `u16` when every vertex id fits (below 65535, the primitive-restart value),
//!   otherwise `u32`;
//! - the animation has one `LINEAR` sampler per animated mesh (the skin's when it has targets),
//!   on its node's `weights`, all with
//!   one input (key times, s); each output is keys × targets weights, sparse where mostly zero;
//! - every dense accessor has its own tightly packed buffer view (no `byteStride`), each
//!   starting on a 4-byte boundary, all in one buffer: the GLB `BIN` chunk, or a base64 `data:`
//!   URI in `.gltf`.
//!
//! Everything is validated and built in memory before a byte is written, so an invalid scene
//! writes nothing; [`save_glb`], [`save_gltf`] and [`save`] also write atomically (temporary
//! file, then rename).

use std::io::Write;
use std::path::{Path, PathBuf};

use glam::Vec3;
use serde_json::{Map, Value, json};
use thiserror::Error;

use super::obj::save_atomically;
use crate::error::{ExportError, clip};
use crate::landmarks::Landmarks68;
use crate::mesh::{Mesh, compute_normals};

/// Metres per centimetre: this crate's unit to glTF's.
pub const METRES_PER_CM: f32 = 0.01;

/// One blend shape of the skin: where every vertex goes when the shape is fully on.
#[derive(Debug, Clone, PartialEq)]
pub struct MorphTarget {
    /// The name engines show (e.g. an AU or ARKit blend-shape name).
    pub name: String,
    /// Absolute positions (cm), one per base-mesh vertex, in the base mesh's order.
    pub positions: Vec<Vec3>,
}

/// Keyframed morph-target weights, played with linear interpolation.
#[derive(Debug, Clone, PartialEq)]
pub struct WeightsAnimation {
    /// The animation's name.
    pub name: String,
    /// Key times in seconds: finite, the first at or after 0, strictly increasing.
    pub times_s: Vec<f32>,
    /// Per key, one weight per morph target (in the order of [`GltfScene::targets`]).
    pub weights: Vec<Vec<f32>>,
}

/// A further mesh with its own node (eyeballs, teeth, tongue, mouth cavity), with morph targets
/// of its own and, when the scene has an animation, their weights per key.
#[derive(Debug, Clone, Copy)]
pub struct ExtraMesh<'a> {
    /// The node's and mesh's name.
    pub name: &'a str,
    /// The mesh at rest (cm).
    pub mesh: &'a Mesh,
    /// Linear RGB colours in 0..=1, one per vertex (`COLOR_0`).
    pub colors: Option<&'a [[f32; 3]]>,
    /// Its morph targets (absolute positions, one per vertex of `mesh`).
    pub targets: &'a [MorphTarget],
    /// Per key of the scene's animation, one weight per target; `None` leaves the mesh still.
    pub weights: Option<&'a [Vec<f32>]>,
}

impl<'a> ExtraMesh<'a> {
    /// A still mesh without targets.
    pub fn new(name: &'a str, mesh: &'a Mesh, colors: Option<&'a [[f32; 3]]>) -> Self {
        ExtraMesh {
            name,
            mesh,
            colors,
            targets: &[],
            weights: None,
        }
    }
}

/// Everything one glTF file holds; borrowed, so writing copies nothing the caller keeps.
#[derive(Debug, Clone, Copy)]
pub struct GltfScene<'a> {
    /// The skin (written as mesh 0, node 0).
    pub mesh: &'a Mesh,
    /// Linear RGB vertex colours of the skin in 0..=1, one per vertex (`COLOR_0`).
    pub colors: Option<&'a [[f32; 3]]>,
    /// Morph targets of the skin.
    pub targets: &'a [MorphTarget],
    /// An animation of the targets' weights (its keys' weights are the skin's; extra meshes
    /// bring their own); needs at least one animated target, on the skin or an extra mesh.
    pub animation: Option<&'a WeightsAnimation>,
    /// Further meshes, each with its own node, e.g. the eyeballs.
    pub extra_meshes: &'a [ExtraMesh<'a>],
    /// The 68 landmarks as skin vertex ids, stored in mesh 0's `extras.landmarks68`.
    pub landmarks68: Option<Landmarks68>,
}

impl<'a> GltfScene<'a> {
    /// A scene holding just `mesh`: no colours, targets, animation, extra meshes or landmarks.
    pub fn new(mesh: &'a Mesh) -> Self {
        GltfScene {
            mesh,
            colors: None,
            targets: &[],
            animation: None,
            extra_meshes: &[],
            landmarks68: None,
        }
    }
}

/// Why a scene could not be exported. Input errors name the mesh, target, key or index.
#[derive(Debug, Error)]
pub enum GltfExportError {
    /// A mesh has no vertices or no triangles (glTF accessors may not be empty).
    #[error("mesh `{mesh}` is empty ({vertices} vertices, {triangles} triangles)")]
    EmptyMesh {
        /// The mesh's name in the file.
        mesh: String,
        /// Its vertex count.
        vertices: usize,
        /// Its triangle count.
        triangles: usize,
    },
    /// A per-vertex array (normals, uvs, colours) does not have one entry per vertex.
    #[error("mesh `{mesh}`: {found} {attribute} for {expected} vertices")]
    AttributeCount {
        /// The mesh's name in the file.
        mesh: String,
        /// Which array.
        attribute: &'static str,
        /// Its length.
        found: usize,
        /// The vertex count.
        expected: usize,
    },
    /// A position, normal, uv or colour is NaN or infinite.
    #[error("mesh `{mesh}`: {attribute} of vertex {vertex} is not finite")]
    NonFinite {
        /// The mesh's name in the file.
        mesh: String,
        /// Which kind of value.
        attribute: &'static str,
        /// The vertex id.
        vertex: usize,
    },
    /// A vertex colour component is outside 0..=1.
    #[error("mesh `{mesh}`: colour of vertex {vertex} is {value:?}, outside 0..=1")]
    ColorOutOfRange {
        /// The mesh's name in the file.
        mesh: String,
        /// The vertex id.
        vertex: usize,
        /// The colour given.
        value: [f32; 3],
    },
    /// A triangle refers to a vertex the mesh does not have.
    #[error("mesh `{mesh}`: triangle {triangle} has vertex index {index}, but there are {vertex_count} vertices")]
    IndexOutOfRange {
        /// The mesh's name in the file.
        mesh: String,
        /// The triangle's position in the list.
        triangle: usize,
        /// The bad index.
        index: u32,
        /// The vertex count.
        vertex_count: usize,
    },
    /// A morph target does not have one position per base vertex.
    #[error("morph target {target} (`{name}`): {found} positions for a mesh of {expected} vertices")]
    TargetVertexCount {
        /// The target's position in [`GltfScene::targets`].
        target: usize,
        /// Its name.
        name: String,
        /// Its position count.
        found: usize,
        /// The base mesh's vertex count.
        expected: usize,
    },
    /// A morph target position, or its delta from the base, is NaN or infinite.
    #[error("morph target {target} (`{name}`): position or delta of vertex {vertex} is not finite")]
    TargetNonFinite {
        /// The target's position in [`GltfScene::targets`].
        target: usize,
        /// Its name.
        name: String,
        /// The vertex id.
        vertex: usize,
    },
    /// An animation was given but there are no morph targets for it to drive.
    #[error("animation `{animation}`: there are no morph targets to animate")]
    AnimationWithoutTargets {
        /// The animation's name.
        animation: String,
    },
    /// The animation has no keys.
    #[error("animation `{animation}` has no keys")]
    NoKeys {
        /// The animation's name.
        animation: String,
    },
    /// The number of times and of weight lists differ.
    #[error("animation `{animation}`: {times} key times but {weights} weight lists")]
    KeyCountMismatch {
        /// The animation's name.
        animation: String,
        /// Number of times.
        times: usize,
        /// Number of weight lists.
        weights: usize,
    },
    /// A key time is NaN or infinite.
    #[error("animation `{animation}`: time of key {key} is not finite")]
    TimeNonFinite {
        /// The animation's name.
        animation: String,
        /// The key.
        key: usize,
    },
    /// The first key time is negative.
    #[error("animation `{animation}`: time of key {key} is {time} s, before 0")]
    NegativeTime {
        /// The animation's name.
        animation: String,
        /// The key.
        key: usize,
        /// Its time.
        time: f32,
    },
    /// A key time is not after the one before it.
    #[error("animation `{animation}`: time of key {key} ({time} s) is not after the previous key's ({previous} s)")]
    TimesNotIncreasing {
        /// The animation's name.
        animation: String,
        /// The key.
        key: usize,
        /// The previous key's time.
        previous: f32,
        /// This key's time.
        time: f32,
    },
    /// A key does not have one weight per morph target.
    #[error("animation `{animation}`: key {key} has {found} weights for {expected} morph targets")]
    KeyWeightCount {
        /// The animation's name.
        animation: String,
        /// The key.
        key: usize,
        /// Its number of weights.
        found: usize,
        /// The number of morph targets.
        expected: usize,
    },
    /// A weight is NaN or infinite.
    #[error("animation `{animation}`: weight of target {target} at key {key} is not finite")]
    WeightNonFinite {
        /// The animation's name.
        animation: String,
        /// The key.
        key: usize,
        /// The morph target.
        target: usize,
    },
    /// An extra mesh's target or weights do not fit it.
    #[error("mesh `{mesh}`: {message}")]
    ExtraMeshMorph {
        /// The extra mesh's name.
        mesh: String,
        /// What does not fit.
        message: String,
    },
    /// A landmark names a vertex the skin does not have.
    #[error("landmarks68[{landmark}] = vertex {vertex}, but the mesh has {vertex_count} vertices")]
    LandmarkOutOfRange {
        /// Which landmark (0..68).
        landmark: usize,
        /// The vertex id given.
        vertex: u32,
        /// The skin's vertex count.
        vertex_count: usize,
    },
    /// The binary data would exceed glTF's 32-bit lengths.
    #[error("the file would be {bytes} bytes, more than glTF's 4 GiB limit")]
    TooLarge {
        /// The size it would have had.
        bytes: u64,
    },
    /// The path's extension is neither `.glb` nor `.gltf` (for [`save`]).
    #[error("{path}: unsupported file type for glTF export (expected .glb or .gltf)")]
    UnsupportedExtension {
        /// The path given.
        path: PathBuf,
    },
    /// Writing to the caller's writer failed.
    #[error("cannot write glTF: {0}")]
    Write(#[source] std::io::Error),
    /// Saving to a file failed (the previous file, if any, is left as it was).
    #[error(transparent)]
    Save(#[from] ExportError),
}

/// Normal deltas shorter than this are written as zero.
const NORMAL_STILL: f32 = 1e-4;
/// The skin mesh's name in the file.
const HEAD_NAME: &str = "head";
/// glTF constants.
const FLOAT: u32 = 5126;
const UNSIGNED_SHORT: u32 = 5123;
const UNSIGNED_INT: u32 = 5125;
const ARRAY_BUFFER: u32 = 34962;
const ELEMENT_ARRAY_BUFFER: u32 = 34963;
const TRIANGLES: u32 = 4;
/// GLB header and chunk magic numbers.
const GLB_MAGIC: u32 = 0x4654_6C67;
const CHUNK_JSON: u32 = 0x4E4F_534A;
const CHUNK_BIN: u32 = 0x004E_4942;

/// Writes `scene` as binary glTF (GLB) to `out`. On an invalid scene nothing is written.
pub fn write_glb(scene: &GltfScene, out: &mut impl Write) -> Result<(), GltfExportError> {
    let bytes = glb_bytes(scene)?;
    out.write_all(&bytes)
        .and_then(|()| out.flush())
        .map_err(GltfExportError::Write)
}

/// Writes `scene` as glTF JSON with the buffer embedded as a base64 `data:` URI.
/// On an invalid scene nothing is written.
pub fn write_gltf(scene: &GltfScene, out: &mut impl Write) -> Result<(), GltfExportError> {
    let bytes = gltf_bytes(scene)?;
    out.write_all(&bytes)
        .and_then(|()| out.flush())
        .map_err(GltfExportError::Write)
}

/// The GLB file of `scene`, in memory.
pub fn glb_bytes(scene: &GltfScene) -> Result<Vec<u8>, GltfExportError> {
    let (document, bin) = build(scene)?;
    let mut json = serde_json::to_vec(&document).map_err(|e| GltfExportError::Write(e.into()))?;
    pad(&mut json, b' ');
    // `build` pads the binary buffer to 4 bytes already.
    let total = 12 + 8 + json.len() as u64 + 8 + bin.len() as u64;
    let too_large = || GltfExportError::TooLarge { bytes: total };
    let total32 = u32::try_from(total).map_err(|_| too_large())?;
    let json_len = u32::try_from(json.len()).map_err(|_| too_large())?;
    let bin_len = u32::try_from(bin.len()).map_err(|_| too_large())?;

    let mut glb = Vec::with_capacity(total32 as usize);
    for word in [GLB_MAGIC, 2, total32, json_len, CHUNK_JSON] {
        glb.extend_from_slice(&word.to_le_bytes());
    }
    glb.extend_from_slice(&json);
    for word in [bin_len, CHUNK_BIN] {
        glb.extend_from_slice(&word.to_le_bytes());
    }
    glb.extend_from_slice(&bin);
    Ok(glb)
}

/// The `.gltf` JSON of `scene` (buffer embedded as base64), in memory.
pub fn gltf_bytes(scene: &GltfScene) -> Result<Vec<u8>, GltfExportError> {
    let (mut document, bin) = build(scene)?;
    document["buffers"][0]["uri"] = json!(format!("data:application/octet-stream;base64,{}", base64(&bin)));
    serde_json::to_vec_pretty(&document).map_err(|e| GltfExportError::Write(e.into()))
}

/// Saves `scene` as GLB at `path` atomically (temporary file beside it, then rename).
pub fn save_glb(scene: &GltfScene, path: &Path) -> Result<(), GltfExportError> {
    let bytes = glb_bytes(scene)?;
    save_atomically(path, |file| file.write_all(&bytes))?;
    Ok(())
}

/// Saves `scene` as `.gltf` with an embedded buffer at `path`, atomically.
pub fn save_gltf(scene: &GltfScene, path: &Path) -> Result<(), GltfExportError> {
    let bytes = gltf_bytes(scene)?;
    save_atomically(path, |file| file.write_all(&bytes))?;
    Ok(())
}

/// Saves `scene` as GLB or `.gltf`, chosen by `path`'s extension (case-insensitive).
pub fn save(scene: &GltfScene, path: &Path) -> Result<(), GltfExportError> {
    match path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .as_deref()
    {
        Some("glb") => save_glb(scene, path),
        Some("gltf") => save_gltf(scene, path),
        _ => Err(GltfExportError::UnsupportedExtension {
            path: path.to_path_buf(),
        }),
    }
}

/// Validates `scene` and builds the glTF document (buffer 0 without a URI) and its binary buffer.
fn build(scene: &GltfScene) -> Result<(Value, Vec<u8>), GltfExportError> {
    validate(scene)?;
    let mut bin = Bin::default();
    let mut materials = Materials::default();
    let mut meshes = Vec::new();
    let mut nodes = Vec::new();

    // The skin, with its morph targets.
    let mut skin = primitive(&mut bin, &mut materials, scene.mesh, scene.colors, true);
    if !scene.targets.is_empty() {
        skin["targets"] = morph_targets(&mut bin, scene.mesh, scene.targets);
    }
    let mut head = json!({ "name": HEAD_NAME, "primitives": [skin] });
    let mut extras = Map::new();
    if !scene.targets.is_empty() {
        head["weights"] = json!(vec![0.0f32; scene.targets.len()]);
        let names: Vec<&str> = scene.targets.iter().map(|t| t.name.as_str()).collect();
        extras.insert("targetNames".into(), json!(names));
    }
    if let Some(landmarks) = &scene.landmarks68 {
        extras.insert("landmarks68".into(), json!(landmarks.0.to_vec()));
    }
    if !extras.is_empty() {
        head["extras"] = Value::Object(extras);
    }
    meshes.push(head);
    nodes.push(json!({ "name": HEAD_NAME, "mesh": 0 }));

    for extra in scene.extra_meshes {
        let mut part = primitive(&mut bin, &mut materials, extra.mesh, extra.colors, false);
        let mut mesh = json!({ "name": extra.name });
        if !extra.targets.is_empty() {
            part["targets"] = morph_targets(&mut bin, extra.mesh, extra.targets);
            mesh["weights"] = json!(vec![0.0f32; extra.targets.len()]);
            let names: Vec<&str> = extra.targets.iter().map(|t| t.name.as_str()).collect();
            mesh["extras"] = json!({ "targetNames": names });
        }
        mesh["primitives"] = json!([part]);
        nodes.push(json!({ "name": extra.name, "mesh": meshes.len() }));
        meshes.push(mesh);
    }

    let mut document = json!({
        "asset": { "version": "2.0", "generator": "tension" },
        "scene": 0,
        "scenes": [{ "nodes": (0..nodes.len()).collect::<Vec<_>>() }],
        "nodes": nodes,
        "meshes": meshes,
        "materials": materials.list,
    });

    if let Some(animation) = scene.animation {
        let input = bin.floats(&animation.times_s, "SCALAR", 1, None);
        let mut samplers = Vec::new();
        let mut channels = Vec::new();
        let skin_track = (!scene.targets.is_empty()).then_some((0usize, animation.weights.as_slice()));
        let tracks = skin_track.into_iter().chain(
            scene
                .extra_meshes
                .iter()
                .enumerate()
                .filter(|(_, e)| !e.targets.is_empty())
                .filter_map(|(k, e)| e.weights.map(|w| (k + 1, w))),
        );
        for (node, weights) in tracks {
            let flat: Vec<f32> = weights.iter().flatten().copied().collect();
            let output = bin.sparse_scalars(&flat);
            channels.push(json!({ "sampler": samplers.len(), "target": { "node": node, "path": "weights" } }));
            samplers.push(json!({ "input": input, "output": output, "interpolation": "LINEAR" }));
        }
        document["animations"] = json!([{
            "name": animation.name,
            "samplers": samplers,
            "channels": channels,
        }]);
    }

    pad(&mut bin.data, 0);
    let byte_length = bin.data.len();
    if u32::try_from(byte_length).is_err() {
        return Err(GltfExportError::TooLarge {
            bytes: byte_length as u64,
        });
    }
    document["buffers"] = json!([{ "byteLength": byte_length }]);
    document["bufferViews"] = Value::Array(bin.views);
    document["accessors"] = Value::Array(bin.accessors);
    Ok((document, bin.data))
}

/// The `targets` array of a primitive of `mesh`: per target, sparse `POSITION` deltas (m) and
/// `NORMAL` deltas over the vertices that change (dense where most do).
fn morph_targets(bin: &mut Bin, mesh: &Mesh, targets: &[MorphTarget]) -> Value {
    let base_normals = area_normals(&mesh.positions, &mesh.triangles);
    let mut target_normals = vec![Vec3::Z; mesh.vertex_count()];
    let mut out = Vec::with_capacity(targets.len());
    for target in targets {
        let deltas: Vec<Vec3> = target
            .positions
            .iter()
            .zip(&mesh.positions)
            .map(|(t, b)| (*t - *b) * METRES_PER_CM)
            .collect();
        compute_normals(&target.positions, &mesh.triangles, &mut target_normals);
        // A normal that turns by less than 1e-4 rad (invisible) is stored unchanged, so the
        // normal deltas are as sparse as the positions'.
        let normal_deltas: Vec<Vec3> = target_normals
            .iter()
            .zip(&base_normals)
            .map(|(t, b)| {
                let d = *t - *b;
                if d.length() < NORMAL_STILL { Vec3::ZERO } else { d }
            })
            .collect();
        let position = bin.sparse_vec3(&deltas);
        let normal = bin.sparse_vec3(&normal_deltas);
        out.push(json!({ "POSITION": position, "NORMAL": normal }));
    }
    Value::Array(out)
}

/// One triangle primitive of `mesh`: attributes, indices and material.
fn primitive(bin: &mut Bin, materials: &mut Materials, mesh: &Mesh, colors: Option<&[[f32; 3]]>, skin: bool) -> Value {
    let computed = area_normals(&mesh.positions, &mesh.triangles);
    let normals: Vec<Vec3> = mesh
        .normals
        .iter()
        .zip(&computed)
        .map(|(n, fallback)| n.try_normalize().unwrap_or(*fallback))
        .collect();
    let mut attributes = Map::new();
    let metres: Vec<Vec3> = mesh.positions.iter().map(|p| *p * METRES_PER_CM).collect();
    attributes.insert("POSITION".into(), json!(bin.vec3(&metres, Some(ARRAY_BUFFER))));
    attributes.insert("NORMAL".into(), json!(bin.vec3(&normals, Some(ARRAY_BUFFER))));
    if let Some(uvs) = &mesh.uvs {
        let flat: Vec<f32> = uvs.iter().flat_map(|uv| uv.to_array()).collect();
        attributes.insert(
            "TEXCOORD_0".into(),
            json!(bin.floats(&flat, "VEC2", 2, Some(ARRAY_BUFFER))),
        );
    }
    if let Some(colors) = colors {
        let flat: Vec<f32> = colors.iter().flatten().copied().collect();
        attributes.insert(
            "COLOR_0".into(),
            json!(bin.floats(&flat, "VEC3", 3, Some(ARRAY_BUFFER))),
        );
    }
    let indices = bin.indices(&mesh.triangles, mesh.vertex_count());
    let material = match (colors.is_some(), skin) {
        (true, _) => materials.get(Material::VertexColour),
        (false, true) => materials.get(Material::Skin),
        (false, false) => materials.get(Material::Extra),
    };
    json!({ "attributes": attributes, "indices": indices, "material": material, "mode": TRIANGLES })
}

/// Area-weighted unit normals of `positions` under `triangles`.
fn area_normals(positions: &[Vec3], triangles: &[[u32; 3]]) -> Vec<Vec3> {
    let mut normals = vec![Vec3::Z; positions.len()];
    compute_normals(positions, triangles, &mut normals);
    normals
}

/// The materials written, added on first use so none is left unused.
#[derive(Default)]
struct Materials {
    list: Vec<Value>,
    index: [Option<usize>; 3],
}

/// The three materials the exporter knows.
#[derive(Clone, Copy)]
enum Material {
    /// Skin colour, for a skin without vertex colours.
    Skin,
    /// White base colour, so `COLOR_0` shows as given.
    VertexColour,
    /// Light grey, for extra meshes without colours.
    Extra,
}

impl Materials {
    fn get(&mut self, material: Material) -> usize {
        let slot = material as usize;
        if let Some(i) = self.index[slot] {
            return i;
        }
        let (name, colour, roughness) = match material {
            // Linear, as glTF's baseColorFactor is: the renderer's default skin (sRGB 0.86, 0.67, 0.56).
            Material::Skin => ("skin", [0.712, 0.406, 0.274, 1.0], 0.6),
            Material::VertexColour => ("vertex colour", [1.0, 1.0, 1.0, 1.0], 0.6),
            Material::Extra => ("extra", [0.79, 0.79, 0.79, 1.0], 0.3),
        };
        let colour: [f32; 4] = colour;
        let roughness: f32 = roughness;
        self.list.push(json!({
            "name": name,
            "pbrMetallicRoughness": {
                "baseColorFactor": colour,
                "metallicFactor": 0.0,
                "roughnessFactor": roughness,
            },
        }));
        let i = self.list.len() - 1;
        self.index[slot] = Some(i);
        i
    }
}

/// The binary buffer under construction, with its buffer views and accessors.
#[derive(Default)]
struct Bin {
    data: Vec<u8>,
    views: Vec<Value>,
    accessors: Vec<Value>,
}

impl Bin {
    /// Appends `bytes` as a new buffer view starting on a 4-byte boundary; returns its index.
    fn view(&mut self, bytes: &[u8], target: Option<u32>) -> usize {
        pad(&mut self.data, 0);
        let mut view = json!({ "buffer": 0, "byteOffset": self.data.len(), "byteLength": bytes.len() });
        if let Some(target) = target {
            view["target"] = json!(target);
        }
        self.data.extend_from_slice(bytes);
        self.views.push(view);
        self.views.len() - 1
    }

    /// A float accessor of `components`-wide elements with exact min and max; returns its index.
    fn floats(&mut self, values: &[f32], kind: &str, components: usize, target: Option<u32>) -> usize {
        let mut min = vec![f32::INFINITY; components];
        let mut max = vec![f32::NEG_INFINITY; components];
        for element in values.chunks_exact(components) {
            for (c, &v) in element.iter().enumerate() {
                min[c] = min[c].min(v);
                max[c] = max[c].max(v);
            }
        }
        let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
        let view = self.view(&bytes, target);
        self.accessors.push(json!({
            "bufferView": view,
            "componentType": FLOAT,
            "count": values.len() / components,
            "type": kind,
            "min": min,
            "max": max,
        }));
        self.accessors.len() - 1
    }

    /// A `VEC3` float accessor; returns its index.
    fn vec3(&mut self, values: &[Vec3], target: Option<u32>) -> usize {
        let flat: Vec<f32> = values.iter().flat_map(|v| v.to_array()).collect();
        self.floats(&flat, "VEC3", 3, target)
    }

    /// A `VEC3` float accessor of `values` that stores only the non-zero elements (a sparse
    /// accessor without a base view, which reads as zeros elsewhere) when they are fewer than
    /// half; returns its index.
    fn sparse_vec3(&mut self, values: &[Vec3]) -> usize {
        let flat: Vec<f32> = values.iter().flat_map(|v| v.to_array()).collect();
        self.sparse_floats(&flat, "VEC3", 3, Some(ARRAY_BUFFER))
    }

    /// A `SCALAR` float accessor stored sparse where most values are zero; returns its index.
    fn sparse_scalars(&mut self, values: &[f32]) -> usize {
        self.sparse_floats(values, "SCALAR", 1, None)
    }

    /// `values` as a sparse accessor where fewer than half its elements are non-zero, else a
    /// dense one whose view has `target` (a sparse accessor's views have none, as glTF requires).
    fn sparse_floats(&mut self, values: &[f32], kind: &str, components: usize, target: Option<u32>) -> usize {
        let count = values.len() / components;
        let nonzero: Vec<u32> = values
            .chunks_exact(components)
            .enumerate()
            .filter(|(_, e)| e.iter().any(|&v| v != 0.0))
            .map(|(i, _)| i as u32)
            .collect();
        if count == 0 || 2 * nonzero.len() >= count {
            return self.floats(values, kind, components, target);
        }
        // A sparse accessor needs at least one entry: an all-zero one stores element 0.
        let indices = if nonzero.is_empty() { vec![0] } else { nonzero };
        let mut min = vec![0.0f32; components];
        let mut max = vec![0.0f32; components];
        let mut picked = Vec::with_capacity(indices.len() * components);
        for &i in &indices {
            let element = &values[i as usize * components..(i as usize + 1) * components];
            for (c, &v) in element.iter().enumerate() {
                min[c] = min[c].min(v);
                max[c] = max[c].max(v);
            }
            picked.extend_from_slice(element);
        }
        let (index_bytes, index_type): (Vec<u8>, u32) = if count <= usize::from(u16::MAX) + 1 {
            (
                indices.iter().flat_map(|&i| (i as u16).to_le_bytes()).collect(),
                UNSIGNED_SHORT,
            )
        } else {
            (indices.iter().flat_map(|&i| i.to_le_bytes()).collect(), UNSIGNED_INT)
        };
        let index_view = self.view(&index_bytes, None);
        let value_bytes: Vec<u8> = picked.iter().flat_map(|v| v.to_le_bytes()).collect();
        let value_view = self.view(&value_bytes, None);
        self.accessors.push(json!({
            "componentType": FLOAT,
            "count": count,
            "type": kind,
            "min": min,
            "max": max,
            "sparse": {
                "count": indices.len(),
                "indices": { "bufferView": index_view, "componentType": index_type },
                "values": { "bufferView": value_view },
            },
        }));
        self.accessors.len() - 1
    }

    /// The index accessor: `u16` when every id is below 65535, else `u32`; returns its index.
    fn indices(&mut self, triangles: &[[u32; 3]], vertex_count: usize) -> usize {
        let ids = triangles.iter().flatten();
        let (bytes, component): (Vec<u8>, u32) = if vertex_count <= usize::from(u16::MAX) {
            (ids.flat_map(|&i| (i as u16).to_le_bytes()).collect(), UNSIGNED_SHORT)
        } else {
            (ids.flat_map(|&i| i.to_le_bytes()).collect(), UNSIGNED_INT)
        };
        let view = self.view(&bytes, Some(ELEMENT_ARRAY_BUFFER));
        self.accessors.push(json!({
            "bufferView": view,
            "componentType": component,
            "count": triangles.len() * 3,
            "type": "SCALAR",
        }));
        self.accessors.len() - 1
    }
}

/// Pads `bytes` with `fill` to a multiple of 4.
fn pad(bytes: &mut Vec<u8>, fill: u8) {
    while !bytes.len().is_multiple_of(4) {
        bytes.push(fill);
    }
}

/// Standard base64 with padding (RFC 4648).
fn base64(bytes: &[u8]) -> String {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut text = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let byte = |i: usize| u32::from(chunk.get(i).copied().unwrap_or(0));
        let n = (byte(0) << 16) | (byte(1) << 8) | byte(2);
        let digit = |shift: u32| char::from(ALPHABET[((n >> shift) & 63) as usize]);
        text.push(digit(18));
        text.push(digit(12));
        text.push(if chunk.len() > 1 { digit(6) } else { '=' });
        text.push(if chunk.len() > 2 { digit(0) } else { '=' });
    }
    text
}

/// Checks every input the document is built from; the first problem found is returned.
fn validate(scene: &GltfScene) -> Result<(), GltfExportError> {
    validate_mesh(HEAD_NAME, scene.mesh, scene.colors)?;
    for extra in scene.extra_meshes {
        validate_mesh(extra.name, extra.mesh, extra.colors)?;
        validate_extra_morphs(extra, scene.animation)?;
    }
    let base = &scene.mesh.positions;
    for (t, target) in scene.targets.iter().enumerate() {
        if target.positions.len() != base.len() {
            return Err(GltfExportError::TargetVertexCount {
                target: t,
                name: target.name.clone(),
                found: target.positions.len(),
                expected: base.len(),
            });
        }
        if let Some(vertex) = target
            .positions
            .iter()
            .zip(base)
            .position(|(p, b)| !p.is_finite() || !(*p - *b).is_finite())
        {
            return Err(GltfExportError::TargetNonFinite {
                target: t,
                name: target.name.clone(),
                vertex,
            });
        }
    }
    if let Some(landmarks) = &scene.landmarks68
        && let Some((landmark, &vertex)) = landmarks.0.iter().enumerate().find(|&(_, &v)| v as usize >= base.len())
    {
        return Err(GltfExportError::LandmarkOutOfRange {
            landmark,
            vertex,
            vertex_count: base.len(),
        });
    }
    if let Some(animation) = scene.animation {
        let extra_targets = scene
            .extra_meshes
            .iter()
            .any(|e| !e.targets.is_empty() && e.weights.is_some());
        validate_animation(animation, scene.targets.len(), extra_targets)?;
    }
    Ok(())
}

/// Checks an extra mesh's targets and weights against it and the scene's animation.
fn validate_extra_morphs(extra: &ExtraMesh, animation: Option<&WeightsAnimation>) -> Result<(), GltfExportError> {
    let bad = |message: String| GltfExportError::ExtraMeshMorph {
        mesh: extra.name.into(),
        message,
    };
    let n = extra.mesh.vertex_count();
    for (t, target) in extra.targets.iter().enumerate() {
        if target.positions.len() != n {
            return Err(bad(format!(
                "morph target {t} (`{}`) has {} positions for {n} vertices",
                clip(&target.name),
                target.positions.len()
            )));
        }
        if let Some(v) = target.positions.iter().position(|p| !p.is_finite()) {
            return Err(bad(format!(
                "morph target {t} (`{}`): position of vertex {v} is not finite",
                clip(&target.name)
            )));
        }
    }
    if let Some(weights) = extra.weights {
        let Some(animation) = animation else {
            return Err(bad("weights are given but the scene has no animation".into()));
        };
        if weights.len() != animation.times_s.len() {
            return Err(bad(format!(
                "{} weight lists for {} animation keys",
                weights.len(),
                animation.times_s.len()
            )));
        }
        for (key, w) in weights.iter().enumerate() {
            if w.len() != extra.targets.len() {
                return Err(bad(format!(
                    "key {key} has {} weights for {} morph targets",
                    w.len(),
                    extra.targets.len()
                )));
            }
            if let Some(t) = w.iter().position(|v| !v.is_finite()) {
                return Err(bad(format!("weight of target {t} at key {key} is not finite")));
            }
        }
    }
    Ok(())
}

/// Checks one mesh and its colours.
fn validate_mesh(name: &str, mesh: &Mesh, colors: Option<&[[f32; 3]]>) -> Result<(), GltfExportError> {
    let n = mesh.positions.len();
    if n == 0 || mesh.triangles.is_empty() {
        return Err(GltfExportError::EmptyMesh {
            mesh: name.into(),
            vertices: n,
            triangles: mesh.triangles.len(),
        });
    }
    let count = |attribute: &'static str, found: usize| {
        if found == n {
            Ok(())
        } else {
            Err(GltfExportError::AttributeCount {
                mesh: name.into(),
                attribute,
                found,
                expected: n,
            })
        }
    };
    let non_finite = |attribute: &'static str, vertex: usize| GltfExportError::NonFinite {
        mesh: name.into(),
        attribute,
        vertex,
    };
    count("normals", mesh.normals.len())?;
    if let Some(vertex) = mesh.positions.iter().position(|p| !p.is_finite()) {
        return Err(non_finite("position", vertex));
    }
    if let Some(vertex) = mesh.normals.iter().position(|v| !v.is_finite()) {
        return Err(non_finite("normal", vertex));
    }
    if let Some(uvs) = &mesh.uvs {
        count("uvs", uvs.len())?;
        if let Some(vertex) = uvs.iter().position(|uv| !uv.is_finite()) {
            return Err(non_finite("uv", vertex));
        }
    }
    if let Some(colors) = colors {
        count("colours", colors.len())?;
        if let Some(vertex) = colors.iter().position(|c| c.iter().any(|v| !v.is_finite())) {
            return Err(non_finite("colour", vertex));
        }
        if let Some((vertex, &value)) = colors
            .iter()
            .enumerate()
            .find(|(_, c)| c.iter().any(|v| !(0.0..=1.0).contains(v)))
        {
            return Err(GltfExportError::ColorOutOfRange {
                mesh: name.into(),
                vertex,
                value,
            });
        }
    }
    for (triangle, tri) in mesh.triangles.iter().enumerate() {
        if let Some(&index) = tri.iter().find(|&&i| i as usize >= n) {
            return Err(GltfExportError::IndexOutOfRange {
                mesh: name.into(),
                triangle,
                index,
                vertex_count: n,
            });
        }
    }
    Ok(())
}

/// Checks an animation's keys against the number of the skin's morph targets (which may be
/// none where `extra_targets`: an extra mesh's targets are animated).
fn validate_animation(
    animation: &WeightsAnimation,
    target_count: usize,
    extra_targets: bool,
) -> Result<(), GltfExportError> {
    let name = || animation.name.clone();
    if target_count == 0 && !extra_targets {
        return Err(GltfExportError::AnimationWithoutTargets { animation: name() });
    }
    if animation.times_s.is_empty() {
        return Err(GltfExportError::NoKeys { animation: name() });
    }
    if animation.times_s.len() != animation.weights.len() {
        return Err(GltfExportError::KeyCountMismatch {
            animation: name(),
            times: animation.times_s.len(),
            weights: animation.weights.len(),
        });
    }
    let mut previous: Option<f32> = None;
    for (key, (&time, weights)) in animation.times_s.iter().zip(&animation.weights).enumerate() {
        if !time.is_finite() {
            return Err(GltfExportError::TimeNonFinite { animation: name(), key });
        }
        match previous {
            None if time < 0.0 => {
                return Err(GltfExportError::NegativeTime {
                    animation: name(),
                    key,
                    time,
                });
            }
            Some(previous) if time <= previous => {
                return Err(GltfExportError::TimesNotIncreasing {
                    animation: name(),
                    key,
                    previous,
                    time,
                });
            }
            _ => {}
        }
        previous = Some(time);
        if weights.len() != target_count {
            return Err(GltfExportError::KeyWeightCount {
                animation: name(),
                key,
                found: weights.len(),
                expected: target_count,
            });
        }
        if let Some(target) = weights.iter().position(|w| !w.is_finite()) {
            return Err(GltfExportError::WeightNonFinite {
                animation: name(),
                key,
                target,
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_matches_rfc_4648_vectors() {
        let cases = [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
        ];
        for (plain, encoded) in cases {
            assert_eq!(base64(plain.as_bytes()), encoded);
        }
        assert_eq!(base64(b"foobar"), "Zm9vYmFy");
    }
}
