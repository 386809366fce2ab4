//! The rigid parts of a head beside its skin (eyeballs, teeth, tongue, mouth cavity) and where a
//! face's rigid status puts them: one kinematics for drawing, glTF and OBJ.
//!
//! The skin is the tension net's; these parts are not in the net. Eyeballs turn about their
//! centres with the gaze AUs (61-66), the upper teeth and the cavity's dome stay on the skull,
//! and the lower teeth, the cavity's bowl and the tongue turn with the jaw's hinge and glide with
//! it (AU 29, 30) exactly as the net's jaw body does; AU 19 slides the tongue forward out of the mouth.

use glam::{Quat, Vec3};

use crate::head::{Carrier, GeneratedHead};
use crate::mesh::Mesh;
use crate::rig::Face;

/// How a part moves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PartMotion {
    /// Fixed to the skull.
    Skull,
    /// Turned with the jaw hinge.
    Jaw,
    /// With the jaw, and slid by `out_cm` (head coordinates, before the jaw's turn) at full
    /// tongue show.
    Tongue {
        /// The slide at `tongue_out = 1`, cm.
        out_cm: Vec3,
    },
    /// An eyeball, turned about `centre` by the gaze of eye `eye` (0 right, 1 left).
    Eye {
        /// Which eye: 0 the subject's right, 1 the left.
        eye: usize,
        /// Centre of rotation, cm.
        centre: Vec3,
    },
}

/// A rigid part: its mesh at rest, colours and motion.
#[derive(Debug, Clone)]
pub struct HeadPart {
    /// Its name in exports (`eye_right`, `teeth_lower`, ...).
    pub name: String,
    /// The mesh at rest, cm.
    pub mesh: Mesh,
    /// Linear RGB per vertex, if any.
    pub colors: Option<Vec<[f32; 3]>>,
    /// How it moves.
    pub motion: PartMotion,
}

/// Where the rigid status of a face puts the parts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PartPose {
    /// A point on the jaw's hinge axis, cm.
    pub jaw_pivot: Vec3,
    /// The jaw's turn about that point: the hinge's, then its glide's (AU 30's turn about a condyle).
    pub jaw_rotation: Quat,
    /// The jaw's slide after its turn (AU 29's protrusion, AU 30's shift), cm: the glide's
    /// translation, as the net's jaw body has it.
    pub jaw_offset_cm: Vec3,
    /// Each eye's turn about its centre, [right, left].
    pub eye_rotation: [Quat; 2],
    /// Tongue show, 0..=1.
    pub tongue_out: f32,
}

impl PartPose {
    /// Everything at rest.
    pub const REST: PartPose = PartPose {
        jaw_pivot: Vec3::ZERO,
        jaw_rotation: Quat::IDENTITY,
        jaw_offset_cm: Vec3::ZERO,
        eye_rotation: [Quat::IDENTITY; 2],
        tongue_out: 0.0,
    };

    /// The pose of `face` now: its jaw body's hinge and glide as the solver holds them, its gaze
    /// and its tongue show.
    pub fn of(face: &Face) -> PartPose {
        let mut pose = PartPose::REST;
        if let Some(jaw) = face.rig().jaw_body {
            let s = face.solver();
            let bodies = s.net().bodies();
            if let (Some(body), Some(&angle), Some(glide)) = (
                bodies.get(jaw as usize),
                s.hinge_angles().get(jaw as usize),
                s.glides().get(jaw as usize),
            ) {
                let hinge = tension_core::Hinge {
                    angle_rad: angle,
                    ..body.hinge
                };
                pose.jaw_pivot = body.hinge.pivot;
                pose.jaw_rotation = hinge.rotation_with(glide);
                pose.jaw_offset_cm = glide.translation_cm;
            }
        }
        let r = face.rigid_status();
        pose.eye_rotation = [0, 1].map(|eye| gaze(r.eyes_yaw, r.eyes_pitch, r.eyes_vergence, eye));
        pose.tongue_out = face.rigid_status().tongue_out.clamp(0.0, 1.0);
        pose
    }

    /// Where the jaw puts a point at rest position `p`.
    pub fn on_jaw(&self, p: Vec3) -> Vec3 {
        self.jaw_pivot + self.jaw_rotation * (p - self.jaw_pivot) + self.jaw_offset_cm
    }
}

/// Degrees of gaze turn at a gaze status of 1 (FACS 61-64 at E, ARKit `eyeLook*` at 1).
pub const GAZE_DEG: f32 = 30.0;

/// The turn of eye `eye` (0 right, 1 left) for a gaze `yaw` (positive towards the subject's
/// left), `pitch` (positive up) and `vergence` (positive crossing), each 1 at [`GAZE_DEG`]
/// (vergence at half of it per eye).
pub fn gaze(yaw: f32, pitch: f32, vergence: f32, eye: usize) -> Quat {
    let r = GAZE_DEG.to_radians();
    // Crossing turns the right eye (at -x) towards +x and the left one towards -x.
    let inward = if eye == 0 { 1.0 } else { -1.0 };
    let yaw = (yaw + 0.5 * vergence * inward) * r;
    // A positive turn about +x takes +z towards -y (down): up is the negative turn.
    Quat::from_rotation_y(yaw) * Quat::from_rotation_x(-pitch * r)
}

impl HeadPart {
    /// The part's vertex positions in `pose`, written into `out` (cleared first).
    pub fn place_into(&self, pose: &PartPose, out: &mut Vec<Vec3>) {
        out.clear();
        let rest = &self.mesh.positions;
        match self.motion {
            PartMotion::Skull => out.extend_from_slice(rest),
            PartMotion::Jaw => out.extend(rest.iter().map(|&p| pose.on_jaw(p))),
            PartMotion::Tongue { out_cm } => {
                let slide = out_cm * pose.tongue_out;
                out.extend(rest.iter().map(|&p| pose.on_jaw(p + slide)));
            }
            PartMotion::Eye { eye, centre } => {
                let r = pose.eye_rotation[eye.min(1)];
                out.extend(rest.iter().map(|&p| centre + r * (p - centre)));
            }
        }
    }

    /// The part's vertex positions in `pose`.
    pub fn placed(&self, pose: &PartPose) -> Vec<Vec3> {
        let mut out = Vec::with_capacity(self.mesh.vertex_count());
        self.place_into(pose, &mut out);
        out
    }

    /// Whether the part moves at all with the rigid status.
    pub fn moves(&self) -> bool {
        self.motion != PartMotion::Skull
    }
}

/// The generated head's parts: the eyeballs (`eye_right`, `eye_left`), then the mouth interior
/// (`cavity_upper`, `teeth_upper`, `cavity_lower`, `teeth_lower`, `tongue`).
pub fn generated_parts(head: &GeneratedHead) -> Vec<HeadPart> {
    let mut parts: Vec<HeadPart> = head
        .eyes
        .iter()
        .zip(["eye_right", "eye_left"])
        .enumerate()
        .map(|(eye, (e, name))| HeadPart {
            name: name.to_string(),
            mesh: e.mesh.clone(),
            colors: Some(e.colors.clone()),
            motion: PartMotion::Eye { eye, centre: e.centre },
        })
        .collect();
    for p in &head.mouth.parts {
        let motion = match p.carrier {
            Carrier::Skull => PartMotion::Skull,
            Carrier::Jaw => PartMotion::Jaw,
            Carrier::Tongue => PartMotion::Tongue {
                out_cm: head.mouth.tongue_out_cm,
            },
        };
        parts.push(HeadPart {
            name: p.name.to_string(),
            mesh: p.mesh.clone(),
            colors: Some(p.colors.clone()),
            motion,
        });
    }
    parts
}
