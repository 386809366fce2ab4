//! The GPU backend against the CPU reference: random sheets, one sweep and at convergence, masking,
//! the bone floor, hinges and glides, ramped forces, the sweep cap and non-finite input.
//!
//! Tolerances are relative to the net's mean arc rest length: [`ONE_SWEEP_TOL`] after one sweep
//! (rounding only: the GPU may fuse multiply-adds and its square root and division may differ by an
//! ulp or two) and [`CONVERGED_TOL`] at convergence (both stop within the solver's tolerance of the
//! same fixed point, 1e-4 of the mean arc length per sweep, possibly a few sweeps apart).
//!
//! With no adapter these tests print "skipped: no adapter" and pass, unless `TENSION_REQUIRE_GPU=1`
//! (CI sets it and installs lavapipe), when they fail.
#![cfg(feature = "gpu")]

use glam::{Quat, Vec3};
use tension_core::synthetic::{Sheet, SheetSpec, sheet};
use tension_core::*;

/// Largest position difference after one sweep, relative to the mean arc rest length.
const ONE_SWEEP_TOL: f32 = 1.0e-5;
/// Largest position difference at convergence, relative to the mean arc rest length.
const CONVERGED_TOL: f32 = 5.0e-3;

fn gpu() -> Option<GpuSolver> {
    match GpuSolver::new() {
        Ok(g) => {
            eprintln!("adapter: {}", g.adapter_name());
            Some(g)
        }
        Err(e) if std::env::var("TENSION_REQUIRE_GPU").as_deref() == Ok("1") => {
            panic!("TENSION_REQUIRE_GPU=1 but: {e}")
        }
        Err(e) => {
            eprintln!("skipped: no adapter ({e})");
            None
        }
    }
}

/// A small deterministic generator (xorshift64*), so the random nets are the same on every run.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn unit(&mut self) -> f32 {
        (self.next() >> 40) as f32 / (1u64 << 24) as f32
    }
    fn range(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.unit()
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// A random sheet whose point count is not a multiple of 16, a random pre-stretch, random applied
/// forces on a few skin points and a random activation of its muscle.
struct Case {
    sheet: Sheet,
    forces: Vec<(u32, Vec3)>,
    activation: f32,
}

fn random_case(rng: &mut Rng) -> Case {
    loop {
        let mut spec = SheetSpec::new(5 + rng.below(30), 5 + rng.below(30));
        spec.pre_stretch = rng.range(1.0, 1.25);
        // Half the sheets with a shape stiffness on the skin (the preload and its pull on the GPU).
        if rng.below(2) == 0 {
            spec.skin = spec.skin.with_shape(rng.range(0.05, 0.6));
        }
        let sheet = sheet(&spec).unwrap();
        if sheet.net.point_count().is_multiple_of(16) {
            continue;
        }
        let forces = (0..1 + rng.below(6))
            .map(|_| {
                let p = sheet.skin(rng.below(spec.nx), rng.below(spec.ny));
                (
                    p,
                    Vec3::new(rng.range(-0.05, 0.05), rng.range(-0.05, 0.05), rng.range(-0.05, 0.05)),
                )
            })
            .collect();
        return Case {
            sheet,
            forces,
            activation: rng.range(0.0, 1.0),
        };
    }
}

fn solver(net: &TensionNet, config: SolverConfig, backend: Backend, gpu: &GpuSolver) -> Solver {
    let s = Solver::new(net.clone(), SolverConfig { backend, ..config });
    if backend == Backend::Gpu {
        s.with_gpu(gpu.clone())
    } else {
        s
    }
}

fn load(s: &mut Solver, case: &Case) {
    for &(p, f) in &case.forces {
        s.set_external_force(p, f).unwrap();
    }
    if case.sheet.muscle.is_some() {
        s.set_activation(0, case.activation).unwrap();
    }
}

/// Largest position difference between two solvers, relative to the mean arc rest length.
fn max_diff(a: &Solver, b: &Solver) -> f32 {
    let d = a
        .positions()
        .iter()
        .zip(b.positions())
        .map(|(p, q)| (Vec3::from_slice(p) - Vec3::from_slice(q)).length())
        .fold(0.0f32, f32::max);
    d / a.net().mean_rest_len()
}

#[test]
fn one_sweep_matches_the_reference_on_random_sheets() {
    let Some(gpu) = gpu() else { return };
    let mut rng = Rng(0x5eed_0001);
    let mut worst = 0.0f32;
    for _ in 0..12 {
        let case = random_case(&mut rng);
        let net = &case.sheet.net;
        let (mut cpu, mut gpu_s) = (
            solver(net, SolverConfig::default(), Backend::Reference, &gpu),
            solver(net, SolverConfig::default(), Backend::Gpu, &gpu),
        );
        load(&mut cpu, &case);
        load(&mut gpu_s, &case);
        for sweep in 0..3 {
            // Plain, then two Chebyshev-weighted sweeps (which read prev).
            let omega = if sweep == 0 { 1.0 } else { 1.4 };
            let a = cpu.sweep_with(omega, sweep).unwrap();
            let b = gpu_s.sweep_with(omega, sweep).unwrap();
            let d = max_diff(&cpu, &gpu_s);
            worst = worst.max(d);
            assert!(
                d <= ONE_SWEEP_TOL,
                "{} points, sweep {sweep}: differ by {d} mean arcs",
                net.point_count()
            );
            let rel = (a.residual_max - b.residual_max).abs() / a.residual_max.max(1e-12);
            assert!(rel < 1e-3, "residuals {} vs {}", a.residual_max, b.residual_max);
        }
    }
    eprintln!("one sweep: largest difference {worst:e} mean arc lengths (tolerance {ONE_SWEEP_TOL:e})");
}

#[test]
fn converged_positions_match_the_reference_and_warm_starts_carry_on() {
    let Some(gpu) = gpu() else { return };
    let mut rng = Rng(0x5eed_0002);
    let mut worst = 0.0f32;
    for k in 0..6 {
        let case = random_case(&mut rng);
        let net = &case.sheet.net;
        // Every other case on a short readback interval, so batches end at every kind of sweep.
        let g = if k % 2 == 0 {
            gpu.clone()
        } else {
            gpu.clone().with_sweeps_per_readback(3)
        };
        let (mut cpu, mut gpu_s) = (
            solver(net, SolverConfig::default(), Backend::Reference, &g),
            solver(net, SolverConfig::default(), Backend::Gpu, &g),
        );
        load(&mut cpu, &case);
        load(&mut gpu_s, &case);
        let (a, b) = (cpu.solve().unwrap(), gpu_s.solve().unwrap());
        assert!(a.converged && b.converged, "cpu {a:?}, gpu {b:?}");
        let d = max_diff(&cpu, &gpu_s);
        worst = worst.max(d);
        assert!(
            d <= CONVERGED_TOL,
            "converged positions differ by {d} mean arcs ({a:?} vs {b:?})"
        );
        // The next frame starts from this one on both (the GPU keeps its positions).
        let f = Vec3::new(0.03, -0.02, 0.0);
        cpu.set_external_force(case.sheet.centre(), f).unwrap();
        gpu_s.set_external_force(case.sheet.centre(), f).unwrap();
        let (a, b) = (cpu.solve().unwrap(), gpu_s.solve().unwrap());
        assert!(a.converged && b.converged, "cpu {a:?}, gpu {b:?}");
        let d = max_diff(&cpu, &gpu_s);
        worst = worst.max(d);
        assert!(
            d <= CONVERGED_TOL,
            "second frame differs by {d} mean arcs ({a:?} vs {b:?})"
        );
    }
    eprintln!("converged: largest difference {worst:e} mean arc lengths (tolerance {CONVERGED_TOL:e})");
}

#[test]
fn plain_jacobi_runs_the_same_sweeps_as_the_reference() {
    let Some(gpu) = gpu() else { return };
    let mut spec = SheetSpec::new(23, 17);
    spec.pre_stretch = 1.1;
    let sh = sheet(&spec).unwrap();
    let config = SolverConfig {
        tolerance: 1.0e-4,
        ..SolverConfig::plain()
    };
    let (mut cpu, mut g) = (
        solver(&sh.net, config, Backend::Reference, &gpu),
        solver(&sh.net, config, Backend::Gpu, &gpu),
    );
    for s in [&mut cpu, &mut g] {
        s.set_activation(0, 1.0).unwrap();
    }
    let (a, b) = (cpu.solve().unwrap(), g.solve().unwrap());
    assert!(a.converged && b.converged, "cpu {a:?}, gpu {b:?}");
    assert!(a.sweeps.abs_diff(b.sweeps) <= 2, "cpu {a:?}, gpu {b:?}");
    assert!(max_diff(&cpu, &g) <= CONVERGED_TOL);
}

#[test]
fn masking_stretched_skin_moves_less_on_the_gpu_too() {
    let Some(gpu) = gpu() else { return };
    let moved = |pre_stretch: f32, backend| {
        let mut spec = SheetSpec::new(21, 21);
        spec.pre_stretch = pre_stretch;
        spec.muscle = false;
        let sh = sheet(&spec).unwrap();
        let mut s = solver(&sh.net, SolverConfig::default(), backend, &gpu);
        let c = sh.centre();
        let start = s.position(c);
        s.set_external_force(c, Vec3::new(0.05, 0.0, 0.0)).unwrap();
        assert!(s.solve().unwrap().converged);
        (s.position(c) - start).length()
    };
    let (slack_cpu, slack_gpu) = (moved(1.0, Backend::Reference), moved(1.0, Backend::Gpu));
    let (tight_cpu, tight_gpu) = (moved(1.3, Backend::Reference), moved(1.3, Backend::Gpu));
    assert!(
        tight_gpu < 0.8 * slack_gpu,
        "stretched {tight_gpu} vs slack {slack_gpu}"
    );
    assert!(
        (slack_cpu - slack_gpu).abs() < CONVERGED_TOL * 0.2,
        "{slack_cpu} vs {slack_gpu}"
    );
    assert!(
        (tight_cpu - tight_gpu).abs() < CONVERGED_TOL * 0.2,
        "{tight_cpu} vs {tight_gpu}"
    );
}

#[test]
fn the_bone_floor_holds_on_the_gpu() {
    let Some(gpu) = gpu() else { return };
    let mut spec = SheetSpec::new(19, 13);
    spec.muscle = false;
    let sh = sheet(&spec).unwrap();
    let mut cpu = solver(&sh.net, SolverConfig::default(), Backend::Reference, &gpu);
    let mut g = solver(&sh.net, SolverConfig::default(), Backend::Gpu, &gpu);
    for s in [&mut cpu, &mut g] {
        for iy in 4..9 {
            for ix in 6..13 {
                // Far more than the tissue can hold: the skin is pressed onto the bone.
                s.set_external_force(sh.skin(ix, iy), Vec3::new(0.0, 0.0, -2.0))
                    .unwrap();
            }
        }
        s.solve().unwrap();
    }
    let floors = g.floors().to_vec();
    for (p, f) in floors.iter().enumerate() {
        if f.anchor == NO_FLOOR {
            continue;
        }
        let depth = (g.position(p as u32) - g.position(f.anchor)).dot(Vec3::from_array(f.normal));
        assert!(depth >= -1.0e-5, "point {p} is {depth} cm under its bone");
    }
    let pressed = sh.skin(9, 6);
    assert!(
        g.position(pressed).z < -0.45,
        "the skin reached the bone: {}",
        g.position(pressed)
    );
    assert!(max_diff(&cpu, &g) <= CONVERGED_TOL);
}

#[test]
fn a_hinge_carries_its_bone_points_and_the_flesh_follows_on_the_gpu() {
    let Some(gpu) = gpu() else { return };
    let mut b = NetBuilder::new();
    let l = b.add_law(SpringLaw::new(1.0, 2.0, 0.2)).unwrap();
    let bones: Vec<u32> = (0..20)
        .map(|k| {
            b.add_point(Vec3::new(k as f32 * 0.3, -1.0, 1.0), PointKind::Bone)
                .unwrap()
        })
        .collect();
    let skins: Vec<u32> = (0..20)
        .map(|k| {
            b.add_point(Vec3::new(k as f32 * 0.3, -1.0, 1.5), PointKind::Skin)
                .unwrap()
        })
        .collect();
    for k in 0..20 {
        b.add_arc(bones[k], skins[k], l).unwrap();
        if k > 0 {
            b.add_arc(skins[k - 1], skins[k], l).unwrap();
        }
    }
    let hinge = Hinge {
        pivot: Vec3::ZERO,
        axis: Vec3::X,
        angle_rad: 0.0,
    };
    let body = b.add_rigid_body("jaw", hinge, bones.clone()).unwrap();
    let net = b.build().unwrap();
    let mut cpu = solver(&net, SolverConfig::default(), Backend::Reference, &gpu);
    let mut g = solver(&net, SolverConfig::default(), Backend::Gpu, &gpu);
    for angle in [0.0f32, 0.3, -0.2] {
        for s in [&mut cpu, &mut g] {
            s.set_hinge_angle(body, angle).unwrap();
            assert!(s.solve().unwrap().converged);
        }
        let rot = Quat::from_axis_angle(Vec3::X, angle);
        for (&bp, &sp) in bones.iter().zip(&skins) {
            assert!((g.position(bp) - rot * net.rest_positions()[bp as usize]).length() < 1e-5);
            let d = (g.position(sp) - g.position(bp)).length();
            assert!((d - 0.5).abs() < 1.0e-3, "skin follows the jaw at {angle}: {d}");
        }
        assert!(max_diff(&cpu, &g) <= CONVERGED_TOL);
    }
}

#[test]
fn glides_and_forces_ramped_in_increments_match_the_reference_on_the_gpu() {
    let Some(gpu) = gpu() else { return };
    // A grid of skin over bone whose lower half of bone is a body (a toy jaw): it slides forward
    // and turns about a vertical axis through a corner, while a pressure pushes a patch of skin out.
    let (nx, ny) = (20usize, 14usize);
    let mut b = NetBuilder::new();
    let skin_law = b.add_law(SpringLaw::new(1.0, 1.6, 0.2)).unwrap();
    let tissue = b.add_law(SpringLaw::new(0.05, 3.0, 0.5)).unwrap();
    let at = |ix: usize, iy: usize| Vec3::new(ix as f32 * 0.2, iy as f32 * 0.2, 0.0);
    let mut skin = Vec::new();
    let mut jaw = Vec::new();
    for iy in 0..ny {
        for ix in 0..nx {
            let s = b.add_point(at(ix, iy) + Vec3::Z * 0.5, PointKind::Skin).unwrap();
            let bone = b.add_point(at(ix, iy), PointKind::Bone).unwrap();
            b.add_arc(s, bone, tissue).unwrap();
            if ix > 0 {
                b.add_arc(skin[iy * nx + ix - 1], s, skin_law).unwrap();
            }
            if iy > 0 {
                b.add_arc(skin[(iy - 1) * nx + ix], s, skin_law).unwrap();
            }
            skin.push(s);
            if iy < ny / 2 {
                jaw.push(bone);
            }
        }
    }
    let hinge = Hinge {
        pivot: Vec3::new(2.0, 2.0, -2.0),
        axis: Vec3::X,
        angle_rad: 0.0,
    };
    let body = b.add_rigid_body("jaw", hinge, jaw.clone()).unwrap();
    let net = b.build().unwrap();
    let corner = net.rest_positions()[jaw[0] as usize];
    let mut glide = Glide::turn_about(hinge.pivot, corner, Vec3::Y, 0.05);
    glide.translation_cm += Vec3::new(0.0, 0.0, 0.15);
    let patch: Vec<(u32, Vec3)> = (8..12)
        .flat_map(|ix| (9..12).map(move |iy| (ix, iy)))
        .map(|(ix, iy)| (skin[iy * nx + ix], Vec3::new(0.0, 0.0, 0.02)))
        .collect();
    let change = StatusChange {
        hinge_angles: vec![(body, 0.1)],
        glides: vec![(body, glide)],
        forces: patch.clone(),
        ..StatusChange::default()
    };
    let mut frames = [Vec::new(), Vec::new()];
    let mut solvers = Vec::new();
    for (k, backend) in [Backend::Reference, Backend::Gpu].into_iter().enumerate() {
        let mut s = solver(&net, SolverConfig::default(), backend, &gpu);
        s.apply_in_increments(&change, 3, IncrementPolicy::Converge, |inc, s| {
            assert!(inc.report.converged, "{backend:?} increment {}", inc.step);
            frames[k].push(s.positions().to_vec());
        })
        .unwrap();
        solvers.push(s);
    }
    let mean = net.mean_rest_len();
    for (step, (c, g)) in frames[0].iter().zip(&frames[1]).enumerate() {
        let d = c
            .iter()
            .zip(g)
            .map(|(p, q)| (Vec3::from_slice(p) - Vec3::from_slice(q)).length())
            .fold(0.0f32, f32::max);
        assert!(
            d / mean <= CONVERGED_TOL,
            "increment {}: GPU {d} cm from the reference",
            step + 1
        );
    }
    let g = &solvers[1];
    // The carried bone points sit where the hinge and glide put them, on the GPU too.
    let turned = Hinge {
        angle_rad: 0.1,
        ..hinge
    };
    for &p in &jaw {
        let want = turned.transform_with(&glide, net.rest_positions()[p as usize]);
        assert!((g.position(p) - want).length() < 1.0e-5);
    }
    // The pushed patch bulged outwards.
    let (p, _) = patch[4];
    assert!(g.position(p).z - net.rest_positions()[p as usize].z > 0.01);
}

#[test]
fn hitting_the_sweep_cap_is_reported_as_not_converged_on_both() {
    let Some(gpu) = gpu() else { return };
    let sh = sheet(&SheetSpec::new(30, 30)).unwrap();
    let config = SolverConfig {
        tolerance: 1.0e-9,
        ..SolverConfig::default()
    };
    for cap in [1, 5, 13] {
        let mut cpu = solver(&sh.net, config, Backend::Reference, &gpu);
        let mut g = solver(&sh.net, config, Backend::Gpu, &gpu);
        for s in [&mut cpu, &mut g] {
            s.set_activation(0, 1.0).unwrap();
        }
        let (a, b) = (cpu.solve_for(cap).unwrap(), g.solve_for(cap).unwrap());
        assert!(!a.converged && !b.converged, "cpu {a:?}, gpu {b:?}");
        assert_eq!((a.sweeps, b.sweeps), (cap, cap));
        assert!(max_diff(&cpu, &g) <= ONE_SWEEP_TOL * cap as f32 * 10.0);
    }
}

#[test]
fn overflowing_positions_are_an_error_on_both_and_keep_the_last_valid_state() {
    let Some(gpu) = gpu() else { return };
    let sh = sheet(&SheetSpec::new(11, 9)).unwrap();
    for backend in [Backend::Reference, Backend::Gpu] {
        let mut s = solver(&sh.net, SolverConfig::default(), backend, &gpu);
        let mut p: Vec<Vec3> = s.positions().iter().map(|q| Vec3::from_slice(q)).collect();
        p[sh.centre() as usize] = Vec3::splat(3.0e38);
        s.set_positions(&p).unwrap();
        let before = s.positions().to_vec();
        match s.solve() {
            Err(SolveError::NonFinite {
                sweep: 0,
                what: "position",
                ..
            }) => {}
            other => panic!("{backend:?}: {other:?}"),
        }
        assert_eq!(s.positions(), &before[..], "{backend:?} kept the last valid state");
        // NaN never gets in at all.
        p[3] = Vec3::NAN;
        assert!(s.set_positions(&p).is_err());
        assert!(s.set_external_force(3, Vec3::new(f32::NAN, 0.0, 0.0)).is_err());
    }
}

/// With an adapter, Gpu resolves to the GPU, and Auto too unless the adapter is a software one
/// (by its device type), where Auto settles for the CPU with a notice; without one (e.g.
/// `WGPU_BACKEND=metal` on Linux), Auto falls back to the CPU with a notice and a GPU solve is a
/// typed error.
#[test]
fn backend_choice_resolves_to_the_gpu_or_falls_back_with_a_notice() {
    assert_eq!(BackendChoice::Cpu.resolve().unwrap(), (Backend::Parallel, None));
    if let Ok(gpu) = GpuSolver::new() {
        assert_eq!(BackendChoice::Gpu.resolve().unwrap(), (Backend::Gpu, None));
        let (backend, notice) = BackendChoice::Auto.resolve().unwrap();
        if gpu.is_software() {
            assert_eq!(backend, Backend::Parallel);
            let notice = notice.expect("a notice saying why");
            assert!(
                notice.contains("software") && notice.contains(gpu.adapter_name()),
                "{notice}"
            );
        } else {
            assert_eq!((backend, notice), (Backend::Gpu, None));
        }
        return;
    }
    let (backend, notice) = BackendChoice::Auto.resolve().unwrap();
    assert_eq!(backend, Backend::Parallel);
    eprintln!("notice: {}", notice.expect("a fallback notice"));
    assert!(matches!(BackendChoice::Gpu.resolve(), Err(GpuError::NoAdapter { .. })));
    let sh = sheet(&SheetSpec::new(5, 5)).unwrap();
    let mut s = Solver::new(
        sh.net,
        SolverConfig {
            backend: Backend::Gpu,
            ..SolverConfig::default()
        },
    );
    assert!(matches!(s.solve(), Err(SolveError::Gpu(GpuError::NoAdapter { .. }))));
}

#[test]
fn laws_that_follow_an_activation_follow_it_on_the_gpu_too() {
    let Some(gpu) = gpu() else { return };
    let mut spec = SheetSpec::new(21, 15);
    spec.muscle_relaxed_share = Some(0.05);
    let sh = sheet(&spec).unwrap();
    let muscle = sh.muscle.expect("the sheet's muscle");
    let config = SolverConfig {
        tolerance: 1.0e-6,
        ..SolverConfig::default()
    };
    let mut cpu = solver(&sh.net, config, Backend::Reference, &gpu);
    let mut g = solver(&sh.net, config, Backend::Gpu, &gpu);
    // A push on one of the muscle's heads, away from the muscle point along its arc, which the
    // muscle's head arcs resist as stiffly as its activation makes them.
    let (cx, cy) = (spec.nx / 2, spec.ny / 2);
    let head = sh.skin(cx - 1, cy);
    let mut states = Vec::new();
    for activation in [1.0, 0.0, 0.6] {
        for s in [&mut cpu, &mut g] {
            s.set_external_force(head, Vec3::new(-0.3, 0.0, 0.0)).unwrap();
            s.set_activation(muscle, activation).unwrap();
            assert!(s.solve().unwrap().converged);
        }
        let d = max_diff(&cpu, &g);
        assert!(
            d <= CONVERGED_TOL,
            "activation {activation}: GPU {d} mean arcs from the reference"
        );
        states.push(g.positions().to_vec());
    }
    // The laws made a difference the GPU had to follow: relaxed, the muscle's heads sit elsewhere.
    let apart = states[0]
        .iter()
        .zip(&states[1])
        .map(|(p, q)| (Vec3::from_slice(p) - Vec3::from_slice(q)).length())
        .fold(0.0f32, f32::max)
        / sh.net.mean_rest_len();
    assert!(
        apart > 5.0 * CONVERGED_TOL,
        "active and relaxed states {apart} mean arcs apart"
    );
}
