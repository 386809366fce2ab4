//! The rig: a head (mesh and 68 landmarks) turned into a tension net with muscles, and a [`Face`]
//! that FACS drives: AU notation or a timeline, through the facs tables, to muscle status, to skin.

pub mod air;
pub mod build;
pub mod check;
pub mod drive;
pub mod estimate;
pub mod jaw;
pub mod layout;

pub use build::{RigConfig, RigMap, build_net};
pub use drive::{Face, FaceFrame, StatusSteps};
pub use layout::{EntrySide, LayoutError, MuscleLayout, PaintedInsertion};

use crate::{EyeLids, GeneratedHead, JawHinge, Landmarks68, Mesh};
use glam::Vec3;

/// What the rig builds from: a mesh with its landmarks, and whatever hints the head brings.
/// Missing hints are estimated from the landmarks (see [`estimate`]).
#[derive(Debug, Clone, Copy)]
pub struct RigInput<'a> {
    /// The skin mesh; skin point `i` of the net is vertex `i`.
    pub mesh: &'a Mesh,
    /// Its 68 landmarks.
    pub landmarks: &'a Landmarks68,
    /// Soft-tissue depth per vertex, cm.
    pub tissue_depth_cm: Option<&'a [f32]>,
    /// How much each vertex follows the jaw, 0-1.
    pub jaw_weights: Option<&'a [f32]>,
    /// The jaw hinge.
    pub jaw_hinge: Option<JawHinge>,
    /// Lid margins, [right, left].
    pub lids: Option<&'a [EyeLids; 2]>,
    /// Eyeball centres, [right, left].
    pub eye_centres: Option<[Vec3; 2]>,
}

impl<'a> RigInput<'a> {
    /// A head with no hints: everything is estimated from the landmarks.
    pub fn new(mesh: &'a Mesh, landmarks: &'a Landmarks68) -> Self {
        Self {
            mesh,
            landmarks,
            tissue_depth_cm: None,
            jaw_weights: None,
            jaw_hinge: None,
            lids: None,
            eye_centres: None,
        }
    }

    /// The generated head, with all the hints it knows by construction.
    pub fn generated(head: &'a GeneratedHead) -> Self {
        Self {
            mesh: &head.mesh,
            landmarks: &head.landmarks,
            tissue_depth_cm: Some(&head.tissue_depth_cm),
            jaw_weights: Some(&head.jaw_weights),
            jaw_hinge: Some(head.jaw_hinge),
            lids: Some(&head.lids),
            eye_centres: Some([head.eyes[0].centre, head.eyes[1].centre]),
        }
    }
}

/// A head that cannot be rigged or driven.
#[derive(Debug, thiserror::Error)]
pub enum RigError {
    /// The muscle layout is unusable.
    #[error(transparent)]
    Layout(#[from] LayoutError),
    /// The mesh breaks an invariant or a size limit (see [`check::check_input`]).
    #[error("mesh: {0}")]
    Mesh(String),
    /// The landmarks do not fit the mesh.
    #[error("landmarks: {0}")]
    Landmarks(#[from] crate::error::LandmarkError),
    /// A hint (tissue depth, jaw weights, ...) does not fit the mesh, or the mesh lacks what a muscle needs.
    #[error("rig: {0}")]
    Hint(String),
    /// The net could not be built.
    #[error("tension net: {0}")]
    Net(#[from] tension_core::NetError),
    /// The solver failed.
    #[error("solver: {0}")]
    Solve(#[from] tension_core::SolveError),
    /// Bad FACS notation.
    #[error("FACS: {0}")]
    Facs(#[from] facs::NotationError),
    /// The default head could not be generated (see [`default_face`]).
    #[error(transparent)]
    Head(#[from] crate::error::HeadError),
}

/// The generated default head at `resolution` vertices and its face, rigged with the shipped
/// layout, the default rig settings and [`Face::default_solver_config`]: what `animate` shows
/// without `--face`.
pub fn default_face(resolution: usize) -> Result<(GeneratedHead, Face), RigError> {
    let head = crate::generate_head(&crate::HeadParams::default(), resolution)?;
    let face = rig_generated(&head)?;
    Ok((head, face))
}

/// An imported mesh with its 68 landmarks rigged with the shipped layout, the default rig
/// settings and [`Face::default_solver_config`] (as `animate --face` rigs it by default).
pub fn rig_mesh(mesh: &crate::Mesh, landmarks: &crate::Landmarks68) -> Result<Face, RigError> {
    let layout = MuscleLayout::default_layout()?;
    Face::new(
        RigInput::new(mesh, landmarks),
        &layout,
        &RigConfig::default(),
        Face::default_solver_config(),
    )
}

/// A generated head (of any proportions) rigged as [`default_face`] rigs the default one: the
/// shipped layout, the default rig settings and [`Face::default_solver_config`].
pub fn rig_generated(head: &GeneratedHead) -> Result<Face, RigError> {
    let layout = MuscleLayout::default_layout()?;
    Face::new(
        RigInput::generated(head),
        &layout,
        &RigConfig::default(),
        Face::default_solver_config(),
    )
}
