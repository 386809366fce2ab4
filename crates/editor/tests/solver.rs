//! The editor's solver thread on either solver: on a hardware adapter it poses on the GPU (on a
//! software one, lavapipe, on the CPU, and says why), and the GPU solver poses the face as the CPU
//! one does, through the editor's own increments (previews on the residual, the last to the
//! solver's accuracy). Run on lavapipe here, with the GPU solver asked for by name.
//!
//! With no adapter the GPU half prints "skipped: no adapter" and passes, unless
//! `TENSION_REQUIRE_GPU=1`.

use std::time::{Duration, Instant};

use editor::poser::{HeadSource, Poser, Update};
use face::rig::MuscleLayout;
use face_render::FacePose;
use facs::{AuSet, IntensityScale, MuscleTable};
use tension_core::{Backend, BackendChoice};

/// Within this many mean arc lengths of each other: face's GPU parity tolerance for whole poses
/// (both stop within the solver's accuracy of the same equilibrium, some sweeps apart).
const POSE_TOL: f32 = 2.0e-2;

/// Starts a poser on `choice`, waits for its rig and poses 12E in four increments: the face's
/// backend, the poser's word on it, the mean arc, and the rest and last frames.
fn smile(choice: BackendChoice) -> (Backend, String, f32, Vec<glam::Vec3>, FacePose) {
    let head = face::generate_head(&face::HeadParams::default(), editor::EDITOR_RESOLUTION).expect("head");
    let table = MuscleTable::default();
    let mut poser = Poser::start_on(
        HeadSource::Generated(Box::new(head)),
        MuscleLayout::default_layout().expect("layout"),
        table.clone(),
        choice,
    );
    let (m, r) = AuSet::parse("12E")
        .expect("notation")
        .to_status(&table, &IntensityScale::default());
    let t = Instant::now();
    let (mut rigged, mut last, mut asked) = (None, None, false);
    while last.is_none() {
        for u in poser.poll() {
            match u {
                Update::Rigged { face, solver, .. } => rigged = Some((face, solver)),
                Update::Frame {
                    pose, done, of, sweeps, ..
                } if asked => {
                    eprintln!("{choice:?}: increment {done} of {of}, {sweeps} sweeps");
                    if done == of {
                        last = Some(*pose);
                    }
                }
                Update::Failed { why, .. } => panic!("{choice:?}: {why}"),
                _ => {}
            }
        }
        if rigged.is_some() && !asked && !poser.busy() {
            poser.pose(m.clone(), r, 4);
            asked = true;
        }
        assert!(t.elapsed() < Duration::from_secs(300), "{choice:?}: no smile in 300 s");
        std::thread::sleep(Duration::from_millis(2));
    }
    eprintln!("{choice:?}: rigged and smiled in {:.2} s", t.elapsed().as_secs_f64());
    let (face, solver) = rigged.expect("rigged");
    let backend = face.solver().config().backend;
    let mean = face.solver().net().mean_rest_len();
    (backend, solver, mean, face.skin_positions(), last.expect("smiled"))
}

#[test]
fn the_solver_thread_poses_on_the_gpu_as_on_the_cpu_and_says_which() {
    let (cpu, said, mean, rest, on_cpu) = smile(BackendChoice::Cpu);
    assert_eq!(cpu, Backend::Parallel);
    assert!(said.contains("CPU"), "{said}");
    // The smile moves the skin: a comparison below means something.
    let moved = rest
        .iter()
        .zip(&on_cpu.skin)
        .map(|(a, b)| (*a - *b).length())
        .fold(0.0f32, f32::max);
    assert!(moved > 0.3, "12E moved the skin {moved} cm");

    // The adapter the policy picks (a hardware one first): whether it is a software one.
    let software = match tension_core::GpuSolver::new() {
        Ok(g) => {
            eprintln!("adapter: {} (software: {})", g.adapter_name(), g.is_software());
            g.is_software()
        }
        Err(e) if std::env::var("TENSION_REQUIRE_GPU").as_deref() == Ok("1") => {
            panic!("TENSION_REQUIRE_GPU=1 but: {e}")
        }
        Err(e) => {
            eprintln!("skipped: no adapter ({e})");
            return;
        }
    };
    let (gpu, said, _, _, on_gpu) = smile(BackendChoice::Gpu);
    assert_eq!(gpu, Backend::Gpu, "{said}");
    let d = on_cpu
        .skin
        .iter()
        .zip(&on_gpu.skin)
        .map(|(a, b)| (*a - *b).length())
        .fold(0.0f32, f32::max)
        / mean;
    eprintln!("12E on the GPU against the CPU: {d:e} mean arcs (tolerance {POSE_TOL:e})");
    assert!(d <= POSE_TOL, "the GPU's smile is {d} mean arcs from the CPU's");

    // The default choice takes a hardware adapter's GPU, and passes a software one over.
    let (auto, said, ..) = smile(BackendChoice::Auto);
    if software {
        assert_eq!(auto, Backend::Parallel, "{said}");
        assert!(said.contains("software"), "the poser says why it is on the CPU: {said}");
    } else {
        assert_eq!(auto, Backend::Gpu, "{said}");
    }
}
