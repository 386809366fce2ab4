//! Building the tension net of a head: skin from the mesh, the bone layer under it at the soft-tissue
//! depth, tissue arcs between them, the bone floor, the jaw on its hinge, kinematic lid margins and
//! the muscles of a layout.

use super::estimate;
use super::layout::{Anchor, LayoutKind, MuscleEntry, MuscleLayout};
use super::{RigError, RigInput};
use crate::{Landmarks68, compute_normals};
use facs::{Muscle, Side};
use glam::Vec3;
use std::collections::BTreeMap;
use tension_core::{Fiber, Hinge, LawId, MuscleKind, NetBuilder, PointKind, SpringLaw, TensionNet};

/// Material and rig parameters. Every stiffness is per unit length or per unit area, so a head
/// gives the same shape at 1k and at 100k vertices.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigConfig {
    /// Skin arcs along the mesh edges (a triangulated spring sheet's modulus does not depend on its
    /// edge length). Its shape stiffness is the skin's resting tension: the membrane term that makes
    /// a sheet resist displacement that varies across it, so it folds smoothly instead of crumpling
    /// at the scale of its edges (per edge, like the modulus, it gives the same membrane energy at
    /// any edge length).
    pub skin: SpringLaw,
    /// Bending arcs across each interior edge (between the two opposite vertices).
    pub bending: SpringLaw,
    /// Eyelid skin: soft and extensible, since the open lid's skin is folded in the crease. Its shape
    /// stiffness is eight times the open skin's: the lid moves as one piece over its tarsal plate (the
    /// dense plate that keeps the margin's curve), so its displacement varies little across it (at
    /// 1.5 the default head's small lid units, 5 and 7, were rougher than the scan shapes, 0.13-0.14).
    pub lid_skin: SpringLaw,
    /// Arcs joining a muscle point to its heads; `stiffness` is per cm^2 of insertion at full weight.
    pub muscle_head: SpringLaw,
    /// Shear modulus of the soft tissue between skin and bone: a skin point of area `A` over tissue
    /// of depth `d` resists sliding over the bone with `tissue_shear A / d` (force / cm).
    pub tissue_shear: f32,
    /// Compression modulus of the tissue: resistance to moving along the normal, `tissue_normal A / d`.
    pub tissue_normal: f32,
    /// Limit stretch of tissue arcs.
    pub tissue_limit_stretch: f32,
    /// How much firmer the tissue that ties skin to the jaw is (the chin and lower lip are bound to
    /// the mandible; the cheek's fat slides).
    pub jaw_tissue_factor: f32,
    /// Scales every muscle's `max_force`.
    pub force_scale: f32,
    /// A fiber's heads reach `head_falloff x head_radius_cm` from its insertion, their weight falling
    /// smoothly from 1 at the insertion to 0 there.
    pub head_falloff: f32,
    /// Reach of the lid skin that follows the upper / lower lid margin, cm at the reference scale:
    /// the weight falls from 1 at the margin to 0 at this distance along the skin.
    pub lid_reach_cm: [f32; 2],
    /// Limit stretch of the skin at the mouth corners: the commissure's folded mucosa and vermilion
    /// unfold when the lips part (ICT-FaceKit's scan jawOpen stretches the skin within 0.6 cm of a
    /// corner 2.2x on average), so its arcs harden much later than the rest of the skin; at small
    /// strains they are ordinary skin.
    pub commissure_limit_stretch: f32,
    /// Reach of the commissure around the segment from the outer (L48/L54) to the inner (L60/L64)
    /// mouth corner, cm at the reference scale.
    pub commissure_reach_cm: f32,
    /// Shape stiffness (resting tension) of the commissure's skin: the modiolus, where eight or
    /// nine muscles knot together under the corner, moves as one compact mass, so the skin over it
    /// resists displacement that varies across it more than the open skin does.
    pub commissure_shape: f32,
    /// Radius of the modiolus, cm at the reference scale: the fibromuscular knot about 1 cm lateral
    /// to each mouth corner and up to 1 cm deep (shared/reference/anatomy.md, section 2), where the
    /// corner's muscles meet. Skin within this distance of its centre moves with it as one mass: it
    /// has the commissure's shape stiffness, so the pulls that converge on it (12, 13, 15, 20) do not
    /// crumple the skin over it.
    pub modiolus_reach_cm: f32,
    /// The share of its depth that the tissue under the skin keeps however hard it is squeezed: the
    /// floor a skin point cannot pass lies this far above the bone.
    pub tissue_min_thickness: f32,
    /// A paired muscle's heads fade from full weight this far (cm at the reference scale) on its
    /// own side of the face's midline to none at [`RigConfig::midline_reach`] bands past it: the two
    /// halves of the nasalis, mentalis or depressors meet at the midline (see `Midline::own_side_weight`).
    pub midline_band_cm: f32,
    /// How far past the midline a paired muscle's heads reach, as a share of the band (0: none).
    pub midline_reach: f32,
    /// The share of its heads' stiffness a relaxed muscle keeps (1: as stiff as when it pulls). A
    /// muscle stiffens as it contracts; a relaxed one is soft, so its muscle points do not tie the
    /// skin its heads reach into one piece while another muscle moves that skin. Between, the
    /// stiffness follows the activation linearly ([`tension_core::NetBuilder::tone_law`]). Default
    /// 0.3 (0.5 until the fascia, [`RigConfig::muscle_fascia`], held relaxed muscle points in place).
    pub relaxed_head_share: f32,
    /// The fascia under a muscle, as a share of its heads' summed stiffness (0: none): loose
    /// tissue binds each muscle point to the bone under [`FASCIA_ARCS`] of its heads, so a relaxed
    /// muscle point, held only by its soft heads, does not slide to another rest on its floor
    /// (which made the pose depend on the path to it). Arcs in several directions hold it
    /// sideways too; they slacken when compressed.
    pub muscle_fascia: f32,
}

impl Default for RigConfig {
    fn default() -> Self {
        Self {
            skin: SpringLaw::new(0.5, 1.6, 0.35).with_shape(1.1),
            bending: SpringLaw::new(0.3, 1.6, 1.0),
            lid_skin: SpringLaw::new(0.25, 2.5, 0.1).with_shape(5.0),
            muscle_head: SpringLaw::new(30.0, 1.5, 0.3),
            tissue_shear: 0.5,
            tissue_normal: 5.0,
            tissue_limit_stretch: 40.0,
            jaw_tissue_factor: 2.0,
            force_scale: 15.0,
            head_falloff: 1.75,
            lid_reach_cm: [1.0, 0.6],
            commissure_limit_stretch: 4.0,
            commissure_reach_cm: 0.6,
            commissure_shape: 4.0,
            modiolus_reach_cm: 1.5,
            tissue_min_thickness: 0.8,
            midline_band_cm: MIDLINE_BAND_CM,
            midline_reach: MIDLINE_REACH,
            relaxed_head_share: 0.3,
            muscle_fascia: MUSCLE_FASCIA,
        }
    }
}

impl RigConfig {
    /// The names [`RigConfig::set`] takes, for tools that tune a rig (`fidelity --set`, `fit`).
    pub const PARAMETERS: &'static [&'static str] = &[
        "skin",
        "skin_limit",
        "skin_compression",
        "bending",
        "lid_skin",
        "muscle_head",
        "tissue_shear",
        "tissue_normal",
        "tissue_limit",
        "jaw_tissue_factor",
        "force_scale",
        "head_falloff",
        "lid_reach_upper",
        "lid_reach_lower",
        "commissure_limit",
        "commissure_reach",
        "commissure_shape",
        "modiolus_reach",
        "tissue_min_thickness",
        "skin_shape",
        "lid_shape",
        "midline_band",
        "midline_reach",
        "relaxed_head_share",
        "muscle_fascia",
    ];

    /// Sets one scalar parameter by name (see [`RigConfig::PARAMETERS`]); the value must be finite
    /// and positive (limits greater than 1, compression at most 1; `muscle_fascia` may be 0: none).
    pub fn set(&mut self, name: &str, value: f32) -> Result<(), String> {
        if name == "muscle_fascia" {
            if !(value.is_finite() && value >= 0.0) {
                return Err(format!("{name} must be finite and at least 0 (0: none), got {value}"));
            }
        } else if !(value.is_finite() && value > 0.0) {
            return Err(format!("{name} must be finite and positive, got {value}"));
        }
        match name {
            "skin" => self.skin.stiffness = value,
            "skin_limit" if value > 1.0 => self.skin.limit_stretch = value,
            "skin_compression" if value <= 1.0 => self.skin.compression = value,
            "bending" => self.bending.stiffness = value,
            "lid_skin" => self.lid_skin.stiffness = value,
            "muscle_head" => self.muscle_head.stiffness = value,
            "tissue_shear" => self.tissue_shear = value,
            "tissue_normal" => self.tissue_normal = value,
            "tissue_limit" if value > 1.0 => self.tissue_limit_stretch = value,
            "jaw_tissue_factor" => self.jaw_tissue_factor = value,
            "force_scale" => self.force_scale = value,
            "head_falloff" if value >= 1.0 => self.head_falloff = value,
            "lid_reach_upper" => self.lid_reach_cm[0] = value,
            "lid_reach_lower" => self.lid_reach_cm[1] = value,
            "commissure_limit" if value > 1.0 => self.commissure_limit_stretch = value,
            "commissure_reach" => self.commissure_reach_cm = value,
            "commissure_shape" => self.commissure_shape = value,
            "modiolus_reach" => self.modiolus_reach_cm = value,
            "tissue_min_thickness" if value < 1.0 => self.tissue_min_thickness = value,
            "skin_shape" => self.skin.shape = value,
            "lid_shape" => self.lid_skin.shape = value,
            "midline_band" => self.midline_band_cm = value,
            "midline_reach" => self.midline_reach = value,
            "relaxed_head_share" if value <= 1.0 => self.relaxed_head_share = value,
            "muscle_fascia" => self.muscle_fascia = value,
            "skin_limit" | "head_falloff" | "commissure_limit" => {
                return Err(format!("{name} must be greater than 1, got {value}"));
            }
            "skin_compression" | "relaxed_head_share" => return Err(format!("{name} must be at most 1, got {value}")),
            "tissue_min_thickness" => return Err(format!("{name} must be less than 1, got {value}")),
            _ => {
                return Err(format!(
                    "unknown rig parameter `{name}` (one of {})",
                    Self::PARAMETERS.join(", ")
                ));
            }
        }
        Ok(())
    }
}

/// One vertex of a lid margin, turned by its own hinge.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LidMargin {
    /// 0 for the right eye, 1 for the left.
    pub eye: usize,
    /// Whether it is on the lower lid.
    pub lower: bool,
    /// Its rigid body: a hinge parallel to x near the eyeball centre, placed so that the turn
    /// `close_rad` brings the vertex to where the two margins meet (85 % of the way down from the
    /// upper margin at its x): every vertex closes on the head's own eye contour.
    pub body: u32,
    /// The signed hinge angle that closes the eye (positive turns the upper margin down).
    pub close_rad: f32,
    /// How far the vertex travels when the eye closes, cm.
    pub travel_cm: f32,
    /// Its slide towards the nose at full closure, cm (lower margins; zero on the upper ones):
    /// `lids.lower_nasal_cm` mid-lid, less towards the corners as the closing travel is.
    pub nasal_cm: Vec3,
}

/// Where the pieces of a face are in its net.
#[derive(Debug, Clone)]
pub struct RigMap {
    /// Skin vertex `i` is point `i`; its bone point is `bone_start + i`.
    pub bone_start: u32,
    /// Net muscle index of each (muscle, side); midline muscles appear once, under `Side::Right`.
    pub muscles: BTreeMap<(Muscle, Side), u32>,
    /// The jaw's rigid body.
    pub jaw_body: Option<u32>,
    /// Bodies of the bone points that hang from the mandible's border (the skin under the jaw line):
    /// each turns with the jaw, by the jaw's angle, so that it moves as its anchor on the border does.
    pub jaw_followers: Vec<u32>,
    /// The lid margins: every margin vertex turns on its own hinge about its eyeball's centre, so
    /// each closes by the angle that meets the opposite margin (the head's own eye contour).
    pub lid_margins: Vec<LidMargin>,
    /// How far mid-lid the [upper, lower] margin of the [right, left] eye travels to close, cm.
    pub lid_travel_cm: [[f32; 2]; 2],
    /// The head's scale (biocular width / 9.6 cm).
    pub scale: f32,
    /// Muscle fibers for drawing: (muscle point, anchor point) pairs.
    pub fibers: Vec<(u32, u32, u32)>,
    /// Jaw opening at `jaw_open = 1`, radians.
    pub jaw_max_rad: f32,
    /// Lid raise / tighten distances, cm (scaled).
    pub lid_raise_cm: f32,
    /// Lower-lid rise at full tightening, cm (scaled).
    pub lid_tighten_cm: f32,
    /// Upper-lid fall and lower-lid rise at full orbital orbicularis, cm (scaled).
    pub lid_squint_cm: [f32; 2],
}

fn anchor_point(lm: &[Vec3; 68], a: &Anchor, mirror: bool, scale: f32) -> Vec3 {
    let ids: Vec<usize> =
        a.at.iter()
            .map(|&i| if mirror { Landmarks68::mirror(i) } else { i })
            .collect();
    let base = ids.iter().map(|&i| lm[i]).sum::<Vec3>() / ids.len() as f32;
    let mut off = Vec3::from_array(a.offset) * scale;
    if mirror {
        off.x = -off.x;
    }
    base + off
}

/// Skin vertex under `p` seen from the front: the front-facing vertex nearest in x and y,
/// preferring the one nearest in depth among near ties.
fn surface_vertex(pos: &[Vec3], nrm: &[Vec3], eligible: &[bool], p: Vec3) -> Option<u32> {
    let mut best: Option<(f32, u32)> = None;
    for (i, (q, n)) in pos.iter().zip(nrm).enumerate() {
        if !eligible[i] || n.z < 0.05 {
            continue;
        }
        let d = (q.truncate() - p.truncate()).length_squared() + 0.01 * (q.z - p.z).powi(2);
        if best.is_none_or(|b| d < b.0) {
            best = Some((d, i as u32));
        }
    }
    best.map(|b| b.1)
}

/// Builds the net; returns it with its map.
pub fn build_net(input: &RigInput, layout: &MuscleLayout, cfg: &RigConfig) -> Result<(TensionNet, RigMap), RigError> {
    super::check::check_input(input)?;
    let mesh = input.mesh;
    let n = mesh.positions.len();
    let pos = &mesh.positions;
    let lm = input.landmarks.positions(pos).ok_or_else(|| {
        let (landmark, vertex) = (0..Landmarks68::COUNT)
            .filter_map(|k| input.landmarks.vertex(k).map(|v| (k, v)))
            .find(|&(_, v)| v as usize >= n)
            .unwrap_or((0, 0));
        RigError::Landmarks(crate::LandmarkError::VertexOutOfRange {
            landmark,
            vertex,
            vertices: n,
        })
    })?;
    let scale = estimate::head_scale(&lm);
    let layout_scale = (lm[layout.scale.from] - lm[layout.scale.to]).length() / layout.scale.reference_cm;
    let mut raw_nrm = vec![Vec3::ZERO; n];
    compute_normals(pos, &mesh.triangles, &mut raw_nrm);
    // The bone lies under the skin along a normal smoothed over half a centimetre, so creases, the
    // mouth corners and a lip that rolls inwards do not send their bone points the wrong way.
    let nrm = smooth_normals(pos, &raw_nrm, NORMAL_SMOOTHING_CM * scale);
    let depth: Vec<f32> = match input.tissue_depth_cm {
        Some(d) if d.len() == n => d.to_vec(),
        Some(d) => {
            return Err(RigError::Hint(format!(
                "tissue depth has {} entries for {n} vertices",
                d.len()
            )));
        }
        None => estimate::estimate_tissue_depth(pos, &lm),
    };
    if let Some((i, d)) = depth.iter().enumerate().find(|(_, d)| !(d.is_finite() && **d > 0.0)) {
        return Err(RigError::Hint(format!(
            "tissue depth of vertex {i} must be positive, got {d}"
        )));
    }
    let hinge = input.jaw_hinge.unwrap_or_else(|| estimate::estimate_jaw_hinge(&lm));
    // Skin that faces into the head (the inside of a lip roll, a mouth corner's crease) has no bone
    // under its own normal: its bone lies towards the head's centre, and it gets no floor.
    let mut nrm = nrm;
    let faces_in: Vec<bool> = (0..n)
        .map(|i| {
            let outward = (pos[i] - hinge.centre()).normalize_or(Vec3::Z);
            let inward = nrm[i].dot(outward) < 0.0 || raw_nrm[i].dot(nrm[i]) < 0.0;
            if inward {
                nrm[i] = outward;
            }
            inward
        })
        .collect();
    let jaw_w: Vec<f32> = match input.jaw_weights {
        Some(w) if w.len() == n => w.to_vec(),
        Some(w) => {
            return Err(RigError::Hint(format!(
                "jaw weights have {} entries for {n} vertices",
                w.len()
            )));
        }
        None => estimate::estimate_jaw_weights_on_mesh(mesh, &lm, &hinge),
    };
    let lids = match input.lids {
        Some(l) => Some(l.clone()),
        // The visible margins: the skin's own paths through the eye landmarks (an opening's boundary
        // may lie deeper, where the lid turns in against the eyeball); the opening where no path exists.
        None => estimate::lids_through_landmarks(mesh, input.landmarks).or_else(|| estimate::find_lids(mesh, &lm)),
    };
    if let Some(l) = &lids
        && let Some(v) = l
            .iter()
            .flat_map(|e| e.upper.iter().chain(&e.lower))
            .find(|&&v| v as usize >= n)
    {
        return Err(RigError::Hint(format!(
            "lid margin vertex {v} is out of range (the mesh has {n} vertices)"
        )));
    }
    let eye_centres = input.eye_centres.unwrap_or_else(|| estimate::estimate_eye_centres(&lm));
    let margins = lid_margins(pos, &lids, &eye_centres);

    // Kinematic lid margins: skin vertices carried by hinges. Corners stay fixed.
    let mut kinematic = vec![false; n];
    let mut lid_area = vec![false; n];
    if let Some(l) = &lids {
        for (e, eye) in l.iter().enumerate() {
            for v in eye.upper.iter().chain(&eye.lower) {
                kinematic[*v as usize] = true;
            }
            let _ = e;
            // Lid skin: within the orbit ellipse around the eye, soft and extensible.
            let c = (lm[36 + 6 * e] + lm[39 + 6 * e] + lm[37 + 6 * e] + lm[40 + 6 * e]) / 4.0;
            for (i, p) in pos.iter().enumerate() {
                let d = *p - c;
                if (d.x / (1.9 * scale)).powi(2) + (d.y / (1.25 * scale)).powi(2) < 1.0 && d.z > -1.5 * scale {
                    lid_area[i] = true;
                }
            }
        }
    }

    // The lid's inner rim: skin between the visible margin and the opening's own boundary (where the
    // lid turns in against the eyeball) is part of the margin and turns with its nearest vertex.
    let mut rim_of: Vec<Vec<u32>> = vec![Vec::new(); margins.len()];
    if !margins.is_empty() {
        let mut adj: Vec<Vec<u32>> = vec![Vec::new(); n];
        for e in mesh.edges() {
            adj[e[0] as usize].push(e[1]);
            adj[e[1] as usize].push(e[0]);
        }
        let holes = estimate::find_lids(mesh, &lm);
        let mut flooded = vec![false; n];
        let mut stack: Vec<u32> = holes
            .iter()
            .flatten()
            .flat_map(|e| e.upper.iter().chain(&e.lower).copied())
            .filter(|&v| !kinematic[v as usize] && lid_area[v as usize])
            .collect();
        while let Some(v) = stack.pop() {
            if std::mem::replace(&mut flooded[v as usize], true) {
                continue;
            }
            for &w in &adj[v as usize] {
                if !flooded[w as usize] && !kinematic[w as usize] && lid_area[w as usize] {
                    stack.push(w);
                }
            }
        }
        let sources: Vec<(u32, usize)> = margins.iter().enumerate().map(|(k, m)| (m.vertex, k)).collect();
        let inside: Vec<bool> = (0..n).map(|i| flooded[i] || kinematic[i]).collect();
        let (dist, from) = estimate::geodesic(pos, &adj, &sources, f32::INFINITY, &inside);
        for i in 0..n {
            if flooded[i] && dist[i].is_finite() {
                kinematic[i] = true;
                rim_of[from[i]].push(i as u32);
            }
        }
    }

    let mut b = NetBuilder::new();
    let skin_law = b.add_law(cfg.skin)?;
    let bend_law = b.add_law(cfg.bending)?;
    let lid_law = b.add_law(cfg.lid_skin)?;
    let corner_law = b.add_law(
        SpringLaw::new(cfg.skin.stiffness, cfg.commissure_limit_stretch, cfg.skin.compression)
            .with_shape(cfg.commissure_shape),
    )?;
    // The lids' skin is the body's thinnest (anatomy.md: under 1 mm): it bends as much more easily
    // than the face's skin as it stretches, so its bending arcs are scaled by the same ratio (and
    // carry a blink's pull no further up the brow than its own arcs do).
    let lid_bend_law = b.add_law(SpringLaw::new(
        cfg.bending.stiffness * cfg.lid_skin.stiffness / cfg.skin.stiffness,
        cfg.lid_skin.limit_stretch,
        cfg.bending.compression,
    ))?;
    let corner_bend_law = b.add_law(SpringLaw::new(
        cfg.bending.stiffness,
        cfg.commissure_limit_stretch,
        cfg.bending.compression,
    ))?;
    // The mouth corners: skin within reach of the segment from the outer to the inner corner.
    let corner_reach = cfg.commissure_reach_cm * scale;
    let commissure: Vec<bool> = pos
        .iter()
        .map(|p| {
            [(48, 60), (54, 64)]
                .iter()
                .any(|&(outer, inner)| distance_to_segment(*p, lm[outer], lm[inner]) < corner_reach)
        })
        .collect();
    // The modioli: a sphere round each knot's centre, ~1 cm lateral to the outer corner and 0.75 cm
    // deep, so the skin over it is a disc of about 1 cm radius.
    let modiolus_reach = cfg.modiolus_reach_cm * scale;
    let modiolus_centres = [
        lm[48] + Vec3::new(-MODIOLUS_LATERAL_CM, MODIOLUS_ABOVE_CM, -MODIOLUS_DEPTH_CM) * scale,
        lm[54] + Vec3::new(MODIOLUS_LATERAL_CM, MODIOLUS_ABOVE_CM, -MODIOLUS_DEPTH_CM) * scale,
    ];
    let modiolus: Vec<bool> = pos
        .iter()
        .map(|p| modiolus_centres.iter().any(|c| (*p - *c).length() < modiolus_reach))
        .collect();
    let modiolus_law = b.add_law(cfg.skin.with_shape(cfg.commissure_shape))?;
    // Vertex areas (a third of each triangle), the measure every per-area stiffness is taken over.
    let mut area = vec![0.0f32; n];
    for t in &mesh.triangles {
        let [a, bb, c] = t.map(|i| pos[i as usize]);
        let ar = (bb - a).cross(c - a).length() / 6.0;
        for &i in t {
            area[i as usize] += ar;
        }
    }

    for i in 0..n {
        b.add_point(pos[i], if kinematic[i] { PointKind::Bone } else { PointKind::Skin })?;
    }
    let bone_start = n as u32;
    for i in 0..n {
        b.add_point(pos[i] - nrm[i] * depth[i], PointKind::Bone)?;
    }
    // Skin arcs along the edges, bending arcs across them.
    let mut edge_opp: BTreeMap<(u32, u32), Vec<u32>> = BTreeMap::new();
    for t in &mesh.triangles {
        for k in 0..3 {
            let (a, c, o) = (t[k], t[(k + 1) % 3], t[(k + 2) % 3]);
            edge_opp.entry((a.min(c), a.max(c))).or_default().push(o);
        }
    }
    let both_fixed = |a: u32, c: u32| kinematic[a as usize] && kinematic[c as usize];
    for (&(a, c), opp) in &edge_opp {
        if both_fixed(a, c) || pos[a as usize] == pos[c as usize] {
            continue;
        }
        let corner = commissure[a as usize] && commissure[c as usize];
        let law = if lid_area[a as usize] || lid_area[c as usize] {
            lid_law
        } else if corner {
            corner_law
        } else if modiolus[a as usize] && modiolus[c as usize] {
            modiolus_law
        } else {
            skin_law
        };
        b.add_arc(a, c, law)?;
        if let [o1, o2] = opp[..]
            && o1 != o2
            && !both_fixed(o1, o2)
            && pos[o1 as usize] != pos[o2 as usize]
        {
            let corner = corner || (commissure[o1 as usize] && commissure[o2 as usize]);
            let lid = lid_area[o1 as usize] || lid_area[o2 as usize];
            b.add_arc(
                o1,
                o2,
                if corner {
                    corner_bend_law
                } else if lid {
                    lid_bend_law
                } else {
                    bend_law
                },
            )?;
        }
    }
    let mut ring: Vec<Vec<u32>> = vec![Vec::new(); n];
    for &(a, c) in edge_opp.keys() {
        ring[a as usize].push(c);
        ring[c as usize].push(a);
    }

    // What each skin point's tissue holds on to: the skull, the jaw, a lid margin, blended by weight,
    // so the skin over the jaw's edge and around the eyes follows its bone smoothly instead of tearing.
    let lid_weights = lid_attachment(
        pos,
        &ring,
        &margins,
        &lid_area,
        &kinematic,
        cfg.lid_reach_cm.map(|r| r * scale),
    );
    let mut attach: Vec<Vec<(usize, f32, u32)>> = vec![Vec::new(); n];
    // The jaw's share of the skin under the jaw line hangs from the mandible's border: its bone points
    // move as their anchor on the border does (`estimate::jaw_border_anchor`).
    let border_anchor: Vec<Option<Vec3>> = (0..n)
        .map(|i| {
            if jaw_w[i] > ATTACH_MIN {
                estimate::jaw_border_anchor(&lm, pos[i])
            } else {
                None
            }
        })
        .collect();
    let mut jaw_followers: Vec<(u32, Vec3)> = Vec::new();
    let mut body_points: Vec<Vec<u32>> = vec![Vec::new(); FIRST_MARGIN + margins.len()];
    for i in 0..n {
        if kinematic[i] {
            continue;
        }
        let (lid_slot, w_lid) = lid_weights[i];
        let w_jaw = if w_lid > 0.0 { 0.0 } else { jaw_w[i].clamp(0.0, 1.0) };
        let mut parts = vec![(SKULL, 1.0 - w_jaw - w_lid), (JAW, w_jaw)];
        if w_lid > 0.0 {
            parts.push((lid_slot, w_lid));
        }
        parts.retain(|p| p.1 > ATTACH_MIN);
        let total: f32 = parts.iter().map(|p| p.1).sum();
        parts.sort_by(|a, c| c.1.total_cmp(&a.1));
        for (k, (slot, w)) in parts.into_iter().enumerate() {
            // The heaviest attachment uses the bone point under the vertex; the others a twin of it.
            let point = if k == 0 {
                bone_start + i as u32
            } else {
                b.add_point(pos[i] - nrm[i] * depth[i], PointKind::Bone)?
            };
            if slot == JAW
                && let Some(a) = border_anchor[i]
            {
                jaw_followers.push((point, a));
            } else if slot != SKULL {
                body_points[slot].push(point);
            }
            attach[i].push((slot, w / total, point));
        }
    }
    // Tissue arcs: straight down to the bone under the point, and slanted to its neighbours' bone
    // points of the same body. Their stiffnesses are solved so that the point resists sliding with
    // `tissue_shear A / d` and sinking with `tissue_normal A / d`, whatever its edge lengths.
    //
    // The slanted arcs reach the bone points of skin about one tissue depth away, in six directions
    // round the normal, so they stand at about 45 degrees: a point sliding over its bone stretches
    // some of them in proportion to the slide. (Arcs to the nearest neighbours' bone points stand
    // almost upright where the mesh is fine; skin can then swing about its bone point, as on a
    // pendulum, at no cost.)
    let shear_partners = shear_partners(pos, &nrm, &depth, &ring);
    let mut tissue_arcs: Vec<(u32, u32, f32)> = Vec::new();
    for i in 0..n {
        let nrm_i = nrm[i];
        let kt = cfg.tissue_shear * area[i] / depth[i];
        let kn = cfg.tissue_normal * area[i] / depth[i];
        for &(slot, w, point) in &attach[i] {
            let slanted: Vec<u32> = shear_partners[i]
                .iter()
                .filter_map(|&j| attach[j as usize].iter().find(|a| a.0 == slot).map(|a| a.2))
                .filter(|&q| (b.position(q).unwrap_or(pos[i]) - pos[i]).length() > 0.0)
                .collect();
            let (mut s_h, mut s_d) = (0.0f32, 0.0f32);
            for &q in &slanted {
                let v = b.position(q).unwrap_or(pos[i]) - pos[i];
                let l2 = v.length_squared();
                let d2 = v.dot(nrm_i).powi(2);
                s_d += d2 / l2;
                s_h += (l2 - d2) / l2;
            }
            let k_slant = if s_h > 1.0e-6 { 2.0 * kt / s_h } else { 0.0 };
            let k_straight = (kn - k_slant * s_d).max(0.2 * kn);
            let firm = if slot == JAW { cfg.jaw_tissue_factor } else { 1.0 };
            tissue_arcs.push((i as u32, point, firm * w * k_straight));
            for q in slanted {
                tissue_arcs.push((i as u32, q, firm * w * k_slant));
            }
        }
        // The floor is the plane of the bone under the point, turning with its body. Where the skin
        // blends between bodies (the jaw's edge, the lids over the eyeball) no single plane is under
        // it, and in a crease or a rolled lip the surface faces away from its bone: no floor there,
        // the skin around carries it.
        // The floor lies above the bone by the thickness the tissue keeps when it is squeezed: soft
        // tissue is nearly incompressible, so skin pushed or swung towards its bone (a tissue arc
        // turning about its bone point keeps its length) meets the tissue's own bulk first.
        if let Some(&(slot, w, _)) = attach[i].first()
            && w >= FLOOR_MIN_WEIGHT
            && !faces_in[i]
        {
            let floor = b.add_point(
                pos[i] - nrm_i * depth[i] * (1.0 - cfg.tissue_min_thickness),
                PointKind::Bone,
            )?;
            if slot == JAW
                && let Some(a) = border_anchor[i]
            {
                jaw_followers.push((floor, a));
            } else if slot != SKULL {
                body_points[slot].push(floor);
            }
            b.set_floor(i as u32, floor, nrm_i)?;
        }
    }
    add_binned_arcs(&mut b, &tissue_arcs, TISSUE_BINS, |k| {
        SpringLaw::new(k, cfg.tissue_limit_stretch, 0.5)
    })?;

    // The jaw: bone points of vertices that follow it.
    let mut jaw_points = std::mem::take(&mut body_points[JAW]);

    // Muscles.
    let eligible: Vec<bool> = (0..n).map(|i| !kinematic[i]).collect();
    // Per muscle and side: its kind, its fibers, each fiber's peak force and its heads' stiffnesses.
    type Group = (Option<MuscleKind>, Vec<Fiber>, Vec<f32>, Vec<Vec<f32>>);
    let mut groups: BTreeMap<(Muscle, Side), Group> = BTreeMap::new();
    let mut fibers_out = Vec::new();
    for entry in &layout.muscles {
        let sides: &[Side] = match (entry.midline, entry.side) {
            (true, _) | (false, Some(super::layout::EntrySide::Right)) => &[Side::Right],
            (false, Some(super::layout::EntrySide::Left)) => &[Side::Left],
            (false, None) => &[Side::Right, Side::Left],
        };
        for &side in sides {
            let mirror = side == Side::Left;
            let surface = Surface {
                pos,
                nrm: &nrm,
                depth: &depth,
                jaw_w: &jaw_w,
                eligible: &eligible,
                area: &area,
                ring: &ring,
                bone_start,
            };
            let (fibers, head_k) =
                build_entry(&mut b, entry, mirror, &lm, layout_scale, &surface, cfg, &mut jaw_points)?;
            let kind = match entry.kind {
                LayoutKind::Linear => MuscleKind::Linear,
                LayoutKind::Sphincter => MuscleKind::Sphincter {
                    normal: Vec3::from_array(entry.normal.unwrap_or([0.0, 0.0, 1.0])),
                },
            };
            let g = groups
                .entry((entry.muscle, side))
                .or_insert((None, Vec::new(), Vec::new(), Vec::new()));
            if g.0
                .is_some_and(|k| std::mem::discriminant(&k) != std::mem::discriminant(&kind))
            {
                return Err(RigError::Hint(format!(
                    "{}: entries mix linear and sphincter fibers",
                    entry.muscle.name()
                )));
            }
            g.0 = Some(kind);
            // Each entry keeps its own force: its total over its fibers (a muscle of several
            // entries pulls harder with some fibers than with others; see the weights below).
            let per_fiber = entry.max_force * cfg.force_scale / entry.fibers as f32;
            g.2.extend(std::iter::repeat_n(per_fiber, fibers.len()));
            g.1.extend(fibers);
            g.3.extend(head_k);
        }
    }
    // Head arcs share a few laws, log-spaced over the stiffnesses the insertions ask for.
    let all_k: Vec<f32> = groups.values().flat_map(|g| g.3.iter().flatten().copied()).collect();
    let head_bins = LawBins::new(&mut b, &all_k, HEAD_BINS, |k| {
        SpringLaw::new(k, cfg.muscle_head.limit_stretch, cfg.muscle_head.compression)
    })?;
    let mut muscles = BTreeMap::new();
    for ((m, side), (kind, mut fibers, per_fiber, head_k)) in groups {
        let count = fibers.len().max(1) as f32;
        // The muscle's peak force is its strongest fiber's; the others pull their share of it.
        let peak = per_fiber.iter().copied().fold(0.0, f32::max);
        if peak > 0.0 {
            for (f, force) in fibers.iter_mut().zip(&per_fiber) {
                f.weight = (force / peak).clamp(0.0, 1.0);
            }
        }
        for f in &fibers {
            fibers_out.push((f.muscle_point, f.anchor, 0));
        }
        let fascia: Vec<(u32, Vec<u32>)> = fibers.iter().map(|f| (f.muscle_point, f.heads.clone())).collect();
        let name = if m.is_midline() {
            m.name().to_string()
        } else {
            format!("{}.{}", m.name(), if side == Side::Left { "left" } else { "right" })
        };
        // A muscle whose stiffness follows its activation has laws of its own, binned over the
        // stiffnesses its own heads ask for.
        let own = if cfg.relaxed_head_share < 1.0 {
            let ks: Vec<f32> = head_k.iter().flatten().copied().collect();
            Some(LawBins::new(&mut b, &ks, HEAD_BINS, |k| {
                SpringLaw::new(k, cfg.muscle_head.limit_stretch, cfg.muscle_head.compression)
            })?)
        } else {
            None
        };
        let bins = own.as_ref().unwrap_or(&head_bins);
        let laws: Vec<Vec<LawId>> = head_k
            .iter()
            .map(|ks| ks.iter().map(|&k| bins.law(k)).collect())
            .collect();
        let id = b.add_muscle_with_head_laws(
            tension_core::Muscle {
                name,
                kind: kind.unwrap_or(MuscleKind::Linear),
                max_force: peak,
                fibers,
            },
            &laws,
        )?;
        if let Some(own) = &own {
            for &law in &own.laws {
                b.tone_law(law, id, cfg.relaxed_head_share)?;
            }
        }
        if cfg.muscle_fascia > 0.0 {
            // The fascia under a muscle: each muscle point is bound to the bone under some of its
            // heads by loose tissue (arcs in several directions hold it from sliding as well).
            let ks: Vec<f32> = head_k
                .iter()
                .map(|ks| cfg.muscle_fascia * ks.iter().sum::<f32>() / FASCIA_ARCS as f32)
                .collect();
            let fascia_laws = LawBins::new(&mut b, &ks, 2, |k| SpringLaw::new(k, FASCIA_LIMIT, FASCIA_COMPRESSION))?;
            for (((mp, heads), k), hk) in fascia.iter().zip(&ks).zip(&head_k) {
                // The bone the muscle lies on: that of its stiffest (nearest) head; the fascia
                // binds it to that bone only, as the tissue arcs bind skin (an opening jaw does not
                // tear a muscle over both jaws from either).
                let Some(near) = hk.iter().enumerate().max_by(|a, c| a.1.total_cmp(c.1)).map(|(j, _)| j) else {
                    continue;
                };
                let Some(&(body, ..)) = attach[heads[near] as usize].first() else {
                    continue;
                };
                let step = heads.len().div_ceil(FASCIA_ARCS).max(1);
                for &h in heads.iter().step_by(step) {
                    if let Some(&(_, _, bone)) = attach[h as usize].iter().find(|a| a.0 == body) {
                        b.add_arc(*mp, bone, fascia_laws.law(*k))?;
                    }
                }
            }
        }
        muscles.insert((m, side), id);
        let start = fibers_out.len() - count as usize;
        for f in &mut fibers_out[start..] {
            f.2 = id;
        }
    }

    let jaw_body = if jaw_points.is_empty() {
        None
    } else {
        jaw_points.sort_unstable();
        jaw_points.dedup();
        Some(b.add_rigid_body(
            "jaw",
            Hinge {
                // The mandible opens about a centre below the condyles (anatomy.md section 4, Mehl
                // 2025): rotation plus the condyles' slide down the eminence, as one turn.
                pivot: hinge.centre() - Vec3::Y * (JAW_ROTATION_DROP_CM * scale),
                axis: hinge.axis(),
                angle_rad: 0.0,
            },
            jaw_points,
        )?)
    };

    // Each bone point that hangs from the border turns on a hinge of its own, the jaw's axis through
    // the jaw's pivot shifted by the point's offset from its anchor: at every angle it moves exactly
    // as its anchor on the border does.
    let mut jaw_follower_bodies = Vec::with_capacity(jaw_followers.len());
    if jaw_body.is_some() {
        let pivot = hinge.centre() - Vec3::Y * (JAW_ROTATION_DROP_CM * scale);
        for (k, &(point, anchor)) in jaw_followers.iter().enumerate() {
            let rest = b.position(point).unwrap_or(anchor);
            jaw_follower_bodies.push(b.add_rigid_body(
                &format!("jaw_border.{k}"),
                Hinge {
                    pivot: pivot + (rest - anchor),
                    axis: hinge.axis(),
                    angle_rad: 0.0,
                },
                vec![point],
            )?);
        }
    }

    let mut lid_travel_cm = [[0.0f32; 2]; 2];
    for m in &margins {
        let t = &mut lid_travel_cm[m.eye][m.lower as usize];
        *t = t.max(m.travel_cm);
    }
    // Towards the nose: from each eyeball centre towards the other's, level.
    let nasal_dir = [0usize, 1].map(|e| {
        let d = eye_centres[1 - e] - eye_centres[e];
        Vec3::new(d.x, 0.0, d.z).normalize_or_zero()
    });
    let mut lid_margins = Vec::with_capacity(margins.len());
    for (k, m) in margins.iter().enumerate() {
        let mut points = vec![m.vertex];
        points.append(&mut rim_of[k]);
        points.append(&mut body_points[FIRST_MARGIN + k]);
        let name = format!(
            "{}_lid.{}.{}",
            if m.lower { "lower" } else { "upper" },
            if m.eye == 0 { "right" } else { "left" },
            m.vertex
        );
        let body = b.add_rigid_body(
            &name,
            Hinge {
                pivot: m.pivot,
                axis: Vec3::X,
                angle_rad: 0.0,
            },
            points,
        )?;
        lid_margins.push(LidMargin {
            eye: m.eye,
            lower: m.lower,
            body,
            close_rad: m.close_rad,
            travel_cm: m.travel_cm,
            nasal_cm: if m.lower {
                nasal_dir[m.eye] * (layout.lids.lower_nasal_cm * layout_scale * m.profile)
            } else {
                Vec3::ZERO
            },
        });
    }
    let net = b.build()?;
    Ok((
        net,
        RigMap {
            bone_start,
            muscles,
            jaw_body,
            jaw_followers: jaw_follower_bodies,
            lid_margins,
            lid_travel_cm,
            scale,
            fibers: fibers_out,
            jaw_max_rad: layout.jaw.max_open_deg.to_radians(),
            lid_raise_cm: layout.lids.raise_cm * layout_scale,
            lid_tighten_cm: layout.lids.tighten_cm * layout_scale,
            lid_squint_cm: layout.lids.squint().map(|v| v * layout_scale),
        },
    ))
}

/// For each vertex, up to six vertices about one tissue depth away along the mesh (between 0.6 and
/// 1.6 depths in space), one per 60-degree sector round its normal, each the nearest to one depth in
/// its sector; the 1-ring where the mesh is coarser than the tissue is deep.
fn shear_partners(pos: &[Vec3], nrm: &[Vec3], depth: &[f32], ring: &[Vec<u32>]) -> Vec<Vec<u32>> {
    let n = pos.len();
    let mut seen = vec![u32::MAX; n];
    (0..n)
        .map(|i| {
            let (p, d) = (pos[i], depth[i]);
            let nn = nrm[i];
            let t1 = nn.any_orthonormal_vector();
            let t2 = nn.cross(t1);
            let mut best: [Option<(f32, u32)>; 6] = [None; 6];
            let mut frontier = vec![i as u32];
            seen[i] = i as u32;
            while !frontier.is_empty() {
                let mut next = Vec::new();
                for &v in &frontier {
                    for &w in &ring[v as usize] {
                        if seen[w as usize] == i as u32 {
                            continue;
                        }
                        seen[w as usize] = i as u32;
                        let off = pos[w as usize] - p;
                        let r = off.length();
                        if r > 1.6 * d {
                            continue;
                        }
                        next.push(w);
                        if r >= 0.6 * d {
                            let a = off.dot(t2).atan2(off.dot(t1));
                            let sector = (((a + std::f32::consts::PI) / (std::f32::consts::PI / 3.0)) as usize).min(5);
                            let score = (r - d).abs();
                            if best[sector].is_none_or(|b| score < b.0) {
                                best[sector] = Some((score, w));
                            }
                        }
                    }
                }
                frontier = next;
            }
            let chosen: Vec<u32> = best.iter().flatten().map(|b| b.1).collect();
            if chosen.len() >= 3 { chosen } else { ring[i].clone() }
        })
        .collect()
}

/// Distance from `p` to the segment from `a` to `b`.
fn distance_to_segment(p: Vec3, a: Vec3, b: Vec3) -> f32 {
    let ab = b - a;
    let t = if ab.length_squared() > 0.0 {
        ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - (a + ab * t)).length()
}

/// The skin surface a muscle is placed on.
struct Surface<'a> {
    pos: &'a [Vec3],
    nrm: &'a [Vec3],
    depth: &'a [f32],
    jaw_w: &'a [f32],
    eligible: &'a [bool],
    area: &'a [f32],
    ring: &'a [Vec<u32>],
    bone_start: u32,
}

impl Surface<'_> {
    /// Pushes `p` down onto the bone if it lies above the bone under its surface vertex; returns the
    /// point and whether that vertex follows the jaw.
    fn onto_bone(&self, p: Vec3) -> Option<(Vec3, bool)> {
        let u = surface_vertex(self.pos, self.nrm, self.eligible, p)? as usize;
        let bone = self.pos[u] - self.nrm[u] * self.depth[u];
        let above = (p - bone).dot(self.nrm[u]);
        Some((
            if above > 0.0 { p - self.nrm[u] * above } else { p },
            self.jaw_w[u] > 0.5,
        ))
    }
}

/// The narrowest insertion, in mesh edges at the insertion vertex (its reach, where the heads'
/// weight reaches zero): with the smooth weight profile the heads' pull then falls off over about
/// two rings of vertices.
const MIN_INSERTION_EDGES: f32 = 2.0;

/// Mean length of the mesh edges at vertex `v`.
fn mean_edge(pos: &[Vec3], ring: &[Vec<u32>], v: usize) -> f32 {
    let r = &ring[v];
    if r.is_empty() {
        return 0.0;
    }
    r.iter().map(|&u| (pos[u as usize] - pos[v]).length()).sum::<f32>() / r.len() as f32
}

/// Weight of a head at distance `d` from its fiber's insertion, reach `r`: 1 at the insertion,
/// falling smoothly (with zero slope at both ends) to 0 at `r`.
fn head_weight(d: f32, r: f32) -> f32 {
    let t = (d / r).clamp(0.0, 1.0);
    (1.0 - t * t).powi(2)
}

/// Landmarks on the face's midline: nasal bridge and tip, subnasale, the lips' middles, the chin.
const MIDLINE_LANDMARKS: [usize; 8] = [27, 28, 29, 30, 33, 51, 57, 8];
/// A paired muscle's heads fade out over this band (cm at layout scale 1) on its side of the midline.
const MIDLINE_BAND_CM: f32 = 0.5;
/// How far past the midline a paired muscle's heads reach, as a share of the band: 0.1 cm, so the
/// halves' insertions overlap a little where they meet (the nasal muscles' aponeurosis over the
/// dorsum). On the default head, reaching 0.2 bands of 0.5 cm gives 39E roughness 0.103 (none
/// 0.116); 0.4 bands of 0.25 cm let the resting left nasalis carry R6E across the nose (Fig. 4's
/// other half at 1/7.0 of the acting half, the bound 1/7).
const MIDLINE_REACH: f32 = 0.2;

/// The face's midsagittal plane, for keeping a paired muscle's insertion on its own side: through
/// the midline landmarks, its normal from the right eye's outer corner to the left's.
struct Midline {
    centre: Vec3,
    left: Vec3,
}

impl Midline {
    fn of(lm: &[Vec3; 68]) -> Midline {
        let centre = MIDLINE_LANDMARKS.iter().map(|&i| lm[i]).sum::<Vec3>() / MIDLINE_LANDMARKS.len() as f32;
        Midline {
            centre,
            left: (lm[45] - lm[36]).normalize_or(Vec3::X),
        }
    }

    /// How much of a paired muscle's insertion a skin point at `p` may be: 1 from `band` cm away
    /// on the muscle's own side (the left when `mirror`), fading to 0 at `reach` bands past the
    /// plane. The two halves of a paired muscle meet at the midline and do not reach over it: each
    /// pulls its own side of the nose's dorsum, the lips and the chin, as the anatomy has them, and
    /// neither joins the other side's skin to its own through its muscle points.
    fn own_side_weight(&self, mirror: bool, band: f32, reach: f32, p: Vec3) -> f32 {
        let d = (p - self.centre).dot(self.left);
        let own = if mirror { d } else { -d };
        ((own + reach * band) / ((1.0 + reach) * band)).clamp(0.0, 1.0)
    }
}

/// Adds one layout entry's fibers; returns them with each head's arc stiffness.
#[allow(clippy::too_many_arguments)]
fn build_entry(
    b: &mut NetBuilder,
    e: &MuscleEntry,
    mirror: bool,
    lm: &[Vec3; 68],
    s: f32,
    surf: &Surface,
    cfg: &RigConfig,
    jaw_points: &mut Vec<u32>,
) -> Result<(Vec<Fiber>, Vec<Vec<f32>>), RigError> {
    let no_surface = || RigError::Hint(format!("{}: no front-facing skin under the muscle", e.muscle.name()));
    let anatomical_reach = e.head_radius_cm * s * cfg.head_falloff;
    let midline = Midline::of(lm);
    let (pos, nrm) = (surf.pos, surf.nrm);
    let mut fibers = Vec::new();
    let mut head_k = Vec::new();
    let mut add_fiber =
        |b: &mut NetBuilder, skin_at: Vec3, anchor: u32, painted: Option<&[(u32, f32)]>| -> Result<(), RigError> {
            let v = surface_vertex(pos, nrm, surf.eligible, skin_at).ok_or_else(no_surface)? as usize;
            // An insertion is a patch of skin, not a point: on a coarse mesh it spans at least
            // `MIN_INSERTION_EDGES` of the mesh's edges at the insertion, so the pull is spread over
            // rings of vertices the mesh can bend smoothly (a point load shows as a one-vertex spike).
            let reach = anatomical_reach.max(MIN_INSERTION_EDGES * mean_edge(pos, surf.ring, v));
            let mut heads = Vec::new();
            let mut ks = Vec::new();
            // A painted insertion: its points, with their painted weights.
            for &(i, w) in painted.unwrap_or(&[]) {
                let i = i as usize;
                if i < pos.len() && surf.eligible[i] {
                    heads.push(i as u32);
                    ks.push(cfg.muscle_head.stiffness * surf.area[i] * w);
                }
            }
            // Heads spread along the skin (not across the mouth or an eye to the other lip).
            let (dist, _) = if heads.is_empty() {
                estimate::geodesic(pos, surf.ring, &[(v as u32, 0)], reach, surf.eligible)
            } else {
                (Vec::new(), Vec::new())
            };
            for (i, &d) in dist.iter().enumerate() {
                if !surf.eligible[i] || d >= reach || nrm[i].dot(nrm[v]) < 0.3 {
                    continue;
                }
                let mut w = head_weight(d, reach);
                if !e.midline {
                    w *= midline.own_side_weight(mirror, cfg.midline_band_cm * s, cfg.midline_reach, pos[i]);
                }
                if w < 0.02 {
                    continue;
                }
                heads.push(i as u32);
                ks.push(cfg.muscle_head.stiffness * surf.area[i] * w);
            }
            if heads.is_empty() {
                heads.push(v as u32);
                ks.push(cfg.muscle_head.stiffness * surf.area[v].max(1.0e-4));
            }
            let mp = b.add_point(pos[v] - nrm[v] * (0.4 * surf.depth[v]), PointKind::Muscle)?;
            b.set_floor(mp, surf.bone_start + v as u32, nrm[v])?;
            fibers.push(Fiber {
                muscle_point: mp,
                anchor,
                heads,
                weight: 1.0,
            });
            head_k.push(ks);
            Ok(())
        };
    match e.kind {
        LayoutKind::Linear => {
            let (Some(o), Some(ins)) = (&e.origin, &e.insertion) else {
                return Err(no_surface());
            };
            let origin = anchor_point(lm, o, mirror, s);
            let insertion = anchor_point(lm, ins, mirror, s);
            let v = surface_vertex(pos, nrm, surf.eligible, insertion).ok_or_else(no_surface)? as usize;
            let pull = (origin - pos[v]).normalize_or(Vec3::Y);
            let across = pull.cross(nrm[v]).normalize_or(Vec3::X);
            let nf = e.fibers as usize;
            let shifts: Vec<Vec3> = (0..nf)
                .map(|f| {
                    let t = if nf > 1 { f as f32 / (nf - 1) as f32 - 0.5 } else { 0.0 };
                    across * (t * e.spread_cm * s)
                })
                .collect();
            let painted = painted_by_fiber(
                e,
                mirror,
                lm,
                pos,
                &shifts.iter().map(|d| insertion + *d).collect::<Vec<_>>(),
            );
            for (f, shift) in shifts.iter().enumerate() {
                let (o_pt, on_jaw) = surf.onto_bone(origin + *shift).ok_or_else(no_surface)?;
                let anchor = b.add_point(o_pt, PointKind::Bone)?;
                if on_jaw {
                    jaw_points.push(anchor);
                }
                add_fiber(b, insertion + *shift, anchor, painted.as_ref().map(|p| p[f].as_slice()))?;
            }
        }
        LayoutKind::Sphincter => {
            let Some(c) = &e.centre else { return Err(no_surface()) };
            let centre = anchor_point(lm, c, mirror, s);
            let [ax, ay] = e.semi_axes_cm.unwrap_or([1.0, 1.0]);
            let (c_pt, _) = surf.onto_bone(centre).ok_or_else(no_surface)?;
            let anchor = b.add_point(c_pt, PointKind::Bone)?;
            // A part of a ring counts its angles from the lateral side: -x on the right (the entry's
            // side), +x when mirrored. A whole ring is symmetric and keeps +x.
            let lateral = if mirror || e.arc_deg.is_none() { 1.0 } else { -1.0 };
            let [from, to] = e.arc_deg.unwrap_or([0.0, 360.0]);
            for k in 0..e.fibers {
                // A whole ring closes on itself; a part of one has fibers at both its ends.
                let t = match e.arc_deg {
                    None => k as f32 / e.fibers as f32,
                    Some(_) if e.fibers > 1 => k as f32 / (e.fibers - 1) as f32,
                    Some(_) => 0.5,
                };
                let a = (from + t * (to - from)).to_radians();
                let ring = centre + Vec3::new(lateral * a.cos() * ax * s, a.sin() * ay * s, 0.0);
                add_fiber(b, ring, anchor, None)?;
            }
        }
    }
    Ok((fibers, head_k))
}

/// A painted insertion's points for each fiber of entry `e` (on the mirrored side, the mirror
/// images of the painted points): each point goes to the fiber whose insertion is nearest. `None`
/// when the entry is not painted or was painted on a mesh of another vertex count.
fn painted_by_fiber(
    e: &MuscleEntry,
    mirror: bool,
    lm: &[Vec3; 68],
    pos: &[Vec3],
    insertions: &[Vec3],
) -> Option<Vec<Vec<(u32, f32)>>> {
    let p = e
        .painted
        .as_ref()
        .filter(|p| p.vertex_count == pos.len() && !p.weights.is_empty())?;
    let mid_x = (27..31).map(|k| lm[k].x).sum::<f32>() / 4.0;
    let mut out = vec![Vec::new(); insertions.len().max(1)];
    for &(v, w) in &p.weights {
        let Some(&at) = pos.get(v as usize) else { continue };
        let (v, at) = if mirror {
            let m = Vec3::new(2.0 * mid_x - at.x, at.y, at.z);
            let nearest = pos
                .iter()
                .enumerate()
                .min_by(|a, b| (*a.1 - m).length_squared().total_cmp(&(*b.1 - m).length_squared()))
                .map(|(i, _)| i as u32)?;
            (nearest, pos[nearest as usize])
        } else {
            (v, at)
        };
        let f = insertions
            .iter()
            .enumerate()
            .min_by(|a, b| (*a.1 - at).length_squared().total_cmp(&(*b.1 - at).length_squared()))
            .map_or(0, |(f, _)| f);
        out[f].push((v, w));
    }
    Some(out)
}

/// A fascia arc's limit stretch: its law stiffens towards it enough to hold the muscle points that
/// 27E pulls off their bone (at 3 two of them went past it on the default head; at 6 and at 100
/// relaxed muscle points drifted again, 0.016 cm between one increment and five).
const FASCIA_LIMIT: f32 = 4.0;
/// A fascia arc's compression factor: loose tissue slackens when compressed.
const FASCIA_COMPRESSION: f32 = 0.02;
/// How many fascia arcs bind a muscle point to the bone under its heads (spread over its heads).
pub const FASCIA_ARCS: usize = 6;
/// The fascia's stiffness, as a share of a muscle point's summed head stiffness (see
/// [`RigConfig::muscle_fascia`]): it holds relaxed muscle points in place, so that 29E+L30C+34E
/// ends where it does in one increment in five too (0.0155 cm apart without it, with relaxed heads
/// at 0.25), at the cost of a few per cent of a smile's travel on the default head (7 % at 0.01,
/// 16 % at 0.03).
const MUSCLE_FASCIA: f32 = 0.01;

/// How far below the condyles the mandible's full-opening centre of rotation lies, cm: Mehl's 32.4
/// +- 7.4 mm (anatomy.md section 4) at mean + 1 sd, fitted on ICT-FaceKit's jawOpen (the chin's path:
/// at the mean, 3.24 cm, it went 20 % too far back, so the skin under the chin bunched into folds).
const JAW_ROTATION_DROP_CM: f32 = 3.98;

/// Radius over which the rig smooths the skin's normals, cm at the reference scale.
const NORMAL_SMOOTHING_CM: f32 = 0.8;

/// Normals averaged over a ball of radius `r`, weighted `(1 - d^2 / r^2)^2`; a vertex whose
/// neighbourhood's normals cancel out (both faces of an ear's rim) keeps its own.
fn smooth_normals(pos: &[Vec3], nrm: &[Vec3], r: f32) -> Vec<Vec3> {
    use std::collections::HashMap;
    let cell = |p: Vec3| ((p / r).floor()).as_ivec3();
    let mut grid: HashMap<glam::IVec3, Vec<u32>> = HashMap::new();
    for (i, p) in pos.iter().enumerate() {
        grid.entry(cell(*p)).or_default().push(i as u32);
    }
    let r2 = r * r;
    pos.iter()
        .enumerate()
        .map(|(i, p)| {
            let c = cell(*p);
            let (mut sum, mut total) = (Vec3::ZERO, 0.0f32);
            for dx in -1..=1 {
                for dy in -1..=1 {
                    for dz in -1..=1 {
                        let Some(ids) = grid.get(&(c + glam::IVec3::new(dx, dy, dz))) else {
                            continue;
                        };
                        for &j in ids {
                            let d2 = (pos[j as usize] - *p).length_squared();
                            if d2 < r2 {
                                let w = (1.0 - d2 / r2).powi(2);
                                sum += nrm[j as usize] * w;
                                total += w;
                            }
                        }
                    }
                }
            }
            if sum.length() > 0.3 * total {
                sum.normalize()
            } else {
                nrm[i]
            }
        })
        .collect()
}

/// Attachment slots: the skull (fixed), the jaw, and the [upper, lower] lid of each eye.
const SKULL: usize = 0;
const JAW: usize = 1;
/// Slot of the first lid margin vertex (one slot per margin vertex follows).
const FIRST_MARGIN: usize = 2;
/// A skin point has a bone floor only where one body holds at least this share of it.
const FLOOR_MIN_WEIGHT: f32 = 0.9;
/// Attachments lighter than this are dropped (the rest renormalised).
const ATTACH_MIN: f32 = 0.02;
/// Laws the tissue arcs and the head arcs share out (log-spaced stiffness bins). With the null law
/// and the skin, bending, lid and two commissure laws a rig has 18, two more than the 16 the AVX-512
/// sweep keeps in registers: it takes the gathering loop (same result, slower per sweep).
const TISSUE_BINS: usize = 8;
/// Where the modiolus lies from the outer mouth corner (L48 / L54), cm at the reference scale:
/// lateral, above and deep (shared/reference/anatomy.md: L48 + (-1.0, +0.1, -0.5...-1.0)).
const MODIOLUS_LATERAL_CM: f32 = 1.0;
const MODIOLUS_ABOVE_CM: f32 = 0.1;
const MODIOLUS_DEPTH_CM: f32 = 0.75;
const HEAD_BINS: usize = 4;

/// Share of the eye's width (corner to corner) over which a lid margin's closing fades out
/// towards each corner.
const CANTHAL_TAPER: f32 = 0.15;

/// A margin vertex before its body exists.
struct MarginVertex {
    eye: usize,
    lower: bool,
    vertex: u32,
    pivot: Vec3,
    close_rad: f32,
    travel_cm: f32,
    profile: f32,
}

/// The margin vertices of both eyes (corners excluded: they stay). Each closes by turning about its
/// own axis parallel to x, near the eyeball centre, to the point where the margins meet at its x.
fn lid_margins(pos: &[Vec3], lids: &Option<[crate::EyeLids; 2]>, centres: &[Vec3; 2]) -> Vec<MarginVertex> {
    let Some(lids) = lids else { return Vec::new() };
    let mut out = Vec::new();
    for (e, eye) in lids.iter().enumerate() {
        let c = centres[e];
        // Position of a margin (sorted by x) at `x`, linearly interpolated.
        let at = |margin: &[u32], x: f32| -> Option<Vec3> {
            let ps: Vec<Vec3> = margin.iter().map(|&v| pos[v as usize]).collect();
            let (first, last) = (*ps.first()?, *ps.last()?);
            if x <= first.x {
                return Some(first);
            }
            for w in ps.windows(2) {
                if x <= w[1].x {
                    let t = (x - w[0].x) / (w[1].x - w[0].x).max(1.0e-6);
                    return Some(w[0].lerp(w[1], t));
                }
            }
            Some(last)
        };
        let inner = |v: &Vec<u32>| {
            if v.len() > 2 {
                v[1..v.len() - 1].to_vec()
            } else {
                Vec::new()
            }
        };
        let mut eye_out = Vec::new();
        for (lower, margin, other) in [(false, &eye.upper, &eye.lower), (true, &eye.lower, &eye.upper)] {
            let (Some(&first), Some(&last)) = (margin.first(), margin.last()) else {
                continue;
            };
            let (c0, c1) = (pos[first as usize], pos[last as usize]);
            let width = (c1 - c0).length();
            for v in inner(margin) {
                let p = pos[v as usize];
                // The canthal tendons hold the corners: within `CANTHAL_TAPER` of the eye's width
                // from a corner a margin closes less and less, so it meets the fixed corner
                // smoothly instead of shearing the tiny triangles there.
                let to_corner = (p - c0).length().min((p - c1).length());
                let taper = smoothstep(0.0, CANTHAL_TAPER * width, to_corner);
                let Some(q) = at(other, p.x) else { continue };
                // Where the margins meet: 85 % of the way down from the upper one.
                let meet = if lower { q.lerp(p, 0.85) } else { p.lerp(q, 0.85) };
                let (start, target) = (glam::Vec2::new(p.y, p.z), glam::Vec2::new(meet.y, meet.z));
                let chord = target - start;
                if chord.length() < 1.0e-5 {
                    continue;
                }
                // The pivot in the y-z plane: on the chord's bisector, nearest the eyeball centre.
                let mid = (start + target) * 0.5;
                let dir = glam::Vec2::new(-chord.y, chord.x).normalize();
                let centre = glam::Vec2::new(c.y, c.z);
                let pivot = mid + dir * (centre - mid).dot(dir);
                let (a, b) = (start - pivot, target - pivot);
                let close = taper * (a.x * b.y - a.y * b.x).atan2(a.dot(b));
                eye_out.push(MarginVertex {
                    eye: e,
                    lower,
                    vertex: v,
                    pivot: Vec3::new(c.x, pivot.x, pivot.y),
                    close_rad: close,
                    travel_cm: taper * chord.length(),
                    profile: 0.0,
                });
            }
        }
        for lower in [false, true] {
            let widest = eye_out
                .iter()
                .filter(|m| m.lower == lower)
                .map(|m| m.travel_cm)
                .fold(0.0f32, f32::max);
            for m in eye_out.iter_mut().filter(|m| m.lower == lower) {
                m.profile = if widest > 0.0 { m.travel_cm / widest } else { 0.0 };
            }
        }
        out.extend(eye_out);
    }
    out
}

/// Per skin vertex, the body slot of the margin vertex its lid skin follows and how much: 1 beside
/// the margin, falling smoothly to 0 at `reach` [upper, lower] cm along the skin; (SKULL, 0)
/// outside the lids.
fn lid_attachment(
    pos: &[Vec3],
    ring: &[Vec<u32>],
    margins: &[MarginVertex],
    lid_area: &[bool],
    kinematic: &[bool],
    reach: [f32; 2],
) -> Vec<(usize, f32)> {
    let mut out = vec![(SKULL, 0.0f32); pos.len()];
    for lower in [false, true] {
        let k = lower as usize;
        let sources: Vec<(u32, usize)> = margins
            .iter()
            .enumerate()
            .filter(|(_, m)| m.lower == lower)
            .map(|(i, m)| (m.vertex, FIRST_MARGIN + i))
            .collect();
        let (dist, from) = estimate::geodesic(pos, ring, &sources, reach[k], lid_area);
        for i in 0..pos.len() {
            if kinematic[i] || !lid_area[i] || !dist[i].is_finite() {
                continue;
            }
            // The margin's own reach shrinks towards the corners, where the lids hardly move.
            let profile = margins[from[i] - FIRST_MARGIN].profile;
            let w = (1.0 - smoothstep(0.0, reach[k], dist[i])) * profile.sqrt();
            if w > out[i].1 {
                out[i] = (from[i], w);
            }
        }
    }
    out
}

fn smoothstep(e0: f32, e1: f32, x: f32) -> f32 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// A family of laws over log-spaced stiffness bins: arcs that ask for stiffness `k` get the bin's law.
struct LawBins {
    laws: Vec<LawId>,
    lo: f32,
    hi: f32,
}

impl LawBins {
    fn new(b: &mut NetBuilder, ks: &[f32], bins: usize, law: impl Fn(f32) -> SpringLaw) -> Result<Self, RigError> {
        let (kmin, kmax) = ks
            .iter()
            .filter(|k| **k > 0.0 && k.is_finite())
            .fold((f32::INFINITY, 0.0f32), |(lo, hi), &k| (lo.min(k), hi.max(k)));
        let kmin = if kmin.is_finite() { kmin } else { 1.0 };
        let (lo, hi) = (kmin.max(1.0e-9).ln(), kmax.max(kmin * 1.0001).ln());
        let mut laws = Vec::with_capacity(bins);
        for bin in 0..bins {
            let k = (lo + (hi - lo) * (bin as f32 + 0.5) / bins as f32).exp();
            laws.push(b.add_law(law(k))?);
        }
        Ok(Self { laws, lo, hi })
    }

    fn law(&self, k: f32) -> LawId {
        let n = self.laws.len();
        let t = (k.max(1.0e-9).ln() - self.lo) / (self.hi - self.lo);
        self.laws[((t * n as f32).max(0.0) as usize).min(n - 1)]
    }
}

/// Adds `(a, b, stiffness)` arcs through `bins` log-spaced laws made by `law`; arcs asking for no
/// stiffness are left out.
fn add_binned_arcs(
    b: &mut NetBuilder,
    arcs: &[(u32, u32, f32)],
    bins: usize,
    law: impl Fn(f32) -> SpringLaw,
) -> Result<(), RigError> {
    let ks: Vec<f32> = arcs.iter().map(|a| a.2).collect();
    let family = LawBins::new(b, &ks, bins, law)?;
    for &(p, q, k) in arcs {
        if k > 0.0 {
            b.add_arc(p, q, family.law(k))?;
        }
    }
    Ok(())
}
