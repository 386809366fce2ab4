//! The GPU solver on the default head against the CPU one: one sweep from a posed state, and whole
//! poses (several AU sets, the jaw hinge among them) solved to the face's tolerance.
//!
//! Tolerances are relative to the head's mean arc rest length: [`ONE_SWEEP_TOL`] after one sweep
//! (rounding only) and [`POSE_TOL`] after a pose (both solves stop within the face's tolerance, 1e-3
//! of the mean arc length per sweep, of the same equilibrium, possibly some sweeps apart).
//!
//! With no adapter these tests print "skipped: no adapter" and pass, unless `TENSION_REQUIRE_GPU=1`.

use face::generate_head;
use face::rig::{Face, MuscleLayout, RigConfig, RigInput};
use glam::Vec3;
use tension_core::{Backend, GpuSolver, Solver, SolverConfig};

const ONE_SWEEP_TOL: f32 = 1.0e-5;
const POSE_TOL: f32 = 2.0e-2;

fn have_gpu() -> bool {
    match GpuSolver::new() {
        Ok(g) => {
            eprintln!("adapter: {}", g.adapter_name());
            true
        }
        Err(e) if std::env::var("TENSION_REQUIRE_GPU").as_deref() == Ok("1") => {
            panic!("TENSION_REQUIRE_GPU=1 but: {e}")
        }
        Err(e) => {
            eprintln!("skipped: no adapter ({e})");
            false
        }
    }
}

fn face(backend: Backend) -> Face {
    let head = generate_head(&face::HeadParams::default(), 5000).expect("default head");
    let layout = MuscleLayout::default_layout().expect("shipped layout");
    let config = SolverConfig {
        backend,
        ..Face::default_solver_config()
    };
    Face::new(RigInput::generated(&head), &layout, &RigConfig::default(), config).expect("rig")
}

fn max_diff(a: &[Vec3], b: &[Vec3], mean: f32) -> f32 {
    a.iter().zip(b).map(|(p, q)| (*p - *q).length()).fold(0.0f32, f32::max) / mean
}

#[test]
fn poses_on_the_gpu_match_the_cpu_on_the_default_head() {
    if !have_gpu() {
        return;
    }
    let (mut cpu, mut gpu) = (face(Backend::Parallel), face(Backend::Gpu));
    let mean = cpu.solver().net().mean_rest_len();
    let d = max_diff(&cpu.skin_positions(), &gpu.skin_positions(), mean);
    assert!(d <= POSE_TOL, "rest: {d}");
    let mut worst = d;
    // A smile, brows up, a frown with the nose wrinkler, the jaw dropped and stretched open (the hinge), lips pressed,
    // the jaw thrust and shifted (its glide) and the cheeks puffed (air pressure: applied forces).
    for aus in [
        "12E", "1+2", "4+9", "26", "27", "23+24", "6+12+25", "29E", "R30E", "26+L30E", "34E",
    ] {
        let (a, b) = (cpu.pose(aus).unwrap(), gpu.pose(aus).unwrap());
        let (ra, rb) = (a.last().unwrap().report, b.last().unwrap().report);
        assert!(ra.converged && rb.converged, "{aus}: cpu {ra:?}, gpu {rb:?}");
        let d = max_diff(&cpu.skin_positions(), &gpu.skin_positions(), mean);
        eprintln!(
            "{aus}: {d:e} mean arcs (cpu {} sweeps, gpu {} sweeps)",
            ra.sweeps, rb.sweeps
        );
        worst = worst.max(d);
        assert!(d <= POSE_TOL, "{aus}: skin differs by {d} mean arc lengths");
        // The same masking and bone-floor behaviour: the muscle status and hinge angles agree.
        assert_eq!(cpu.solver().activations(), gpu.solver().activations());
        assert_eq!(cpu.solver().hinge_angles(), gpu.solver().hinge_angles());
        assert_eq!(cpu.solver().glides(), gpu.solver().glides());
    }
    eprintln!("largest pose difference {worst:e} mean arc lengths (tolerance {POSE_TOL:e})");
}

#[test]
fn one_sweep_on_the_gpu_matches_the_reference_on_a_posed_head() {
    if !have_gpu() {
        return;
    }
    let mut posed = face(Backend::Parallel);
    posed.pose("12E+26+29C+L30C+34C").unwrap();
    let s = posed.solver();
    // Start both from the posed state with more force, so the sweep moves every loaded point.
    let make = |backend| {
        let mut t = Solver::new(
            s.net().clone(),
            SolverConfig {
                backend,
                ..Face::default_solver_config()
            },
        );
        for (b, &a) in s.hinge_angles().iter().enumerate() {
            t.set_hinge_angle(b as u32, a).unwrap();
            t.set_glide(b as u32, s.glides()[b]).unwrap();
        }
        let forces: Vec<(u32, Vec3)> = (0..s.net().point_count() as u32)
            .map(|p| (p, s.applied_force(p)))
            .collect();
        t.set_external_forces(&forces).unwrap();
        let pos: Vec<Vec3> = s.positions().iter().map(|p| Vec3::from_slice(p)).collect();
        t.set_positions(&pos).unwrap();
        let act: Vec<f32> = s.activations().iter().map(|a| (a * 1.5 + 0.1).min(1.0)).collect();
        t.set_activations(&act).unwrap();
        t
    };
    let (mut cpu, mut gpu) = (make(Backend::Reference), make(Backend::Gpu));
    let mean = cpu.net().mean_rest_len();
    for (sweep, omega) in [(0, 1.0), (1, 1.5), (2, 1.7)] {
        let a = cpu.sweep_with(omega, sweep).unwrap();
        let b = gpu.sweep_with(omega, sweep).unwrap();
        let pa: Vec<Vec3> = cpu.positions().iter().map(|p| Vec3::from_slice(p)).collect();
        let pb: Vec<Vec3> = gpu.positions().iter().map(|p| Vec3::from_slice(p)).collect();
        let d = max_diff(&pa, &pb, mean);
        eprintln!(
            "sweep {sweep}: {d:e} mean arcs; residuals {} / {}",
            a.residual_max, b.residual_max
        );
        assert!(d <= ONE_SWEEP_TOL, "sweep {sweep}: {d} mean arc lengths");
    }
}
