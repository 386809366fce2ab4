//! Camera conventions without a GPU: which way the presets look, rotation, projection and rays.

use std::f32::consts::FRAC_PI_2;

use glam::{UVec2, Vec2, Vec3};
use tension_render::{Bounds, Camera, Projection};

const SIZE: UVec2 = UVec2::new(128, 128);

fn bounds() -> Bounds {
    Bounds::new(Vec3::new(0.5, 1.0, -0.5), 12.0)
}

fn near(a: Vec3, b: Vec3) -> bool {
    (a - b).length() < 1e-4 * (1.0 + a.length())
}

#[test]
fn front_puts_subject_right_on_image_left_and_up_on_top() {
    let cam = Camera::front(bounds());
    let c = bounds().center;
    let right_cheek = cam.project(c + Vec3::new(-5.0, 0.0, 0.0), SIZE).unwrap();
    let left_cheek = cam.project(c + Vec3::new(5.0, 0.0, 0.0), SIZE).unwrap();
    let brow = cam.project(c + Vec3::new(0.0, 5.0, 0.0), SIZE).unwrap();
    assert!(right_cheek.x < 64.0 && left_cheek.x > 64.0);
    assert!(brow.y < 64.0, "+y is up, pixel y grows downwards");
    assert!(cam.eye.z > c.z && near(cam.forward(), Vec3::NEG_Z));
}

#[test]
fn profile_looks_at_the_subject_right_with_the_nose_to_the_image_right() {
    let cam = Camera::profile(bounds());
    assert!(near(cam.forward(), Vec3::X), "camera on -x looking along +x");
    let c = bounds().center;
    let nose = cam.project(c + Vec3::new(0.0, 0.0, 8.0), SIZE).unwrap();
    let back = cam.project(c + Vec3::new(0.0, 0.0, -8.0), SIZE).unwrap();
    assert!(nose.x > 64.0 + 10.0 && back.x < 64.0 - 10.0);
}

#[test]
fn profile_is_the_front_turned_a_quarter_about_y() {
    let a = Camera::front(bounds()).rotated(0.0, FRAC_PI_2, 0.0);
    let b = Camera::profile(bounds());
    assert!(near(a.eye, b.eye) && near(a.up, b.up));
}

#[test]
fn chin_camera_is_below_and_in_front_with_the_forehead_up() {
    let cam = Camera::chin(bounds());
    let c = bounds().center;
    assert!(cam.eye.y < c.y - 10.0 && cam.eye.z > c.z);
    let forehead = cam.project(c + Vec3::new(0.0, 8.0, 4.0), SIZE).unwrap();
    let chin = cam.project(c + Vec3::new(0.0, -8.0, 4.0), SIZE).unwrap();
    assert!(forehead.y < chin.y);
}

#[test]
fn three_quarter_turns_towards_the_subject_right() {
    let cam = Camera::three_quarter(bounds());
    let off = cam.eye - bounds().center;
    assert!(off.x < 0.0 && off.z > 0.0 && (off.x.abs() - off.z).abs() < 0.3 * off.z);
}

#[test]
fn positive_y_rotation_turns_the_nose_to_the_image_right() {
    let c = bounds().center;
    let nose = c + Vec3::new(0.0, 0.0, 10.0);
    let turned = Camera::front(bounds()).rotated(0.0, 0.4, 0.0);
    assert!(turned.project(nose, SIZE).unwrap().x > 70.0);
    let tilted = Camera::front(bounds()).rotated(0.4, 0.0, 0.0);
    // Turning the head about +x by a positive angle brings the nose down.
    assert!(tilted.project(nose, SIZE).unwrap().y > 70.0);
}

#[test]
fn presets_keep_the_framed_sphere_inside_the_image() {
    for cam in [
        Camera::front(bounds()),
        Camera::profile(bounds()),
        Camera::chin(bounds()),
        Camera::three_quarter(bounds()),
        Camera::front(bounds()).orthographic(),
    ] {
        for size in [SIZE, UVec2::new(200, 100), UVec2::new(100, 200)] {
            for d in [Vec3::X, Vec3::NEG_X, Vec3::Y, Vec3::NEG_Y, Vec3::Z, Vec3::NEG_Z] {
                let p = cam.project(bounds().center + d * 12.0, size).unwrap();
                assert!(
                    p.x >= 0.0 && p.y >= 0.0 && p.x <= size.x as f32 && p.y <= size.y as f32,
                    "{d} at {p} outside {size} for {cam:?}"
                );
            }
        }
    }
}

#[test]
fn orthographic_keeps_the_framing_and_has_no_perspective() {
    let cam = Camera::front(bounds()).orthographic();
    assert!(matches!(cam.projection, Projection::Orthographic { .. }));
    let c = bounds().center;
    let a = cam.project(c + Vec3::new(3.0, 0.0, 5.0), SIZE).unwrap();
    let b = cam.project(c + Vec3::new(3.0, 0.0, -5.0), SIZE).unwrap();
    assert!((a - b).length() < 1e-3);
    let persp = Camera::front(bounds());
    let on_plane = c + Vec3::new(6.0, 0.0, 0.0);
    let pa = persp.project(on_plane, SIZE).unwrap();
    let oa = cam.project(on_plane, SIZE).unwrap();
    assert!((pa - oa).length() < 0.01, "same size at the target's depth");
}

#[test]
fn points_behind_the_camera_do_not_project() {
    let cam = Camera::front(bounds());
    assert!(cam.project(cam.eye + Vec3::Z * 5.0, SIZE).is_none());
}

#[test]
fn ray_through_a_projected_point_passes_through_it() {
    for cam in [Camera::three_quarter(bounds()), Camera::chin(bounds()).orthographic()] {
        let size = UVec2::new(160, 96);
        let p = bounds().center + Vec3::new(2.0, -3.0, 4.0);
        let px = cam.project(p, size).unwrap();
        let ray = cam.ray(px, size);
        assert!((ray.dir.length() - 1.0).abs() < 1e-5);
        let t = (p - ray.origin).dot(ray.dir);
        assert!(t > 0.0);
        assert!(
            (ray.at(t) - p).length() < 1e-3,
            "ray misses by {}",
            (ray.at(t) - p).length()
        );
    }
}

#[test]
fn the_image_centre_is_the_target() {
    let cam = Camera::profile(bounds()).rotated(0.3, -0.2, 0.7);
    let p = cam.project(bounds().center, SIZE).unwrap();
    assert!((p - Vec2::splat(64.0)).length() < 1e-3);
}

#[test]
fn degenerate_cameras_are_errors() {
    let mut cam = Camera::front(bounds());
    cam.up = cam.forward();
    assert!(cam.validate().is_err());
    let mut cam = Camera::front(bounds());
    cam.eye = cam.target;
    assert!(cam.validate().is_err());
    let mut cam = Camera::front(bounds());
    cam.near = f32::NAN;
    assert!(cam.validate().is_err());
    assert!(Camera::front(bounds()).validate().is_ok());
}
