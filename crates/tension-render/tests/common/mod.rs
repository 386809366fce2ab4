//! Shared test helpers: a renderer or a clear skip where no adapter exists, pixel inspection.

#![allow(dead_code)]

pub(crate) mod head;

use glam::Vec2;
use image::RgbaImage;
use tension_render::{RenderConfig, RenderError, Renderer};

/// A renderer of `width` x `height`, or `None` (after printing "skipped: no adapter") when there
/// is no adapter and `TENSION_REQUIRE_GPU` is not `1`. With `TENSION_REQUIRE_GPU=1` (CI) a missing
/// adapter fails the test.
pub(crate) fn renderer(width: u32, height: u32, msaa: bool) -> Option<Renderer> {
    match Renderer::new(RenderConfig { width, height, msaa }) {
        Ok(r) => Some(r),
        Err(e @ RenderError::NoAdapter { .. }) => {
            if std::env::var("TENSION_REQUIRE_GPU").as_deref() == Ok("1") {
                panic!("TENSION_REQUIRE_GPU=1 but {e}");
            }
            eprintln!("skipped: no adapter ({e})");
            None
        }
        Err(e) => panic!("renderer: {e}"),
    }
}

/// The pixel containing pixel coordinates `p` (origin top-left, +y down).
pub(crate) fn pixel_at(img: &RgbaImage, p: Vec2) -> [u8; 4] {
    img.get_pixel(p.x.floor() as u32, p.y.floor() as u32).0
}

/// `c` (0..1 display RGB) as the bytes the renderer writes.
pub(crate) fn bytes(c: [f32; 3]) -> [u8; 4] {
    let b = |v: f32| (v * 255.0).round() as u8;
    [b(c[0]), b(c[1]), b(c[2]), 255]
}

/// Largest channel difference between two pixels.
pub(crate) fn diff(a: [u8; 4], b: [u8; 4]) -> u8 {
    a.iter().zip(b).map(|(x, y)| x.abs_diff(y)).max().unwrap()
}

/// Pixels (x, y) whose colour satisfies `pred`.
pub(crate) fn pixels_where(img: &RgbaImage, pred: impl Fn([u8; 4]) -> bool) -> Vec<(u32, u32)> {
    img.enumerate_pixels()
        .filter(|(_, _, p)| pred(p.0))
        .map(|(x, y, _)| (x, y))
        .collect()
}

/// Pure red, lit or in shade: a red marker or red-painted skin (not the pinkish lips).
pub(crate) fn is_red(p: [u8; 4]) -> bool {
    p[0] > 60 && p[1] < 40 && p[2] < 40 && p[0] as u32 > 2 * (p[1] as u32 + p[2] as u32)
}

/// Blue clearly dominating red and green.
pub(crate) fn is_blue(p: [u8; 4]) -> bool {
    p[2] > 80 && p[2] as u32 > p[0] as u32 + 40 && p[2] as u32 > p[1] as u32 + 25
}
