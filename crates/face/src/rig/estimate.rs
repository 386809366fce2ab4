//! Rig hints for heads that do not bring their own: soft-tissue depth, jaw weights, the jaw hinge,
//! eyelid margins and eyeball centres, estimated from the mesh and its 68 landmarks.
//!
//! Tissue depths are interpolated between forensic soft-tissue sites (shared/reference/anatomy.md
//! section 3, mostly Rhine 1983 via Taylor 2001), placed relative to the landmarks.

use crate::{EyeLids, JawHinge, Landmarks68, Mesh};
use glam::Vec3;

/// Biocular width L36-L45 over the 9.6 cm average: the head's scale factor.
pub fn head_scale(lm: &[Vec3; 68]) -> f32 {
    ((lm[36] - lm[45]).length() / 9.6).max(1.0e-3)
}

fn mean(lm: &[Vec3; 68], ids: &[usize]) -> Vec3 {
    ids.iter().map(|&i| lm[i]).sum::<Vec3>() / ids.len() as f32
}

/// Soft-tissue sites: `(position, depth in cm)` for one head, both sides.
pub fn tissue_sites(lm: &[Vec3; 68]) -> Vec<(Vec3, f32)> {
    let s = head_scale(lm);
    let up = Vec3::Y * s;
    let mut sites = vec![
        (mean(lm, &[21, 22]), 0.45),            // glabella
        (mean(lm, &[21, 22]) + up * 1.5, 0.45), // supraglabella
        (lm[27], 0.65),                         // nasion
        (mean(lm, &[28, 29]), 0.28),            // rhinion
        (lm[30], 0.35),                         // nose tip (cartilage, thin)
        (lm[33], 1.2),                          // subnasale region (capped: columella is not bone-backed)
        ((lm[33] + lm[51]) * 0.5, 1.05),        // mid-philtrum
        (lm[51], 1.15),                         // upper lip
        (lm[57], 1.25),                         // lower lip
        ((lm[57] + lm[8]) * 0.5, 1.05),         // chin-lip fold
        (lm[8] + up * 1.0, 1.2),                // pogonion
        (lm[8], 0.75),                          // menton
    ];
    for side in [0usize, 1] {
        let m = |i: usize| if side == 0 { i } else { Landmarks68::mirror(i) };
        let out = if side == 0 { -Vec3::X } else { Vec3::X } * s;
        sites.extend([
            (lm[m(19)] + up * 3.0, 0.42),                 // frontal eminence
            (lm[m(19)] + up * 0.5, 0.75),                 // supraorbital
            (mean(lm, &[m(40), m(41)]) - up * 0.9, 0.62), // infraorbital rim
            (lm[m(36)] + out * 1.0, 1.05),                // lateral orbit
            (lm[m(41)] - up * 2.5, 1.25),                 // inferior malar
            (lm[m(1)], 0.72),                             // zygomatic arch
            ((lm[m(2)] + lm[m(3)]) * 0.5, 1.75),          // mid-masseter
            (lm[m(4)], 1.15),                             // gonion
            (mean(lm, &[m(37), m(38)]), 0.3),             // upper lid over the eyeball
            (mean(lm, &[m(40), m(41)]), 0.3),             // lower lid
        ]);
    }
    sites
}

/// Soft-tissue depth per vertex, cm: Gaussian-weighted mean of the sites, tending to 0.55 cm (scalp)
/// far from all of them.
pub fn estimate_tissue_depth(positions: &[Vec3], lm: &[Vec3; 68]) -> Vec<f32> {
    let sites = tissue_sites(lm);
    let sigma = 1.4 * head_scale(lm);
    let inv = 1.0 / (2.0 * sigma * sigma);
    positions
        .iter()
        .map(|p| {
            let (mut wsum, mut dsum) = (0.02f32, 0.02 * 0.55);
            for (q, d) in &sites {
                let w = (-(*p - *q).length_squared() * inv).exp();
                wsum += w;
                dsum += w * d;
            }
            dsum / wsum
        })
        .collect()
}

fn smoothstep(e0: f32, e1: f32, x: f32) -> f32 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// The jaw line's height under `x`, from the landmarks 0-16.
fn jaw_line_y(lm: &[Vec3; 68], x: f32) -> f32 {
    let pts: Vec<Vec3> = (0..17).map(|i| lm[i]).collect();
    if x <= pts[0].x {
        return pts[0].y;
    }
    for w in pts.windows(2) {
        if x <= w[1].x {
            let t = (x - w[0].x) / (w[1].x - w[0].x).max(1.0e-6);
            return w[0].y + (w[1].y - w[0].y) * t;
        }
    }
    pts[16].y
}

/// Where the skin under the jaw line hangs from the mandible: for a point below the jaw line (more
/// than the weights' 0.2 cm margin, scaled), the point it follows, between its own place (at the
/// line) and the nearest point of the lower jaw contour (landmarks 2-14, the mandible's border in 3D),
/// reached 1.5 cm (scaled) below the line; `None` above it.
///
/// The submental and upper-neck skin is not on the bone: it hangs from the border through the
/// platysma and the investing fascia, so as the jaw opens it follows the border's motion (down and
/// back with the chin), not the motion that a point of the rigid mandible at its own place would
/// have (below the centre of rotation that is backwards, into the throat).
pub fn jaw_border_anchor(lm: &[Vec3; 68], p: Vec3) -> Option<Vec3> {
    let s = head_scale(lm);
    let below = jaw_line_y(lm, p.x) - 0.2 * s - p.y;
    if below <= 0.0 {
        return None;
    }
    let border = (2..14)
        .map(|i| {
            let (a, b) = (lm[i], lm[i + 1]);
            let ab = b - a;
            let t = ((p - a).dot(ab) / ab.length_squared().max(1.0e-12)).clamp(0.0, 1.0);
            a + ab * t
        })
        .min_by(|a, b| (*a - p).length_squared().total_cmp(&(*b - p).length_squared()))?;
    Some(p + (border - p) * smoothstep(0.0, BORDER_BLEND_CM * s, below))
}

/// How far below the jaw line the skin's motion has turned from the mandible's own (at its place)
/// to that of the border it hangs from, cm at the reference scale.
const BORDER_BLEND_CM: f32 = 1.5;

/// How much each vertex follows the jaw: 1 on the chin and lower lip, 0 above the mouth and on the neck.
///
/// Where the mesh has a mouth opening, the weight near it follows the skin's own distance to the
/// upper and the lower lip line (so an upper lip that rolls below the mouth line stays with the
/// skull, and the corners blend); elsewhere it follows the height above the mouth line. Towards the
/// neck it falls off smoothly below the jaw line.
pub fn estimate_jaw_weights(positions: &[Vec3], lm: &[Vec3; 68], hinge: &JawHinge) -> Vec<f32> {
    jaw_weights_with_mouth(positions, lm, hinge, None)
}

/// [`estimate_jaw_weights`] using the mesh's mouth opening where it has one.
pub fn estimate_jaw_weights_on_mesh(mesh: &Mesh, lm: &[Vec3; 68], hinge: &JawHinge) -> Vec<f32> {
    let lips = mouth_distances(mesh, lm);
    jaw_weights_with_mouth(&mesh.positions, lm, hinge, lips.as_ref())
}

fn jaw_weights_with_mouth(
    positions: &[Vec3],
    lm: &[Vec3; 68],
    hinge: &JawHinge,
    lips: Option<&(Vec<f32>, Vec<f32>)>,
) -> Vec<f32> {
    let s = head_scale(lm);
    let mouth_y = (lm[62].y + lm[66].y) * 0.5;
    let front_z = hinge.centre().z - 0.5 * s;
    let half_mouth = 0.5 * (lm[54].x - lm[48].x).abs();
    positions
        .iter()
        .enumerate()
        .map(|(i, p)| {
            // Between the corners the lips part along the mouth line, so the jaw's edge is sharp there;
            // beyond the corners the cheek blends over a wide band (3 cm: the scan jawOpen stretches
            // the whole cheek between the mouth line and the jaw line; a 0.6 cm band creased it).
            let beyond = smoothstep(0.8 * half_mouth, 1.4 * half_mouth, p.x.abs());
            let band = 0.06 * s + (3.0 - 0.06) * s * beyond;
            let mut below_mouth = smoothstep(0.0, band, mouth_y - p.y);
            if let Some((up, lo)) = lips {
                let (du, dl) = (up[i], lo[i]);
                if du.is_finite() && dl.is_finite() {
                    // Regularised so the corners, where both distances vanish, blend smoothly.
                    let eps = 0.4 * s;
                    let t = (du + eps) / (du + dl + 2.0 * eps);
                    let near = 1.0 - smoothstep(1.0 * s, 2.5 * s, du.min(dl));
                    below_mouth = near * smoothstep(0.15, 0.85, t) + (1.0 - near) * below_mouth;
                }
            }
            // The jaw line itself is on the mandible's border; the skin under it is bound to the
            // mandible less and less into the neck (the platysma and the submental fat stretch).
            let under_jawline = (jaw_line_y(lm, p.x) - 0.2 * s - p.y).max(0.0) / (NECK_FALLOFF_CM * s);
            let neck = 1.0 / (1.0 + under_jawline * under_jawline);
            // Beside the mouth the skin lies over the masseter and the buccal fat, which hang between
            // the mandible and the cheekbone: the farther out towards the ear, the less of its tissue
            // the mandible carries.
            let out = (p.x.abs() - 0.7 * half_mouth).max(0.0) / (1.1 * half_mouth);
            let lateral = 1.0 / (1.0 + out * out);
            let in_front = smoothstep(front_z - 0.5 * s, front_z + 1.0 * s, p.z);
            below_mouth * neck * lateral * in_front
        })
        .collect()
}

/// Distances along the skin from the upper and from the lower lip line of the mouth opening (the
/// boundary loop nearest the inner-lip landmarks, split at the corners), within 3 cm (scaled).
/// `None` where the mesh has no mouth opening.
fn mouth_distances(mesh: &Mesh, lm: &[Vec3; 68]) -> Option<(Vec<f32>, Vec<f32>)> {
    let s = head_scale(lm);
    let pos = &mesh.positions;
    let centre = mean(lm, &[60, 61, 62, 63, 64, 65, 66, 67]);
    let mouth = mesh
        .boundary_loops()
        .into_iter()
        .filter(|l| l.len() >= 6 && l.iter().all(|&v| (v as usize) < pos.len()))
        .map(|l| {
            let c = l.iter().map(|&v| pos[v as usize]).sum::<Vec3>() / l.len() as f32;
            ((c - centre).length(), l)
        })
        .filter(|(d, _)| *d < 1.0 * s)
        .min_by(|a, b| a.0.total_cmp(&b.0))?
        .1;
    let nearest = |target: Vec3| {
        (0..mouth.len()).min_by(|&a, &b| {
            (pos[mouth[a] as usize] - target)
                .length()
                .total_cmp(&(pos[mouth[b] as usize] - target).length())
        })
    };
    let (ia, ib) = (nearest(lm[60])?, nearest(lm[64])?);
    if ia == ib {
        return None;
    }
    let m = mouth.len();
    let walk = |from: usize, to: usize| {
        let mut v = vec![mouth[from]];
        let mut k = from;
        while k != to {
            k = (k + 1) % m;
            v.push(mouth[k]);
        }
        v
    };
    let (a, b) = (walk(ia, ib), walk(ib, ia));
    let avg_y = |v: &[u32]| v.iter().map(|&i| pos[i as usize].y).sum::<f32>() / v.len() as f32;
    let (upper, lower) = if avg_y(&a) > avg_y(&b) { (a, b) } else { (b, a) };
    // Corners belong to neither side.
    let strip = |v: Vec<u32>| v[1..v.len() - 1].to_vec();
    let (upper, lower) = (strip(upper), strip(lower));
    if upper.is_empty() || lower.is_empty() {
        return None;
    }
    let mut adj: Vec<Vec<u32>> = vec![Vec::new(); pos.len()];
    for e in mesh.edges() {
        if (e[0] as usize) < pos.len() && (e[1] as usize) < pos.len() {
            adj[e[0] as usize].push(e[1]);
            adj[e[1] as usize].push(e[0]);
        }
    }
    let limit = 3.0 * s;
    let all = vec![true; pos.len()];
    let tagged = |v: &[u32]| v.iter().map(|&i| (i, 0)).collect::<Vec<_>>();
    Some((
        geodesic(pos, &adj, &tagged(&upper), limit, &all).0,
        geodesic(pos, &adj, &tagged(&lower), limit, &all).0,
    ))
}

/// Distance along the skin's edges from the nearest of `sources` (vertex, tag), and that source's
/// tag, up to `limit` (infinite beyond), walking only through vertices where `inside` holds.
pub(crate) fn geodesic(
    pos: &[Vec3],
    ring: &[Vec<u32>],
    sources: &[(u32, usize)],
    limit: f32,
    inside: &[bool],
) -> (Vec<f32>, Vec<usize>) {
    use std::cmp::Reverse;
    use std::collections::BinaryHeap;
    let mut dist = vec![f32::INFINITY; pos.len()];
    let mut from = vec![0usize; pos.len()];
    let mut heap = BinaryHeap::new();
    for &(s, tag) in sources {
        if (s as usize) < pos.len() {
            dist[s as usize] = 0.0;
            from[s as usize] = tag;
            heap.push(Reverse((0u32, s)));
        }
    }
    while let Some(Reverse((dk, v))) = heap.pop() {
        let d = f32::from_bits(dk);
        if d > dist[v as usize] {
            continue;
        }
        for &w in &ring[v as usize] {
            let nd = d + (pos[v as usize] - pos[w as usize]).length();
            if nd < dist[w as usize] && nd <= limit && inside[w as usize] {
                dist[w as usize] = nd;
                from[w as usize] = from[v as usize];
                heap.push(Reverse((nd.to_bits(), w)));
            }
        }
    }
    (dist, from)
}

/// The jaw hinge after anatomy.md section 4: 1 cm behind and 1.75 cm medial of L0/L16, at the height
/// of the Frankfort horizontal (the condyle sits just below the tragion, which is level with the
/// orbitale, the orbit's lowest rim, about 1.5 cm below the outer eye corners). Where the landmarks put
/// L0/L16 level with the eyes (a scan's contour at the ear), that is a centimetre and a half lower than
/// L0/L16; the hinge never rises above them.
pub fn estimate_jaw_hinge(lm: &[Vec3; 68]) -> JawHinge {
    let s = head_scale(lm);
    let frankfort = 0.5 * (lm[36].y + lm[45].y) - FRANKFORT_BELOW_CANTHI_CM * s;
    let at = |p: Vec3, medial: f32| Vec3::new(p.x + medial * s, p.y.min(frankfort), p.z - 1.0 * s);
    JawHinge {
        right: at(lm[0], 1.75),
        left: at(lm[16], -1.75),
    }
}

/// Distance under the jaw line at which the neck skin is bound to the mandible at half weight, cm.
const NECK_FALLOFF_CM: f32 = 1.0;

/// How far the Frankfort horizontal (tragion to orbitale) lies below the outer eye corners, cm.
const FRANKFORT_BELOW_CANTHI_CM: f32 = 1.5;

/// Eyeball centres, [right, left]: 1.2 cm (scaled) behind the middle of each eye's landmarks.
pub fn estimate_eye_centres(lm: &[Vec3; 68]) -> [Vec3; 2] {
    let s = head_scale(lm);
    let c = |ids: &[usize]| mean(lm, ids) - Vec3::Z * 1.1 * s;
    [c(&[36, 37, 38, 39, 40, 41]), c(&[42, 43, 44, 45, 46, 47])]
}

/// Lid margins from the mesh's eye openings: the boundary loop nearest each eye's landmarks, split at
/// the corners into the part above and below the corner line. `None` where the mesh has no opening.
pub fn find_lids(mesh: &Mesh, lm: &[Vec3; 68]) -> Option<[EyeLids; 2]> {
    let loops = mesh.boundary_loops();
    let s = head_scale(lm);
    let mut out = Vec::new();
    for (outer, inner, ids) in [
        (36usize, 39usize, [36, 37, 38, 39, 40, 41]),
        (45, 42, [42, 43, 44, 45, 46, 47]),
    ] {
        let centre = mean(lm, &ids);
        let best = loops
            .iter()
            .filter(|l| l.len() >= 6)
            .map(|l| {
                let c = l.iter().map(|&v| mesh.positions[v as usize]).sum::<Vec3>() / l.len() as f32;
                ((c - centre).length(), l)
            })
            .filter(|(d, _)| *d < 1.0 * s)
            .min_by(|a, b| a.0.total_cmp(&b.0))?
            .1;
        let nearest = |target: Vec3| {
            best.iter().enumerate().min_by(|a, b| {
                (mesh.positions[*a.1 as usize] - target)
                    .length()
                    .total_cmp(&(mesh.positions[*b.1 as usize] - target).length())
            })
        };
        let (ia, _) = nearest(lm[outer])?;
        let (ib, _) = nearest(lm[inner])?;
        let n = best.len();
        let walk = |from: usize, to: usize| {
            let mut v = vec![best[from]];
            let mut k = from;
            while k != to {
                k = (k + 1) % n;
                v.push(best[k]);
            }
            v
        };
        let (a, b) = (walk(ia, ib), walk(ib, ia));
        let avg_y = |v: &Vec<u32>| v.iter().map(|&i| mesh.positions[i as usize].y).sum::<f32>() / v.len() as f32;
        let (mut upper, mut lower) = if avg_y(&a) > avg_y(&b) { (a, b) } else { (b, a) };
        upper.sort_by(|p, q| mesh.positions[*p as usize].x.total_cmp(&mesh.positions[*q as usize].x));
        lower.sort_by(|p, q| mesh.positions[*p as usize].x.total_cmp(&mesh.positions[*q as usize].x));
        out.push(EyeLids { upper, lower });
    }
    let left = out.pop()?;
    let right = out.pop()?;
    Some([right, left])
}

/// Shortest path along mesh edges from vertex `a` to vertex `b` (both included), or `None` if they
/// are not connected.
pub fn edge_path(mesh: &Mesh, a: u32, b: u32) -> Option<Vec<u32>> {
    use std::cmp::Reverse;
    use std::collections::BinaryHeap;
    let n = mesh.positions.len();
    let mut adj: Vec<Vec<u32>> = vec![Vec::new(); n];
    for e in mesh.edges() {
        adj[e[0] as usize].push(e[1]);
        adj[e[1] as usize].push(e[0]);
    }
    let mut dist = vec![f32::INFINITY; n];
    let mut prev = vec![u32::MAX; n];
    let mut heap = BinaryHeap::new();
    dist[a as usize] = 0.0;
    heap.push(Reverse((0u64, a)));
    while let Some(Reverse((dk, v))) = heap.pop() {
        let d = f32::from_bits(dk as u32);
        if v == b {
            break;
        }
        if d > dist[v as usize] {
            continue;
        }
        for &w in &adj[v as usize] {
            let nd = d + (mesh.positions[v as usize] - mesh.positions[w as usize]).length();
            if nd < dist[w as usize] {
                dist[w as usize] = nd;
                prev[w as usize] = v;
                heap.push(Reverse((nd.to_bits() as u64, w)));
            }
        }
    }
    if !dist[b as usize].is_finite() {
        return None;
    }
    let mut path = vec![b];
    let mut v = b;
    while v != a {
        v = prev[v as usize];
        path.push(v);
    }
    path.reverse();
    Some(path)
}

/// Lid margins through the eye landmarks: the upper margin along the mesh from the outer corner
/// through L37, L38 to the inner corner, the lower one back through L40, L41 (mirrored for the left
/// eye). Each is sorted by x and includes both corners.
pub fn lids_through_landmarks(mesh: &Mesh, lm: &Landmarks68) -> Option<[EyeLids; 2]> {
    let chain = |ids: &[usize]| -> Option<Vec<u32>> {
        let mut out: Vec<u32> = Vec::new();
        for w in ids.windows(2) {
            let seg = edge_path(mesh, lm.0[w[0]], lm.0[w[1]])?;
            for v in seg {
                if out.last() != Some(&v) && !out.contains(&v) {
                    out.push(v);
                }
            }
        }
        out.sort_by(|p, q| mesh.positions[*p as usize].x.total_cmp(&mesh.positions[*q as usize].x));
        Some(out)
    };
    let right = EyeLids {
        upper: chain(&[36, 37, 38, 39])?,
        lower: chain(&[39, 40, 41, 36])?,
    };
    let left = EyeLids {
        upper: chain(&[42, 43, 44, 45])?,
        lower: chain(&[45, 46, 47, 42])?,
    };
    Some([right, left])
}
