//! The n-increment contraction: a change of muscle status applied in n steps of 1/n, each a frame.
//!
//! As in the paper's Euler analogy, the change is not applied at once: after increment `s` of `n`
//! the activations (and hinge angles) are `start + (target - start) s / n`, and the net is relaxed
//! before the next increment. Every increment leaves a valid frame; the state persists afterwards,
//! so the next change starts from here and the order of changes matters.

use crate::error::{NetError, SolveError};
use crate::solver::{SolveReport, Solver};

/// A change of muscle status: new activations for some muscles and new angles for some hinges.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct StatusChange {
    /// `(muscle index, target activation in [0, 1])`.
    pub activations: Vec<(u32, f32)>,
    /// `(rigid body index, target hinge angle in radians)`.
    pub hinge_angles: Vec<(u32, f32)>,
}

impl StatusChange {
    /// A change that sets the given muscles' activations.
    pub fn activations(pairs: impl IntoIterator<Item = (u32, f32)>) -> Self {
        Self {
            activations: pairs.into_iter().collect(),
            hinge_angles: Vec::new(),
        }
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
    start_act: Vec<(u32, f32)>,
    target_act: Vec<(u32, f32)>,
    start_hinge: Vec<(u32, f32)>,
    target_hinge: Vec<(u32, f32)>,
    policy: IncrementPolicy,
    step: u32,
    n: u32,
    failed: bool,
}

impl<'a> Increments<'a> {
    /// Prepares applying `change` to `solver` in `n` increments (n >= 1). The change is validated
    /// first: bad activations, angles or ids are an error and nothing changes.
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
        let mut probe = solver.activations().to_vec();
        for &(m, a) in &change.activations {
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
        for &(b, angle) in &change.hinge_angles {
            solver.check_hinge_angle(b, angle)?;
        }
        let start_act = change
            .activations
            .iter()
            .map(|&(m, _)| (m, solver.activations()[m as usize]))
            .collect();
        let start_hinge = change
            .hinge_angles
            .iter()
            .map(|&(b, _)| (b, solver.hinge_angles()[b as usize]))
            .collect();
        Ok(Self {
            solver,
            start_act,
            target_act: change.activations.clone(),
            start_hinge,
            target_hinge: change.hinge_angles.clone(),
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
        let t = self.step as f32 / self.n as f32;
        let lerp = |a: f32, b: f32| if self.step == self.n { b } else { a + (b - a) * t };
        for (&(m, a0), &(_, a1)) in self.start_act.iter().zip(&self.target_act) {
            if let Err(e) = self.solver.set_activation(m, lerp(a0, a1).clamp(0.0, 1.0)) {
                self.failed = true;
                return Some(Err(e.into()));
            }
        }
        for (&(b, a0), &(_, a1)) in self.start_hinge.iter().zip(&self.target_hinge) {
            if let Err(e) = self.solver.set_hinge_angle(b, lerp(a0, a1)) {
                self.failed = true;
                return Some(Err(e.into()));
            }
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
