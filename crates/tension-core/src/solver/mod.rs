//! The force-reflection solver: state, inputs (activations, forces, hinge angles, glides) and the sweep loop.
//!
//! [`Solver`] owns a [`TensionNet`] and its changing state. [`Solver::solve`] repeats relaxation
//! sweeps from the last state (a warm start) until the largest residual move falls below a tolerance
//! relative to the mean arc length, or an iteration cap is hit (reported as not converged). One phase
//! per file: [`schedule`] (the Chebyshev weights and the stop rules, which every path drives),
//! [`forces`] (the external forces, assembled once), [`reference`] (the readable reference sweep),
//! [`parallel`] (threads; portable and AVX-512 loops over the same layout), [`wave`] (the paper's
//! one-pass reflection wave) and `gpu` (feature `gpu`: the same sweep in WGSL compute shaders,
//! chosen by [`Backend::Gpu`]).

mod coarse;
mod forces;
pub(crate) mod gpu;
mod parallel;
mod reference;
mod schedule;
mod wave;

use crate::error::{GpuError, NetError, SolveError};
use crate::net::{FloorRecord, NO_BODY, NO_FLOOR, TensionNet};
use crate::rigid::Glide;
use glam::Vec3;
use schedule::{Observed, Schedule, Step};

/// Which implementation runs the relaxation sweep.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Backend {
    /// The readable single-threaded reference path.
    #[default]
    Reference,
    /// Multithreaded (rayon) sweep over 16-point slices, vectorised where the CPU allows.
    Parallel,
    /// WGSL compute shaders via wgpu (`GpuSolver`, feature `gpu`): the same sweep, within a stated
    /// tolerance of the reference. Without an adapter (or the feature) a solve is a [`GpuError`].
    Gpu,
}

/// Which backend a user asked for; [`BackendChoice::resolve`] turns it into a [`Backend`] by the
/// one adapter policy of `tension-gpu` (shared with the renderer and the `animate` binary).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum BackendChoice {
    /// The GPU on a hardware adapter; else the parallel CPU sweep, with a notice saying why (no
    /// adapter, or only a software one: the CPU sweep outruns a software rasteriser's compute).
    #[default]
    Auto,
    /// The parallel CPU sweep.
    Cpu,
    /// The GPU on whatever adapter there is, software included; none is an error.
    Gpu,
}

impl BackendChoice {
    /// The backend to use, plus a one-line notice when `Auto` settles for the CPU.
    pub fn resolve(self) -> Result<(Backend, Option<String>), GpuError> {
        if self == BackendChoice::Cpu {
            return Ok((Backend::Parallel, None));
        }
        #[cfg(feature = "gpu")]
        let probe = gpu::probe();
        #[cfg(not(feature = "gpu"))]
        let probe: Result<NoInfo, GpuError> = Err(GpuError::NotBuilt);
        match (self, probe) {
            (BackendChoice::Gpu, probe) => probe.map(|_| (Backend::Gpu, None)),
            #[cfg(feature = "gpu")]
            (_, Ok(info)) if tension_gpu::is_software(&info) => Ok((
                Backend::Parallel,
                Some(format!(
                    "using the CPU solver: the only GPU adapter is a software one ({})",
                    tension_gpu::describe(&info)
                )),
            )),
            (_, Ok(_)) => Ok((Backend::Gpu, None)),
            (_, Err(e)) => Ok((Backend::Parallel, Some(format!("using the CPU solver: {e}")))),
        }
    }
}

/// Stands in for an adapter's description in a build without the GPU backend.
#[cfg(not(feature = "gpu"))]
enum NoInfo {}

/// How successive sweeps are combined.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Acceleration {
    /// Plain Jacobi: every sweep moves each point by `gamma x F / K`.
    None,
    /// Chebyshev semi-iterative acceleration (Wang 2015): same fixed point, far fewer sweeps.
    Chebyshev {
        /// Spectral radius of the plain iteration; `None` estimates it from the first `delay` sweeps.
        rho: Option<f32>,
        /// Plain sweeps before acceleration starts (and after each restart).
        delay: u32,
    },
}

/// How the change of a muscle status is reflected across the net.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ReflectionMode {
    /// Parallel relaxation sweeps until the residual is below tolerance (the default).
    Relaxation,
    /// The paper's literal reflection: one breadth-first pass outwards from the forced points, each
    /// point moving once by its dl = df / k using its neighbours' newest positions.
    OnePassWave,
}

/// The default [`SolverConfig::accuracy`]: 1 % of the pose's largest displacement.
pub const DEFAULT_ACCURACY: f32 = 0.01;

/// A period for [`SolverConfig::coarse_every`]: a coarse correction every 20 sweeps (and one to
/// confirm a claimed convergence). Measured on the ICT head's rig (2 cores, AVX2), it halves the
/// sweeps of a change (2,774 -> 1,299 for ten units in one increment) with frames as close to
/// their equilibrium, but a correction costs about eleven of this CPU's vectorised sweeps, so the
/// time is about the same in all and the median change slower; only the slowest changes gain (12E
/// in one increment 2.1x). Off by default, in [`SolverConfig::default`] and in the face rig's
/// solver, until the correction is cheaper; the GPU path runs without it.
pub const DEFAULT_COARSE_EVERY: u32 = 20;

/// Solver settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolverConfig {
    /// A solve may stop once the largest residual move is below `tolerance x mean arc rest
    /// length` (and [`SolverConfig::accuracy`] is met).
    pub tolerance: f32,
    /// The position error a solve stops at, as a share of the pose's largest displacement from
    /// rest (0 for none: the residual rule alone). The error is estimated from the residual and
    /// the iteration's contraction rate: a mode of the plain sweep with eigenvalue `lambda` is
    /// `1 / (1 - lambda)` times as far from equilibrium as the move it makes, so the solve goes on
    /// until `residual / (1 - lambda) <= 0.8 x accuracy x largest displacement` (a margin for
    /// the estimate's `lambda`, which is approximate; see
    /// [`SolveReport::error_estimate_cm`]), with `lambda` the schedule's spectral radius. A solve
    /// whose residual has reached the f32 floor of the positions (or stopped improving for 64
    /// sweeps: a floor of switching constraints) stops there, reporting the estimate.
    pub accuracy: f32,
    /// Sweeps between coarse corrections (0: none), on the CPU backends: every this many sweeps
    /// the smooth error that the sweeps leave is solved for on a coarse net of aggregates and taken
    /// out, and a solve that claims convergence is confirmed by one more correction finding almost
    /// nothing to correct. See [`DEFAULT_COARSE_EVERY`] for what it gains; the GPU path runs
    /// without it.
    pub coarse_every: u32,
    /// Iteration cap per solve; hitting it is reported as not converged.
    pub max_sweeps: u32,
    /// Damping of each move, in (0, 1]: `gamma = 1` moves by exactly F / K.
    pub gamma: f32,
    /// Sweep acceleration.
    pub acceleration: Acceleration,
    /// Which sweep implementation to run.
    pub backend: Backend,
    /// Relaxation or the paper's one-pass wave.
    pub mode: ReflectionMode,
}

impl Default for SolverConfig {
    fn default() -> Self {
        Self {
            tolerance: 1.0e-4,
            accuracy: DEFAULT_ACCURACY,
            coarse_every: 0,
            max_sweeps: 20_000,
            gamma: 0.9,
            acceleration: Acceleration::Chebyshev {
                rho: Some(0.99),
                delay: 10,
            },
            backend: Backend::Reference,
            mode: ReflectionMode::Relaxation,
        }
    }
}

impl SolverConfig {
    /// Plain Jacobi with `gamma = 1`: each sweep moves each point by exactly F / K.
    pub fn plain() -> Self {
        Self {
            gamma: 1.0,
            acceleration: Acceleration::None,
            ..Self::default()
        }
    }
}

/// What one solve did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolveReport {
    /// Whether the residual fell below tolerance (false: the sweep cap was hit first).
    pub converged: bool,
    /// Sweeps run.
    pub sweeps: u32,
    /// Largest residual move of the last sweep, relative to the mean arc rest length.
    pub residual: f32,
    /// Largest move of the last sweep, cm.
    pub largest_move_cm: f32,
    /// The estimated largest position error at the end, cm: the last residual move over
    /// `1 - lambda` (see [`SolverConfig::accuracy`]); infinite when the solve did not converge.
    pub error_estimate_cm: f32,
}

impl SolveReport {
    /// A solve that has not run a sweep yet.
    pub const NONE: SolveReport = SolveReport {
        converged: false,
        sweeps: 0,
        residual: f32::INFINITY,
        largest_move_cm: 0.0,
        error_estimate_cm: f32::INFINITY,
    };
}

/// Inputs of one sweep (the state it reads).
#[derive(Debug, Clone, Copy)]
pub(crate) struct SweepInput<'a> {
    /// Positions now.
    pub x: &'a [[f32; 4]],
    /// Positions one sweep ago (for Chebyshev).
    pub prev: &'a [[f32; 4]],
    /// External force per point (muscle pulls and applied forces, on the net's shape preload).
    pub ext: &'a [[f32; 4]],
    /// Bone floor per point, normals turned with their rigid bodies.
    pub floors: &'a [FloorRecord],
    /// Damping.
    pub gamma: f32,
    /// Chebyshev weight of this sweep (1 = no acceleration).
    pub omega: f32,
}

/// Reductions over one sweep.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SweepStats {
    /// Largest residual move (plain projected F / K), cm.
    pub residual_max: f32,
    /// Sum of squared residual moves, cm^2 (for the spectral-radius estimate).
    pub residual_sq: f64,
    /// Largest actual move, cm.
    pub move_max: f32,
    /// First point whose new position is not finite.
    pub non_finite: Option<u32>,
}

impl SweepStats {
    #[inline]
    pub(crate) fn record(&mut self, i: u32, new: Vec3, residual: f32, old: Vec3) {
        if !new.is_finite() || !residual.is_finite() {
            if self.non_finite.is_none_or(|p| i < p) {
                self.non_finite = Some(i);
            }
            return;
        }
        self.residual_max = self.residual_max.max(residual);
        self.residual_sq += (residual as f64) * (residual as f64);
        self.move_max = self.move_max.max((new - old).length());
    }

    pub(crate) fn merge(mut self, o: SweepStats) -> SweepStats {
        self.residual_max = self.residual_max.max(o.residual_max);
        self.residual_sq += o.residual_sq;
        self.move_max = self.move_max.max(o.move_max);
        self.non_finite = match (self.non_finite, o.non_finite) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        };
        self
    }
}

/// Projects `p` onto the allowed side of its bone floor (flesh flows over bone, not through it).
#[inline]
pub fn project_floor(p: Vec3, floor: &FloorRecord, x: &[[f32; 4]]) -> Vec3 {
    if floor.anchor == NO_FLOOR {
        return p;
    }
    let n = Vec3::from_array(floor.normal);
    let depth = (p - Vec3::from_slice(&x[floor.anchor as usize])).dot(n);
    if depth < 0.0 { p - n * depth } else { p }
}

/// What the one-pass wave reads and writes of a solver.
pub(crate) struct WaveParts<'a> {
    pub net: &'a TensionNet,
    pub x: &'a mut Vec<[f32; 4]>,
    pub ext: &'a [[f32; 4]],
    pub floors: &'a [FloorRecord],
    pub forced: &'a [u32],
}

/// The tension net in motion: positions, muscle activations, applied forces, hinge angles and glides.
#[derive(Debug, Clone)]
pub struct Solver {
    net: TensionNet,
    config: SolverConfig,
    x: Vec<[f32; 4]>,
    prev: Vec<[f32; 4]>,
    out: Vec<[f32; 4]>,
    ext: Vec<[f32; 4]>,
    floors: Vec<FloorRecord>,
    activations: Vec<f32>,
    hinge_angles: Vec<f32>,
    glides: Vec<Glide>,
    applied: Vec<(u32, Vec3)>,
    forced: Vec<u32>,
    /// The spectral radius the last solves raised the configured one to (the net's smooth modes),
    /// which the next solve of this net starts from: an increment of a change is then accelerated
    /// from its first sweeps, which on the ICT rig leaves its skin 2-9x closer to the equilibrium
    /// for about a tenth more sweeps (see the README's performance notes).
    pub(crate) learned_rho: Option<f32>,
    pool: Option<std::sync::Arc<rayon::ThreadPool>>,
    /// The net's aggregates for the coarse correction, grouped at the first solve that needs them,
    /// and the correction's buffers.
    aggregates: Option<std::sync::Arc<coarse::Aggregates>>,
    coarse_buffers: coarse::Workspace,
    #[cfg(feature = "gpu")]
    gpu: gpu::GpuSlot,
}

impl Solver {
    /// A solver at the net's rest state, all muscles relaxed.
    pub fn new(net: TensionNet, config: SolverConfig) -> Self {
        let x: Vec<[f32; 4]> = net.rest_positions.iter().map(|p| [p.x, p.y, p.z, 0.0]).collect();
        let n = x.len();
        let floors = net.floors.clone();
        let activations = vec![0.0; net.muscles.len()];
        let hinge_angles = net.bodies.iter().map(|b| b.hinge.angle_rad).collect();
        let glides = vec![Glide::NONE; net.bodies.len()];
        let mut s = Self {
            prev: x.clone(),
            out: x.clone(),
            x,
            ext: if net.preload.is_empty() {
                vec![[0.0; 4]; n]
            } else {
                net.preload.clone()
            },
            floors,
            activations,
            hinge_angles,
            glides,
            applied: Vec::new(),
            forced: Vec::new(),
            learned_rho: None,
            net,
            config,
            pool: None,
            aggregates: None,
            coarse_buffers: Default::default(),
            #[cfg(feature = "gpu")]
            gpu: Default::default(),
        };
        s.apply_rigid_bodies();
        s
    }

    /// Runs the parallel backend on this thread pool instead of rayon's global one.
    pub fn with_thread_pool(mut self, pool: std::sync::Arc<rayon::ThreadPool>) -> Self {
        self.pool = Some(pool);
        self
    }

    /// The net being solved.
    pub fn net(&self) -> &TensionNet {
        &self.net
    }
    /// The settings.
    pub fn config(&self) -> &SolverConfig {
        &self.config
    }
    /// Changes the settings (the state is kept).
    pub fn set_config(&mut self, config: SolverConfig) {
        self.config = config;
    }
    /// Positions now, as `[x, y, z, 0]` records (the layout the GPU path shares).
    pub fn positions(&self) -> &[[f32; 4]] {
        &self.x
    }
    /// Position of one point now, cm.
    pub fn position(&self, point: u32) -> Vec3 {
        Vec3::from_slice(&self.x[point as usize])
    }
    /// Bone floors now (normals turned with their bodies).
    pub fn floors(&self) -> &[FloorRecord] {
        &self.floors
    }
    /// Activation of each muscle.
    pub fn activations(&self) -> &[f32] {
        &self.activations
    }
    /// Angle of each rigid body's hinge, radians.
    pub fn hinge_angles(&self) -> &[f32] {
        &self.hinge_angles
    }
    /// Each rigid body's glide on top of its hinge.
    pub fn glides(&self) -> &[Glide] {
        &self.glides
    }
    /// The external force applied to a point ([`Solver::set_external_force`]); zero where none is.
    pub fn applied_force(&self, point: u32) -> Vec3 {
        self.applied
            .binary_search_by_key(&point, |a| a.0)
            .map_or(Vec3::ZERO, |k| self.applied[k].1)
    }

    /// Sets a muscle's activation; NaN or outside [0, 1] is an error and changes nothing.
    pub fn set_activation(&mut self, muscle: u32, activation: f32) -> Result<(), NetError> {
        let m = self.net.muscles.get(muscle as usize).ok_or(NetError::UnknownId {
            what: "muscle",
            index: muscle as usize,
            count: self.net.muscles.len(),
        })?;
        if !(0.0..=1.0).contains(&activation) {
            return Err(NetError::ActivationOutOfRange {
                muscle: muscle as usize,
                name: m.name.clone(),
                value: activation,
            });
        }
        self.activations[muscle as usize] = activation;
        self.tone_laws(Some(muscle));
        Ok(())
    }

    /// Sets the laws that follow a muscle's activation ([`crate::NetBuilder::tone_law`]) to the
    /// activations now: those of `muscle`, or of every muscle.
    fn tone_laws(&mut self, muscle: Option<u32>) {
        for t in self.net.toned.iter().filter(|t| muscle.is_none_or(|m| m == t.muscle)) {
            self.net.laws[t.law as usize] = t.at(self.activations[t.muscle as usize]);
        }
    }

    /// Sets every muscle's activation at once; checked before anything changes.
    pub fn set_activations(&mut self, activations: &[f32]) -> Result<(), NetError> {
        self.check_activations(activations)?;
        self.activations.copy_from_slice(activations);
        self.tone_laws(None);
        Ok(())
    }

    /// Checks a full activation vector without applying it: one per muscle, each in [0, 1].
    pub(crate) fn check_activations(&self, activations: &[f32]) -> Result<(), NetError> {
        if activations.len() != self.activations.len() {
            return Err(NetError::LengthMismatch {
                what: "activations, one per muscle",
                got: activations.len(),
                expected: self.activations.len(),
            });
        }
        for (m, &a) in activations.iter().enumerate() {
            if !(0.0..=1.0).contains(&a) {
                return Err(NetError::ActivationOutOfRange {
                    muscle: m,
                    name: self.net.muscles[m].name.clone(),
                    value: a,
                });
            }
        }
        Ok(())
    }

    /// Checks a hinge angle without applying it: the body exists and the angle is finite.
    pub(crate) fn check_hinge_angle(&self, body: u32, angle_rad: f32) -> Result<(), NetError> {
        if body as usize >= self.hinge_angles.len() {
            return Err(NetError::UnknownId {
                what: "rigid body",
                index: body as usize,
                count: self.hinge_angles.len(),
            });
        }
        if !angle_rad.is_finite() {
            return Err(NetError::NotFinite {
                what: "hinge angle of body",
                index: body as usize,
                value: angle_rad,
            });
        }
        Ok(())
    }

    /// Checks a glide without applying it: the body exists, the glide is finite and turns at
    /// most [`crate::MAX_GLIDE_TURN_RAD`].
    pub(crate) fn check_glide(&self, body: u32, glide: &Glide) -> Result<(), NetError> {
        let b = self.net.bodies.get(body as usize).ok_or(NetError::UnknownId {
            what: "rigid body",
            index: body as usize,
            count: self.net.bodies.len(),
        })?;
        let mut components = glide
            .translation_cm
            .to_array()
            .into_iter()
            .chain(glide.turn_rad.to_array());
        if let Some(value) = components.find(|v| !v.is_finite()) {
            return Err(NetError::NotFinite {
                what: "glide of body",
                index: body as usize,
                value,
            });
        }
        let turn_rad = glide.turn_rad.length();
        if turn_rad > crate::rigid::MAX_GLIDE_TURN_RAD {
            return Err(NetError::GlideOutOfRange {
                body: body as usize,
                name: b.name.clone(),
                turn_rad,
                max_rad: crate::rigid::MAX_GLIDE_TURN_RAD,
            });
        }
        Ok(())
    }

    /// Checks an external force without applying it: the point exists and the force is finite.
    pub(crate) fn check_external_force(&self, point: u32, force: Vec3) -> Result<(), NetError> {
        if point as usize >= self.x.len() {
            return Err(NetError::PointOutOfRange {
                what: "external force",
                index: point,
                count: self.x.len(),
            });
        }
        if let Some(value) = [force.x, force.y, force.z].into_iter().find(|v| !v.is_finite()) {
            return Err(NetError::NotFinite {
                what: "external force on point",
                index: point as usize,
                value,
            });
        }
        Ok(())
    }

    /// Applies an external force (force units) to a free point, replacing any earlier one there.
    /// A non-finite force is an error and changes nothing.
    pub fn set_external_force(&mut self, point: u32, force: Vec3) -> Result<(), NetError> {
        self.check_external_force(point, force)?;
        self.applied.retain(|(p, _)| *p != point);
        if force != Vec3::ZERO {
            self.applied.push((point, force));
            self.applied.sort_by_key(|a| a.0);
        }
        Ok(())
    }

    /// Applies several external forces at once, as [`Solver::set_external_force`] each in turn
    /// (a later entry for the same point wins); checked first, so an error changes nothing.
    pub fn set_external_forces(&mut self, forces: &[(u32, Vec3)]) -> Result<(), NetError> {
        for &(p, f) in forces {
            self.check_external_force(p, f)?;
        }
        let mut named: Vec<(u32, Vec3)> = forces.to_vec();
        // A stable sort keeps the entries of one point in their order: the last one wins.
        named.sort_by_key(|a| a.0);
        named.reverse();
        named.dedup_by_key(|a| a.0);
        named.reverse();
        self.applied
            .retain(|(p, _)| named.binary_search_by_key(p, |a| a.0).is_err());
        self.applied.extend(named.into_iter().filter(|a| a.1 != Vec3::ZERO));
        self.applied.sort_by_key(|a| a.0);
        Ok(())
    }

    /// Removes every applied external force.
    pub fn clear_external_forces(&mut self) {
        self.applied.clear();
    }

    /// Turns rigid body `body`'s hinge to `angle_rad` from rest, moving its bone points and the
    /// floors anchored on them. Flesh follows in the next solve.
    pub fn set_hinge_angle(&mut self, body: u32, angle_rad: f32) -> Result<(), NetError> {
        self.check_hinge_angle(body, angle_rad)?;
        self.hinge_angles[body as usize] = angle_rad;
        self.apply_rigid_bodies();
        Ok(())
    }

    /// Slides and turns rigid body `body` by `glide` on top of its hinge's turn (see [`Glide`]),
    /// moving its bone points and the floors anchored on them. Flesh follows in the next solve.
    /// A non-finite glide, or one that turns too far, is an error and changes nothing.
    pub fn set_glide(&mut self, body: u32, glide: Glide) -> Result<(), NetError> {
        self.check_glide(body, &glide)?;
        self.glides[body as usize] = glide;
        self.apply_rigid_bodies();
        Ok(())
    }

    /// Turns and slides several rigid bodies at once: every hinge angle and glide is checked first
    /// (on an error nothing changes), then the bodies' points and floors are moved once. A rig with
    /// many bodies (a jaw whose followers each turn on a hinge of their own, a hinge per lid-margin
    /// vertex) moves them all for the cost of one [`Solver::set_hinge_angle`].
    pub fn set_rigid(&mut self, hinge_angles: &[(u32, f32)], glides: &[(u32, Glide)]) -> Result<(), NetError> {
        for &(b, angle) in hinge_angles {
            self.check_hinge_angle(b, angle)?;
        }
        for (b, glide) in glides {
            self.check_glide(*b, glide)?;
        }
        if hinge_angles.is_empty() && glides.is_empty() {
            return Ok(());
        }
        for &(b, angle) in hinge_angles {
            self.hinge_angles[b as usize] = angle;
        }
        for &(b, glide) in glides {
            self.glides[b as usize] = glide;
        }
        self.apply_rigid_bodies();
        Ok(())
    }

    fn apply_rigid_bodies(&mut self) {
        for (b, body) in self.net.bodies.iter().enumerate() {
            let hinge = crate::rigid::Hinge {
                angle_rad: self.hinge_angles[b],
                ..body.hinge
            };
            let glide = self.glides[b];
            for &p in &body.points {
                let q = hinge.transform_with(&glide, self.net.rest_positions[p as usize]);
                self.x[p as usize] = [q.x, q.y, q.z, 0.0];
                self.prev[p as usize] = self.x[p as usize];
            }
        }
        let rotations: Vec<glam::Quat> = self
            .net
            .bodies
            .iter()
            .enumerate()
            .map(|(b, body)| {
                crate::rigid::Hinge {
                    angle_rad: self.hinge_angles[b],
                    ..body.hinge
                }
                .rotation_with(&self.glides[b])
            })
            .collect();
        for (f, rest) in self.floors.iter_mut().zip(&self.net.floors) {
            if rest.anchor == NO_FLOOR {
                continue;
            }
            let body = self.net.body_of_point[rest.anchor as usize];
            if body != NO_BODY {
                f.normal = (rotations[body as usize] * Vec3::from_array(rest.normal)).to_array();
            }
        }
    }

    /// Recomputes the external force of every forced point: fiber pulls plus applied forces, on
    /// the net's shape preload (which every point carries).
    fn update_external_forces(&mut self) {
        for &p in &self.forced {
            self.ext[p as usize] = self.net.preload.get(p as usize).copied().unwrap_or([0.0; 4]);
        }
        self.forced.clear();
        let fibers = forces::fiber_records(&self.net, &self.activations);
        forces::sum_external_forces(&fibers, &self.applied, &self.x, &mut self.ext, &mut self.forced);
    }

    /// External force on each point at the current state (fiber pulls plus applied forces, plus
    /// the net's [`TensionNet::preload`] where a law has a shape stiffness), `[fx, fy, fz, k]`: the
    /// fourth component is the pulling fibers' spring constant ([`crate::fiber_stiffness`]),
    /// which joins the point's spring sum.
    pub fn external_forces(&mut self) -> &[[f32; 4]] {
        self.update_external_forces();
        &self.ext
    }

    /// Largest residual move at the current state (plain projected F / K), relative to the mean arc length.
    pub fn residual(&mut self) -> f32 {
        self.update_external_forces();
        let input = SweepInput {
            x: &self.x,
            prev: &self.x,
            ext: &self.ext,
            floors: &self.floors,
            gamma: 1.0,
            omega: 1.0,
        };
        let stats = match self.config.backend {
            Backend::Reference => reference::sweep(&self.net, &input, &mut self.out),
            // A diagnostic: the GPU path computes the same residual, so the CPU twin answers.
            Backend::Parallel | Backend::Gpu => parallel::sweep(&self.net, &input, &mut self.out, self.pool.as_deref()),
        };
        stats.residual_max / self.net.mean_rest_len
    }

    /// One relaxation sweep with Chebyshev weight `omega` (1 for none). On a non-finite result the
    /// state is left as it was.
    pub fn sweep_with(&mut self, omega: f32, sweep_no: u32) -> Result<SweepStats, SolveError> {
        if self.config.backend == Backend::Gpu {
            #[cfg(feature = "gpu")]
            return gpu::sweep_with(self, omega, sweep_no);
            #[cfg(not(feature = "gpu"))]
            return Err(GpuError::NotBuilt.into());
        }
        self.cpu_sweep(omega, 1.0, sweep_no)
    }

    /// One sweep on the CPU backends with every move scaled by `gamma_scale` (times the configured
    /// `gamma`); the GPU path scales its batches' moves itself (`gpu::batch`).
    fn cpu_sweep(&mut self, omega: f32, gamma_scale: f32, sweep_no: u32) -> Result<SweepStats, SolveError> {
        self.update_external_forces();
        if let Some(p) = self
            .forced
            .iter()
            .copied()
            .find(|&p| !Vec3::from_slice(&self.ext[p as usize]).is_finite())
        {
            return Err(SolveError::NonFinite {
                sweep: sweep_no,
                point: p,
                what: "force",
            });
        }
        let input = SweepInput {
            x: &self.x,
            prev: &self.prev,
            ext: &self.ext,
            floors: &self.floors,
            gamma: self.config.gamma * gamma_scale,
            omega,
        };
        let stats = match self.config.backend {
            Backend::Reference => reference::sweep(&self.net, &input, &mut self.out),
            Backend::Parallel | Backend::Gpu => parallel::sweep(&self.net, &input, &mut self.out, self.pool.as_deref()),
        };
        if let Some(point) = stats.non_finite {
            return Err(SolveError::NonFinite {
                sweep: sweep_no,
                point,
                what: "position",
            });
        }
        // Rotate buffers: prev <- x <- out.
        std::mem::swap(&mut self.prev, &mut self.x);
        std::mem::swap(&mut self.x, &mut self.out);
        Ok(stats)
    }

    /// One plain sweep (no acceleration). Returns its statistics.
    pub fn sweep(&mut self) -> Result<SweepStats, SolveError> {
        let s = self.sweep_with(1.0, 0)?;
        self.prev.copy_from_slice(&self.x);
        Ok(s)
    }

    /// Relaxes from the current state until converged or the sweep cap (warm start).
    pub fn solve(&mut self) -> Result<SolveReport, SolveError> {
        self.solve_for(self.config.max_sweeps)
    }

    /// Relaxes for at most `max_sweeps` sweeps (still stopping early when converged).
    pub fn solve_for(&mut self, max_sweeps: u32) -> Result<SolveReport, SolveError> {
        if self.config.mode == ReflectionMode::OnePassWave {
            return wave::one_pass(self);
        }
        if self.config.backend == Backend::Gpu {
            #[cfg(feature = "gpu")]
            return gpu::solve_for(self, max_sweeps);
            #[cfg(not(feature = "gpu"))]
            return Err(GpuError::NotBuilt.into());
        }
        let mut schedule = Schedule::new(&self.config, self.net.mean_rest_len).with_learned_rho(self.learned_rho);
        self.prev.copy_from_slice(&self.x);
        let mut report = SolveReport::NONE;
        let mut coarse = CoarseRun::default();
        for sweep in 0..max_sweeps {
            if self.config.coarse_every > 0 && sweep > 0 && sweep % self.config.coarse_every == 0 {
                coarse.last = Some((sweep, self.coarse_correct()));
            }
            let (omega, accelerating) = schedule.plan();
            let stats = self.cpu_sweep(omega, schedule.gamma_scale(), sweep)?;
            let observed = Observed {
                residual_max: stats.residual_max,
                residual_sq: stats.residual_sq,
                move_max: stats.move_max,
            };
            let step = schedule.observe(sweep, observed, accelerating, &mut report);
            if let Some(rho) = schedule.learned_rho(&self.config) {
                self.learned_rho = Some(rho);
            }
            match step {
                Step::Continue => {}
                Step::ResetPrev => self.prev.copy_from_slice(&self.x),
                Step::Converged => {
                    let (moved, extent) = self.displacement();
                    if schedule.accept(&mut report, moved, extent) {
                        if self.config.coarse_every == 0 || self.config.accuracy <= 0.0 {
                            return Ok(report);
                        }
                        // The claim stands when a coarse correction finds little left to
                        // correct; the sweeps' floor rule ends a solve whose corrections keep
                        // finding more only after three times as many sweeps again.
                        let allowed = (self.config.accuracy * moved).max(schedule.tol_cm);
                        if coarse.confirms(self, sweep, allowed, &mut report)
                            || schedule.settled_after(report.sweeps, 3)
                        {
                            return Ok(report);
                        }
                    }
                }
                Step::Diverged(e) => return Err(e),
            }
        }
        Ok(report)
    }

    /// One coarse correction of the current state (see [`coarse`]); the previous positions move
    /// with it, so a Chebyshev recurrence goes on from the corrected state.
    fn coarse_correct(&mut self) -> coarse::Correction {
        let agg = self
            .aggregates
            .get_or_insert_with(|| std::sync::Arc::new(coarse::Aggregates::new(&self.net)))
            .clone();
        self.update_external_forces();
        let (net, ext, floors, backend, pool) = (
            &self.net,
            &self.ext,
            &self.floors,
            self.config.backend,
            self.pool.as_deref(),
        );
        let state = coarse::State {
            net,
            agg: &agg,
            ext,
            floors,
            pool: (backend != Backend::Reference).then_some(pool),
        };
        // The residual moves of a state, by the solver's own sweep.
        let mut plain = |x: &[[f32; 4]], out: &mut [[f32; 4]]| {
            let input = SweepInput {
                x,
                prev: x,
                ext,
                floors,
                gamma: 1.0,
                omega: 1.0,
            };
            match backend {
                Backend::Reference => reference::sweep(net, &input, out),
                Backend::Parallel | Backend::Gpu => parallel::sweep(net, &input, out, pool),
            };
        };
        self.out.copy_from_slice(&self.x);
        let c = coarse::correct(&state, &mut self.coarse_buffers, &mut self.x, &mut plain);
        if c.step > 0.0 {
            for ((p, x), before) in self.prev.iter_mut().zip(&self.x).zip(&self.out) {
                for k in 0..3 {
                    p[k] += x[k] - before[k];
                }
            }
        }
        c
    }

    /// The largest displacement of a free point from its rest position, and the largest
    /// coordinate of any point (the scale of the positions' f32 rounding), cm.
    pub(crate) fn displacement(&self) -> (f32, f32) {
        let rest = &self.net.rest_positions;
        let (mut moved, mut extent) = (0.0f32, 0.0f32);
        for (i, x) in self.x.iter().enumerate() {
            extent = extent.max(x[0].abs()).max(x[1].abs()).max(x[2].abs());
            if self.net.kinds[i].is_free() {
                moved = moved.max((Vec3::new(x[0], x[1], x[2]) - rest[i]).length_squared());
            }
        }
        (moved.sqrt(), extent)
    }

    /// Overwrites the free points' positions (e.g. to restore a saved frame). Checked for NaN first.
    pub fn set_positions(&mut self, positions: &[Vec3]) -> Result<(), NetError> {
        if positions.len() != self.x.len() {
            return Err(NetError::LengthMismatch {
                what: "positions, one per point",
                got: positions.len(),
                expected: self.x.len(),
            });
        }
        if let Some((i, p)) = positions.iter().enumerate().find(|(_, p)| !p.is_finite()) {
            return Err(NetError::NotFinite {
                what: "position of point",
                index: i,
                value: p.x + p.y + p.z,
            });
        }
        for (i, p) in positions.iter().enumerate() {
            if self.net.kinds[i].is_free() {
                self.x[i] = [p.x, p.y, p.z, 0.0];
            }
        }
        self.prev.copy_from_slice(&self.x);
        Ok(())
    }

    pub(crate) fn wave_parts(&mut self) -> WaveParts<'_> {
        self.update_external_forces();
        WaveParts {
            net: &self.net,
            x: &mut self.x,
            ext: &self.ext,
            floors: &self.floors,
            forced: &self.forced,
        }
    }

    /// Bytes held by the solver's state arrays plus its net.
    pub fn memory_bytes(&self) -> usize {
        self.net.memory_bytes() + (self.x.len() * 4) * 16 + self.floors.len() * 16
    }
}

/// What a solve remembers of its coarse corrections (see [`SolverConfig::coarse_every`]).
#[derive(Debug, Default)]
struct CoarseRun {
    /// The sweep of the last correction and what it did.
    last: Option<(u32, coarse::Correction)>,
    /// Corrections refused in a row at claims.
    refused: u32,
}

/// A claimed convergence stands when a coarse correction moves no point by more than this share of
/// the allowed error: a correction finds only part of the smooth error (in the ICT head's first
/// trials, about half of what was left), so what it moves, doubled, is taken as the error's
/// estimate. Measured against floor references on the ICT head, the corrected solves ended within
/// 0.55 % in one increment (see the README's notes on the coarse correction).
const CONFIRM_SHARE: f32 = 0.5;
/// A correction is tried at a claim only this many sweeps after the last one, so the sweeps first
/// even out the jumps between aggregates that the last one left.
const CONFIRM_GAP: u32 = 8;
/// Refused corrections in a row after which a claim stands on the sweeps' estimate alone.
const REFUSALS: u32 = 3;

impl CoarseRun {
    /// Whether the solve's claim of convergence after sweep `sweep` stands: the last coarse
    /// correction (a fresh one where the last is older than [`SolverConfig::coarse_every`] sweeps,
    /// or found too much) moved no point by more than [`CONFIRM_SHARE`] of `allowed` (cm), with a
    /// secant step below the cap (a capped step moved less than the error along it). A correction
    /// that was not taken (the force did not fall along it) defers the claim to the next one, and
    /// after [`REFUSALS`] in a row leaves it to the sweeps' own estimate. Where a fresh correction
    /// finds too much, it stays applied and the solve goes on.
    fn confirms(&mut self, solver: &mut Solver, sweep: u32, allowed: f32, report: &mut SolveReport) -> bool {
        // A correction whose secant step was capped moved less than the error along it.
        let small = |c: &coarse::Correction| c.step < coarse::MAX_STEP && c.largest_move_cm <= CONFIRM_SHARE * allowed;
        let recent = self
            .last
            .filter(|(at, _)| sweep.saturating_sub(*at) < solver.config.coarse_every);
        if let Some((_, c)) = recent {
            if c.step > 0.0 && small(&c) {
                report.error_estimate_cm = report.error_estimate_cm.max(c.largest_move_cm / CONFIRM_SHARE);
                return true;
            }
            if sweep.saturating_sub(self.last.map_or(0, |l| l.0)) < CONFIRM_GAP {
                report.converged = false;
                return false;
            }
        }
        let before = solver.x.clone();
        let prev = solver.prev.clone();
        let c = solver.coarse_correct();
        self.last = Some((sweep + 1, c));
        if c.step == 0.0 {
            // Refused: the force does not fall along it (a constraint switching, or rounding). The
            // state is as it was; the claim waits for the next correction, and stands on the
            // sweeps' own estimate after [`REFUSALS`] in a row.
            solver.x = before;
            solver.prev = prev;
            self.refused += 1;
            if self.refused >= REFUSALS {
                return true;
            }
            report.converged = false;
            return false;
        }
        self.refused = 0;
        if small(&c) {
            // Nothing worth keeping: the claim stands on the state it was made on.
            solver.x = before;
            solver.prev = prev;
            report.error_estimate_cm = report.error_estimate_cm.max(c.largest_move_cm / CONFIRM_SHARE);
            return true;
        }
        report.converged = false;
        false
    }
}
