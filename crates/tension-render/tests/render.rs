//! Rendering on a real adapter (lavapipe in CI): what the images show. Without an adapter these
//! print "skipped: no adapter" and pass, unless `TENSION_REQUIRE_GPU=1`, where they fail.

mod common;

use common::head::{self, Head};
use common::{bytes, diff, is_blue, is_red, pixel_at, pixels_where, renderer};
use glam::{UVec2, Vec2, Vec3};
use image::RgbaImage;
use tension_render::{
    Bounds, Camera, Layer, LineInput, MeshInput, Overlays, PointInput, RenderConfig, RenderError, Renderer, Scene,
    Style, pick_triangle,
};

const W: u32 = 128;
const SIZE: UVec2 = UVec2::new(W, W);

fn bounds() -> Bounds {
    Bounds::new(Vec3::ZERO, head::RADIUS + head::NOSE_HEIGHT)
}

fn head_scene(h: &Head) -> Scene<'_> {
    Scene::new().with_mesh(MeshInput::new(&h.positions, &h.triangles).with_colors(&h.colors))
}

fn shaded_bg() -> [u8; 4] {
    bytes(Style::Shaded.default_background())
}

/// Leftmost and rightmost pixel of row `y` that is not background.
fn row_extent(img: &RgbaImage, y: u32, bg: [u8; 4]) -> Option<(u32, u32)> {
    let xs: Vec<u32> = (0..img.width())
        .filter(|&x| diff(img.get_pixel(x, y).0, bg) > 8)
        .collect();
    Some((*xs.first()?, *xs.last()?))
}

/// Distance from pixel centre `p` to the segment `a`-`b` (pixels).
fn dist_to_segment(p: Vec2, a: Vec2, b: Vec2) -> f32 {
    let ab = b - a;
    let t = ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0);
    (a + ab * t - p).length()
}

#[test]
fn front_view_shows_lit_skin_at_the_nose_dark_eyes_and_background_corners() {
    let Some(mut r) = renderer(W, W, true) else { return };
    let h = head::head(32, 48);
    let cam = Camera::front(bounds());
    let img = r.render(&head_scene(&h), &cam, Style::Shaded).unwrap();
    let tip = pixel_at(&img, cam.project(h.nose_tip, SIZE).unwrap());
    assert!(
        tip[0] > 150 && tip[0] > tip[1] && tip[1] > tip[2],
        "nose tip {tip:?} is not lit skin"
    );
    for corner in [(0, 0), (W - 1, 0), (0, W - 1), (W - 1, W - 1)] {
        assert_eq!(img.get_pixel(corner.0, corner.1).0, shaded_bg(), "corner {corner:?}");
    }
    for eye in h.eyes {
        let e = pixel_at(&img, cam.project(eye, SIZE).unwrap());
        assert!(e[..3].iter().all(|&c| c < 70), "eye {e:?} is not dark");
    }
    // The key light is at the viewer's upper left: that side of the head is brighter.
    let lum = |p: Vec3| {
        let c = pixel_at(&img, cam.project(p, SIZE).unwrap());
        c[0] as u32 + c[1] as u32 + c[2] as u32
    };
    assert!(lum(Vec3::new(-5.0, 5.0, 7.0)) > lum(Vec3::new(5.0, -5.0, 7.0)) + 60);
}

#[test]
fn subject_right_appears_on_the_image_left() {
    let Some(mut r) = renderer(W, W, false) else { return };
    let mut h = head::head(32, 48);
    // Paint the subject's right cheek (x < -4) red.
    for (c, p) in h.colors.iter_mut().zip(&h.positions) {
        if p.x < -4.0 {
            *c = [1.0, 0.0, 0.0];
        }
    }
    let img = r
        .render(&head_scene(&h), &Camera::front(bounds()), Style::Shaded)
        .unwrap();
    let red = pixels_where(&img, is_red);
    assert!(red.len() > 200, "only {} red pixels", red.len());
    assert!(red.iter().all(|&(x, _)| x < W / 2), "red pixels on the image's right");

    // And a lone red dot at x = -1 (no mesh) lands in the left half.
    let dot = [Vec3::new(-1.0, 0.0, 0.0)];
    let scene = Scene::new()
        .with_points(PointInput::new(&dot, Layer::Landmarks).with_color([1.0, 0.0, 0.0]))
        .with_overlays(Overlays {
            landmarks: true,
            ..Overlays::default()
        });
    let img = r.render(&scene, &Camera::front(bounds()), Style::Shaded).unwrap();
    let red = pixels_where(&img, is_red);
    assert!(!red.is_empty() && red.iter().all(|&(x, _)| x < W / 2));
}

#[test]
fn profile_shows_the_nose_at_the_image_right_edge_of_the_head() {
    let Some(mut r) = renderer(W, W, true) else { return };
    let h = head::head(32, 48);
    let scene = head_scene(&h);
    let cam = Camera::profile(bounds());
    let img = r.render(&scene, &cam, Style::Shaded).unwrap();
    let front = r.render(&scene, &Camera::front(bounds()), Style::Shaded).unwrap();
    assert_ne!(img, front);
    let tip = cam.project(h.nose_tip, SIZE).unwrap();
    assert!(tip.x > 64.0 + 30.0, "nose at {tip}");
    let (left, right) = row_extent(&img, tip.y as u32, shaded_bg()).unwrap();
    assert!(
        (right as f32 - tip.x).abs() <= 2.0,
        "silhouette ends at {right}, nose at {tip}"
    );
    // The back of the head is the left edge, a sphere radius from the centre.
    let back = cam.project(Vec3::new(0.0, h.nose_tip.y, -head::RADIUS), SIZE).unwrap();
    assert!((left as f32 - back.x).abs() <= 2.5, "back at {left}, expected {back}");
}

#[test]
fn chin_view_shows_the_underside_of_the_head() {
    let Some(mut r) = renderer(W, W, true) else { return };
    let h = head::head(32, 48);
    let scene = head_scene(&h);
    let chin = r.render(&scene, &Camera::chin(bounds()), Style::Shaded).unwrap();
    let front = r.render(&scene, &Camera::front(bounds()), Style::Shaded).unwrap();
    let (under_chin, under_front) = (pixels_where(&chin, is_blue).len(), pixels_where(&front, is_blue).len());
    assert!(
        under_chin > 4 * under_front && under_chin > 1500,
        "{under_chin} vs {under_front}"
    );
    // Looking up: the nose is near the top of the image.
    let tip = Camera::chin(bounds()).project(h.nose_tip, SIZE).unwrap();
    assert!(tip.y < 32.0, "nose at {tip}");
}

#[test]
fn three_quarter_view_differs_from_front_and_profile() {
    let Some(mut r) = renderer(W, W, true) else { return };
    let h = head::head(32, 48);
    let scene = head_scene(&h);
    let tq = r
        .render(&scene, &Camera::three_quarter(bounds()), Style::Shaded)
        .unwrap();
    let front = r.render(&scene, &Camera::front(bounds()), Style::Shaded).unwrap();
    let profile = r.render(&scene, &Camera::profile(bounds()), Style::Shaded).unwrap();
    assert_ne!(tq, front);
    assert_ne!(tq, profile);
    let cam = Camera::three_quarter(bounds());
    // The cheek nearest the camera is lit skin, and the subject's right eye is in full view.
    let cheek = (cam.eye - bounds().center).normalize() * head::RADIUS;
    let skin = pixel_at(&tq, cam.project(cheek, SIZE).unwrap());
    assert!(
        skin[0] > 150 && skin[0] > skin[1] && skin[1] > skin[2],
        "cheek {skin:?}"
    );
    let eye = pixel_at(&tq, cam.project(h.eyes[0], SIZE).unwrap());
    assert!(eye[..3].iter().all(|&c| c < 70), "right eye {eye:?}");
    let tip = cam.project(h.nose_tip, SIZE).unwrap();
    assert!(tip.x > 64.0 + 20.0, "the nose points to the image right: {tip}");
}

#[test]
fn arcs_style_draws_lines_where_the_segments_project_and_nothing_elsewhere() {
    let Some(mut r) = renderer(W, W, false) else { return };
    let h = head::head(16, 24);
    let net = [
        Vec3::new(-8.0, 6.0, 0.0),
        Vec3::new(7.0, 6.5, 0.0),
        Vec3::new(2.0, -8.0, 3.0),
    ];
    let arcs = [[0, 1], [1, 2]];
    let fibre = [[Vec3::new(-9.0, -9.0, 0.0), Vec3::new(-4.0, -9.5, 0.0)]];
    let scene = head_scene(&h)
        .with_lines(LineInput::indexed(&net, &arcs, Layer::Arcs).with_color([1.0, 1.0, 1.0]))
        .with_lines(LineInput::segments(&fibre, Layer::Muscles));
    let cam = Camera::front(bounds());
    let img = r.render(&scene, &cam, Style::Arcs).unwrap();
    let bg = bytes(Style::Arcs.default_background());
    let ends: Vec<(Vec2, Vec2)> = arcs
        .iter()
        .map(|&[a, b]| {
            let p = |i: u32| cam.project(net[i as usize], SIZE).unwrap();
            (p(a), p(b))
        })
        .collect();
    // Along each arc, a white pixel within one pixel of the projected line.
    for &(a, b) in &ends {
        for k in 1..10 {
            let p = a.lerp(b, k as f32 / 10.0);
            let hit = (-1..=1).any(|dy| {
                (-1..=1).any(|dx| {
                    let q = p + Vec2::new(dx as f32, dy as f32);
                    pixel_at(&img, q) == [255, 255, 255, 255]
                })
            });
            assert!(hit, "no line pixel near {p}");
        }
    }
    // Everywhere else (the skin and the muscle fibre included): background.
    for (x, y, px) in img.enumerate_pixels() {
        let c = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
        let near_line = ends.iter().any(|&(a, b)| dist_to_segment(c, a, b) < 1.5);
        if !near_line {
            assert_eq!(px.0, bg, "pixel {x},{y} away from the arcs is drawn");
        }
    }
}

#[test]
fn muscles_style_draws_fibres_over_the_skin_and_shaded_does_not() {
    let Some(mut r) = renderer(W, W, false) else { return };
    let h = head::head(32, 48);
    let fibre = [[Vec3::new(-6.0, -2.0, 8.0), Vec3::new(-2.0, 3.0, 9.5)]];
    let scene = head_scene(&h).with_lines(LineInput::segments(&fibre, Layer::Muscles).with_color([0.0, 1.0, 0.0]));
    let cam = Camera::front(bounds());
    let green = |img: &RgbaImage| pixels_where(img, |p| p == [0, 255, 0, 255]).len();
    let muscles = r.render(&scene, &cam, Style::Muscles).unwrap();
    let shaded = r.render(&scene, &cam, Style::Shaded).unwrap();
    let a = cam.project(fibre[0][0], SIZE).unwrap();
    let b = cam.project(fibre[0][1], SIZE).unwrap();
    assert!(green(&muscles) as f32 >= 0.8 * (b - a).abs().max_element());
    assert_eq!(green(&shaded), 0);
    // The skin is still there.
    let tip = pixel_at(&muscles, cam.project(h.nose_tip, SIZE).unwrap());
    assert!(tip[0] > 150 && tip[0] > tip[2]);
}

#[test]
fn the_same_scene_renders_bit_identical_pixels() {
    let Some(mut r) = renderer(W, W, true) else { return };
    let h = head::head(32, 48);
    let marks = [h.nose_tip, h.eyes[0], h.eyes[1]];
    let pairs: Vec<[u32; 2]> = h.triangles.iter().map(|t| [t[0], t[1]]).collect();
    let scene = head_scene(&h)
        .with_lines(LineInput::indexed(&h.positions, &pairs, Layer::Arcs))
        .with_points(PointInput::new(&marks, Layer::Landmarks))
        .with_overlays(Overlays {
            arcs: true,
            landmarks: true,
            ..Overlays::default()
        });
    let cam = Camera::three_quarter(bounds()).rotated(0.1, 0.2, 0.05);
    let first = r.render(&scene, &cam, Style::Shaded).unwrap();
    let second = r.render(&scene, &cam, Style::Shaded).unwrap();
    assert!(first == second, "two renders differ");
    // After a smaller scene has reused the buffers, and on a fresh device, still the same.
    r.render(
        &Scene::new().with_points(PointInput::new(&marks[..1], Layer::Landmarks)),
        &cam,
        Style::Arcs,
    )
    .unwrap();
    assert!(r.render(&scene, &cam, Style::Shaded).unwrap() == first);
    // A fresh device whose buffers must grow from a tiny first frame.
    let mut fresh = renderer(W, W, true).unwrap();
    let tiny = [[0, 1, 2]];
    let tiny_scene = Scene::new().with_mesh(MeshInput::new(&h.positions, &tiny));
    fresh.render(&tiny_scene, &cam, Style::Shaded).unwrap();
    let mut reused = RgbaImage::new(W, W);
    fresh.render_into(&scene, &cam, Style::Shaded, &mut reused).unwrap();
    assert!(reused == first);
}

#[test]
fn project_matches_where_markers_are_drawn() {
    let pts = [
        Vec3::new(0.3, 0.2, 0.0),
        Vec3::new(-7.7, 5.1, 2.0),
        Vec3::new(6.2, -6.9, -3.0),
        Vec3::new(8.9, 7.3, 4.0),
        Vec3::new(-5.5, -8.2, 1.0),
    ];
    let cams = [
        Camera::front(bounds()),
        Camera::three_quarter(bounds()).rotated(0.2, -0.3, 0.4),
        Camera::chin(bounds()).orthographic(),
    ];
    for msaa in [false, true] {
        let Some(mut r) = renderer(W, 96, msaa) else { return };
        let size = UVec2::new(W, 96);
        for cam in cams {
            let scene = Scene::new()
                .with_points(
                    PointInput::new(&pts, Layer::Landmarks)
                        .with_color([1.0, 0.0, 0.0])
                        .with_radius_px(1.2),
                )
                .with_overlays(Overlays {
                    landmarks: true,
                    ..Overlays::default()
                });
            let img = r.render(&scene, &cam, Style::Arcs).unwrap();
            for p in pts {
                let at = cam.project(p, size).unwrap();
                assert_eq!(pixel_at(&img, at), [255, 0, 0, 255], "no marker at {at} (msaa {msaa})");
                // The drawn dot's centre is the projected point.
                let near: Vec<Vec2> = pixels_where(&img, |c| c == [255, 0, 0, 255])
                    .into_iter()
                    .map(|(x, y)| Vec2::new(x as f32 + 0.5, y as f32 + 0.5))
                    .filter(|c| (*c - at).length() < 4.0)
                    .collect();
                let centroid = near.iter().copied().sum::<Vec2>() / near.len() as f32;
                assert!((centroid - at).length() < 1.0, "dot at {centroid}, projected {at}");
            }

            // A small mesh diamond around each point lands where `project` says, too.
            let mut positions = Vec::new();
            let mut triangles = Vec::new();
            let (right, up) = (cam.right() * 0.5, cam.image_up() * 0.5);
            for (k, p) in pts.iter().enumerate() {
                positions.extend([*p - right, *p - up, *p + right, *p + up]);
                let b = 4 * k as u32;
                triangles.extend([[b, b + 1, b + 2], [b, b + 2, b + 3]]);
            }
            let red = vec![[1.0, 0.0, 0.0]; positions.len()];
            let scene = Scene::new().with_mesh(MeshInput::new(&positions, &triangles).with_colors(&red));
            let img = r.render(&scene, &cam, Style::Shaded).unwrap();
            for p in pts {
                let at = cam.project(p, size).unwrap();
                let near: Vec<Vec2> = pixels_where(&img, is_red)
                    .into_iter()
                    .map(|(x, y)| Vec2::new(x as f32 + 0.5, y as f32 + 0.5))
                    .filter(|c| (*c - at).length() < 5.0)
                    .collect();
                assert!(!near.is_empty(), "no diamond near {at}");
                let centroid = near.iter().copied().sum::<Vec2>() / near.len() as f32;
                assert!((centroid - at).length() < 1.0, "diamond at {centroid}, projected {at}");
            }
        }
    }
}

#[test]
fn bad_input_is_a_typed_error_and_the_renderer_keeps_working() {
    let Some(mut r) = renderer(64, 64, false) else { return };
    let h = head::head(8, 12);
    let cam = Camera::front(bounds());
    let bad = [[0, 1, h.positions.len() as u32]];
    let err = r.render(
        &Scene::new().with_mesh(MeshInput::new(&h.positions, &bad)),
        &cam,
        Style::Shaded,
    );
    assert!(matches!(err, Err(RenderError::IndexOutOfRange { .. })), "{err:?}");
    let mut nan = h.positions.clone();
    nan[3].x = f32::NAN;
    let err = r.render(
        &Scene::new().with_mesh(MeshInput::new(&nan, &h.triangles)),
        &cam,
        Style::Shaded,
    );
    assert!(matches!(err, Err(RenderError::NonFinite { .. })), "{err:?}");
    let mut broken = cam;
    broken.eye = broken.target;
    let err = r.render(&head_scene(&h), &broken, Style::Shaded);
    assert!(matches!(err, Err(RenderError::DegenerateCamera(_))), "{err:?}");
    assert!(r.render(&head_scene(&h), &cam, Style::Shaded).is_ok());
}

#[test]
fn pick_triangle_finds_the_triangle_drawn_under_a_pixel() {
    let Some(mut r) = renderer(W, W, false) else { return };
    // A bent sheet of separate triangles, so one can be coloured alone.
    let mut positions = Vec::new();
    let n = 8;
    for j in 0..n {
        for i in 0..n {
            let corner = |di: u32, dj: u32| {
                let (x, y) = ((i + di) as f32 * 2.0 - 8.0, (j + dj) as f32 * 2.0 - 8.0);
                Vec3::new(x, y, 0.05 * x * x)
            };
            positions.extend([corner(0, 0), corner(1, 0), corner(1, 1)]);
            positions.extend([corner(0, 0), corner(1, 1), corner(0, 1)]);
        }
    }
    let triangles: Vec<[u32; 3]> = (0..positions.len() as u32 / 3)
        .map(|t| [3 * t, 3 * t + 1, 3 * t + 2])
        .collect();
    let cam = Camera::three_quarter(Bounds::new(Vec3::new(0.0, 0.0, 1.5), 12.0));
    let mesh = MeshInput::new(&positions, &triangles);
    for pixel in [UVec2::new(70, 58), UVec2::new(40, 80), UVec2::new(90, 45)] {
        let ray = cam.ray(pixel.as_vec2() + 0.5, SIZE);
        let hit = pick_triangle(&mesh, &ray).expect("the sheet fills the pixel");
        let mut colors = vec![[0.5, 0.5, 0.5]; positions.len()];
        for k in 0..3 {
            colors[triangles[hit.triangle][k] as usize] = [1.0, 0.0, 0.0];
        }
        let scene = Scene::new().with_mesh(mesh.with_colors(&colors));
        let img = r.render(&scene, &cam, Style::Shaded).unwrap();
        let px = img.get_pixel(pixel.x, pixel.y).0;
        assert!(is_red(px), "pixel {pixel} is {px:?}, not the picked triangle");
        assert!(pixels_where(&img, is_red).len() < 400, "more than one triangle red");
    }
}

#[test]
fn png_is_saved_atomically_and_reads_back_the_same() {
    let Some(mut r) = renderer(64, 48, true) else { return };
    let h = head::head(16, 24);
    let dir = std::env::temp_dir().join(format!("tension-render-png-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("front.png");
    let img = r
        .render_to_png(&head_scene(&h), &Camera::front(bounds()), Style::Shaded, &path)
        .unwrap();
    let back = image::open(&path).unwrap().to_rgba8();
    assert_eq!((back.width(), back.height()), (64, 48));
    assert!(back == img);
    let names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 1, "temporary files left: {names:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn resize_and_shared_device_render_the_same_pixels() {
    let Some(mut r) = renderer(64, 64, true) else { return };
    let h = head::head(16, 24);
    let cam = Camera::profile(bounds());
    r.resize(W, W).unwrap();
    let img = r.render(&head_scene(&h), &cam, Style::Shaded).unwrap();
    assert_eq!(img.dimensions(), (W, W));
    let mut shared = Renderer::with_device(
        r.device().clone(),
        r.queue().clone(),
        RenderConfig {
            width: W,
            height: W,
            msaa: true,
        },
    )
    .unwrap();
    assert!(shared.adapter_info().is_none());
    assert!(shared.render(&head_scene(&h), &cam, Style::Shaded).unwrap() == img);
    assert!(matches!(r.resize(0, 10), Err(RenderError::InvalidSize { .. })));
    assert!(r.adapter_info().is_some_and(|i| !i.name.is_empty()));
}

#[test]
fn several_meshes_draw_each_with_its_own_indices() {
    let Some(mut r) = renderer(W, W, true) else { return };
    let h = head::head(32, 48);
    // A small blue eyeball standing out of the subject's right eye socket.
    let ball = head::head(8, 12);
    let centre = h.eyes[0] + Vec3::new(0.0, 0.0, 1.0);
    let ball_positions: Vec<Vec3> = ball.positions.iter().map(|p| centre + *p * 0.15).collect();
    let blue = vec![[0.1, 0.2, 1.0].map(tension_render::srgb_to_linear); ball_positions.len()];
    let scene = head_scene(&h).with_mesh(MeshInput::new(&ball_positions, &ball.triangles).with_colors(&blue));
    let cam = Camera::front(bounds());
    let img = r.render(&scene, &cam, Style::Shaded).unwrap();
    assert!(is_blue(pixel_at(
        &img,
        cam.project(centre + Vec3::Z * 1.5, SIZE).unwrap()
    )));
    // The other eye stays dark, the nose skin.
    let other = pixel_at(&img, cam.project(h.eyes[1], SIZE).unwrap());
    assert!(other[..3].iter().all(|&c| c < 70), "left eye {other:?}");
    // (The head's underside is blue too; it is in the image's lower half.)
    let blues: Vec<_> = pixels_where(&img, is_blue)
        .into_iter()
        .filter(|&(_, y)| y < W / 2)
        .collect();
    assert!(
        blues.len() > 10 && blues.iter().all(|&(x, _)| x < W / 2),
        "the eyeball is on the subject's right only"
    );
}

#[test]
fn given_normals_are_used_instead_of_computed_ones() {
    let Some(mut r) = renderer(W, W, false) else { return };
    let h = head::head(32, 48);
    let flat = vec![Vec3::Z; h.positions.len()];
    let skin = vec![head::SKIN; h.positions.len()];
    let cam = Camera::front(bounds()).orthographic();
    let (a, b) = (Vec3::new(-5.0, 4.0, 7.5), Vec3::new(5.0, -4.0, 7.5));
    let render = |r: &mut Renderer, mesh: MeshInput<'_>| {
        let img = r.render(&Scene::new().with_mesh(mesh), &cam, Style::Shaded).unwrap();
        (
            pixel_at(&img, cam.project(a, SIZE).unwrap()),
            pixel_at(&img, cam.project(b, SIZE).unwrap()),
        )
    };
    let mesh = MeshInput::new(&h.positions, &h.triangles).with_colors(&skin);
    // With one normal everywhere and no perspective, the whole face has one colour.
    let (fa, fb) = render(&mut r, mesh.with_normals(&flat));
    assert_eq!(fa, fb);
    // Computed normals follow the sphere: the two sides are lit differently.
    let (ca, cb) = render(&mut r, mesh);
    assert!(diff(ca, cb) > 30, "{ca:?} vs {cb:?}");
}

#[test]
fn hide_occluded_hides_overlays_behind_the_skin_but_keeps_marks_on_it() {
    let Some(mut r) = renderer(W, W, false) else { return };
    let h = head::head(32, 48);
    // From the front, the right eye is in view; a mark on the back of the head is behind it.
    let back = Vec3::new(-5.0, -4.0, -(head::RADIUS.powi(2) - 41.0).sqrt());
    let marks = [h.eyes[0], back];
    let fibre = [[Vec3::new(3.0, -6.0, 0.0), Vec3::new(3.0, 6.0, 0.0)]]; // inside the head
    let cam = Camera::front(bounds());
    let render = |r: &mut Renderer, hide_occluded| {
        let scene = head_scene(&h)
            .with_points(PointInput::new(&marks, Layer::Landmarks).with_color([0.0, 1.0, 0.0]))
            .with_lines(LineInput::segments(&fibre, Layer::Muscles).with_color([0.0, 1.0, 0.0]))
            .with_overlays(Overlays {
                landmarks: true,
                hide_occluded,
                ..Overlays::default()
            });
        r.render(&scene, &cam, Style::Muscles).unwrap()
    };
    // Green at or next to (for the one-pixel line) where `p` projects.
    let green = |img: &RgbaImage, p: Vec3| {
        let at = cam.project(p, SIZE).unwrap();
        (-1..=1).any(|dy| (-1..=1).any(|dx| pixel_at(img, at + Vec2::new(dx as f32, dy as f32)) == [0, 255, 0, 255]))
    };

    let xray = render(&mut r, false);
    let hidden = render(&mut r, true);
    let fibre_mid = (fibre[0][0] + fibre[0][1]) * 0.5;
    assert!(green(&xray, h.eyes[0]), "x-ray: the eye's mark");
    assert!(green(&xray, back), "x-ray: the mark on the back");
    assert!(green(&xray, fibre_mid), "x-ray: the fibre");
    assert!(green(&hidden, h.eyes[0]), "a mark on the visible skin stays");
    assert!(!green(&hidden, back), "the mark on the back of the head is hidden");
    assert!(!green(&hidden, fibre_mid), "the fibre inside the head is hidden");
}

#[test]
fn mesh_colours_are_linear_light_encoded_to_srgb_in_the_image() {
    let Some(mut r) = renderer(96, 32, false) else {
        return;
    };
    // Three flat grey patches facing the camera, linear 0, 0.1 and 0.4, under one orthographic
    // view: the same light on each, so the image holds srgb(c * light + specular) per patch.
    let greys = [0.0f32, 0.1, 0.4];
    let mut positions = Vec::new();
    let mut triangles = Vec::new();
    let mut colors = Vec::new();
    for (k, &g) in greys.iter().enumerate() {
        let x0 = -3.0 + 2.0 * k as f32;
        let b = positions.len() as u32;
        for (x, y) in [(x0, -1.0), (x0 + 1.9, -1.0), (x0 + 1.9, 1.0), (x0, 1.0)] {
            positions.push(Vec3::new(x, y, 0.0));
            colors.push([g; 3]);
        }
        triangles.extend([[b, b + 1, b + 2], [b, b + 2, b + 3]]);
    }
    let scene = Scene::new().with_mesh(MeshInput::new(&positions, &triangles).with_colors(&colors));
    let camera = Camera::front(Bounds::new(Vec3::ZERO, 3.0)).orthographic();
    let img = r.render(&scene, &camera, Style::Shaded).unwrap();
    let size = UVec2::new(96, 32);
    let linear: Vec<f32> = (0..3)
        .map(|k| {
            let at = camera
                .project(Vec3::new(-2.05 + 2.0 * k as f32, 0.0, 0.0), size)
                .unwrap();
            let p = pixel_at(&img, at);
            // The green channel (the shader warms the shadow side a little, mostly in red).
            tension_render::srgb_to_linear(f32::from(p[1]) / 255.0)
        })
        .collect();
    // Decoded from sRGB, the pixels are linear in the vertex colour: (d(0.4) - d(0)) is four
    // times (d(0.1) - d(0)). Pixels that held linear values unencoded would break this by far
    // (decoded, they would give about twelve times instead of four).
    let ratio = (linear[2] - linear[0]) / (linear[1] - linear[0]);
    assert!((ratio - 4.0).abs() < 0.15, "ratio {ratio} (decoded {linear:?})");
    // And the pixel of the 0.4 patch is the sRGB encoding of its linear colour under that light
    // (the light measured on the 0.1 patch), within two levels.
    let light = (linear[1] - linear[0]) / 0.1;
    let expected = 255.0 * tension_render::linear_to_srgb(0.4 * light + linear[0]);
    let at = camera.project(Vec3::new(1.95, 0.0, 0.0), size).unwrap();
    let got = f32::from(pixel_at(&img, at)[1]);
    assert!((got - expected).abs() <= 2.0, "pixel {got}, expected {expected}");
    assert!(light > 0.5, "the patches are lit ({light})");
}
