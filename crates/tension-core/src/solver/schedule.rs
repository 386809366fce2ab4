//! The Chebyshev schedule and the stop rules of a solve, written once: the CPU loop
//! ([`super::Solver::solve_for`]) drives it sweep by sweep, the GPU path replays it over the
//! records a batch reads back, and `reduce.wgsl` halts a batch on the same thresholds, which are
//! generated into WGSL from the constants here (see `gpu::records::wgsl_constants`).

use super::{Acceleration, SolveReport, SolverConfig};
use crate::error::SolveError;

/// Sweeps without a 1% improvement of the best residual after which acceleration is switched off.
pub(crate) const STALL_SWEEPS: u32 = 400;
/// The best residual counts as improved when a sweep's residual is below this share of it.
pub(crate) const IMPROVEMENT: f32 = 0.99;
/// An accelerated sweep whose residual grows past this multiple of the last one restarts the
/// schedule (plain sweeps, then acceleration again, with the same spectral radius: such a jump comes
/// from a constraint switching, a floor or the stretch guard, not from a too small radius, which
/// only slows the solve down; [`ADAPT_WINDOW`] raises that).
pub(crate) const RESTART_GROWTH: f32 = 2.0;
/// Every this many accelerated sweeps the schedule compares the residual norm's decay over them
/// with what its spectral radius promises; where the solve is much slower, the radius is raised to
/// the eigenvalue that explains the observed decay (the largest eigenvalue of the plain iteration,
/// which an early estimate or the configured value understated: smooth modes across a large net).
pub(crate) const ADAPT_WINDOW: u32 = 16;
/// The radius is raised when the decay per sweep is worse than this share of the way from the
/// promised rate to 1 (0.5: the solve runs at less than half its promised speed).
const ADAPT_SLOW: f64 = 0.5;
/// A solve diverges when its residual grows past this multiple of its first sweep's residual
/// while also larger than the mean arc rest length.
pub(crate) const DIVERGED_GROWTH: f32 = 1.0e4;

/// Each time a plain (unaccelerated) solve stalls for another [`STALL_SWEEPS`], its moves are scaled
/// by this factor: a damped Jacobi step breaks the two-sweep cycle that plain Jacobi can fall into
/// where a muscle holds an arc at its limit (both ends correct the whole overstretch, the arc drops
/// below its limit, the pull carries it past again), so the solve settles at the same fixed point.
pub(crate) const STALL_DAMPING: f32 = 0.5;
/// While plain sweeps stall, progress is any improvement of the best residual below this share
/// of it: a slow solve still gains this much in [`STALL_SWEEPS`], a cycle does not.
const PLAIN_PROGRESS: f32 = 0.999;
/// Damping is for cycles whose residual is at least this share of the mean arc rest length: the
/// cycle at an arc's limit moves its ends by about the stretch guard's creep (2 % of a rest length),
/// while a plain solve that wanders slowly near a tight tolerance stays far below it (there, smaller
/// moves only slow it down).
const CYCLE_FLOOR: f32 = 5.0e-3;
/// The smallest move scale damping reaches.
const MIN_DAMPING: f32 = 0.125;

/// The smallest and largest spectral radius an estimate may give.
const RHO_RANGE: (f32, f32) = (0.5, 0.9995);

/// The reductions of one sweep the schedule reads.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Observed {
    /// Largest residual move, cm.
    pub(crate) residual_max: f32,
    /// Sum of squared residual moves, cm^2.
    pub(crate) residual_sq: f64,
    /// Largest actual move, cm.
    pub(crate) move_max: f32,
}

/// What a sweep's record means for the solve.
#[derive(Debug)]
pub(crate) enum Step {
    /// Go on.
    Continue,
    /// Go on, with prev set to x first (a restart or a stall).
    ResetPrev,
    /// The residual is below tolerance: the solve is done.
    Converged,
    /// The residual grew without bound.
    Diverged(SolveError),
}

/// The state of a solve's loop: the spectral radius, the Chebyshev weight, and what the stop rules
/// remember of earlier sweeps.
#[derive(Debug, Clone)]
pub(crate) struct Schedule {
    pub(crate) rho: Option<f32>,
    delay: u32,
    auto_rho: bool,
    omega: f32,
    pub(crate) since_restart: u32,
    pub(crate) first_residual: Option<f32>,
    last_norm: f64,
    /// The residual norm at the start of the current window of accelerated sweeps.
    window_norm: f64,
    pub(crate) last_residual: f32,
    pub(crate) best: f32,
    pub(crate) since_best: u32,
    /// Sweeps since the best residual last fell below [`PLAIN_PROGRESS`] of itself while already
    /// plain (acceleration stalled), and that best.
    plain_since_best: u32,
    plain_best: f32,
    /// Scale of every move (1 until plain sweeps stall too).
    damping: f32,
    pub(crate) tol_cm: f32,
    mean: f32,
    /// See [`SolverConfig::accuracy`].
    accuracy: f32,
    /// The residual norm at the start of the current window of plain sweeps, and how many plain
    /// sweeps that window holds so far.
    plain_window: (f64, u32),
    /// The decay of the residual norm per plain sweep over the last full window: the plain
    /// iteration's largest eigenvalue (for a solve without acceleration).
    plain_decay: Option<f32>,
    /// The eigenvalue the last full window of accelerated sweeps decayed as (see
    /// [`Schedule::adapt`]): the mode the residual is made of now.
    window_lambda: Option<f32>,
    /// The sweep at which the residual first fell below tolerance.
    first_claim: Option<u32>,
}

/// The share of [`SolverConfig::accuracy`] the error estimate must reach before a solve stops.
/// The estimate reads the residual through the contraction rate, which the schedule knows only
/// approximately: on the ICT head's 45E in four increments (its lower lids sliding as they close)
/// it read 0.94 % where the frame was 1.21 % from equilibrium, 1.29x low. Aiming at 0.8 keeps such
/// a frame within the accuracy, for the few dozen sweeps that 20 % more of the slowest mode costs.
const ESTIMATE_MARGIN: f32 = 0.8;
/// The f32 floor of a residual: this many units in the last place of the largest coordinate.
const FLOOR_ULPS: f32 = 4.0;
/// The fewest sweeps a solve spends trying to meet the accuracy after its residual first met the
/// tolerance (see [`Schedule::settled`]).
const FLOOR_SWEEPS: u32 = 64;

impl Schedule {
    /// The schedule at the start of a solve of a net with mean arc rest length `mean_rest_len`.
    pub(crate) fn new(config: &SolverConfig, mean_rest_len: f32) -> Self {
        let (rho, delay) = match config.acceleration {
            Acceleration::None => (None, u32::MAX),
            Acceleration::Chebyshev { rho, delay } => (rho, delay.max(2)),
        };
        Self {
            rho,
            delay,
            auto_rho: rho.is_none(),
            omega: 1.0,
            since_restart: 0,
            first_residual: None,
            last_norm: 0.0,
            window_norm: 0.0,
            last_residual: f32::INFINITY,
            best: f32::INFINITY,
            since_best: 0,
            plain_since_best: 0,
            plain_best: f32::INFINITY,
            damping: 1.0,
            tol_cm: config.tolerance * mean_rest_len,
            mean: mean_rest_len,
            accuracy: config.accuracy,
            plain_window: (0.0, 0),
            plain_decay: None,
            window_lambda: None,
            first_claim: None,
        }
    }

    /// Follows the residual norm's decay over windows of [`ADAPT_WINDOW`] plain sweeps.
    fn observe_plain_decay(&mut self, accelerating: bool, norm: f64) {
        if accelerating {
            self.plain_window = (0.0, 0);
            return;
        }
        let (start, n) = self.plain_window;
        if n == 0 || start <= 0.0 {
            self.plain_window = (norm, 1);
        } else if n == ADAPT_WINDOW {
            if norm > 0.0 {
                let q = (norm / start).powf(1.0 / f64::from(ADAPT_WINDOW)) as f32;
                self.plain_decay = Some(q.clamp(RHO_RANGE.0, RHO_RANGE.1));
            }
            self.plain_window = (norm, 1);
        } else {
            self.plain_window.1 += 1;
        }
    }

    /// The eigenvalue of the plain iteration that the residual decays as now: what the last
    /// window of accelerated sweeps showed, else the last window of plain sweeps, else the
    /// Chebyshev radius (configured or estimated), else the largest radius the schedule allows
    /// (the cautious guess). The radius [`Schedule::adapt`] raises is a bound for the weights,
    /// not the mode the residual is in: a solve that raised it early for a slow transient would
    /// read every later residual as that slow.
    fn lambda(&self) -> f32 {
        let accelerated = self.since_restart > self.delay;
        let seen = if accelerated {
            self.window_lambda.or(self.plain_decay)
        } else {
            self.plain_decay.or(self.window_lambda)
        };
        seen.or(self.rho).unwrap_or(RHO_RANGE.1).min(RHO_RANGE.1)
    }

    /// Whether a solve whose residual was below tolerance once is done trying to meet the
    /// accuracy after `sweeps` sweeps: it has run as many sweeps again as it took to get there (at
    /// least [`FLOOR_SWEEPS`]). Where the estimate stays above the accuracy that long, the
    /// residual is at a floor (rounding, constraints switching or creeping at their limits), which
    /// the linear estimate overstates many times (measured on the ICT head). A count of sweeps,
    /// so the GPU's batches end where it falls.
    pub(crate) fn settled(&self, sweeps: u32) -> bool {
        self.settled_after(sweeps, 1)
    }

    /// Whether `times` times as many sweeps again as it took to claim convergence first (at least
    /// `times` x [`FLOOR_SWEEPS`]) have run since (see [`Schedule::settled`]).
    pub(crate) fn settled_after(&self, sweeps: u32, times: u32) -> bool {
        self.first_claim
            .is_some_and(|claimed| sweeps.saturating_sub(claimed) > times * claimed.max(FLOOR_SWEEPS))
    }

    /// Whether a solve whose residual fell below tolerance ([`Step::Converged`]) may stop, given
    /// the largest displacement from rest of a free point (`moved_cm`) and the largest coordinate
    /// (`extent_cm`). Sets the report's error estimate; when the estimate is above what
    /// [`SolverConfig::accuracy`] allows, lowers the tolerance to the residual that would meet it,
    /// marks the report not converged, and says to go on.
    pub(crate) fn accept(&mut self, report: &mut SolveReport, moved_cm: f32, extent_cm: f32) -> bool {
        let r = report.residual * self.mean;
        let gap = 1.0 - self.lambda();
        report.error_estimate_cm = r / gap;
        if self.accuracy <= 0.0 {
            return true;
        }
        // An error below the tolerance's own length is met whatever the displacement. The estimate
        // aims [`ESTIMATE_MARGIN`] under the accuracy.
        let allowed = (ESTIMATE_MARGIN * self.accuracy * moved_cm).max(self.tol_cm);
        let floor = FLOOR_ULPS * extent_cm * f32::EPSILON;
        self.first_claim.get_or_insert(report.sweeps);
        if report.error_estimate_cm <= allowed || r <= floor || self.settled(report.sweeps) {
            return true;
        }
        self.tol_cm = (allowed * gap).max(floor);
        report.converged = false;
        false
    }

    /// Starts from the spectral radius an earlier solve of the same net raised its own to (see
    /// [`ADAPT_WINDOW`]), where that is larger than the configured one.
    pub(crate) fn with_learned_rho(mut self, learned: Option<f32>) -> Self {
        if let (Some(rho), Some(l)) = (self.rho, learned)
            && !self.auto_rho
            && l > rho
        {
            self.rho = Some(l);
        }
        self
    }

    /// The spectral radius this solve raised its configured one to, if it did.
    pub(crate) fn learned_rho(&self, config: &SolverConfig) -> Option<f32> {
        match (config.acceleration, self.rho) {
            (Acceleration::Chebyshev { rho: Some(start), .. }, Some(now)) if now > start => Some(now),
            _ => None,
        }
    }

    /// The weight of the next sweep and whether it is accelerated.
    pub(crate) fn plan(&mut self) -> (f32, bool) {
        let accelerating = self.since_restart >= self.delay && self.rho.is_some() && self.since_best < STALL_SWEEPS;
        if accelerating {
            let r2 = self.rho.unwrap_or(0.0).powi(2);
            self.omega = if self.since_restart == self.delay {
                2.0 / (2.0 - r2)
            } else {
                4.0 / (4.0 - r2 * self.omega)
            };
        } else {
            self.omega = 1.0;
        }
        (self.omega, accelerating)
    }

    /// The scale of the next sweep's moves (multiplies the solver's `gamma`): 1 unless plain sweeps
    /// have stalled (see [`STALL_DAMPING`]).
    pub(crate) fn gamma_scale(&self) -> f32 {
        self.damping
    }

    /// Whether the spectral radius is estimated from this sweep's record (so the next sweep's weight
    /// cannot be planned before it is read back).
    pub(crate) fn estimates_rho(&self, accelerating: bool) -> bool {
        !accelerating && self.auto_rho && self.since_restart + 1 == self.delay
    }

    /// Whether this (planned) sweep ends a window of [`ADAPT_WINDOW`] accelerated sweeps, after
    /// which the spectral radius may change (so the GPU ends its batch there).
    pub(crate) fn ends_window(&self, accelerating: bool) -> bool {
        accelerating
            && self.since_restart > self.delay + ADAPT_WINDOW
            && (self.since_restart - self.delay).is_multiple_of(ADAPT_WINDOW)
    }

    /// Compares the decay of the residual norm over the last window with the rate the radius
    /// promises and raises the radius if the solve is much slower (see [`ADAPT_WINDOW`]).
    fn adapt(&mut self, norm: f64) {
        let Some(rho) = self.rho else { return };
        if self.window_norm > 0.0 && norm > 0.0 {
            let q = (norm / self.window_norm).powf(1.0 / f64::from(ADAPT_WINDOW));
            let rho = f64::from(rho);
            // The eigenvalue lambda whose mode decays by q a sweep under the two-term recurrence
            // e' = omega lambda e + (1 - omega) e_prev: q^2 - omega lambda q + omega - 1 = 0.
            let omega = f64::from(self.omega);
            let lambda = if q < 1.0 {
                (q * q + omega - 1.0) / (omega * q)
            } else {
                1.0
            };
            self.window_lambda = Some((lambda as f32).clamp(RHO_RANGE.0, RHO_RANGE.1));
            let promised = 2.0 / (1.0 + (1.0 - rho * rho).max(0.0).sqrt()) - 1.0;
            if q < 1.0 && q > promised + ADAPT_SLOW * (1.0 - promised) && lambda > rho {
                // A window's decay can be a transient of the recurrence as much as a slow mode:
                // the gap to 1 shrinks at most fourfold a window.
                let raised = lambda.min(1.0 - 0.25 * (1.0 - rho));
                self.rho = Some((raised as f32).clamp(RHO_RANGE.0, RHO_RANGE.1));
            }
        }
        self.window_norm = norm;
    }

    /// Takes in sweep `sweep`'s reductions (planned by the last [`Schedule::plan`], `accelerating`
    /// as it said), updates `report`, and says what the solve does next.
    pub(crate) fn observe(&mut self, sweep: u32, s: Observed, accelerating: bool, report: &mut SolveReport) -> Step {
        let r = s.residual_max;
        report.sweeps = sweep + 1;
        report.residual = r / self.mean;
        report.largest_move_cm = s.move_max;
        let first = *self.first_residual.get_or_insert(r.max(f32::MIN_POSITIVE));
        self.observe_plain_decay(accelerating, s.residual_sq.sqrt());
        if r <= self.tol_cm || self.settled(report.sweeps) {
            // The caller measures the displacement and asks [`Schedule::accept`].
            report.converged = true;
            return Step::Converged;
        }
        let growth = r / first;
        if growth > DIVERGED_GROWTH && r > self.mean {
            return Step::Diverged(SolveError::Diverged {
                sweep,
                largest_move_cm: s.move_max,
                growth,
            });
        }
        // Chebyshev can fall into a slow cycle where constraints switch on and off; when the best
        // residual has not improved for a while, the rest of the solve runs plain (damped) Jacobi.
        let mut reset = false;
        if r < IMPROVEMENT * self.best {
            self.best = r;
            self.since_best = 0;
            self.plain_since_best = 0;
            self.plain_best = r;
        } else if self.since_best < STALL_SWEEPS {
            self.since_best += 1;
            reset |= self.since_best == STALL_SWEEPS;
        } else if r < PLAIN_PROGRESS * self.plain_best {
            // Plain, and slowly getting there.
            self.plain_best = r;
            self.plain_since_best = 0;
        } else if r > CYCLE_FLOOR * self.mean {
            // Plain sweeps make no progress at all, far above rounding: a cycle, so damp the moves.
            self.plain_since_best += 1;
            if self.plain_since_best >= STALL_SWEEPS && self.damping > MIN_DAMPING {
                self.damping *= STALL_DAMPING;
                self.plain_since_best = 0;
            }
        }
        let norm = s.residual_sq.sqrt();
        if self.estimates_rho(accelerating) && self.last_norm > 0.0 {
            self.rho = Some(((norm / self.last_norm) as f32).clamp(RHO_RANGE.0, RHO_RANGE.1));
        }
        if accelerating && r > RESTART_GROWTH * self.last_residual {
            // A constraint switched: restart the acceleration from here.
            self.since_restart = 0;
            self.window_norm = 0.0;
            reset = true;
        } else {
            if accelerating && self.since_restart == self.delay + ADAPT_WINDOW {
                // The first window opens after the recurrence's start-up transient.
                self.window_norm = norm;
            } else if self.ends_window(accelerating) {
                self.adapt(norm);
            }
            self.since_restart += 1;
        }
        self.last_norm = norm;
        self.last_residual = r;
        if reset { Step::ResetPrev } else { Step::Continue }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(s: &mut Schedule, residuals: impl Iterator<Item = f32>) {
        let mut report = SolveReport::NONE;
        for (sweep, r) in residuals.enumerate() {
            let (_, accelerating) = s.plan();
            let seen = Observed {
                residual_max: r,
                residual_sq: f64::from(r * r),
                move_max: 0.9 * r,
            };
            assert!(matches!(
                s.observe(sweep as u32, seen, accelerating, &mut report),
                Step::Continue | Step::ResetPrev
            ));
        }
    }

    #[test]
    fn a_solve_whose_plain_sweeps_stall_too_is_damped() {
        let config = SolverConfig::default();
        // A residual that stays where it is (a two-sweep cycle): acceleration goes off after
        // STALL_SWEEPS, and after as many plain sweeps more the moves are halved, then halved again.
        let mut s = Schedule::new(&config, 1.0);
        run(&mut s, std::iter::repeat_n(0.03, 2 * STALL_SWEEPS as usize + 1));
        assert_eq!(s.gamma_scale(), STALL_DAMPING);
        run(&mut s, std::iter::repeat_n(0.03, STALL_SWEEPS as usize));
        assert_eq!(s.gamma_scale(), STALL_DAMPING * STALL_DAMPING);
        // Damping has a floor.
        run(&mut s, std::iter::repeat_n(0.03, 10 * STALL_SWEEPS as usize));
        assert_eq!(s.gamma_scale(), MIN_DAMPING);
    }

    /// The residuals of a linear mode with eigenvalue `lambda` under the schedule's own weights
    /// (e' = omega lambda e + (1 - omega) e_prev), for `sweeps` sweeps; returns the radius after.
    fn mode(lambda: f32, sweeps: usize) -> Option<f32> {
        let config = SolverConfig::default();
        let mut s = Schedule::new(&config, 1.0);
        let mut report = SolveReport::NONE;
        let (mut e, mut prev) = (1.0f64, 1.0f64);
        for sweep in 0..sweeps {
            let (omega, accelerating) = s.plan();
            let next = f64::from(omega) * f64::from(lambda) * e + (1.0 - f64::from(omega)) * prev;
            // The residual move of a mode is proportional to its error.
            let r = (next * (1.0 - f64::from(lambda))).abs() as f32;
            let seen = Observed {
                residual_max: r,
                residual_sq: f64::from(r * r),
                move_max: r,
            };
            let step = s.observe(sweep as u32, seen, accelerating, &mut report);
            (prev, e) = (e, next);
            if matches!(step, Step::ResetPrev) {
                prev = e;
            }
        }
        s.rho
    }

    /// A solve of one linear mode with eigenvalue `lambda`, starting 1 cm from equilibrium, on a
    /// net whose largest displacement is 1 cm, stopped by the schedule's rules with `accuracy`:
    /// the sweeps, the true error left, and the report.
    fn solve_mode(lambda: f64, accuracy: f32) -> (u32, f64, SolveReport) {
        let config = SolverConfig {
            tolerance: 1.0e-4,
            accuracy,
            ..SolverConfig::default()
        };
        let mut s = Schedule::new(&config, 1.0);
        let mut report = SolveReport::NONE;
        let (mut e, mut prev) = (1.0f64, 1.0f64);
        for sweep in 0..20_000 {
            let (omega, accelerating) = s.plan();
            let next = f64::from(omega) * lambda * e + (1.0 - f64::from(omega)) * prev;
            let r = (next * (1.0 - lambda)).abs() as f32;
            let seen = Observed {
                residual_max: r,
                residual_sq: f64::from(r * r),
                move_max: (next - e).abs() as f32,
            };
            let step = s.observe(sweep, seen, accelerating, &mut report);
            (prev, e) = (e, next);
            match step {
                Step::ResetPrev => prev = e,
                Step::Converged if s.accept(&mut report, 1.0, 10.0) => return (sweep + 1, e.abs(), report),
                _ => {}
            }
        }
        panic!("the mode did not converge: error {e}");
    }

    #[test]
    fn a_solve_goes_on_until_its_estimated_error_meets_the_accuracy() {
        // A smooth mode at 0.998: where its residual first meets the tolerance (1e-4), the mode
        // is 1 / (1 - 0.998) = 500 times as far, 5 % of the displacement.
        let (early, far, _) = solve_mode(0.998, 0.0);
        assert!(far > 0.03, "the residual rule alone stops {far} cm away");
        // With the default accuracy (1 %) the solve goes on until the estimate is within it, and
        // the estimate is near the error that is truly left.
        let (sweeps, near, report) = solve_mode(0.998, DEFAULT_ACCURACY_FOR_TESTS);
        assert!(report.converged && sweeps > early, "{sweeps} sweeps after {early}");
        assert!(near <= 0.012, "the error left is {near} cm, over 1 % of 1 cm");
        let ratio = f64::from(report.error_estimate_cm) / near;
        assert!(
            (0.5..=3.0).contains(&ratio),
            "estimate {} for an error of {near}",
            report.error_estimate_cm
        );
        // A fast mode meets the accuracy as soon as its residual meets the tolerance.
        let (fast, fast_err, _) = solve_mode(0.9, DEFAULT_ACCURACY_FOR_TESTS);
        let (fast_plain_rule, _, _) = solve_mode(0.9, 0.0);
        assert_eq!(fast, fast_plain_rule);
        assert!(fast_err < 1.0e-2);
    }

    const DEFAULT_ACCURACY_FOR_TESTS: f32 = crate::solver::DEFAULT_ACCURACY;

    #[test]
    fn a_slow_mode_raises_the_spectral_radius_to_its_eigenvalue() {
        // The default radius 0.99 promises 0.75 a sweep; a smooth mode at 0.998 decays far slower,
        // so the radius rises to about it (a window's decay mixes the recurrence's two roots, so
        // a little past it), which speeds that mode up.
        let rho = mode(0.998, 400).expect("a radius");
        assert!(rho > 0.995 && rho <= 0.999, "radius {rho}");
        // A mode inside the radius decays as promised: the radius stays.
        assert_eq!(mode(0.95, 400), Some(0.99));
    }

    #[test]
    fn a_solve_starts_from_the_radius_an_earlier_one_learned_never_below_the_configured() {
        let config = SolverConfig::default();
        let learned = Schedule::new(&config, 1.0).with_learned_rho(Some(0.998));
        assert_eq!(learned.rho, Some(0.998));
        assert_eq!(learned.learned_rho(&config), Some(0.998));
        let lower = Schedule::new(&config, 1.0).with_learned_rho(Some(0.95));
        assert_eq!(lower.rho, Some(0.99));
        assert_eq!(lower.learned_rho(&config), None);
        // An estimated radius (rho: None) is the solve's own.
        let auto = SolverConfig {
            acceleration: Acceleration::Chebyshev { rho: None, delay: 10 },
            ..config
        };
        assert_eq!(Schedule::new(&auto, 1.0).with_learned_rho(Some(0.998)).rho, None);
    }

    #[test]
    fn a_solve_that_keeps_improving_is_never_damped() {
        let config = SolverConfig::default();
        let mut s = Schedule::new(&config, 1.0);
        run(&mut s, (0..3 * STALL_SWEEPS).map(|k| 0.03 * 0.998f32.powi(k as i32)));
        assert_eq!(s.gamma_scale(), 1.0);
    }
}
