//! The editor's speed on the default head at the editor's resolution (4,000 vertices): how soon an
//! AU or muscle change is visible, and how fast the viewport draws at 1280 x 800.
//!
//! - `change_visible/*`: from the request to the solver thread (`Poser::pose`) to the first solved
//!   frame back on the UI's side: a slider step (12C -> 12D in one increment, as dragging an AU
//!   slider poses) and a typed change from neutral to 12E (its first of four increments; the face
//!   is visible then, the rest follow).
//! - `muscle_change_visible`: a muscle property edit (the zygomaticus's force) re-rigs the head
//!   and poses it again: from the request to the first frame.
//! - `viewport_*`: one viewport frame drawn into its texture and finished on the device, on
//!   whatever adapter wgpu finds (lavapipe here): at the window's whole 1280 x 800 and at the
//!   viewport's own size in such a window, multisampled (as the editor draws it) and not.
//!
//! `cargo bench -p editor --bench editor`

use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group, criterion_main};
use editor::poser::{HeadSource, Poser, Update};
use face::rig::MuscleLayout;
use face_render::{FaceAssets, FacePose, FaceRenderer, FaceStyle, View};
use facs::{AuSet, IntensityScale, MuscleTable};
use tension_render::RenderConfig;

/// Waits for the first frame (or rig) of request `id`; panics on a failure or after 60 s.
fn first_frame(poser: &mut Poser, id: u64) {
    let t = Instant::now();
    loop {
        for u in poser.poll() {
            match u {
                Update::Frame { id: got, .. } | Update::Rigged { id: got, .. } if got == id => return,
                Update::Failed { id: got, why } if got == id => panic!("request failed: {why}"),
                _ => {}
            }
        }
        assert!(t.elapsed() < Duration::from_secs(60), "no frame in 60 s");
        std::thread::sleep(Duration::from_micros(100));
    }
}

/// Waits until the solver thread has finished everything it was sent.
fn drain(poser: &mut Poser) {
    let t = Instant::now();
    while poser.busy() {
        poser.poll();
        assert!(t.elapsed() < Duration::from_secs(120), "the solver did not finish");
        std::thread::sleep(Duration::from_micros(200));
    }
    poser.poll();
}

fn bench(c: &mut Criterion) {
    let head = face::generate_head(&face::HeadParams::default(), editor::EDITOR_RESOLUTION).expect("head");
    let source = HeadSource::Generated(Box::new(head.clone()));
    let layout = MuscleLayout::default_layout().expect("layout");
    let table = MuscleTable::default();
    let scale = IntensityScale::default();
    let status = |n: &str| {
        if n.is_empty() {
            (facs::MuscleStatus::new(), facs::RigidStatus::default())
        } else {
            AuSet::parse(n).expect("notation").to_status(&table, &scale)
        }
    };
    let mut poser = Poser::start(source.clone(), layout.clone(), table.clone());
    drain(&mut poser);

    let mut g = c.benchmark_group("editor");
    g.sample_size(20);
    // From `from` (solved) to `to` in `increments`: the time to the first frame back.
    let mut change = |from: &str, to: &str, increments: u32, iters: u64| {
        let mut total = Duration::ZERO;
        for _ in 0..iters {
            let (m, r) = status(from);
            poser.pose(m, r, increments);
            drain(&mut poser);
            let (m, r) = status(to);
            let t = Instant::now();
            let id = poser.pose(m, r, increments);
            first_frame(&mut poser, id);
            total += t.elapsed();
            drain(&mut poser);
        }
        total
    };
    g.bench_function("change_visible/slider_step_12C_to_12D", |b| {
        b.iter_custom(|iters| change("12C", "12D", 1, iters))
    });
    g.bench_function("change_visible/neutral_to_12E_first_increment", |b| {
        b.iter_custom(|iters| change("", "12E", 4, iters))
    });
    g.sample_size(10);
    g.bench_function("muscle_change_visible/zygomaticus_force", |b| {
        let zyg = layout
            .muscles
            .iter()
            .position(|e| e.muscle == facs::Muscle::ZygomaticusMajor)
            .expect("a zygomaticus entry");
        let mut k = 0u32;
        b.iter_custom(|iters| {
            let mut total = Duration::ZERO;
            for _ in 0..iters {
                k += 1;
                let mut edited = layout.clone();
                edited.muscles[zyg].max_force *= 1.0 + 0.01 * (k % 7) as f32;
                let (m, r) = status("12D");
                let t = Instant::now();
                let id = poser.rig(edited, table.clone(), m, r);
                first_frame(&mut poser, id);
                total += t.elapsed();
                drain(&mut poser);
            }
            total
        })
    });

    let mut face = source.rig(&layout, &table).expect("rig");
    face.pose("12D").expect("pose");
    let pose = FacePose::capture(&face);
    // The whole window's size, and the viewport's own in a 1280 x 800 window (the middle panel,
    // 724 x 693 points at 1 pixel a point, as the screenshot in the README shows it).
    for (name, width, height, msaa) in [
        ("viewport_1280x800_msaa", 1280, 800, true),
        ("viewport_1280x800", 1280, 800, false),
        ("viewport_in_1280x800_window_msaa", 724, 693, true),
        ("viewport_in_1280x800_window", 724, 693, false),
    ] {
        let config = RenderConfig { width, height, msaa };
        match FaceRenderer::new(&face, FaceAssets::from_generated(&head), config) {
            Ok(mut renderer) => {
                println!("{name} on {}", renderer.renderer().adapter_summary());
                let camera = renderer.camera(View::Front);
                g.bench_function(name, |b| {
                    b.iter(|| {
                        renderer
                            .render_pose_to_texture(&pose, &camera, FaceStyle::Shaded)
                            .expect("draw");
                        renderer
                            .renderer()
                            .device()
                            .poll(wgpu::PollType::wait_indefinitely())
                            .expect("device");
                    })
                });
            }
            Err(e) => println!("{name} skipped: {e}"),
        }
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
