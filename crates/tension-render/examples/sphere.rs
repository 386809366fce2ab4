//! Renders a synthetic head (a sphere with a nose, eyes and lips) from the front, in profile,
//! from three-quarter and below, and as arc lines, to PNGs; prints the adapter and frame time.
//!
//! `cargo run -p tension-render --example sphere --release -- [out_dir]`

#[path = "../tests/common/head.rs"]
mod head;

use std::time::Instant;

use glam::Vec3;
use tension_render::{
    Bounds, Camera, Layer, LineInput, MeshInput, Overlays, PointInput, RenderConfig, Renderer, Scene, Style,
};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args().nth(1).unwrap_or_else(|| ".".into());
    std::fs::create_dir_all(&out)?;
    let h = head::head(48, 64);
    // The mesh's edges as arcs, each once.
    let mut arcs: Vec<[u32; 2]> = h
        .triangles
        .iter()
        .flat_map(|&[a, b, c]| [[a, b], [b, c], [c, a]])
        .map(|[a, b]| [a.min(b), a.max(b)])
        .collect();
    arcs.sort_unstable();
    arcs.dedup();
    let marks = [h.nose_tip, h.eyes[0], h.eyes[1]];
    let fibre = [[Vec3::new(-4.0, -4.0, 9.2), Vec3::new(-7.5, 1.0, 6.5)]];
    let scene = Scene::new()
        .with_mesh(MeshInput::new(&h.positions, &h.triangles).with_colors(&h.colors))
        .with_lines(LineInput::indexed(&h.positions, &arcs, Layer::Arcs))
        .with_lines(LineInput::segments(&fibre, Layer::Muscles))
        .with_points(PointInput::new(&marks, Layer::Landmarks))
        .with_overlays(Overlays {
            landmarks: true,
            // Marks on the far side of the head are hidden by the skin.
            hide_occluded: true,
            ..Overlays::default()
        });
    let bounds = Bounds::new(Vec3::ZERO, head::RADIUS + head::NOSE_HEIGHT);

    let mut renderer = Renderer::new(RenderConfig::default())?;
    println!("adapter: {}", renderer.adapter_summary());
    let views = [
        ("front", Camera::front(bounds), Style::Shaded),
        ("profile", Camera::profile(bounds), Style::Shaded),
        ("three_quarter", Camera::three_quarter(bounds), Style::Muscles),
        ("chin", Camera::chin(bounds), Style::Shaded),
        ("arcs", Camera::three_quarter(bounds), Style::Arcs),
    ];
    for (name, camera, style) in views {
        let path = format!("{out}/sphere_{name}.png");
        renderer.render_to_png(&scene, &camera, style, &path)?;
        println!("wrote {path}");
    }
    // Steady-state frame time: buffers are warm, so this is upload + draw + readback.
    let camera = Camera::front(bounds);
    let frames = 20;
    let start = Instant::now();
    for k in 0..frames {
        let cam = camera.rotated(0.0, k as f32 * 0.05, 0.0);
        renderer.render(&scene, &cam, Style::Shaded)?;
    }
    let per = start.elapsed().as_secs_f64() * 1000.0 / frames as f64;
    let c = renderer.config();
    println!("{}x{} shaded frame: {per:.1} ms", c.width, c.height);
    Ok(())
}
