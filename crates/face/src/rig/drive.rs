//! Driving a rigged face with FACS: AU sets and timelines become muscle status (and rigid status for
//! the jaw, lids, head and eyes, and the air in the cheeks), applied to the tension net in increments.

use super::air::{CHEEK_PRESSURE, CheekAir};
use super::build::{RigConfig, RigMap, build_net};
use super::jaw::JawGlide;
use super::layout::MuscleLayout;
use super::{RigError, RigInput};
use crate::{Landmarks68, compute_normals};
use facs::{AuSet, IntensityScale, Muscle, MuscleStatus, MuscleTable, RigidStatus, Side, Timeline};
use glam::{Quat, Vec3};
use tension_core::{Increment, IncrementPolicy, Solver, SolverConfig, StatusChange};

/// Increments of [`Face::settle_status`].
pub const SETTLE_INCREMENTS: u32 = 2;
/// How much looser than the solver's tolerance [`Face::settle_status`] solves its intermediate increments.
pub const SETTLE_LOOSENESS: f32 = 30.0;

/// One frame of a face being driven.
#[derive(Debug, Clone, Copy)]
pub struct FaceFrame<'a> {
    /// Index of the frame within this drive call (0-based).
    pub index: usize,
    /// The muscle status of this frame.
    pub muscles: &'a MuscleStatus,
    /// The rigid status of this frame.
    pub rigid: &'a RigidStatus,
    /// The solver's report for it.
    pub increment: Increment,
}

/// A rigged face: its tension net in a solver, the map from FACS muscles to net muscles, and the
/// FACS tables that turn AUs into muscle status.
#[derive(Debug, Clone)]
pub struct Face {
    solver: Solver,
    map: RigMap,
    triangles: Vec<[u32; 3]>,
    landmarks: Landmarks68,
    vertex_count: usize,
    table: MuscleTable,
    scale: IntensityScale,
    muscles: MuscleStatus,
    rigid: RigidStatus,
    increments: u32,
    jaw_glide: Option<JawGlide>,
    air: CheekAir,
}

impl Face {
    /// Rigs a head with a muscle layout.
    pub fn new(
        input: RigInput,
        layout: &MuscleLayout,
        config: &RigConfig,
        solver: SolverConfig,
    ) -> Result<Face, RigError> {
        let (net, map) = build_net(&input, layout, config)?;
        let mut solver = Solver::new(net, solver);
        solver.solve()?;
        let pos = &input.mesh.positions;
        let lm = input
            .landmarks
            .positions(pos)
            .ok_or_else(|| RigError::Mesh("landmarks outside the mesh".into()))?;
        let jaw_glide = map
            .jaw_body
            .and_then(|jaw| solver.net().bodies().get(jaw as usize))
            .map(|body| JawGlide {
                condyles: input
                    .jaw_hinge
                    .unwrap_or_else(|| super::estimate::estimate_jaw_hinge(&lm)),
                pivot: body.hinge.pivot,
                incisors: (lm[62] + lm[66]) * 0.5,
                scale: map.scale,
            });
        let air = CheekAir::new(input.mesh, &lm, map.scale);
        Ok(Face {
            solver,
            map,
            triangles: input.mesh.triangles.clone(),
            landmarks: *input.landmarks,
            vertex_count: input.mesh.positions.len(),
            table: MuscleTable::default(),
            scale: IntensityScale::default(),
            muscles: MuscleStatus::new(),
            rigid: RigidStatus::default(),
            increments: 4,
            jaw_glide,
            air,
        })
    }

    /// The solver settings a face uses by default: the parallel backend, converged when the largest
    /// move is below 1e-4 of the mean arc length (0.3 micrometres on a head). A move that small is
    /// not yet an accuracy of the same size (Jacobi's last moves shrink slowly): measured on both heads,
    /// 1e-4 leaves the smile's corner 3-4 % short of its equilibrium (1e-5) and one side's smile equal
    /// to the other's, where 1e-3 left it 15-20 % short and the sides 10 % apart, for 2-3x the sweeps.
    pub fn default_solver_config() -> SolverConfig {
        SolverConfig {
            backend: tension_core::Backend::Parallel,
            tolerance: 1.0e-4,
            ..SolverConfig::default()
        }
    }

    /// Replaces the solver's settings (backend, tolerance, acceleration); the state is kept.
    pub fn set_solver_config(&mut self, config: SolverConfig) {
        self.solver.set_config(config);
    }
    /// Increments per change (default 4).
    pub fn set_increments(&mut self, n: u32) {
        self.increments = n.max(1);
    }
    /// Replaces the AU-to-muscle table (e.g. one loaded from the editor's JSON).
    pub fn set_table(&mut self, table: MuscleTable) {
        self.table = table;
    }
    /// Replaces the intensity scale.
    pub fn set_intensity_scale(&mut self, scale: IntensityScale) {
        self.scale = scale;
    }
    /// The rig's map (muscle ids, bodies, fibers).
    pub fn rig(&self) -> &RigMap {
        &self.map
    }
    /// The solver (its net and state).
    pub fn solver(&self) -> &Solver {
        &self.solver
    }
    /// The muscle status now.
    pub fn muscle_status(&self) -> &MuscleStatus {
        &self.muscles
    }
    /// The rigid status now.
    pub fn rigid_status(&self) -> &RigidStatus {
        &self.rigid
    }
    /// Number of skin vertices (the mesh's).
    pub fn vertex_count(&self) -> usize {
        self.vertex_count
    }
    /// The mesh triangles.
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }
    /// The landmarks (vertex ids).
    pub fn landmarks(&self) -> &Landmarks68 {
        &self.landmarks
    }
    /// Where the jaw glides from (AU 29, 30), if the rig has a jaw.
    pub fn jaw_glide(&self) -> Option<&JawGlide> {
        self.jaw_glide.as_ref()
    }
    /// The cheek skin the air in the mouth presses (AU 33, 34).
    pub fn cheek_air(&self) -> &CheekAir {
        &self.air
    }

    /// Skin positions now, in the mesh's vertex order, cm.
    pub fn skin_positions(&self) -> Vec<Vec3> {
        let mut out = vec![Vec3::ZERO; self.vertex_count];
        self.write_skin_positions(&mut out);
        out
    }
    /// Writes skin positions into `out` (at most `vertex_count` entries).
    pub fn write_skin_positions(&self, out: &mut [Vec3]) {
        for (o, p) in out.iter_mut().zip(self.solver.positions()) {
            *o = Vec3::from_slice(p);
        }
    }
    /// Writes area-weighted skin normals for `positions` into `out`.
    pub fn write_skin_normals(&self, positions: &[Vec3], out: &mut [Vec3]) {
        compute_normals(positions, &self.triangles, out);
    }
    /// The 68 landmarks' positions now.
    pub fn landmark_positions(&self) -> [Vec3; 68] {
        std::array::from_fn(|i| self.solver.position(self.landmarks.0[i]))
    }

    /// The skin's arcs (both ends skin vertices), for the arc-lines view.
    pub fn skin_arcs(&self) -> Vec<[u32; 2]> {
        let n = self.vertex_count as u32;
        self.solver
            .net()
            .arcs()
            .filter(|&(a, b)| a < n && b < n)
            .map(|(a, b)| [a, b])
            .collect()
    }

    /// Line segments of every muscle fiber now: muscle point to its anchor, and muscle point to each
    /// head, with the net muscle index of each segment.
    pub fn muscle_segments(&self) -> Vec<([Vec3; 2], u32)> {
        let net = self.solver.net();
        let mut out = Vec::new();
        for (m, muscle) in net.muscles().iter().enumerate() {
            for f in &muscle.fibers {
                let mp = self.solver.position(f.muscle_point);
                out.push(([mp, self.solver.position(f.anchor)], m as u32));
                for &h in &f.heads {
                    out.push(([mp, self.solver.position(h)], m as u32));
                }
            }
        }
        out
    }

    /// The head's rigid rotation for the head AUs (51-58): yaw, pitch, roll at 1 = 30 degrees. The
    /// face looks along +z with y up, so a positive turn about +y takes the nose to the subject's
    /// left (51), and up (53) and a tilt to the left (55) are negative turns about +x and +z.
    pub fn head_rotation(&self) -> Quat {
        let r = 30f32.to_radians();
        Quat::from_euler(
            glam::EulerRot::YXZ,
            self.rigid.head_yaw * r,
            -self.rigid.head_pitch * r,
            -self.rigid.head_roll * r,
        )
    }
    /// The eyes' rotation for the eye AUs (61-66): yaw and pitch at 1 = 30 degrees (up, 63, is a
    /// negative turn about +x, as for the head).
    pub fn eye_rotation(&self) -> Quat {
        let r = 30f32.to_radians();
        Quat::from_euler(
            glam::EulerRot::YXZ,
            self.rigid.eyes_yaw * r,
            -self.rigid.eyes_pitch * r,
            0.0,
        )
    }

    fn change_to(&self, m: &MuscleStatus, r: &RigidStatus) -> StatusChange {
        let mut change = StatusChange::default();
        for (&(muscle, side), &id) in &self.map.muscles {
            change.activations.push((id, m.get(muscle, side).clamp(0.0, 1.0)));
        }
        if let Some(jaw) = self.map.jaw_body {
            let angle = r.jaw_open.clamp(0.0, 1.0) * self.map.jaw_max_rad;
            change.hinge_angles.push((jaw, angle));
            change
                .hinge_angles
                .extend(self.map.jaw_followers.iter().map(|&body| (body, angle)));
            if let Some(g) = &self.jaw_glide {
                // The bone under the jaw line glides as its anchor on the border does: each
                // follower's hinge is the jaw's shifted by its offset from the anchor, so the same
                // glide (a turn about its own pivot, and the slide) moves it exactly with the anchor.
                let glide = g.glide(r.jaw_thrust.clamp(0.0, 1.0), r.jaw_sideways.clamp(-1.0, 1.0));
                change.glides.push((jaw, glide));
                change
                    .glides
                    .extend(self.map.jaw_followers.iter().map(|&body| (body, glide)));
            }
        }
        // Air in the closed mouth presses the cheeks out (a NaN status is caught by the change's check).
        let puff = [Side::Right, Side::Left].map(|s| r.cheek_puff.get(s).clamp(0.0, 1.0) * CHEEK_PRESSURE);
        change.forces = self.air.forces(puff);
        for (e, side) in [(0usize, Side::Right), (1, Side::Left)] {
            let close = r.eyelid_closure.get(side).clamp(0.0, 1.0);
            let [up_cm, lo_cm] = self.map.lid_travel_cm[e];
            let frac = |cm: f32, travel: f32| if travel > 0.0 { cm / travel } else { 0.0 };
            // Raising lifts the upper margin, tightening lifts the lower one (and the upper a little),
            // the orbital part raises the cheek under the lower lid: distances mid-lid, as fractions of
            // each margin's closing travel. At 1 both margins meet where a blink closes them; the
            // lower may rise past that point (a squint lifts it further than a blink does) as long
            // as it stays below the upper margin.
            let raise = frac(
                m.get(Muscle::LevatorPalpebraeSuperioris, side) * self.map.lid_raise_cm,
                up_cm,
            );
            let tighten = m.get(Muscle::OrbicularisOculiPalpebral, side) * self.map.lid_tighten_cm;
            let orbital = m.get(Muscle::OrbicularisOculiOrbital, side);
            let cheek = orbital * self.map.lid_squint_cm[1];
            let upper = (close - raise + frac(0.3 * tighten + orbital * self.map.lid_squint_cm[0], up_cm)).min(1.0);
            let room = if lo_cm > 0.0 {
                1.0 + (1.0 - upper) * up_cm / lo_cm
            } else {
                1.0
            };
            let lower = (close + frac(tighten + cheek, lo_cm)).clamp(0.0, room.max(1.0));
            for lid in self.map.lid_margins.iter().filter(|l| l.eye == e) {
                let f = if lid.lower { lower } else { upper };
                change.hinge_angles.push((lid.body, f * lid.close_rad));
                // A closing lower lid slides towards the nose (the blink's pretarsal orbicularis
                // pulls it towards the medial palpebral ligament).
                if lid.nasal_cm != Vec3::ZERO {
                    change
                        .glides
                        .push((lid.body, tension_core::Glide::translation(lid.nasal_cm * close)));
                }
            }
        }
        change
    }

    /// Moves the face to a muscle and rigid status in the configured number of increments, calling
    /// `on_frame` after each increment.
    pub fn apply_status(
        &mut self,
        muscles: &MuscleStatus,
        rigid: &RigidStatus,
        mut on_frame: impl FnMut(&Face, &FaceFrame),
    ) -> Result<Vec<Increment>, RigError> {
        let mut steps = self.begin_status(muscles, rigid)?;
        let mut reports = Vec::with_capacity(steps.of() as usize);
        while let Some(inc) = self.step_status(&mut steps)? {
            reports.push(inc);
            // Each increment is a frame: the face holds its positions and its status when reported.
            let (m, r) = (self.muscles.clone(), self.rigid);
            on_frame(
                self,
                &FaceFrame {
                    index: (inc.step - 1) as usize,
                    muscles: &m,
                    rigid: &r,
                    increment: inc,
                },
            );
        }
        Ok(reports)
    }

    /// Moves the face to a muscle and rigid status where only the end matters (a baked morph
    /// target, not a frame): in [`SETTLE_INCREMENTS`] increments, all but the last solved to
    /// [`SETTLE_LOOSENESS`] times the solver's tolerance, the last to the tolerance itself. The
    /// intermediate increments only keep the nonlinear solve on its path; the last sets the
    /// accuracy. Measured on the default head (`cargo run --release -p face --example
    /// settle_accuracy`) over 32 AU targets at E (every other one the bake solves), against one
    /// increment solved to 2e-6: the largest point error is at most 4.6 % of the largest displacement
    /// (1-2 % typically), as with four increments at full tolerance (4.4 %), in 0.48 of their
    /// sweeps (97 a target on average, against 203).
    /// Returns the last increment's report, its sweeps counting those of every increment.
    pub fn settle_status(
        &mut self,
        muscles: &MuscleStatus,
        rigid: &RigidStatus,
    ) -> Result<tension_core::SolveReport, RigError> {
        let config = *self.solver.config();
        let mut steps = self.begin_status_in(muscles, rigid, SETTLE_INCREMENTS)?;
        let mut settle = || -> Result<Option<tension_core::SolveReport>, RigError> {
            let (mut last, mut sweeps) = (None, 0);
            while !steps.is_finished() {
                let loose = steps.done() + 1 < steps.of();
                self.solver.set_config(SolverConfig {
                    tolerance: config.tolerance * if loose { SETTLE_LOOSENESS } else { 1.0 },
                    // The path only: the last increment meets the accuracy.
                    accuracy: if loose { 0.0 } else { config.accuracy },
                    ..config
                });
                if let Some(inc) = self.step_status(&mut steps)? {
                    sweeps += inc.report.sweeps;
                    last = Some(inc.report);
                }
            }
            Ok(last.map(|r| tension_core::SolveReport { sweeps, ..r }))
        };
        let result = settle();
        // The face keeps its own settings, whatever happened.
        self.solver.set_config(config);
        Ok(result?.unwrap_or(tension_core::SolveReport {
            converged: true,
            sweeps: 0,
            residual: 0.0,
            largest_move_cm: 0.0,
            error_estimate_cm: 0.0,
        }))
    }

    /// Prepares moving the face to a muscle and rigid status in the configured number of
    /// increments, one [`Face::step_status`] call per increment: [`Face::apply_status`] one step at
    /// a time, for a caller that draws (or hands back control) between increments. The whole
    /// change is validated here; nothing moves until the first step.
    pub fn begin_status(&mut self, muscles: &MuscleStatus, rigid: &RigidStatus) -> Result<StatusSteps, RigError> {
        self.begin_status_in(muscles, rigid, self.increments)
    }

    /// Prepares one frame of [`Face::play`]: the status of `timeline` at `t` seconds (through this
    /// face's tables) in a single warm-started increment, taken by one [`Face::step_status`].
    pub fn begin_timeline_frame(&mut self, timeline: &Timeline, t: f64) -> Result<StatusSteps, RigError> {
        let (m, r) = timeline.sample_status(t, &self.table, &self.scale);
        self.begin_status_in(&m, &r, 1)
    }

    fn begin_status_in(
        &mut self,
        muscles: &MuscleStatus,
        rigid: &RigidStatus,
        n: u32,
    ) -> Result<StatusSteps, RigError> {
        let change = self.change_to(muscles, rigid);
        // Validate the whole change before anything moves.
        let start = change.now(&self.solver)?;
        Ok(StatusSteps {
            change,
            start,
            start_muscles: self.muscles.clone(),
            start_rigid: self.rigid,
            muscles: muscles.clone(),
            rigid: *rigid,
            done: 0,
            n: n.max(1),
        })
    }

    /// Takes the next increment of `steps` (from [`Face::begin_status`] or
    /// [`Face::begin_timeline_frame`] on this face): the net's activations, hinge angles, glides and
    /// forces move `k / n` of the way from where they were when the change began, the solver relaxes
    /// (warm-started), and the face's status becomes that of the increment. `None` once every
    /// increment is taken.
    pub fn step_status(&mut self, steps: &mut StatusSteps) -> Result<Option<Increment>, RigError> {
        while steps.done < steps.n {
            steps.done += 1;
            let (k, n) = (steps.done, steps.n);
            let t = if k == n { 1.0 } else { k as f32 / n as f32 };
            let step = steps.change.lerp_from(&steps.start, t);
            let mut one = tension_core::Increments::new(&mut self.solver, &step, 1, IncrementPolicy::Converge)?;
            let report = match one.next() {
                Some(r) => r?.report,
                None => continue,
            };
            self.muscles = if k == n {
                steps.muscles.clone()
            } else {
                steps.start_muscles.lerp(&steps.muscles, t)
            };
            self.rigid = if k == n {
                steps.rigid
            } else {
                lerp_rigid(&steps.start_rigid, &steps.rigid, t)
            };
            return Ok(Some(Increment { step: k, of: n, report }));
        }
        Ok(None)
    }

    /// The intensity scale its notation's letters are read with.
    pub fn intensity_scale(&self) -> &IntensityScale {
        &self.scale
    }

    /// The muscle and rigid status continuous AU intensities (0-1 per AU and side) ask for,
    /// through this face's table.
    pub fn status_for_intensities(&self, aus: &facs::AuIntensities) -> (MuscleStatus, RigidStatus) {
        aus.to_status(&self.table)
    }

    /// The muscle and rigid status an AU set asks for, through this face's tables.
    pub fn status_for(&self, aus: &AuSet) -> (MuscleStatus, RigidStatus) {
        aus.to_status(&self.table, &self.scale)
    }

    /// Poses the face to an AU set given in FACS notation (or an emotion name), from the current state.
    pub fn pose(&mut self, notation: &str) -> Result<Vec<Increment>, RigError> {
        let aus = AuSet::parse(notation).map_err(RigError::Facs)?;
        let (m, r) = self.status_for(&aus);
        self.apply_status(&m, &r, |_, _| {})
    }

    /// Back to neutral.
    pub fn relax(&mut self) -> Result<(), RigError> {
        self.apply_status(&MuscleStatus::new(), &RigidStatus::default(), |_, _| {})?;
        Ok(())
    }

    /// Plays a timeline at `fps`, one solve per frame (warm-started), calling `on_frame` with each.
    pub fn play(
        &mut self,
        timeline: &Timeline,
        fps: f64,
        mut on_frame: impl FnMut(&Face, &FaceFrame),
    ) -> Result<usize, RigError> {
        let mut count = 0;
        for (i, t) in timeline.frame_times(fps).enumerate() {
            let mut steps = self.begin_timeline_frame(timeline, t)?;
            while let Some(inc) = self.step_status(&mut steps)? {
                let (m, r) = (self.muscles.clone(), self.rigid);
                on_frame(
                    self,
                    &FaceFrame {
                        index: i,
                        muscles: &m,
                        rigid: &r,
                        increment: inc,
                    },
                );
            }
            count += 1;
        }
        Ok(count)
    }
}

/// A change of a [`Face`]'s status under way, taken one increment at a time by
/// [`Face::step_status`]: from [`Face::begin_status`] (the face's configured increments) or
/// [`Face::begin_timeline_frame`] (one). It interpolates from the state the face had when the
/// change began, and belongs to that face.
#[derive(Debug, Clone)]
pub struct StatusSteps {
    change: StatusChange,
    start: StatusChange,
    start_muscles: MuscleStatus,
    start_rigid: RigidStatus,
    muscles: MuscleStatus,
    rigid: RigidStatus,
    done: u32,
    n: u32,
}

impl StatusSteps {
    /// Increments taken so far.
    pub fn done(&self) -> u32 {
        self.done
    }
    /// Increments in all.
    pub fn of(&self) -> u32 {
        self.n
    }
    /// Whether every increment is taken.
    pub fn is_finished(&self) -> bool {
        self.done >= self.n
    }
    /// The muscle status the change ends at.
    pub fn target_muscles(&self) -> &MuscleStatus {
        &self.muscles
    }
    /// The rigid status the change ends at.
    pub fn target_rigid(&self) -> &RigidStatus {
        &self.rigid
    }
}

fn lerp_rigid(a: &RigidStatus, b: &RigidStatus, t: f32) -> RigidStatus {
    let mut out = *b;
    let l = |x: f32, y: f32| x + (y - x) * t;
    out.jaw_open = l(a.jaw_open, b.jaw_open);
    out.jaw_thrust = l(a.jaw_thrust, b.jaw_thrust);
    out.jaw_sideways = l(a.jaw_sideways, b.jaw_sideways);
    out.lips_part = l(a.lips_part, b.lips_part);
    out.head_yaw = l(a.head_yaw, b.head_yaw);
    out.head_pitch = l(a.head_pitch, b.head_pitch);
    out.head_roll = l(a.head_roll, b.head_roll);
    out.eyes_yaw = l(a.eyes_yaw, b.eyes_yaw);
    out.eyes_pitch = l(a.eyes_pitch, b.eyes_pitch);
    for side in [Side::Left, Side::Right] {
        out.eyelid_closure
            .set(side, l(a.eyelid_closure.get(side), b.eyelid_closure.get(side)));
        out.cheek_puff
            .set(side, l(a.cheek_puff.get(side), b.cheek_puff.get(side)));
    }
    out
}
