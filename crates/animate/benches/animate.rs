//! Frames per second of `animate`-style exports at 512x512 on the default head (about 7k
//! vertices): each stage alone (solve a warm-started ramp frame, render on whatever adapter wgpu
//! finds, lavapipe here; PNG encode) and the three-thread pipeline that overlaps them, writing
//! PNG files (96-frame ramps, so the pipeline runs at its steady rate). Throughput is in frames
//! (elements) per second.
//!
//! `cargo bench -p tension --bench animate`

use std::hint::black_box;

use animate::animation::{FramePlan, default_face, solve_plan};
use animate::pipeline::{FrameOutputs, encode_png_fast, export_frames};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use face_render::{FaceAssets, FacePose, FaceRenderer, FaceStyle, View};
use facs::{AuSet, IntensityScale, MuscleTable};
use tension_render::{RenderConfig, RenderError};

const FRAMES: usize = 96;

fn bench(c: &mut Criterion) {
    let (head, face) = default_face(animate::animation::DEFAULT_RESOLUTION).expect("default face");
    let mut face = face;
    face.set_increments(1);
    let scale = IntensityScale::default();
    let table = MuscleTable::default();
    let plan = FramePlan::ramp(&AuSet::parse("1+2+12E").unwrap(), &scale, FRAMES, 24.0);
    println!("default head: {} vertices", face.vertex_count());

    let mut g = c.benchmark_group("animate_512");
    g.sample_size(10);
    g.throughput(Throughput::Elements(FRAMES as u64));
    g.bench_function("solve_ramp_frames", |b| {
        b.iter(|| {
            let mut f = face.clone();
            for i in &plan.intensities {
                let (m, r) = i.to_status(&table);
                f.apply_status(&m, &r, |_, _| {}).unwrap();
            }
            black_box(f.skin_positions());
        })
    });

    let config = RenderConfig {
        width: 512,
        height: 512,
        msaa: true,
    };
    let mut renderer = match FaceRenderer::new(&face, FaceAssets::from_generated(&head), config) {
        Ok(r) => r,
        Err(RenderError::NoAdapter { .. }) => {
            println!("skipped: no adapter (render, encode and pipeline benchmarks)");
            g.finish();
            return;
        }
        Err(e) => panic!("renderer: {e}"),
    };
    println!("drawing on {}", renderer.renderer().adapter_summary());
    let mut posed = face.clone();
    posed.pose("1+2+12E").unwrap();
    let pose = FacePose::capture(&posed);
    let mut image = image::RgbaImage::new(0, 0);
    g.throughput(Throughput::Elements(1));
    g.bench_function("render_shaded", |b| {
        b.iter(|| {
            renderer
                .render_pose_into(&pose, View::Front, FaceStyle::Shaded, &mut image)
                .unwrap();
        })
    });
    let mut plain = FaceRenderer::new(
        &face,
        FaceAssets::from_generated(&head),
        RenderConfig { msaa: false, ..config },
    )
    .unwrap();
    g.bench_function("render_shaded_no_msaa", |b| {
        b.iter(|| {
            plain
                .render_pose_into(&pose, View::Front, FaceStyle::Shaded, &mut image)
                .unwrap();
        })
    });
    // Two renderers (two devices) drawing at once on two threads: frames per second together.
    let mut second = FaceRenderer::new(&face, FaceAssets::from_generated(&head), config).unwrap();
    g.throughput(Throughput::Elements(2));
    g.bench_function("render_shaded_two_threads", |b| {
        b.iter(|| {
            std::thread::scope(|s| {
                let (r1, r2) = (&mut renderer, &mut second);
                let p = &pose;
                let a = s.spawn(move || r1.render_pose(p, View::Front, FaceStyle::Shaded).unwrap());
                let b2 = s.spawn(move || r2.render_pose(p, View::Front, FaceStyle::Shaded).unwrap());
                black_box((a.join().unwrap(), b2.join().unwrap()));
            })
        })
    });
    g.throughput(Throughput::Elements(1));
    g.bench_function("encode_png_fast", |b| {
        b.iter(|| black_box(encode_png_fast(&image).unwrap()))
    });
    g.bench_function("encode_png_default", |b| {
        b.iter(|| {
            let mut bytes = Vec::new();
            image::DynamicImage::ImageRgba8(image.clone())
                .write_to(&mut std::io::Cursor::new(&mut bytes), image::ImageFormat::Png)
                .unwrap();
            black_box(bytes)
        })
    });

    let dir = std::env::temp_dir().join(format!("tension-bench-animate-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let outputs = FrameOutputs {
        png_dir: Some(dir.clone()),
        ..FrameOutputs::default()
    };
    g.throughput(Throughput::Elements(FRAMES as u64));
    let mut pair = [renderer, second];
    g.bench_function("pipeline_solve_render_encode", |b| {
        b.iter(|| {
            let mut f = face.clone();
            let report = export_frames(&mut pair, &outputs, &|| {}, |sink| {
                solve_plan(&mut f, &plan, &table, View::Front, FaceStyle::Shaded, sink)
            })
            .unwrap();
            assert_eq!(report.frames, FRAMES);
            black_box(report.times)
        })
    });
    let second_plain = plain.duplicate().unwrap();
    let mut pair = [plain, second_plain];
    g.bench_function("pipeline_solve_render_encode_no_msaa", |b| {
        b.iter(|| {
            let mut f = face.clone();
            let report = export_frames(&mut pair, &outputs, &|| {}, |sink| {
                solve_plan(&mut f, &plan, &table, View::Front, FaceStyle::Shaded, sink)
            })
            .unwrap();
            black_box(report.times)
        })
    });
    g.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

criterion_group!(benches, bench);
criterion_main!(benches);
