//! Builds a skin-over-bone sheet with one linear muscle, contracts the muscle in increments and
//! prints how far the skin at the muscle's heads and further out has moved in each frame.
//!
//! Run: `cargo run --release -p tension-core --example contract`

use tension_core::synthetic::{SheetSpec, sheet};
use tension_core::{IncrementPolicy, Solver, SolverConfig, StatusChange};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let sh = sheet(&SheetSpec::new(60, 40))?;
    let muscle = sh.muscle.ok_or("the sheet has no muscle")?;
    let (cx, cy) = (sh.nx / 2, sh.ny / 2);
    let probes = [
        ("head", sh.skin(cx, cy)),
        ("1 cm out", sh.skin(cx - 5, cy)),
        ("2 cm out", sh.skin(cx - 10, cy)),
    ];
    let rest = sh.net.rest_positions().to_vec();
    println!(
        "net: {} points, {} arcs; contracting muscle {muscle} from 0 to 1 in 8 increments",
        sh.net.point_count(),
        sh.net.arc_count()
    );
    let mut solver = Solver::new(sh.net, SolverConfig::default());
    let change = StatusChange::activations([(muscle, 1.0)]);
    solver.apply_in_increments(&change, 8, IncrementPolicy::Converge, |inc, s| {
        let moved: Vec<String> = probes
            .iter()
            .map(|(name, p)| format!("{name} {:.4} cm", (s.position(*p) - rest[*p as usize]).length()))
            .collect();
        println!(
            "frame {}/{}: activation {:.3}, {} sweeps, converged {}; displacement: {}",
            inc.step,
            inc.of,
            s.activations()[muscle as usize],
            inc.report.sweeps,
            inc.report.converged,
            moved.join(", ")
        );
    })?;
    Ok(())
}
