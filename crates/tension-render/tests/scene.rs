//! Input validation: bad indices, NaNs, wrong lengths and radii are typed errors, never panics.

use glam::Vec3;
use tension_render::{Bounds, Layer, LineInput, MeshInput, Overlays, PointInput, RenderError, Scene, Style};

const P: [Vec3; 3] = [Vec3::ZERO, Vec3::X, Vec3::Y];

#[test]
fn triangle_index_out_of_range_names_mesh_and_triangle() {
    let tris = [[0, 1, 2], [0, 2, 9]];
    let scene = Scene::new()
        .with_mesh(MeshInput::new(&P, &[[0, 1, 2]]))
        .with_mesh(MeshInput::new(&P, &tris));
    match scene.validate() {
        Err(RenderError::IndexOutOfRange {
            input,
            item,
            element,
            index,
            len,
        }) => {
            assert_eq!((input, item, element, index, len), ("mesh", 1, 1, 9, 3));
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn nan_position_is_not_finite_error() {
    let mut p = P;
    p[2].y = f32::NAN;
    let err = Scene::new()
        .with_mesh(MeshInput::new(&p, &[[0, 1, 2]]))
        .validate()
        .unwrap_err();
    assert!(matches!(
        err,
        RenderError::NonFinite {
            input: "mesh",
            field: "position",
            element: 2,
            ..
        }
    ));
    assert!(err.to_string().contains("position 2"), "{err}");
}

#[test]
fn lines_and_points_are_checked_too() {
    let pairs = [[0, 3]];
    let bad_lines = Scene::new().with_lines(LineInput::indexed(&P, &pairs, Layer::Arcs));
    assert!(matches!(
        bad_lines.validate(),
        Err(RenderError::IndexOutOfRange {
            input: "lines",
            index: 3,
            ..
        })
    ));
    let segs = [[Vec3::ZERO, Vec3::splat(f32::INFINITY)]];
    let inf = Scene::new().with_lines(LineInput::segments(&segs, Layer::Muscles));
    assert!(matches!(
        inf.validate(),
        Err(RenderError::NonFinite { input: "lines", .. })
    ));
    let colors = [[1.0, 0.0, 0.0]; 2];
    let short = Scene::new().with_points(PointInput::new(&P, Layer::Landmarks).with_colors(&colors));
    assert!(matches!(
        short.validate(),
        Err(RenderError::LengthMismatch {
            input: "points",
            expected: 3,
            found: 2,
            ..
        })
    ));
    let zero = Scene::new().with_points(PointInput::new(&P, Layer::Landmarks).with_radius_px(0.0));
    assert!(matches!(zero.validate(), Err(RenderError::InvalidRadius { .. })));
}

#[test]
fn mesh_normals_and_colours_must_match_positions() {
    let normals = [Vec3::Z; 2];
    let scene = Scene::new().with_mesh(MeshInput::new(&P, &[[0, 1, 2]]).with_normals(&normals));
    assert!(matches!(
        scene.validate(),
        Err(RenderError::LengthMismatch { field: "normals", .. })
    ));
}

#[test]
fn styles_draw_their_own_layers_and_toggled_overlays() {
    let none = Overlays::default();
    assert!(none.shows(Layer::Arcs, Style::Arcs));
    assert!(!none.shows(Layer::Arcs, Style::Shaded));
    assert!(none.shows(Layer::Muscles, Style::Muscles));
    assert!(!none.shows(Layer::Landmarks, Style::Muscles));
    let marks = Overlays {
        landmarks: true,
        ..none
    };
    assert!(marks.shows(Layer::Landmarks, Style::Shaded));
    assert!(!Style::Arcs.draws_meshes() && Style::Shaded.draws_meshes());
}

#[test]
fn scene_bounds_cover_meshes_lines_and_points() {
    let far = [Vec3::new(0.0, 0.0, 20.0)];
    let scene = Scene::new()
        .with_mesh(MeshInput::new(&P, &[[0, 1, 2]]))
        .with_points(PointInput::new(&far, Layer::Landmarks));
    let b = scene.bounds().unwrap();
    for p in P.iter().chain(&far) {
        assert!((*p - b.center).length() <= b.radius + 1e-4);
    }
    assert!(Scene::new().bounds().is_none());
    let u = Bounds::new(Vec3::ZERO, 1.0).union(Bounds::new(Vec3::X * 4.0, 1.0));
    assert!((u.center - Vec3::X * 2.0).length() < 1e-5 && (u.radius - 3.0).abs() < 1e-5);
}
