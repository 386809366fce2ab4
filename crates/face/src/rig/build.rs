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

/// Material and rig parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigConfig {
    /// Skin arcs along the mesh edges.
    pub skin: SpringLaw,
    /// Bending arcs across each interior edge (between the two opposite vertices).
    pub bending: SpringLaw,
    /// Eyelid skin: soft and extensible, since the open lid's skin is folded in the crease.
    pub lid_skin: SpringLaw,
    /// Arcs joining a muscle point to its heads.
    pub muscle_head: SpringLaw,
    /// Tissue stiffness per unit area over depth (force / cm, per cm^2 / cm).
    pub tissue_modulus: f32,
    /// Limit stretch of tissue arcs.
    pub tissue_limit_stretch: f32,
    /// Scales every muscle's `max_force`.
    pub force_scale: f32,
}

impl Default for RigConfig {
    fn default() -> Self {
        Self {
            skin: SpringLaw::new(1.0, 1.6, 0.35),
            bending: SpringLaw::new(0.3, 1.6, 1.0),
            lid_skin: SpringLaw::new(0.25, 2.5, 0.1),
            muscle_head: SpringLaw::new(2.0, 1.5, 0.3),
            tissue_modulus: 3.0,
            tissue_limit_stretch: 4.0,
            force_scale: 8.0,
        }
    }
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
    /// Rigid bodies of the [upper, lower] lid margin of the [right, left] eye.
    pub lid_bodies: [[Option<u32>; 2]; 2],
    /// Radius from the eyeball centre to the lid margin, per eye, cm.
    pub lid_radius: [f32; 2],
    /// Upper-lid angle that closes each eye (meets the lower margin), radians.
    pub lid_close_rad: [f32; 2],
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
    let lm = input
        .landmarks
        .positions(pos)
        .ok_or(RigError::Landmarks("a landmark vertex is out of range".into()))?;
    let scale = estimate::head_scale(&lm);
    let layout_scale = (lm[layout.scale.from] - lm[layout.scale.to]).length() / layout.scale.reference_cm;
    let mut nrm = vec![Vec3::ZERO; n];
    compute_normals(pos, &mesh.triangles, &mut nrm);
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
    let jaw_w: Vec<f32> = match input.jaw_weights {
        Some(w) if w.len() == n => w.to_vec(),
        Some(w) => {
            return Err(RigError::Hint(format!(
                "jaw weights have {} entries for {n} vertices",
                w.len()
            )));
        }
        None => estimate::estimate_jaw_weights(pos, &lm, &hinge),
    };
    let lids = match input.lids {
        Some(l) => Some(l.clone()),
        None => estimate::lids_through_landmarks(mesh, input.landmarks),
    };
    let eye_centres = input.eye_centres.unwrap_or_else(|| estimate::estimate_eye_centres(&lm));

    // Kinematic lid margins: skin vertices carried by hinges. Corners stay fixed.
    let mut kinematic = vec![false; n];
    let mut lid_area = vec![false; n];
    if let Some(l) = &lids {
        for (e, eye) in l.iter().enumerate() {
            for v in eye.upper.iter().chain(&eye.lower) {
                kinematic[*v as usize] = true;
            }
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

    let mut b = NetBuilder::new();
    let skin_law = b.add_law(cfg.skin)?;
    let bend_law = b.add_law(cfg.bending)?;
    let lid_law = b.add_law(cfg.lid_skin)?;
    let head_law = b.add_law(cfg.muscle_head)?;
    // Tissue stiffness varies with area and depth: quantised into 8 log-spaced laws.
    let mut area = vec![0.0f32; n];
    for t in &mesh.triangles {
        let [a, bb, c] = t.map(|i| pos[i as usize]);
        let ar = (bb - a).cross(c - a).length() / 6.0;
        for &i in t {
            area[i as usize] += ar;
        }
    }
    let k_t: Vec<f32> = (0..n).map(|i| cfg.tissue_modulus * area[i] / depth[i]).collect();
    let (kmin, kmax) = k_t
        .iter()
        .filter(|k| **k > 0.0)
        .fold((f32::INFINITY, 0.0f32), |(lo, hi), &k| (lo.min(k), hi.max(k)));
    const BINS: usize = 8;
    let (lkmin, lkmax) = (kmin.max(1.0e-9).ln(), kmax.max(kmin.max(1.0e-9) * 1.0001).ln());
    let mut tissue_laws: Vec<LawId> = Vec::new();
    for bin in 0..BINS {
        let k = (lkmin + (lkmax - lkmin) * (bin as f32 + 0.5) / BINS as f32).exp();
        tissue_laws.push(b.add_law(SpringLaw::new(k, cfg.tissue_limit_stretch, 0.5))?);
    }
    let bin_of = |k: f32| (((k.max(1.0e-9).ln() - lkmin) / (lkmax - lkmin) * BINS as f32) as usize).min(BINS - 1);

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
        let law = if lid_area[a as usize] || lid_area[c as usize] {
            lid_law
        } else {
            skin_law
        };
        b.add_arc(a, c, law)?;
        if let [o1, o2] = opp[..]
            && o1 != o2
            && !both_fixed(o1, o2)
            && pos[o1 as usize] != pos[o2 as usize]
        {
            b.add_arc(o1, o2, bend_law)?;
        }
    }
    // Tissue: straight down to the bone point under the vertex, and slanted to its neighbours' bone points.
    let mut ring: Vec<Vec<u32>> = vec![Vec::new(); n];
    for &(a, c) in edge_opp.keys() {
        ring[a as usize].push(c);
        ring[c as usize].push(a);
    }
    for i in 0..n {
        if kinematic[i] {
            continue;
        }
        let law = tissue_laws[bin_of(k_t[i])];
        let (iu, bi) = (i as u32, bone_start + i as u32);
        if !lid_area[i] {
            b.add_arc(iu, bi, law)?;
            for &j in &ring[i] {
                // Slanted arcs only within one bone body: across the jaw's edge they would tear when it opens.
                let same_body = (jaw_w[i] > 0.5) == (jaw_w[j as usize] > 0.5);
                if same_body && (pos[i] - (pos[j as usize] - nrm[j as usize] * depth[j as usize])).length() > 0.0 {
                    b.add_arc(iu, bone_start + j, law)?;
                }
            }
        }
        b.set_floor(iu, bi, nrm[i])?;
    }

    // The jaw: bone points of vertices that follow it.
    let mut jaw_points: Vec<u32> = (0..n)
        .filter(|&i| jaw_w[i] > 0.5)
        .map(|i| bone_start + i as u32)
        .collect();

    // Muscles.
    let eligible: Vec<bool> = (0..n).map(|i| !kinematic[i]).collect();
    // Per muscle and side: its kind, its fibers and their summed peak force.
    type Group = (Option<MuscleKind>, Vec<Fiber>, f32);
    let mut groups: BTreeMap<(Muscle, Side), Group> = BTreeMap::new();
    let mut fibers_out = Vec::new();
    for entry in &layout.muscles {
        let sides: &[Side] = if entry.midline {
            &[Side::Right]
        } else {
            &[Side::Right, Side::Left]
        };
        for &side in sides {
            let mirror = side == Side::Left;
            let fibers = build_entry(
                &mut b,
                entry,
                mirror,
                &lm,
                layout_scale,
                pos,
                &nrm,
                &depth,
                &jaw_w,
                &eligible,
                bone_start,
                &mut jaw_points,
            )?;
            let kind = match entry.kind {
                LayoutKind::Linear => MuscleKind::Linear,
                LayoutKind::Sphincter => MuscleKind::Sphincter {
                    normal: Vec3::from_array(entry.normal.unwrap_or([0.0, 0.0, 1.0])),
                },
            };
            let g = groups.entry((entry.muscle, side)).or_insert((None, Vec::new(), 0.0));
            if g.0
                .is_some_and(|k| std::mem::discriminant(&k) != std::mem::discriminant(&kind))
            {
                return Err(RigError::Hint(format!(
                    "{}: entries mix linear and sphincter fibers",
                    entry.muscle.name()
                )));
            }
            g.0 = Some(kind);
            let per_fiber = entry.max_force * cfg.force_scale / entry.fibers as f32;
            // Fibers of one muscle share its peak force per fiber: keep the entry's total by weighting count.
            g.2 += per_fiber * fibers.len() as f32;
            g.1.extend(fibers);
        }
    }
    let mut muscles = BTreeMap::new();
    for ((m, side), (kind, fibers, total)) in groups {
        let count = fibers.len().max(1) as f32;
        for f in &fibers {
            fibers_out.push((f.muscle_point, f.anchor, 0));
        }
        let name = if m.is_midline() {
            m.name().to_string()
        } else {
            format!("{}.{}", m.name(), if side == Side::Left { "left" } else { "right" })
        };
        let id = b.add_muscle(
            tension_core::Muscle {
                name,
                kind: kind.unwrap_or(MuscleKind::Linear),
                max_force: total / count,
                fibers,
            },
            head_law,
        )?;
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
                pivot: hinge.centre(),
                axis: hinge.axis(),
                angle_rad: 0.0,
            },
            jaw_points,
        )?)
    };

    let mut lid_bodies = [[None; 2]; 2];
    let mut lid_radius = [1.2 * scale; 2];
    let mut lid_close = [0.0f32; 2];
    if let Some(l) = &lids {
        for (e, eye) in l.iter().enumerate() {
            let c = eye_centres[e];
            let angle_of = |v: u32| {
                let d = pos[v as usize] - c;
                d.y.atan2(d.z)
            };
            let inner = |v: &Vec<u32>| {
                if v.len() > 2 {
                    v[1..v.len() - 1].to_vec()
                } else {
                    Vec::new()
                }
            };
            let (up, lo) = (inner(&eye.upper), inner(&eye.lower));
            if up.is_empty() || lo.is_empty() {
                continue;
            }
            let mid = |v: &Vec<u32>| v[v.len() / 2];
            lid_close[e] = (angle_of(mid(&up)) - angle_of(mid(&lo))).max(0.0);
            lid_radius[e] = (pos[mid(&up) as usize] - c).length().max(0.3 * scale);
            let hinge = Hinge {
                pivot: c,
                axis: Vec3::X,
                angle_rad: 0.0,
            };
            lid_bodies[e][0] =
                Some(b.add_rigid_body(if e == 0 { "upper_lid.right" } else { "upper_lid.left" }, hinge, up)?);
            lid_bodies[e][1] =
                Some(b.add_rigid_body(if e == 0 { "lower_lid.right" } else { "lower_lid.left" }, hinge, lo)?);
        }
    }
    let net = b.build()?;
    Ok((
        net,
        RigMap {
            bone_start,
            muscles,
            jaw_body,
            lid_bodies,
            lid_radius,
            lid_close_rad: lid_close,
            scale,
            fibers: fibers_out,
            jaw_max_rad: layout.jaw.max_open_deg.to_radians(),
            lid_raise_cm: layout.lids.raise_cm * layout_scale,
            lid_tighten_cm: layout.lids.tighten_cm * layout_scale,
        },
    ))
}

/// Pushes `p` down onto the bone if it lies above the bone under its surface vertex; returns the point
/// and whether that vertex follows the jaw.
fn onto_bone(
    p: Vec3,
    pos: &[Vec3],
    nrm: &[Vec3],
    depth: &[f32],
    jaw_w: &[f32],
    eligible: &[bool],
) -> Option<(Vec3, bool)> {
    let u = surface_vertex(pos, nrm, eligible, p)? as usize;
    let bone = pos[u] - nrm[u] * depth[u];
    let above = (p - bone).dot(nrm[u]);
    Some((if above > 0.0 { p - nrm[u] * above } else { p }, jaw_w[u] > 0.5))
}

#[allow(clippy::too_many_arguments)]
fn build_entry(
    b: &mut NetBuilder,
    e: &MuscleEntry,
    mirror: bool,
    lm: &[Vec3; 68],
    s: f32,
    pos: &[Vec3],
    nrm: &[Vec3],
    depth: &[f32],
    jaw_w: &[f32],
    eligible: &[bool],
    bone_start: u32,
    jaw_points: &mut Vec<u32>,
) -> Result<Vec<Fiber>, RigError> {
    let no_surface = || RigError::Hint(format!("{}: no front-facing skin under the muscle", e.muscle.name()));
    let radius = e.head_radius_cm * s;
    let mut fibers = Vec::new();
    let mut add_fiber = |b: &mut NetBuilder, skin_at: Vec3, anchor: u32| -> Result<(), RigError> {
        let v = surface_vertex(pos, nrm, eligible, skin_at).ok_or_else(no_surface)? as usize;
        let mut heads: Vec<u32> = (0..pos.len())
            .filter(|&i| eligible[i] && (pos[i] - pos[v]).length() <= radius)
            .map(|i| i as u32)
            .collect();
        if heads.is_empty() {
            heads.push(v as u32);
        }
        let mp = b.add_point(pos[v] - nrm[v] * (0.4 * depth[v]), PointKind::Muscle)?;
        b.set_floor(mp, bone_start + v as u32, nrm[v])?;
        fibers.push(Fiber {
            muscle_point: mp,
            anchor,
            heads,
        });
        Ok(())
    };
    match e.kind {
        LayoutKind::Linear => {
            let (Some(o), Some(ins)) = (&e.origin, &e.insertion) else {
                return Err(no_surface());
            };
            let origin = anchor_point(lm, o, mirror, s);
            let insertion = anchor_point(lm, ins, mirror, s);
            let v = surface_vertex(pos, nrm, eligible, insertion).ok_or_else(no_surface)? as usize;
            let pull = (origin - pos[v]).normalize_or(Vec3::Y);
            let across = pull.cross(nrm[v]).normalize_or(Vec3::X);
            let nf = e.fibers as usize;
            for f in 0..nf {
                let t = if nf > 1 { f as f32 / (nf - 1) as f32 - 0.5 } else { 0.0 };
                let shift = across * (t * e.spread_cm * s);
                let (o_pt, on_jaw) =
                    onto_bone(origin + shift, pos, nrm, depth, jaw_w, eligible).ok_or_else(no_surface)?;
                let anchor = b.add_point(o_pt, PointKind::Bone)?;
                if on_jaw {
                    jaw_points.push(anchor);
                }
                add_fiber(b, insertion + shift, anchor)?;
            }
        }
        LayoutKind::Sphincter => {
            let Some(c) = &e.centre else { return Err(no_surface()) };
            let centre = anchor_point(lm, c, mirror, s);
            let [ax, ay] = e.semi_axes_cm.unwrap_or([1.0, 1.0]);
            let (c_pt, _) = onto_bone(centre, pos, nrm, depth, jaw_w, eligible).ok_or_else(no_surface)?;
            let anchor = b.add_point(c_pt, PointKind::Bone)?;
            for k in 0..e.fibers {
                let a = k as f32 / e.fibers as f32 * std::f32::consts::TAU;
                let ring = centre + Vec3::new(a.cos() * ax * s, a.sin() * ay * s, 0.0);
                add_fiber(b, ring, anchor)?;
            }
        }
    }
    Ok(fibers)
}
