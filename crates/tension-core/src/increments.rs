//! The n-increment contraction: a change of muscle status applied in n steps of 1/n, each a frame.
//!
//! As in the paper's Euler analogy, the change is not applied at once: after increment `s` of `n`
//! the activations (and hinge angles, glides and applied forces) are `start + (target - start) s / n`,
//! and the net is relaxed before the next increment. Every increment leaves a valid frame; the state persists afterwards,
//! so the next change starts from here and the order of changes matters.

use glam::Vec3;

use crate::error::{NetError, SolveError};
use crate::rigid::Glide;
use crate::solver::{SolveReport, Solver};

/// A change of muscle status: new activations for some muscles, new angles and glides for some
/// rigid bodies, new applied forces on some points (air pressure, say). What it does not name
/// stays as it is.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct StatusChange {
    /// `(muscle index, target activation in [0, 1])`.
    pub activations: Vec<(u32, f32)>,
    /// `(rigid body index, target hinge angle in radians)`.
    pub hinge_angles: Vec<(u32, f32)>,
    /// `(rigid body index, target glide)` ([`Solver::set_glide`]).
    pub glides: Vec<(u32, Glide)>,
    /// `(point index, target applied force)` ([`Solver::set_external_force`]; zero removes it).
    pub forces: Vec<(u32, Vec3)>,
}

impl StatusChange {
    /// A change that sets the given muscles' activations.
    pub fn activations(pairs: impl IntoIterator<Item = (u32, f32)>) -> Self {
        Self {
            activations: pairs.into_iter().collect(),
            ..Self::default()
        }
    }

    /// The same ids with the values `solver` holds now (where a change of them starts from),
    /// after [`StatusChange::check`]ing this change against it.
    pub fn now(&self, solver: &Solver) -> Result<StatusChange, NetError> {
        self.check(solver)?;
        Ok(StatusChange {
            activations: self
                .activations
                .iter()
                .map(|&(m, _)| (m, solver.activations()[m as usize]))
                .collect(),
            hinge_angles: self
                .hinge_angles
                .iter()
                .map(|&(b, _)| (b, solver.hinge_angles()[b as usize]))
                .collect(),
            glides: self
                .glides
                .iter()
                .map(|&(b, _)| (b, solver.glides()[b as usize]))
                .collect(),
            forces: self.forces.iter().map(|&(p, _)| (p, solver.applied_force(p))).collect(),
        })
    }

    /// The change a fraction `t` of the way from `start` (the same ids, [`StatusChange::now`]) to
    /// this one's targets, exactly the targets from `t = 1` on: what one increment applies.
    pub fn lerp_from(&self, start: &StatusChange, t: f32) -> StatusChange {
        if t >= 1.0 {
            return self.clone();
        }
        let lerp = |a: f32, b: f32| a + (b - a) * t;
        StatusChange {
            activations: self
                .activations
                .iter()
                .zip(&start.activations)
                .map(|(&(m, a1), &(_, a0))| (m, lerp(a0, a1).clamp(0.0, 1.0)))
                .collect(),
            hinge_angles: self
                .hinge_angles
                .iter()
                .zip(&start.hinge_angles)
                .map(|(&(b, a1), &(_, a0))| (b, lerp(a0, a1)))
                .collect(),
            glides: self
                .glides
                .iter()
                .zip(&start.glides)
                .map(|(&(b, g1), (_, g0))| (b, g0.lerp(&g1, t)))
                .collect(),
            forces: self
                .forces
                .iter()
                .zip(&start.forces)
                .map(|(&(p, f1), &(_, f0))| (p, f0.lerp(f1, t)))
                .collect(),
        }
    }

    /// Checks every target against `solver` without changing anything: ids exist, activations are
    /// in [0, 1], angles, glides and forces finite, glides within range.
    pub fn check(&self, solver: &Solver) -> Result<(), NetError> {
        let mut probe = solver.activations().to_vec();
        for &(m, a) in &self.activations {
            let count = probe.len();
            let slot = probe.get_mut(m as usize).ok_or(NetError::UnknownId {
                what: "muscle",
                index: m as usize,
                count,
            })?;
            *slot = a;
        }
        // Validates the range of every target without touching the solver.
        solver.check_activations(&probe)?;
        for &(b, angle) in &self.hinge_angles {
            solver.check_hinge_angle(b, angle)?;
        }
        for (b, glide) in &self.glides {
            solver.check_glide(*b, glide)?;
        }
        for &(p, f) in &self.forces {
            solver.check_external_force(p, f)?;
        }
        Ok(())
    }

    /// Applies the targets to `solver` at once (checked first: on an error nothing changes).
    pub fn apply(&self, solver: &mut Solver) -> Result<(), NetError> {
        self.check(solver)?;
        for &(m, a) in &self.activations {
            solver.set_activation(m, a)?;
        }
        solver.set_rigid(&self.hinge_angles, &self.glides)?;
        solver.set_external_forces(&self.forces)?;
        Ok(())
    }
}

/// How much relaxation each increment gets.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum IncrementPolicy {
    /// Relax to convergence after every increment: each frame is an equilibrium.
    Converge,
    /// Run at most this many sweeps per increment (a fixed budget per frame, as a real-time loop
    /// would); more increments then mean more relaxation, converging towards the equilibrium.
    Sweeps(u32),
}

/// What one increment did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Increment {
    /// 1-based increment number.
    pub step: u32,
    /// Total increments.
    pub of: u32,
    /// The relaxation after it.
    pub report: SolveReport,
}

/// An iterator over the increments of one change; read the frame from [`Increments::solver`]
/// between calls to `next`.
#[derive(Debug)]
pub struct Increments<'a> {
    solver: &'a mut Solver,
    start: StatusChange,
    target: StatusChange,
    policy: IncrementPolicy,
    step: u32,
    n: u32,
    failed: bool,
}

impl<'a> Increments<'a> {
    /// Prepares applying `change` to `solver` in `n` increments (n >= 1). The change is validated
    /// first: bad activations, angles, glides, forces or ids are an error and nothing changes.
    pub fn new(
        solver: &'a mut Solver,
        change: &StatusChange,
        n: u32,
        policy: IncrementPolicy,
    ) -> Result<Self, NetError> {
        if n == 0 {
            return Err(NetError::UnknownId {
                what: "increment count (must be >= 1)",
                index: 0,
                count: 0,
            });
        }
        Ok(Self {
            start: change.now(solver)?,
            solver,
            target: change.clone(),
            policy,
            step: 0,
            n,
            failed: false,
        })
    }

    /// The solver, holding the frame of the last increment.
    pub fn solver(&self) -> &Solver {
        self.solver
    }
}

impl Iterator for Increments<'_> {
    type Item = Result<Increment, SolveError>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.failed || self.step >= self.n {
            return None;
        }
        self.step += 1;
        let t = if self.step == self.n {
            1.0
        } else {
            self.step as f32 / self.n as f32
        };
        if let Err(e) = self.target.lerp_from(&self.start, t).apply(self.solver) {
            self.failed = true;
            return Some(Err(e.into()));
        }
        let result = match self.policy {
            IncrementPolicy::Converge => self.solver.solve(),
            IncrementPolicy::Sweeps(k) => self.solver.solve_for(k),
        };
        match result {
            Ok(report) => Some(Ok(Increment {
                step: self.step,
                of: self.n,
                report,
            })),
            Err(e) => {
                self.failed = true;
                Some(Err(e))
            }
        }
    }
}

impl Solver {
    /// Applies `change` in `n` increments, calling `on_frame` after each with the solver holding that
    /// frame. Returns the increments' reports.
    pub fn apply_in_increments(
        &mut self,
        change: &StatusChange,
        n: u32,
        policy: IncrementPolicy,
        mut on_frame: impl FnMut(&Increment, &Solver),
    ) -> Result<Vec<Increment>, SolveError> {
        let mut it = Increments::new(self, change, n, policy)?;
        let mut done = Vec::with_capacity(n as usize);
        while let Some(inc) = it.next() {
            let inc = inc?;
            on_frame(&inc, it.solver());
            done.push(inc);
        }
        Ok(done)
    }
}
