//! `FaceRenderer` on a small default head: the same input renders the same pixels, every view
//! and style draws something, the head AUs turn the head, and the landmarks project into the image.

use face::{Face, GeneratedHead};
use face_render::{FaceAssets, FacePose, FaceRenderer, FaceStyle, View};
use tension_render::{RenderConfig, RenderError, Renderer};

/// Whether a wgpu adapter exists. Without one, GPU tests print `skipped: no adapter` and pass,
/// unless `TENSION_REQUIRE_GPU=1`, which makes them fail.
fn gpu_available() -> bool {
    let config = RenderConfig {
        width: 8,
        height: 8,
        msaa: false,
    };
    let have = match Renderer::new(config) {
        Ok(_) => true,
        Err(RenderError::NoAdapter { .. }) => false,
        Err(e) => panic!("renderer: {e}"),
    };
    if !have {
        assert!(
            std::env::var("TENSION_REQUIRE_GPU").as_deref() != Ok("1"),
            "TENSION_REQUIRE_GPU=1 but there is no wgpu adapter (install mesa-vulkan-drivers)"
        );
        println!("skipped: no adapter");
    }
    have
}

/// The generated head at `resolution` vertices, rigged with the shipped layout.
fn default_face(resolution: usize) -> Result<(GeneratedHead, Face), Box<dyn std::error::Error>> {
    Ok(face::rig::default_face(resolution)?)
}

#[test]
fn same_input_same_pixels_every_view_and_style_and_head_turns() {
    if !gpu_available() {
        return;
    }
    let (head, face) = default_face(1500).unwrap();
    let config = RenderConfig {
        width: 96,
        height: 96,
        msaa: true,
    };
    let mut r = FaceRenderer::new(&face, FaceAssets::from_generated(&head), config).unwrap();
    let a = r.render(&face, View::Front, FaceStyle::Shaded).unwrap();
    let b = r.render(&face, View::Front, FaceStyle::Shaded).unwrap();
    assert_eq!(a.image.as_raw(), b.image.as_raw(), "deterministic");
    let mut other = r.duplicate().unwrap();
    let c = other.render(&face, View::Front, FaceStyle::Shaded).unwrap();
    assert_eq!(
        a.image.as_raw(),
        c.image.as_raw(),
        "a duplicate renderer draws the same pixels"
    );
    for p in a.landmarks_px.iter() {
        let p = p.expect("in front of the camera");
        assert!(p.x > 0.0 && p.x < 96.0 && p.y > 0.0 && p.y < 96.0);
    }
    for view in [View::Front, View::Profile, View::Chin, View::ThreeQuarter] {
        for style in [FaceStyle::Shaded, FaceStyle::Arcs, FaceStyle::Muscles] {
            let f = r.render(&face, view, style).unwrap();
            let bg = *f.image.get_pixel(0, 0);
            let drawn = f.image.pixels().filter(|p| **p != bg).count();
            assert!(drawn > 96 * 96 / 8, "{view:?} {style:?}: {drawn} pixels drawn");
        }
    }
    // The muscles style differs from shaded; a head turn (51: head turn left) moves the image.
    let m = r.render(&face, View::Front, FaceStyle::Muscles).unwrap();
    assert_ne!(m.image.as_raw(), a.image.as_raw());
    let mut turned = face.clone();
    turned.pose("51E").unwrap();
    let t = r
        .render_pose(&FacePose::capture(&turned), View::Front, FaceStyle::Shaded)
        .unwrap();
    assert_ne!(t.image.as_raw(), a.image.as_raw());
    let nose0 = a.landmarks_px[30].unwrap();
    let nose1 = t.landmarks_px[30].unwrap();
    assert!(
        (nose1 - nose0).length() > 2.0,
        "the nose tip moves with the head: {nose0} -> {nose1}"
    );
}
