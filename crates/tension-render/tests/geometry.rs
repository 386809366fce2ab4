//! Normals and picking on the CPU: area-weighted vertex normals and ray-triangle picking.

mod common;

use glam::{UVec2, Vec3};
use tension_render::{Bounds, Camera, MeshInput, Ray, RenderError, compute_vertex_normals, pick_triangle};

#[test]
fn sphere_normals_point_outward_along_the_radius() {
    let h = common::head::head(24, 32);
    let mut normals = vec![Vec3::ZERO; h.positions.len()];
    compute_vertex_normals(&h.positions, &h.triangles, &mut normals).unwrap();
    for (p, n) in h.positions.iter().zip(&normals) {
        assert!((n.length() - 1.0).abs() < 1e-4);
        // Away from the nose the head is a sphere: normals are radial.
        if p.z < 5.0 {
            assert!(n.dot(p.normalize()) > 0.98, "normal {n} at {p}");
        }
    }
}

#[test]
fn larger_triangles_weigh_more_in_vertex_normals() {
    // Vertex 0 is shared by a big triangle facing +z and a small one facing +x.
    let positions = [
        Vec3::ZERO,
        Vec3::new(10.0, 0.0, 0.0),
        Vec3::new(0.0, 10.0, 0.0),
        Vec3::new(0.0, 0.0, -1.0),
        Vec3::new(0.0, 1.0, 0.0),
    ];
    let triangles = [[0, 1, 2], [0, 3, 4]];
    let mut normals = [Vec3::ZERO; 5];
    compute_vertex_normals(&positions, &triangles, &mut normals).unwrap();
    let n = normals[0];
    assert!(n.z > 0.9 && n.x > 0.0 && n.x < 0.1, "{n}");
}

#[test]
fn normals_reject_bad_indices_and_lengths() {
    let positions = [Vec3::ZERO, Vec3::X, Vec3::Y];
    let mut out = [Vec3::ZERO; 3];
    assert!(matches!(
        compute_vertex_normals(&positions, &[[0, 1, 3]], &mut out),
        Err(RenderError::IndexOutOfRange { index: 3, len: 3, .. })
    ));
    assert!(matches!(
        compute_vertex_normals(&positions, &[[0, 1, 2]], &mut out[..2]),
        Err(RenderError::LengthMismatch {
            expected: 3,
            found: 2,
            ..
        })
    ));
}

#[test]
fn pick_returns_the_nearest_triangle_and_its_barycentric_point() {
    let h = common::head::head(24, 32);
    let mesh = MeshInput::new(&h.positions, &h.triangles);
    let ray = Ray {
        origin: Vec3::new(0.3, 2.0, 50.0),
        dir: Vec3::NEG_Z,
    };
    let hit = pick_triangle(&mesh, &ray).unwrap();
    // The front of the sphere, not the back.
    assert!(hit.distance > 35.0 && hit.distance < 45.0, "{}", hit.distance);
    let [a, b, c] = h.triangles[hit.triangle].map(|i| h.positions[i as usize]);
    let p = a * hit.barycentric.x + b * hit.barycentric.y + c * hit.barycentric.z;
    assert!((p - ray.at(hit.distance)).length() < 1e-3);
    assert!((hit.barycentric.element_sum() - 1.0).abs() < 1e-5);
    assert!(hit.barycentric.min_element() >= -1e-6);
}

#[test]
fn pick_misses_beside_the_mesh_and_skips_bad_triangles() {
    let positions = [
        Vec3::new(-1.0, -1.0, 0.0),
        Vec3::new(1.0, -1.0, 0.0),
        Vec3::new(0.0, 1.0, 0.0),
    ];
    let tris = [[0, 1, 7], [0, 1, 2]];
    let mesh = MeshInput::new(&positions, &tris);
    let ray = Ray {
        origin: Vec3::new(0.0, 0.0, 5.0),
        dir: Vec3::NEG_Z,
    };
    assert_eq!(pick_triangle(&mesh, &ray).unwrap().triangle, 1);
    let beside = Ray {
        origin: Vec3::new(3.0, 0.0, 5.0),
        dir: Vec3::NEG_Z,
    };
    assert!(pick_triangle(&mesh, &beside).is_none());
    let away = Ray {
        origin: Vec3::new(0.0, 0.0, 5.0),
        dir: Vec3::Z,
    };
    assert!(pick_triangle(&mesh, &away).is_none(), "behind the origin");
}

#[test]
fn camera_ray_picks_the_surface_under_the_pixel() {
    let h = common::head::head(24, 32);
    let mesh = MeshInput::new(&h.positions, &h.triangles);
    let cam = Camera::three_quarter(Bounds::new(Vec3::ZERO, 12.5));
    let size = UVec2::new(128, 128);
    let hit = pick_triangle(&mesh, &cam.ray(glam::Vec2::new(70.5, 60.5), size)).unwrap();
    let [a, b, c] = h.triangles[hit.triangle].map(|i| h.positions[i as usize]);
    let p = a * hit.barycentric.x + b * hit.barycentric.y + c * hit.barycentric.z;
    let back = cam.project(p, size).unwrap();
    assert!((back - glam::Vec2::new(70.5, 60.5)).length() < 1e-2);
    // Facing the camera.
    assert!((p - cam.eye).length() < cam.distance());
}
