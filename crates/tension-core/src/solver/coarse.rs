//! The coarse correction: the smooth error that relaxation sweeps leave, removed directly.
//!
//! A Jacobi sweep evens out the error between neighbouring points within a few sweeps, but an
//! error that changes slowly across the net decays by a factor close to 1 a sweep (the plain
//! iteration's largest eigenvalue, above 0.999 on a scanned head), which Chebyshev acceleration
//! only square-roots. As the second level of an aggregation multigrid does, a correction solves for
//! that error on a coarse net:
//!
//! * the free points are grouped once per net into **aggregates**: a point and its free
//!   neighbours (about 23 points on the ICT head's rig), leftovers joining the aggregate they have
//!   most arcs to;
//! * every arc's **tangent stiffness** at the current state (its spring constant along the arc,
//!   its tension over its length across it, its shape stiffness in every direction; a pulling
//!   fiber's spring constant; a stiff spring along the normal of a bone floor that a point is
//!   pressed onto, so the correction slides it along the bone) is summed into a 3x3 block per pair
//!   of touching aggregates: `P^T K P`, with `P` giving every point its aggregate's translation;
//! * the aggregates' summed residual forces (each point's projected plain move times its spring
//!   sum: the force the sweep would balance) are solved for one translation per aggregate by
//!   block-Jacobi preconditioned conjugate gradients in f64;
//! * the translations, prolonged to the points, are **smoothed** by two damped block-Jacobi steps
//!   on the fine tangent system `K e = r`, so the piecewise-constant field becomes a smooth one
//!   (on the ICT head, unsmoothed corrections left 6E 3.4 % from its equilibrium where the sweeps'
//!   estimate read 1 %, and were refused along the zygomaticus's pull);
//! * the correction is applied with the step length of a **secant** along it (the forces are
//!   gathered once more at the full step): exact for a linear net, shorter where the net stiffens
//!   under the move (an arc near its limit). A correction along which the force does not fall is
//!   not taken.
//!
//! The residual forces are read from the solver's own plain sweep (its move times the spring sum
//! at the tangent's state), so the correction sees the bone floors and the stretch guard as the
//! sweeps do. The sweeps then even out what the correction leaves between points. Everything is
//! computed per point or per aggregate in a fixed order, so the result does not depend on the
//! number of threads, and the reference and parallel backends agree as their sweeps do.
//!
//! Cost: about eleven of the vectorised sweeps on the ICT head's rig (the tangent is evaluated
//! per arc in scalar code), which is why it is off by default (see `DEFAULT_COARSE_EVERY`).

use super::project_floor;
use crate::net::{FloorRecord, NO_FLOOR, SLICE, TensionNet};
use glam::{DMat3, DVec3, Mat3, Vec3};
use rayon::prelude::*;

/// Marks a point that belongs to no aggregate (a bone point).
const NONE: u32 = u32::MAX;
/// Relative residual at which the coarse conjugate gradients stop.
const CG_TOLERANCE: f64 = 1.0e-4;
/// Iteration cap of the coarse conjugate gradients.
const CG_MAX: usize = 400;
/// Stiffness along a bone floor's normal of a point pressed onto it, as a multiple of its spring sum.
const CONTACT_STIFFNESS: f32 = 10.0;
/// The longest step the secant may take along a correction.
pub(crate) const MAX_STEP: f32 = 3.0;
/// Damped block-Jacobi steps that smooth a prolonged correction, and their damping.
const SMOOTHING_STEPS: usize = 2;
const SMOOTHING_DAMPING: f32 = 0.6;

/// The aggregates of a net's free points and the coarse matrix's pattern. Depends on the net only.
#[derive(Debug)]
pub(crate) struct Aggregates {
    /// Aggregate of each point ([`NONE`] for a fixed point).
    of: Vec<u32>,
    /// The points of each aggregate: `members[member_start[a]..member_start[a + 1]]`.
    member_start: Vec<u32>,
    members: Vec<u32>,
    /// Per aggregate, the first entry of its row in `cols` (one more entry than aggregates).
    start: Vec<u32>,
    /// Aggregates touching each aggregate, sorted; its own index is among them.
    cols: Vec<u32>,
}

impl Aggregates {
    /// Groups the free points of `net` into aggregates.
    pub(crate) fn new(net: &TensionNet) -> Self {
        let n = net.point_count();
        let free = |i: usize| net.kinds[i].is_free();
        let mut of = vec![NONE; n];
        let mut count = 0u32;
        // A point whose free neighbours are all unassigned roots an aggregate of them.
        for i in 0..n {
            if !free(i) || of[i] != NONE {
                continue;
            }
            if net.row(i).any(|(j, _, _)| free(j as usize) && of[j as usize] != NONE) {
                continue;
            }
            of[i] = count;
            for (j, _, _) in net.row(i) {
                if free(j as usize) {
                    of[j as usize] = count;
                }
            }
            count += 1;
        }
        // Leftovers join the aggregate they have most arcs to, pass after pass (so chains of
        // leftovers are reached); where none has an assigned free neighbour, one roots its own.
        let mut tally: Vec<(u32, u32)> = Vec::new();
        loop {
            let mut changed = false;
            let mut stranded = None;
            for i in 0..n {
                if !free(i) || of[i] != NONE {
                    continue;
                }
                tally.clear();
                for (j, _, _) in net.row(i) {
                    let a = of[j as usize];
                    if a == NONE || !free(j as usize) {
                        continue;
                    }
                    match tally.iter_mut().find(|t| t.0 == a) {
                        Some(t) => t.1 += 1,
                        None => tally.push((a, 1)),
                    }
                }
                // The most arcs, the lowest index on a tie.
                match tally.iter().max_by_key(|t| (t.1, std::cmp::Reverse(t.0))) {
                    Some(&(a, _)) => {
                        of[i] = a;
                        changed = true;
                    }
                    None => stranded = stranded.or(Some(i)),
                }
            }
            if !changed {
                match stranded {
                    Some(i) => {
                        of[i] = count;
                        count += 1;
                    }
                    None => break,
                }
            }
        }
        let count = count as usize;
        let mut member_start = vec![0u32; count + 1];
        for &a in of.iter().filter(|&&a| a != NONE) {
            member_start[a as usize + 1] += 1;
        }
        for a in 0..count {
            member_start[a + 1] += member_start[a];
        }
        let mut fill = member_start.clone();
        let mut members = vec![0u32; member_start[count] as usize];
        for (i, &a) in of.iter().enumerate() {
            if a != NONE {
                members[fill[a as usize] as usize] = i as u32;
                fill[a as usize] += 1;
            }
        }
        let mut start = Vec::with_capacity(count + 1);
        let mut cols = Vec::new();
        let mut touching = Vec::new();
        for a in 0..count {
            touching.clear();
            touching.push(a as u32);
            for &i in &members[member_start[a] as usize..member_start[a + 1] as usize] {
                touching.extend(
                    net.row(i as usize)
                        .map(|(j, _, _)| of[j as usize])
                        .filter(|&b| b != NONE),
                );
            }
            touching.sort_unstable();
            touching.dedup();
            start.push(cols.len() as u32);
            cols.extend_from_slice(&touching);
        }
        start.push(cols.len() as u32);
        Self {
            of,
            member_start,
            members,
            start,
            cols,
        }
    }

    /// Number of aggregates.
    pub(crate) fn count(&self) -> usize {
        self.start.len() - 1
    }

    fn members(&self, a: usize) -> &[u32] {
        &self.members[self.member_start[a] as usize..self.member_start[a + 1] as usize]
    }

    /// Index in `cols` of the entry `(a, b)`; `b` touches `a` by construction.
    fn entry(&self, a: u32, b: u32) -> usize {
        let (s, e) = (self.start[a as usize] as usize, self.start[a as usize + 1] as usize);
        s + self.cols[s..e].partition_point(|&c| c < b)
    }
}

/// One arc end's tangent stiffness at the current state, `a I + b u u^T`.
#[derive(Debug, Clone, Copy, Default)]
struct ArcBlock {
    u: [f32; 3],
    a: f32,
    b: f32,
}

impl ArcBlock {
    #[inline]
    fn apply(&self, v: Vec3) -> Vec3 {
        let u = Vec3::from_array(self.u);
        v * self.a + u * (self.b * u.dot(v))
    }

    fn matrix(&self) -> Mat3 {
        let u = Vec3::from_array(self.u);
        let bu = u * self.b;
        Mat3::from_cols(bu * u.x, bu * u.y, bu * u.z) + Mat3::from_diagonal(Vec3::splat(self.a))
    }
}

/// The buffers of the coarse correction, reused from one correction to the next.
#[derive(Debug, Default)]
pub(crate) struct Workspace {
    /// Per slot, its arc end's tangent block.
    slots: Vec<ArcBlock>,
    /// Per point, its tangent diagonal block and its inverse.
    diag: Vec<Mat3>,
    diag_inv: Vec<Mat3>,
    /// Per point, the residual force at the state and at the trial step.
    r0: Vec<Vec3>,
    r1: Vec<Vec3>,
    /// Per point, the correction and a second buffer for its smoothing.
    e: Vec<Vec3>,
    e_next: Vec<Vec3>,
    trial: Vec<[f32; 4]>,
    /// Per point, its spring sum at the tangent's state.
    k_sum: Vec<f32>,
    /// The coarse matrix at the tangent's state (a block per entry of the pattern), and its
    /// diagonal blocks' inverses.
    coarse: Vec<DMat3>,
    coarse_inv: Vec<DMat3>,
}

impl Clone for Workspace {
    /// Buffers are scratch: a clone starts without them.
    fn clone(&self) -> Self {
        Self::default()
    }
}

/// What one coarse correction did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Correction {
    /// The step taken along the correction (0: none was taken).
    pub(crate) step: f32,
    /// The largest move of a point the correction made, cm.
    pub(crate) largest_move_cm: f32,
}

impl Correction {
    const NONE: Correction = Correction {
        step: 0.0,
        largest_move_cm: 0.0,
    };
}

/// The state a correction reads.
pub(crate) struct State<'a> {
    pub(crate) net: &'a TensionNet,
    pub(crate) agg: &'a Aggregates,
    pub(crate) ext: &'a [[f32; 4]],
    pub(crate) floors: &'a [FloorRecord],
    /// Run on rayon (the parallel backend) or on the calling thread (the reference).
    pub(crate) pool: Option<Option<&'a rayon::ThreadPool>>,
}

impl State<'_> {
    /// Runs `f` on every slice of [`SLICE`] points with that slice's points and slots.
    fn slices<P: Send, S: Send>(
        &self,
        points: &mut [P],
        slots: &mut [S],
        f: impl Fn(usize, &mut [P], &mut [S]) + Sync + Send,
    ) {
        let base = &self.net.slice_base;
        let mut parts = Vec::with_capacity(base.len());
        let with_slots = !slots.is_empty();
        let (mut p_rest, mut s_rest) = (points, slots);
        for s in 0..base.len() - 1 {
            let np = SLICE.min(p_rest.len());
            let ns = if with_slots {
                (base[s + 1] - base[s]) as usize
            } else {
                0
            };
            let (p, pr) = std::mem::take(&mut p_rest).split_at_mut(np);
            let (q, sr) = std::mem::take(&mut s_rest).split_at_mut(ns);
            p_rest = pr;
            s_rest = sr;
            parts.push((s, p, q));
        }
        match self.pool {
            None => parts.into_iter().for_each(|(s, p, q)| f(s, p, q)),
            Some(pool) => {
                let run = || parts.into_par_iter().for_each(|(s, p, q)| f(s, p, q));
                match pool {
                    Some(pool) => pool.install(run),
                    None => run(),
                }
            }
        }
    }

    /// Every free point's tangent: its arcs' blocks into `slots`, its diagonal block and its
    /// spring sum.
    fn tangents(&self, x: &[[f32; 4]], slots: &mut [ArcBlock], diag: &mut [Mat3], k_sum: &mut [f32]) {
        let mut pts: Vec<(Mat3, f32)> = vec![(Mat3::ZERO, 0.0); diag.len()];
        self.slices(&mut pts, slots, |s, pts, slots| {
            for (k, p) in pts.iter_mut().enumerate() {
                let i = s * SLICE + k;
                if self.agg.of[i] != NONE {
                    *p = self.tangent(x, i, slots, k);
                }
            }
        });
        for (i, (d, k)) in pts.into_iter().enumerate() {
            diag[i] = d;
            k_sum[i] = k;
        }
    }

    /// The diagonal tangent block of free point `i` and its spring sum (as the reference sweep sums it),
    /// writing its arcs' blocks to `slots` (the slots of its slice; `lane` its place there).
    #[inline]
    fn tangent(&self, x: &[[f32; 4]], i: usize, slots: &mut [ArcBlock], lane: usize) -> (Mat3, f32) {
        let net = self.net;
        let ext = self.ext[i];
        let xi = Vec3::from_slice(&x[i]);
        let mut force = Vec3::from_slice(&ext);
        let mut k_sum = ext[3];
        // The diagonal block: `iso I` plus the symmetric sum of `b u u^T`.
        let mut iso = ext[3];
        let mut sym = [0.0f32; 6];
        for (c, (j, rest, law)) in net.row(i).enumerate() {
            let law = &net.laws[law as usize];
            let d = Vec3::from_slice(&x[j as usize]) - xi;
            let len = d.length();
            let arc = law.eval(len, rest);
            let block = if len > 0.0 {
                force += d * (arc.tension / len);
                // Along the arc its spring constant, across it its tension over its length (none
                // in compression: a buckling arc does not push sideways).
                let across = arc.tension.max(0.0) / len;
                let u = d / len;
                ArcBlock {
                    u: u.to_array(),
                    a: law.shape + across,
                    b: arc.stiffness - across,
                }
            } else {
                ArcBlock {
                    u: [0.0; 3],
                    a: law.shape + arc.stiffness,
                    b: 0.0,
                }
            };
            force += d * law.shape;
            k_sum += arc.stiffness + law.shape;
            iso += block.a;
            let [ux, uy, uz] = block.u;
            let bu = [block.b * ux, block.b * uy, block.b * uz];
            sym[0] += bu[0] * ux;
            sym[1] += bu[0] * uy;
            sym[2] += bu[0] * uz;
            sym[3] += bu[1] * uy;
            sym[4] += bu[1] * uz;
            sym[5] += bu[2] * uz;
            slots[c * SLICE + lane] = block;
        }
        let mut diag = Mat3::from_cols(
            Vec3::new(sym[0] + iso, sym[1], sym[2]),
            Vec3::new(sym[1], sym[3] + iso, sym[4]),
            Vec3::new(sym[2], sym[4], sym[5] + iso),
        );
        let floor = &self.floors[i];
        if floor.anchor != NO_FLOOR && k_sum > 0.0 {
            let n = Vec3::from_array(floor.normal);
            if (xi + force / k_sum - Vec3::from_slice(&x[floor.anchor as usize])).dot(n) < 0.0 {
                // Pressed onto the bone: stiff along its normal, so the correction slides it.
                diag += Mat3::from_cols(n * n.x, n * n.y, n * n.z) * (CONTACT_STIFFNESS * k_sum);
            }
        }
        (diag, k_sum)
    }
}

/// Solves the coarse system `blocks e = rhs` by block-Jacobi preconditioned conjugate gradients.
fn solve_coarse(agg: &Aggregates, blocks: &[DMat3], inv: &[DMat3], rhs: &[DVec3]) -> Vec<DVec3> {
    let m = agg.count();
    let apply = |v: &[DVec3], out: &mut [DVec3]| {
        for (a, o) in out.iter_mut().enumerate() {
            let (s, e) = (agg.start[a] as usize, agg.start[a + 1] as usize);
            *o = (s..e).map(|k| blocks[k] * v[agg.cols[k] as usize]).sum();
        }
    };
    let dot = |a: &[DVec3], b: &[DVec3]| a.iter().zip(b).map(|(p, q)| p.dot(*q)).sum::<f64>();
    let mut e = vec![DVec3::ZERO; m];
    let mut r = rhs.to_vec();
    let mut z: Vec<DVec3> = r.iter().zip(inv).map(|(r, m)| *m * *r).collect();
    let mut p = z.clone();
    let mut q = vec![DVec3::ZERO; m];
    let mut rz = dot(&r, &z);
    let stop = dot(rhs, rhs).sqrt() * CG_TOLERANCE;
    for _ in 0..CG_MAX {
        if dot(&r, &r).sqrt() <= stop {
            break;
        }
        apply(&p, &mut q);
        let pq = dot(&p, &q);
        if pq.is_nan() || pq <= 0.0 {
            break;
        }
        let alpha = rz / pq;
        for k in 0..m {
            e[k] += p[k] * alpha;
            r[k] -= q[k] * alpha;
            z[k] = inv[k] * r[k];
        }
        let rz_new = dot(&r, &z);
        let beta = rz_new / rz;
        rz = rz_new;
        for k in 0..m {
            p[k] = z[k] + p[k] * beta;
        }
    }
    e
}

/// A plain sweep: writes to its second argument where one sweep takes the state in its first.
pub(crate) type PlainSweep<'a> = dyn FnMut(&[[f32; 4]], &mut [[f32; 4]]) + 'a;

/// One coarse correction of the free points' positions `x` (each projected onto its bone floor).
/// `plain` writes to its second argument the positions one plain sweep (no acceleration, no
/// damping) takes its first to, as the solver's own sweep does: the residual forces are those
/// moves times the points' spring sums.
pub(crate) fn correct(st: &State, ws: &mut Workspace, x: &mut [[f32; 4]], plain: &mut PlainSweep<'_>) -> Correction {
    let (net, agg) = (st.net, st.agg);
    let n = net.point_count();
    if agg.count() == 0 {
        return Correction::NONE;
    }
    for v in [&mut ws.r0, &mut ws.r1, &mut ws.e, &mut ws.e_next] {
        v.resize(n, Vec3::ZERO);
    }
    ws.trial.resize(n, [0.0; 4]);
    tangent(st, ws, x);
    let residual = |x: &[[f32; 4]], out: &mut [[f32; 4]], r: &mut [Vec3], k_sum: &[f32], plain: &mut PlainSweep<'_>| {
        plain(x, out);
        for i in 0..x.len() {
            r[i] = if agg.of[i] == NONE {
                Vec3::ZERO
            } else {
                (Vec3::from_slice(&out[i]) - Vec3::from_slice(&x[i])) * k_sum[i]
            };
        }
    };
    residual(x, &mut ws.trial, &mut ws.r0, &ws.k_sum, plain);
    if ws.r0.iter().any(|r| !r.is_finite()) {
        return Correction::NONE;
    }
    let mut rhs = vec![DVec3::ZERO; agg.count()];
    for (a, r) in rhs.iter_mut().enumerate() {
        *r = agg.members(a).iter().map(|&i| ws.r0[i as usize].as_dvec3()).sum();
    }
    let coarse = solve_coarse(agg, &ws.coarse, &ws.coarse_inv, &rhs);
    if coarse.iter().any(|v| !v.is_finite()) {
        return Correction::NONE;
    }

    // Prolong and smooth: e <- e + w D^-1 (r - K e), a few times.
    for (i, e) in ws.e.iter_mut().enumerate() {
        let a = agg.of[i];
        *e = if a == NONE {
            Vec3::ZERO
        } else {
            coarse[a as usize].as_vec3()
        };
    }
    for _ in 0..SMOOTHING_STEPS {
        let (e, slots, diag, diag_inv, r0) = (&ws.e, &ws.slots, &ws.diag, &ws.diag_inv, &ws.r0);
        st.slices(&mut ws.e_next, &mut [] as &mut [u8], |s, out, _| {
            for (k, o) in out.iter_mut().enumerate() {
                let i = s * SLICE + k;
                if agg.of[i] == NONE {
                    *o = Vec3::ZERO;
                    continue;
                }
                let mut ke = diag[i] * e[i];
                for (c, (j, _, _)) in net.row(i).enumerate() {
                    if agg.of[j as usize] != NONE {
                        ke -= slots[net.slot(i, c)].apply(e[j as usize]);
                    }
                }
                *o = e[i] + diag_inv[i] * (r0[i] - ke) * SMOOTHING_DAMPING;
            }
        });
        std::mem::swap(&mut ws.e, &mut ws.e_next);
    }
    if ws.e.iter().any(|v| !v.is_finite()) {
        return Correction::NONE;
    }

    // The secant along the correction: the force along it falls from `along0` to `along1`
    // over the full step, so its zero is at along0 / (along0 - along1).
    let moved = |x: &[[f32; 4]], e: &[Vec3], step: f32, out: &mut [[f32; 4]]| {
        for (i, (xi, o)) in x.iter().zip(out.iter_mut()).enumerate() {
            *o = if agg.of[i] == NONE {
                *xi
            } else {
                let p = project_floor(Vec3::from_slice(xi) + e[i] * step, &st.floors[i], x);
                [p.x, p.y, p.z, 0.0]
            };
        }
    };
    let mut at = vec![[0.0f32; 4]; n];
    moved(x, &ws.e, 1.0, &mut at);
    residual(&at, &mut ws.trial, &mut ws.r1, &ws.k_sum, plain);
    let along = |r: &[Vec3]| -> f64 { ws.e.iter().zip(r).map(|(e, r)| f64::from(e.dot(*r))).sum() };
    let (along0, along1) = (along(&ws.r0), along(&ws.r1));
    let slope = along0 - along1;
    if !(along0 > 0.0 && slope > 0.0) {
        return Correction::NONE;
    }
    let step = (along0 / slope).min(f64::from(MAX_STEP)) as f32;
    if step != 1.0 {
        moved(x, &ws.e, step, &mut at);
    }
    let mut largest = 0.0f32;
    for (xi, yi) in x.iter().zip(&at) {
        largest = largest.max((Vec3::from_slice(yi) - Vec3::from_slice(xi)).length());
    }
    if !largest.is_finite() {
        return Correction::NONE;
    }
    x.copy_from_slice(&at);
    Correction {
        step,
        largest_move_cm: largest,
    }
}

/// Computes the tangent at `x`: every arc end's block, every point's diagonal block and spring
/// sum, and the coarse matrix `P^T K P` with its diagonal blocks' inverses.
fn tangent(st: &State, ws: &mut Workspace, x: &[[f32; 4]]) {
    let (net, agg) = (st.net, st.agg);
    let n = net.point_count();
    ws.slots.resize(net.neighbours.len(), ArcBlock::default());
    ws.diag.resize(n, Mat3::ZERO);
    ws.k_sum.resize(n, 0.0);
    st.tangents(x, &mut ws.slots, &mut ws.diag, &mut ws.k_sum);
    let row = |a: usize| -> Vec<DMat3> {
        let (s, e) = (agg.start[a] as usize, agg.start[a + 1] as usize);
        let mut blocks = vec![Mat3::ZERO; e - s];
        let own = agg.entry(a as u32, a as u32) - s;
        for &i in agg.members(a) {
            let i = i as usize;
            blocks[own] += ws.diag[i];
            for (c, (j, _, _)) in net.row(i).enumerate() {
                let b = agg.of[j as usize];
                if b != NONE {
                    blocks[agg.entry(a as u32, b) - s] -= ws.slots[net.slot(i, c)].matrix();
                }
            }
        }
        blocks.iter().map(Mat3::as_dmat3).collect()
    };
    let rows: Vec<Vec<DMat3>> = match st.pool {
        None => (0..agg.count()).map(row).collect(),
        Some(pool) => {
            let run = || (0..agg.count()).into_par_iter().map(row).collect();
            match pool {
                Some(p) => p.install(run),
                None => run(),
            }
        }
    };
    ws.coarse.clear();
    ws.coarse.extend(rows.into_iter().flatten());
    ws.coarse_inv.clear();
    ws.coarse_inv.extend((0..agg.count()).map(|a| {
        let d = ws.coarse[agg.entry(a as u32, a as u32)];
        if d.determinant().abs() > f64::MIN_POSITIVE {
            d.inverse()
        } else {
            DMat3::ZERO
        }
    }));
    ws.diag_inv.clear();
    ws.diag_inv.extend(ws.diag.iter().map(|d| {
        if d.determinant().abs() > f32::MIN_POSITIVE {
            d.inverse()
        } else {
            Mat3::ZERO
        }
    }));
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::synthetic;

    #[test]
    fn aggregates_cover_every_free_point_once_and_only_free_points() {
        let net = synthetic::sheet(&synthetic::SheetSpec::new(40, 30)).expect("sheet").net;
        let agg = Aggregates::new(&net);
        let mut seen = vec![0u32; net.point_count()];
        for a in 0..agg.count() {
            assert!(!agg.members(a).is_empty(), "aggregate {a} is empty");
            for &i in agg.members(a) {
                seen[i as usize] += 1;
                assert_eq!(agg.of[i as usize], a as u32);
            }
        }
        for (i, k) in net.kinds.iter().enumerate() {
            assert_eq!(seen[i], u32::from(k.is_free()), "point {i}");
        }
        // A point and its neighbours: far fewer aggregates than points, far more than one.
        let free = net.kinds.iter().filter(|k| k.is_free()).count();
        assert!(
            agg.count() * 4 < free && agg.count() > 10,
            "{} aggregates of {free} points",
            agg.count()
        );
    }
}
