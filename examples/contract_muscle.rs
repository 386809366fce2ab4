//! The main job until the `animate` binary lands: contract a muscle of a skin-over-bone tension net
//! in increments and print each frame's displacement. Run: `cargo run --release --example contract_muscle`.

use tension::core::synthetic::{SheetSpec, sheet};
use tension::core::{IncrementPolicy, Solver, SolverConfig, StatusChange};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let sh = sheet(&SheetSpec::new(80, 50))?;
    let muscle = sh.muscle.ok_or("no muscle")?;
    let head = sh.centre();
    let rest = sh.net.rest_positions()[head as usize];
    let mut solver = Solver::new(sh.net, SolverConfig::default());
    let frames = solver.apply_in_increments(
        &StatusChange::activations([(muscle, 1.0)]),
        4,
        IncrementPolicy::Converge,
        |inc, s| {
            let d = s.position(head) - rest;
            println!(
                "increment {}/{}: head moved ({:+.4}, {:+.4}, {:+.4}) cm after {} sweeps",
                inc.step, inc.of, d.x, d.y, d.z, inc.report.sweeps
            );
        },
    )?;
    println!(
        "{} frames, all converged: {}",
        frames.len(),
        frames.iter().all(|f| f.report.converged)
    );
    Ok(())
}
