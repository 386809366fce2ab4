//! The tension net: skin, muscle and bone points joined by arcs, stored as per-point rows so a sweep is a gather.
//!
//! Rows are stored as sliced CSR (SELL-16): the rows of each 16 consecutive points are padded to the
//! longest of them and stored column by column. A scalar loop reads one row at a time; a SIMD loop or a
//! GPU workgroup reads 16 rows in lock-step with unit-stride loads. Both paths read this one layout.
//!
//! Build one with [`NetBuilder`]; the finished [`TensionNet`] is immutable topology and rest state.
//! The changing state (positions, activations, hinge angles) lives in the [`crate::Solver`].

use crate::error::NetError;
use crate::muscle::{Muscle, MuscleKind};
use crate::rigid::{Hinge, RigidBody};
use crate::spring::SpringLaw;
use bytemuck::{Pod, Zeroable};
use glam::Vec3;

/// What a point of the net is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum PointKind {
    /// A point of the skin surface: free, pulled by arcs.
    Skin = 0,
    /// A muscle point between skin and bone: free, pulled by its fiber and arcs.
    Muscle = 1,
    /// A point of the rigid bone layer: fixed, or moved by a rigid body.
    Bone = 2,
}

impl PointKind {
    /// Whether the solver moves points of this kind.
    pub fn is_free(self) -> bool {
        !matches!(self, PointKind::Bone)
    }
}

/// Index of a spring law in its net.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct LawId(pub u32);

/// The bone-floor constraint of one point: it may not pass below the plane through its anchor bone point
/// with the given outward normal. The normal turns with the anchor's rigid body.
///
/// This record is shared by the CPU and GPU paths (`anchor == NO_FLOOR` means unconstrained).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct FloorRecord {
    /// Outward unit normal of the bone surface under the point.
    pub normal: [f32; 3],
    /// The bone point the plane passes through, or [`NO_FLOOR`].
    pub anchor: u32,
}

/// Marks a point without a bone floor.
pub const NO_FLOOR: u32 = u32::MAX;

/// Marks a point carried by no rigid body.
pub(crate) const NO_BODY: u32 = u32::MAX;

/// Builds a [`TensionNet`] point by point and arc by arc, validating as it goes.
#[derive(Debug, Clone)]
pub struct NetBuilder {
    positions: Vec<Vec3>,
    kinds: Vec<PointKind>,
    laws: Vec<SpringLaw>,
    arcs: Vec<(u32, u32, u32, f32)>,
    floors: Vec<(u32, u32, Vec3)>,
    bodies: Vec<RigidBody>,
    muscles: Vec<(Muscle, u32)>,
    toned: Vec<TonedLaw>,
}

/// A spring law whose stiffness follows a muscle's activation (see [`NetBuilder::tone_law`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TonedLaw {
    /// The law.
    pub law: u32,
    /// The muscle whose activation sets it.
    pub muscle: u32,
    /// The law at full activation.
    pub active: SpringLaw,
    /// The share of the active stiffness it keeps when the muscle is relaxed, in (0, 1].
    pub relaxed_share: f32,
}

impl TonedLaw {
    /// The law at `activation` (in [0, 1]): the stiffness `k (r + (1 - r) a)`, the rest unchanged.
    pub fn at(&self, activation: f32) -> SpringLaw {
        let r = self.relaxed_share;
        SpringLaw {
            stiffness: self.active.stiffness * (r + (1.0 - r) * activation.clamp(0.0, 1.0)),
            ..self.active
        }
    }
}

impl Default for NetBuilder {
    fn default() -> Self {
        Self {
            positions: Vec::new(),
            kinds: Vec::new(),
            laws: vec![NULL_LAW],
            arcs: Vec::new(),
            floors: Vec::new(),
            bodies: Vec::new(),
            muscles: Vec::new(),
            toned: Vec::new(),
        }
    }
}

/// Points per slice of the sliced-CSR layout: the rows of 16 consecutive points are stored
/// column by column, so lane `l` of column `c` is the `c`-th arc of point `16 g + l`.
pub const SLICE: usize = 16;

/// The law of padding slots: no stiffness and a limit so far away it never guards a move.
pub(crate) const NULL_LAW: SpringLaw = SpringLaw {
    stiffness: 0.0,
    limit_stretch: 1.0e30,
    compression: 1.0,
    shape: 0.0,
};

impl NetBuilder {
    /// An empty builder. Law 0 is reserved: the null law of the padding slots (no stiffness).
    pub fn new() -> Self {
        Self {
            laws: vec![NULL_LAW],
            ..Self::default()
        }
    }

    /// Adds a point at `position` (cm) and returns its index.
    pub fn add_point(&mut self, position: Vec3, kind: PointKind) -> Result<u32, NetError> {
        if !position.is_finite() {
            let value = [position.x, position.y, position.z]
                .into_iter()
                .find(|v| !v.is_finite())
                .unwrap_or(f32::NAN);
            return Err(NetError::NotFinite {
                what: "position of point",
                index: self.positions.len(),
                value,
            });
        }
        self.positions.push(position);
        self.kinds.push(kind);
        Ok((self.positions.len() - 1) as u32)
    }

    /// Number of points added so far.
    pub fn point_count(&self) -> usize {
        self.positions.len()
    }

    /// Position of a point added earlier.
    pub fn position(&self, point: u32) -> Option<Vec3> {
        self.positions.get(point as usize).copied()
    }

    /// Adds a spring law and returns its id.
    pub fn add_law(&mut self, law: SpringLaw) -> Result<LawId, NetError> {
        law.validate(self.laws.len())?;
        self.laws.push(law);
        Ok(LawId((self.laws.len() - 1) as u32))
    }

    /// Makes law `law`'s stiffness follow muscle `muscle`'s activation: an active muscle is stiff, a
    /// relaxed one soft. At activation `a` the law's stiffness is `k (r + (1 - r) a)` with `k` its
    /// stiffness as added and `r = relaxed_share` (in (0, 1]); the solver sets it whenever the
    /// activation changes, so a relaxed muscle's heads do not tie the skin they reach into one piece.
    /// The law must have no shape stiffness and belong to no other muscle; the net starts relaxed.
    pub fn tone_law(&mut self, law: LawId, muscle: u32, relaxed_share: f32) -> Result<(), NetError> {
        let bad = |why: String| NetError::InvalidTone {
            law: law.0 as usize,
            why,
        };
        let active = *self
            .laws
            .get(law.0 as usize)
            .filter(|_| law.0 != 0)
            .ok_or_else(|| bad(format!("no such law (the net has {})", self.laws.len())))?;
        if muscle as usize >= self.muscles.len() {
            return Err(NetError::UnknownId {
                what: "muscle",
                index: muscle as usize,
                count: self.muscles.len(),
            });
        }
        if !(relaxed_share > 0.0 && relaxed_share <= 1.0) {
            return Err(bad(format!("relaxed share must be in (0, 1], got {relaxed_share}")));
        }
        if active.shape != 0.0 {
            return Err(bad("a law with a shape stiffness cannot follow an activation".into()));
        }
        if let Some(t) = self.toned.iter().find(|t| t.law == law.0) {
            return Err(bad(format!("already follows muscle {}", t.muscle)));
        }
        let toned = TonedLaw {
            law: law.0,
            muscle,
            active,
            relaxed_share,
        };
        self.laws[law.0 as usize] = toned.at(0.0);
        self.toned.push(toned);
        Ok(())
    }

    /// A law added earlier.
    pub fn law(&self, law: LawId) -> Option<SpringLaw> {
        self.laws.get(law.0 as usize).copied()
    }

    fn check_point(&self, what: &'static str, index: u32) -> Result<(), NetError> {
        if (index as usize) < self.positions.len() {
            Ok(())
        } else {
            Err(NetError::PointOutOfRange {
                what,
                index,
                count: self.positions.len(),
            })
        }
    }

    /// Joins `a` and `b` by an arc at rest at their current distance, with spring law `law`.
    pub fn add_arc(&mut self, a: u32, b: u32, law: LawId) -> Result<(), NetError> {
        self.check_point("arc", a)?;
        self.check_point("arc", b)?;
        let rest = (self.positions[a as usize] - self.positions[b as usize]).length();
        self.add_arc_with_rest(a, b, law, rest)
    }

    /// Joins `a` and `b` by an arc with an explicit rest length (cm): shorter than the distance
    /// pre-stretches the arc.
    pub fn add_arc_with_rest(&mut self, a: u32, b: u32, law: LawId, rest_len_cm: f32) -> Result<(), NetError> {
        let index = self.arcs.len();
        self.check_point("arc", a)?;
        self.check_point("arc", b)?;
        if law.0 == 0 || law.0 as usize >= self.laws.len() {
            return Err(NetError::UnknownId {
                what: "spring law",
                index: law.0 as usize,
                count: self.laws.len(),
            });
        }
        if a == b {
            return Err(NetError::DegenerateArc {
                index,
                a,
                b,
                why: "both ends are the same point",
            });
        }
        if !(rest_len_cm.is_finite() && rest_len_cm > 0.0) {
            return Err(NetError::DegenerateArc {
                index,
                a,
                b,
                why: "rest length must be positive and finite",
            });
        }
        if (self.positions[a as usize] - self.positions[b as usize]).length() <= 0.0 {
            return Err(NetError::DegenerateArc {
                index,
                a,
                b,
                why: "the ends coincide",
            });
        }
        self.arcs.push((a, b, law.0, rest_len_cm));
        Ok(())
    }

    /// Number of arcs added so far.
    pub fn arc_count(&self) -> usize {
        self.arcs.len()
    }

    /// Gives free point `point` a bone floor: it may not pass below the plane through bone point
    /// `anchor` with outward normal `normal`.
    pub fn set_floor(&mut self, point: u32, anchor: u32, normal: Vec3) -> Result<(), NetError> {
        self.check_point("bone floor", point)?;
        self.check_point("bone floor anchor", anchor)?;
        if !self.kinds[point as usize].is_free() {
            return Err(NetError::InvalidPoint {
                index: point,
                why: "a bone point cannot have a bone floor",
            });
        }
        if self.kinds[anchor as usize] != PointKind::Bone {
            return Err(NetError::InvalidPoint {
                index: anchor,
                why: "a bone floor must be anchored on a bone point",
            });
        }
        let n = normal.normalize_or_zero();
        if n == Vec3::ZERO || !n.is_finite() {
            return Err(NetError::InvalidPoint {
                index: point,
                why: "bone floor normal must be finite and non-zero",
            });
        }
        self.floors.push((point, anchor, n));
        Ok(())
    }

    /// Adds a rigid body (a hinge) carrying the given bone points; returns its index.
    pub fn add_rigid_body(&mut self, name: &str, hinge: Hinge, points: Vec<u32>) -> Result<u32, NetError> {
        for &p in &points {
            self.check_point("rigid body", p)?;
            if self.kinds[p as usize] != PointKind::Bone {
                return Err(NetError::InvalidPoint {
                    index: p,
                    why: "a rigid body carries bone points only",
                });
            }
            if self.bodies.iter().any(|b| b.points.contains(&p)) {
                return Err(NetError::InvalidPoint {
                    index: p,
                    why: "a bone point belongs to one rigid body at most",
                });
            }
        }
        let axis = hinge.axis.normalize_or_zero();
        if axis == Vec3::ZERO || !hinge.pivot.is_finite() || !hinge.angle_rad.is_finite() || !axis.is_finite() {
            return Err(NetError::InvalidPoint {
                index: points.first().copied().unwrap_or(0),
                why: "hinge pivot, axis and angle must be finite and the axis non-zero",
            });
        }
        let mut points = points;
        points.sort_unstable();
        self.bodies.push(RigidBody {
            name: name.to_string(),
            hinge: Hinge { axis, ..hinge },
            points,
        });
        Ok((self.bodies.len() - 1) as u32)
    }

    /// Adds a muscle; each fiber's heads are joined to its muscle point by arcs of law `head_law`.
    /// Returns the muscle's index.
    pub fn add_muscle(&mut self, muscle: Muscle, head_law: LawId) -> Result<u32, NetError> {
        let laws: Vec<Vec<LawId>> = muscle.fibers.iter().map(|f| vec![head_law; f.heads.len()]).collect();
        self.add_muscle_with_head_laws(muscle, &laws)
    }

    /// Adds a muscle whose heads are joined by arcs of their own laws: `head_laws[f][h]` joins head `h`
    /// of fiber `f` to its muscle point, so an insertion can fall off smoothly towards its edge.
    /// Returns the muscle's index.
    pub fn add_muscle_with_head_laws(&mut self, muscle: Muscle, head_laws: &[Vec<LawId>]) -> Result<u32, NetError> {
        let index = self.muscles.len();
        let head_law = head_laws.first().and_then(|l| l.first()).copied().unwrap_or(LawId(0));
        let bad = |why: String| NetError::InvalidMuscle {
            muscle: index,
            name: muscle.name.clone(),
            why,
        };
        if !(muscle.max_force.is_finite() && muscle.max_force >= 0.0) {
            return Err(bad(format!(
                "max force must be finite and non-negative, got {}",
                muscle.max_force
            )));
        }
        if muscle.fibers.is_empty() {
            return Err(bad("a muscle needs at least one fiber".into()));
        }
        if let MuscleKind::Sphincter { normal } = muscle.kind
            && !(normal.is_finite() && normal.length() > 0.0)
        {
            return Err(bad("sphincter plane normal must be finite and non-zero".into()));
        }
        for (f, fiber) in muscle.fibers.iter().enumerate() {
            if !(fiber.weight.is_finite() && (0.0..=1.0).contains(&fiber.weight)) {
                return Err(bad(format!(
                    "fiber {f}: weight must be in [0, 1], got {}",
                    fiber.weight
                )));
            }
            self.check_point("fiber muscle point", fiber.muscle_point)?;
            self.check_point("fiber anchor", fiber.anchor)?;
            if self.kinds[fiber.muscle_point as usize] != PointKind::Muscle {
                return Err(bad(format!(
                    "fiber {f}: point {} is not a muscle point",
                    fiber.muscle_point
                )));
            }
            let taken = self
                .muscles
                .iter()
                .flat_map(|(m, _)| &m.fibers)
                .chain(&muscle.fibers[..f])
                .any(|g| g.muscle_point == fiber.muscle_point);
            if taken {
                return Err(bad(format!(
                    "fiber {f}: muscle point {} already serves another fiber",
                    fiber.muscle_point
                )));
            }
            for &h in &fiber.heads {
                self.check_point("fiber head", h)?;
            }
        }
        for (f, fiber) in muscle.fibers.iter().enumerate() {
            let laws = head_laws
                .get(f)
                .filter(|l| l.len() == fiber.heads.len())
                .ok_or_else(|| {
                    bad(format!(
                        "fiber {f}: {} heads but {} head laws",
                        fiber.heads.len(),
                        head_laws.get(f).map_or(0, Vec::len)
                    ))
                })?;
            for (&h, &law) in fiber.heads.iter().zip(laws) {
                self.add_arc(fiber.muscle_point, h, law)?;
            }
        }
        let mut muscle = muscle;
        if let MuscleKind::Sphincter { normal } = &mut muscle.kind {
            *normal = normal.normalize();
        }
        self.muscles.push((muscle, head_law.0));
        Ok(index as u32)
    }

    /// Finishes the net: sorts each point's arcs into its row (both directions), laid out as sliced CSR.
    pub fn build(self) -> Result<TensionNet, NetError> {
        let n = self.positions.len();
        let mut rows: Vec<Vec<(u32, f32, u32)>> = vec![Vec::new(); n];
        for &(a, b, l, r) in &self.arcs {
            rows[a as usize].push((b, r, l));
            rows[b as usize].push((a, r, l));
        }
        // Rows sorted by neighbour make the gather order, and so the sum, independent of arc insertion order.
        for row in &mut rows {
            row.sort_by(|x, y| x.0.cmp(&y.0).then(x.1.total_cmp(&y.1)));
        }
        let degree: Vec<u32> = rows.iter().map(|r| r.len() as u32).collect();
        let groups = n.div_ceil(SLICE);
        let mut slice_base = Vec::with_capacity(groups + 1);
        let mut total = 0u32;
        for g in 0..groups {
            slice_base.push(total);
            let width = degree[g * SLICE..((g + 1) * SLICE).min(n)]
                .iter()
                .copied()
                .max()
                .unwrap_or(0);
            total += width * SLICE as u32;
        }
        slice_base.push(total);
        let mut neighbours = vec![0u32; total as usize];
        let mut rest_len = vec![1.0f32; total as usize];
        let mut law = vec![0u32; total as usize];
        for g in 0..groups {
            let width = (slice_base[g + 1] - slice_base[g]) as usize / SLICE;
            for lane in 0..SLICE {
                let i = g * SLICE + lane;
                for c in 0..width {
                    let s = slice_base[g] as usize + c * SLICE + lane;
                    match rows.get(i).and_then(|r| r.get(c)) {
                        Some(&(nb, r, l)) => {
                            neighbours[s] = nb;
                            rest_len[s] = r;
                            law[s] = l;
                        }
                        // Padding: a null arc to the point itself (to point 0 past the last point).
                        None => neighbours[s] = if i < n { i as u32 } else { 0 },
                    }
                }
            }
        }
        let mut floors = vec![
            FloorRecord {
                normal: [0.0; 3],
                anchor: NO_FLOOR
            };
            n
        ];
        for &(p, a, nrm) in &self.floors {
            floors[p as usize] = FloorRecord {
                normal: nrm.to_array(),
                anchor: a,
            };
        }
        let mut body_of_point = vec![NO_BODY; n];
        for (b, body) in self.bodies.iter().enumerate() {
            for &p in &body.points {
                body_of_point[p as usize] = b as u32;
            }
        }
        let mean_rest_len = if self.arcs.is_empty() {
            1.0
        } else {
            (self.arcs.iter().map(|a| a.3 as f64).sum::<f64>() / self.arcs.len() as f64) as f32
        };
        // The shape arcs' rest offsets, summed per point in row order: sum_j s (X_i - X_j).
        let preload = if self.laws.iter().any(|l| l.shape > 0.0) {
            rows.iter()
                .enumerate()
                .map(|(i, row)| {
                    let xi = self.positions[i];
                    let mut f = Vec3::ZERO;
                    for &(j, _, l) in row {
                        let s = self.laws[l as usize].shape;
                        if s > 0.0 {
                            f += (xi - self.positions[j as usize]) * s;
                        }
                    }
                    [f.x, f.y, f.z, 0.0]
                })
                .collect()
        } else {
            Vec::new()
        };
        let mut fiber_taper = Vec::new();
        for (m, _) in &self.muscles {
            fiber_taper.push(
                m.fibers
                    .iter()
                    .map(|f| {
                        0.1 * (self.positions[f.anchor as usize] - self.positions[f.muscle_point as usize])
                            .length()
                            .max(1.0e-3)
                    })
                    .collect(),
            );
        }
        Ok(TensionNet {
            rest_positions: self.positions,
            kinds: self.kinds,
            degree,
            slice_base,
            neighbours,
            rest_len,
            law,
            laws: self.laws,
            floors,
            bodies: self.bodies,
            body_of_point,
            muscles: self.muscles.into_iter().map(|(m, _)| m).collect(),
            fiber_taper,
            mean_rest_len,
            arc_count: self.arcs.len(),
            preload,
            toned: self.toned,
        })
    }
}

/// A built tension net: topology, rest state and constraints. Cheap to read, immutable.
#[derive(Debug, Clone)]
pub struct TensionNet {
    pub(crate) rest_positions: Vec<Vec3>,
    pub(crate) kinds: Vec<PointKind>,
    pub(crate) degree: Vec<u32>,
    pub(crate) slice_base: Vec<u32>,
    pub(crate) neighbours: Vec<u32>,
    pub(crate) rest_len: Vec<f32>,
    pub(crate) law: Vec<u32>,
    pub(crate) laws: Vec<SpringLaw>,
    pub(crate) floors: Vec<FloorRecord>,
    pub(crate) bodies: Vec<RigidBody>,
    pub(crate) body_of_point: Vec<u32>,
    pub(crate) muscles: Vec<Muscle>,
    pub(crate) fiber_taper: Vec<Vec<f32>>,
    pub(crate) mean_rest_len: f32,
    pub(crate) arc_count: usize,
    /// Per point, the shape arcs' rest force `sum_j s (X_i - X_j)` (empty when no law has a shape stiffness).
    pub(crate) preload: Vec<[f32; 4]>,
    /// Laws whose stiffness follows a muscle's activation ([`NetBuilder::tone_law`]).
    pub(crate) toned: Vec<TonedLaw>,
}

impl TensionNet {
    /// Number of points.
    pub fn point_count(&self) -> usize {
        self.rest_positions.len()
    }
    /// Number of arcs (each stored twice in the CSR rows, once per end).
    pub fn arc_count(&self) -> usize {
        self.arc_count
    }
    /// Rest positions, cm.
    pub fn rest_positions(&self) -> &[Vec3] {
        &self.rest_positions
    }
    /// Kind of each point.
    pub fn kinds(&self) -> &[PointKind] {
        &self.kinds
    }
    /// Number of arcs of each point (its row length).
    pub fn degree(&self) -> &[u32] {
        &self.degree
    }
    /// First slot of each slice of [`SLICE`] points; one more entry than slices (the total).
    pub fn slice_base(&self) -> &[u32] {
        &self.slice_base
    }
    /// Slot of the `c`-th arc of point `i` (for `c < degree[i]`).
    #[inline]
    pub fn slot(&self, i: usize, c: usize) -> usize {
        self.slice_base[i / SLICE] as usize + c * SLICE + i % SLICE
    }
    /// The row of point `i`: `(neighbour, rest length cm, law index)` for each of its arcs.
    pub fn row(&self, i: usize) -> impl Iterator<Item = (u32, f32, u32)> + '_ {
        (0..self.degree[i] as usize).map(move |c| {
            let s = self.slot(i, c);
            (self.neighbours[s], self.rest_len[s], self.law[s])
        })
    }
    /// Neighbour of each slot (padding slots point at their own point).
    pub fn neighbours(&self) -> &[u32] {
        &self.neighbours
    }
    /// Rest length (cm) of each slot's arc.
    pub fn slot_rest_len(&self) -> &[f32] {
        &self.rest_len
    }
    /// Spring-law index of each slot's arc (0, the null law, on padding).
    pub fn slot_law(&self) -> &[u32] {
        &self.law
    }
    /// The spring laws; law 0 is the null law (no force, padding slots).
    pub fn laws(&self) -> &[SpringLaw] {
        &self.laws
    }
    /// Bone floor of each point at rest.
    pub fn floors(&self) -> &[FloorRecord] {
        &self.floors
    }
    /// The rigid bodies at rest.
    pub fn bodies(&self) -> &[RigidBody] {
        &self.bodies
    }
    /// The laws whose stiffness follows a muscle's activation ([`NetBuilder::tone_law`]), with their
    /// stiffness at full activation; [`TensionNet::laws`] holds them relaxed.
    pub fn toned_laws(&self) -> &[TonedLaw] {
        &self.toned
    }
    /// The muscles.
    pub fn muscles(&self) -> &[Muscle] {
        &self.muscles
    }
    /// Mean rest length of the arcs, cm: the scale that convergence tolerances are relative to.
    pub fn mean_rest_len(&self) -> f32 {
        self.mean_rest_len
    }
    /// Each arc once, as `(a, b)` with `a < b`, in row order (for drawing the arc-lines view).
    pub fn arcs(&self) -> impl Iterator<Item = (u32, u32)> + '_ {
        (0..self.point_count()).flat_map(move |i| {
            self.row(i)
                .filter(move |r| (i as u32) < r.0)
                .map(move |r| (i as u32, r.0))
        })
    }
    /// The constant force of each point's shape arcs, `sum_j s (X_i - X_j)` over its arcs with a
    /// shape stiffness `s` ([`SpringLaw::with_shape`]): it balances their pull `s (x_j - x_i)` at
    /// rest, so the pair acts on displacements only. Empty when no law has a shape stiffness. The
    /// solvers add it to the external force of every point.
    pub fn preload(&self) -> &[[f32; 4]] {
        &self.preload
    }
    /// Bytes held by this net's arrays (topology, rest state, constraints).
    pub fn memory_bytes(&self) -> usize {
        use std::mem::size_of;
        self.rest_positions.len() * size_of::<Vec3>()
            + self.kinds.len()
            + self.degree.len() * 4
            + self.slice_base.len() * 4
            + self.neighbours.len() * 4
            + self.rest_len.len() * 4
            + self.law.len() * 4
            + self.floors.len() * size_of::<FloorRecord>()
            + self.preload.len() * 16
            + self.body_of_point.len() * 4
            + self.bodies.iter().map(|b| b.points.len() * 4).sum::<usize>()
            + self
                .muscles
                .iter()
                .map(|m| m.fibers.iter().map(|f| 8 + f.heads.len() * 4).sum::<usize>())
                .sum::<usize>()
    }
}
