//! The project's own default head: Parke-style identity parameters, a generator that builds
//! the skin, eyeballs, landmarks and rig hints by construction, and the types it returns.
//!
//! How it is built ([`generate_head`]):
//!
//! 1. **Base volume.** A smooth union of ellipsoids (cranium, face mass, jaw, chin) and an
//!    elliptic neck cylinder, sized from [`HeadParams`]; the eye line (the canthi) is y = 0.
//! 2. **Grid.** Columns are angles round the vertical axis (denser over the face), with knots
//!    that put columns exactly at the eye and mouth corners. Rows are rays cast onto the base
//!    surface: from the neck cut up to below the lips (rays fanning down from the axis, spaced
//!    by arc length), horizontal slices across the face (knots on the eye line and the mouth
//!    line), and rays fanning up over the crown to one pole vertex. The grid is mirror
//!    symmetric, quads are split symmetrically, and winding is outward.
//! 3. **Openings.** Between each pair of corner columns the eye-line (and mouth-line) row is
//!    doubled: the upper lid (lip) uses one copy, the lower the other; shifting the rows near the
//!    seam apart opens an almond fissure (upper lid peak medial, lower lateral) and a lip gap.
//!    The openings' boundaries are exactly the lid margins and the inner lip line.
//! 4. **Features.** Smooth displacement fields over the front view move vertices along +z: brow
//!    ridge, glabella, temples, nose (bridge, lobule, alae, alar groove), cheekbones, nasolabial
//!    fold, dental arch, philtrum, lips (cupid's bow, vermilion roll), mentolabial sulcus and
//!    chin; around each eye the skin lies on an ellipsoid just outside the eyeball (the lids),
//!    blended into the face at the orbit rim. Ears are displaced outwards at the sides.
//! 5. **By construction.** Landmarks are the seam corners and margin vertices (eyes, mouth),
//!    midline vertices (nose, lips), vertices nearest parametric targets (brows, vermilion
//!    border, alae) and the outermost forward-facing vertices round the face (jaw line).
//!    Regions, colours, jaw weights, the jaw hinge and tissue depths follow from the same fields.
//! 6. **Mouth interior.** Separate meshes behind the lips, placed from the mouth's landmarks: a
//!    cavity (dome and back wall on the skull, bowl on the jaw), two rows of teeth and a tongue
//!    (see [`MouthInterior`]); the skin's topology does not change.
//!
//! Every identity (preset) uses the average head's step counts, so heads of one resolution
//! share one topology: only positions differ.

mod base;
mod eyeball;
mod generate;
mod grid;
mod layout;
mod mouth;
mod params;
mod region;
mod sculpt;
mod tissue;

pub use eyeball::{EyeRegion, Eyeball};
pub use generate::{MAX_RESOLUTION, MIN_RESOLUTION, generate_head};
pub use mouth::{Carrier, MouthInterior, MouthPart};
pub use params::HeadParams;
pub use region::Region;

use glam::Vec3;

use crate::landmarks::Landmarks68;
use crate::mesh::Mesh;

/// The margins of one eye's lids as vertex loops of the skin mesh, each ordered by
/// increasing x and including both corners (the corners are shared by the two lids).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct EyeLids {
    /// The upper lid margin.
    pub upper: Vec<u32>,
    /// The lower lid margin.
    pub lower: Vec<u32>,
}

/// The lip contours as closed vertex loops of the skin mesh, each starting at the right
/// mouth corner, running along the upper lip to the left corner and back along the lower lip.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LipContours {
    /// The vermilion border (the outer edge of the red lips).
    pub outer: Vec<u32>,
    /// The inner lip line: the boundary of the mouth opening.
    pub inner: Vec<u32>,
}

/// The jaw's hinge axis through the two condyles (anatomy.md section 4: about L0/L16 height,
/// 1 cm behind and 1.75 cm medial of the L0/L16 skin).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JawHinge {
    /// The right condyle centre (x < 0).
    pub right: Vec3,
    /// The left condyle centre (x > 0).
    pub left: Vec3,
}

impl JawHinge {
    /// Unit axis from the right condyle to the left one (about +x); opening the jaw is a
    /// positive rotation about it (the chin moves down and back).
    pub fn axis(&self) -> Vec3 {
        (self.left - self.right).normalize_or(Vec3::X)
    }

    /// The midpoint between the condyles.
    pub fn centre(&self) -> Vec3 {
        (self.left + self.right) * 0.5
    }
}

/// The generated head: skin, eyes, landmarks and the hints the rig builds on.
/// Every per-vertex vector has one entry per skin vertex.
#[derive(Debug, Clone)]
pub struct GeneratedHead {
    /// The parameters it was built from.
    pub params: HeadParams,
    /// The skin: one connected surface closed over the crown, open at the eyes, the mouth
    /// and the neck cut.
    pub mesh: Mesh,
    /// The 68 landmarks, by construction.
    pub landmarks: Landmarks68,
    /// What part of the face each vertex belongs to.
    pub regions: Vec<Region>,
    /// A suggested skin colour per vertex, linear RGB as glTF's `COLOR_0` (lips redder, brows and
    /// hair darker; designed in sRGB from [`HeadParams::skin_color`] and converted).
    pub colors: Vec<[f32; 3]>,
    /// The eyeballs, [right, left].
    pub eyes: [Eyeball; 2],
    /// The mouth interior behind the lips: cavity, teeth, tongue (separate meshes).
    pub mouth: MouthInterior,
    /// The lid margins, [right eye, left eye].
    pub lids: [EyeLids; 2],
    /// The lip contours.
    pub lips: LipContours,
    /// The jaw hinge.
    pub jaw_hinge: JawHinge,
    /// How much each vertex follows the jaw: 1 on the chin and lower lip, 0 above the mouth,
    /// smooth in between.
    pub jaw_weights: Vec<f32>,
    /// Soft-tissue depth from skin to bone along the inward normal, in cm (after anatomy.md
    /// section 3: thin over the forehead and nose bridge, thick over cheeks and lips).
    pub tissue_depth_cm: Vec<f32>,
}
