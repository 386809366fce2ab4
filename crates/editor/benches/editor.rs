//! The editor's speed on the default head at the editor's resolution (4,000 vertices): how soon an
//! AU or muscle change is visible, and how fast the viewport draws at 1280 x 800.
//!
//! - `change_visible/*`: from the request to the solver thread (`Poser::pose`) to the first solved
//!   frame back on the UI's side: a slider step (12C -> 12D in one increment, as dragging an AU
//!   slider poses) and a typed change from neutral to 12E (its first of four increments; the face
//!   is visible then, the rest follow).
//! - `muscle_change_visible`: a muscle property edit (the zygomaticus's force) re-rigs the head
//!   and poses it again: from the request to the first frame.
//! - `window_frame_orbiting/*`: the whole window at 1280 x 800, panels and all, while the mouse
//!   orbits the view (so every frame draws the face again): `ui` is one egui frame of the app (its
//!   layout and widgets, and the face's draw sent to the device), `ui_and_paint` adds painting the
//!   window as eframe does (egui's shapes tessellated and drawn, with the face's texture, into a
//!   window-sized texture by the app's own egui renderer) and waits until the device has finished
//!   both draws; only presenting on a screen is left out. `window_frame_still` is the same frame
//!   when nothing moves (the face is not drawn again).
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

    window_frames(&mut g);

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

/// The whole editor window, orbiting: see the module's notes.
fn window_frames(g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>) {
    use egui_kittest::Harness;
    use egui_kittest::kittest::Queryable;
    if tension_render::Renderer::new(RenderConfig {
        width: 8,
        height: 8,
        msaa: false,
    })
    .is_err()
    {
        println!("window_frame_orbiting skipped: no wgpu adapter");
        return;
    }
    let dir = tempfile::tempdir().expect("temp dir");
    let options = editor::EditorOptions {
        autosave_dir: Some(dir.path().to_path_buf()),
        config_dir: Some(dir.path().join("config")),
        ..editor::EditorOptions::default()
    };
    // egui-wgpu's own defaults, as eframe draws a window (the harness's default filters textures
    // by hand in the shader, for reproducible snapshots, which costs several times more).
    let mut h = Harness::builder()
        .with_size([1280.0, 800.0])
        .with_render_options(egui_wgpu::RendererOptions::default())
        .wgpu()
        .build_eframe(move |cc| editor::EditorApp::new(cc, options));
    let t = Instant::now();
    while h.state().busy() || h.state().pose().is_none() {
        h.step();
        assert!(t.elapsed() < Duration::from_secs(120), "the editor did not settle");
        std::thread::sleep(Duration::from_millis(2));
    }
    h.run_steps(3);
    {
        let out = h.output().clone();
        let prims = h.ctx.tessellate(out.shapes, h.ctx.pixels_per_point());
        let (mut v, mut i) = (0usize, 0usize);
        for p in &prims {
            if let egui::epaint::Primitive::Mesh(m) = &p.primitive {
                v += m.vertices.len();
                i += m.indices.len();
            }
        }
        println!("window: {} primitives, {v} vertices, {} triangles", prims.len(), i / 3);
    }
    // Press in the viewport's middle; each frame then moves the pointer a few pixels, back and
    // forth, as a slow orbit does.
    let view = h.get_by_label("Viewport").rect();
    let centre = view.center();
    let press = |h: &mut Harness<'_, editor::EditorApp>, pressed: bool, at: egui::Pos2| {
        h.input_mut().events.push(egui::Event::PointerButton {
            pos: at,
            button: egui::PointerButton::Primary,
            pressed,
            modifiers: egui::Modifiers::NONE,
        })
    };
    h.input_mut().events.push(egui::Event::PointerMoved(centre));
    press(&mut h, true, centre);
    h.step();
    let mut k = 0u64;
    let mut orbit = |h: &mut Harness<'_, editor::EditorApp>| {
        k += 1;
        let dx = if (k / 8).is_multiple_of(2) { 4.0 } else { -4.0 };
        let at = centre + egui::vec2(dx * (k % 8) as f32, 0.0);
        h.input_mut().events.push(egui::Event::PointerMoved(at));
    };
    for _ in 0..4 {
        orbit(&mut h);
        h.step();
    }
    let drawn = h.state().viewport_frames_drawn();
    orbit(&mut h);
    h.step();
    assert!(
        h.state().viewport_frames_drawn() > drawn,
        "the orbiting drag draws the face again every frame"
    );
    g.bench_function("window_frame_orbiting/ui", |b| {
        b.iter(|| {
            orbit(&mut h);
            h.step();
        })
    });
    let state = h
        .state()
        .render_state()
        .cloned()
        .expect("the harness gives the app a wgpu device");
    let mut painter = WindowPainter::new(&state, 1280, 800);
    g.bench_function("window_frame_orbiting/ui_and_paint", |b| {
        b.iter(|| {
            orbit(&mut h);
            h.step();
            painter.paint(&h.ctx, h.output());
        })
    });
    press(&mut h, false, centre);
    h.step();
    h.step();
    g.bench_function("window_frame_still/ui", |b| b.iter(|| h.step()));
    // Still: the face is not drawn again, only the window painted.
    g.bench_function("window_frame_still/ui_and_paint", |b| {
        b.iter(|| {
            h.step();
            painter.paint(&h.ctx, h.output());
        })
    });
    // The same without the viewport's image (its copy into the pass): what the panels, their text
    // and the clear cost.
    painter.skip_images = true;
    g.bench_function("window_frame_still/ui_and_paint_without_the_image", |b| {
        b.iter(|| {
            h.step();
            painter.paint(&h.ctx, h.output());
        })
    });
    painter.skip_images = false;
}

/// Paints egui's output into a window-sized texture with the app's own egui renderer and waits
/// for the device: what eframe does each frame, but for presenting it on a screen.
struct WindowPainter {
    state: egui_wgpu::RenderState,
    view: wgpu::TextureView,
    size: [u32; 2],
    /// Leaves out the viewport's image (its paint callback, and any shape that draws a user texture).
    skip_images: bool,
}

impl WindowPainter {
    fn new(state: &egui_wgpu::RenderState, width: u32, height: u32) -> WindowPainter {
        let texture = state.device.create_texture(&wgpu::TextureDescriptor {
            label: Some("window"),
            size: wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: state.target_format,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            view_formats: &[],
        });
        WindowPainter {
            state: state.clone(),
            view: texture.create_view(&wgpu::TextureViewDescriptor::default()),
            size: [width, height],
            skip_images: false,
        }
    }

    fn paint(&mut self, ctx: &egui::Context, output: &egui::FullOutput) {
        let ppp = ctx.pixels_per_point();
        let mut jobs = ctx.tessellate(output.shapes.clone(), ppp);
        if self.skip_images {
            jobs.retain(|j| match &j.primitive {
                egui::epaint::Primitive::Mesh(m) => !matches!(m.texture_id, egui::TextureId::User(_)),
                egui::epaint::Primitive::Callback(_) => false,
            });
        }
        let screen = egui_wgpu::ScreenDescriptor {
            size_in_pixels: self.size,
            pixels_per_point: ppp,
        };
        let device = &self.state.device;
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("window") });
        let mut renderer = self.state.renderer.write();
        let user = renderer.update_buffers(device, &self.state.queue, &mut encoder, &jobs, &screen);
        {
            let mut pass = encoder
                .begin_render_pass(&wgpu::RenderPassDescriptor {
                    label: Some("window"),
                    color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                        view: &self.view,
                        resolve_target: None,
                        ops: wgpu::Operations {
                            // eframe clears to the app's clear colour: the panels' (see the app).
                            load: wgpu::LoadOp::Clear(wgpu::Color {
                                r: 0.106,
                                g: 0.106,
                                b: 0.106,
                                a: 1.0,
                            }),
                            store: wgpu::StoreOp::Store,
                        },
                        depth_slice: None,
                    })],
                    ..Default::default()
                })
                .forget_lifetime();
            renderer.render(&mut pass, &jobs, &screen);
        }
        self.state
            .queue
            .submit(user.into_iter().chain(std::iter::once(encoder.finish())));
        device.poll(wgpu::PollType::wait_indefinitely()).expect("device");
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
