//! Physical facts the solver must get right: equilibria, dl = df / k, reflection along arcs, masking,
//! increments, the bone floor, hinges and glides, determinism and errors.

use glam::{Quat, Vec3};
use tension_core::synthetic::{SheetSpec, sheet};
use tension_core::*;

fn law(k: f32, limit: f32) -> SpringLaw {
    SpringLaw::new(k, limit, 0.2)
}

fn tight() -> SolverConfig {
    SolverConfig {
        tolerance: 1.0e-6,
        ..SolverConfig::default()
    }
}

/// Analytic strain of the hardening law under tension `f`: k0 L0 e / (1 - e / e_max) = f.
fn analytic_strain(law: &SpringLaw, rest: f32, f: f32) -> f32 {
    let e_max = law.limit_stretch - 1.0;
    f / (law.stiffness * rest + f / e_max)
}

#[test]
fn single_spring_reaches_its_analytic_equilibrium() {
    let mut b = NetBuilder::new();
    let l = b.add_law(law(2.0, 1.5)).unwrap();
    let bone = b.add_point(Vec3::ZERO, PointKind::Bone).unwrap();
    let p = b.add_point(Vec3::new(0.0, 1.0, 0.0), PointKind::Skin).unwrap();
    b.add_arc(bone, p, l).unwrap();
    let mut s = Solver::new(b.build().unwrap(), tight());
    let f = 0.8;
    s.set_external_force(p, Vec3::new(0.0, f, 0.0)).unwrap();
    let r = s.solve().unwrap();
    assert!(r.converged, "{r:?}");
    let expect = 1.0 + analytic_strain(&law(2.0, 1.5), 1.0, f);
    let got = s.position(p).y;
    assert!((got - expect).abs() < 1.0e-5, "length {got}, analytic {expect}");
    assert!(s.position(p).x.abs() < 1.0e-6);
}

#[test]
fn chain_of_different_springs_reaches_its_analytic_equilibrium() {
    // bone - a - b - c, each arc its own law; a force f on c puts tension f in every arc.
    let laws = [law(1.0, 1.4), law(3.0, 1.8), law(0.5, 1.3)];
    let mut b = NetBuilder::new();
    let ids: Vec<_> = laws.iter().map(|&l| b.add_law(l).unwrap()).collect();
    let mut prev = b.add_point(Vec3::ZERO, PointKind::Bone).unwrap();
    let mut pts = Vec::new();
    for (k, id) in ids.iter().enumerate() {
        let p = b
            .add_point(Vec3::new(k as f32 + 1.0, 0.0, 0.0), PointKind::Skin)
            .unwrap();
        b.add_arc(prev, p, *id).unwrap();
        pts.push(p);
        prev = p;
    }
    let mut s = Solver::new(b.build().unwrap(), tight());
    let f = 0.3;
    s.set_external_force(*pts.last().unwrap(), Vec3::new(f, 0.0, 0.0))
        .unwrap();
    assert!(s.solve().unwrap().converged);
    let mut x = 0.0;
    for (k, l) in laws.iter().enumerate() {
        x += 1.0 + analytic_strain(l, 1.0, f);
        let got = s.position(pts[k]).x;
        assert!((got - x).abs() < 1.0e-4, "point {k}: {got} vs analytic {x}");
    }
}

#[test]
fn one_sweep_moves_a_point_by_exactly_df_over_k() {
    // A skin point joined to four fixed bone points by arcs at rest: K is the sum of their k0.
    let mut b = NetBuilder::new();
    let ks = [1.0f32, 2.0, 0.5, 4.0];
    let p = b.add_point(Vec3::ZERO, PointKind::Skin).unwrap();
    for (k, dir) in ks.iter().zip([Vec3::X, -Vec3::X, Vec3::Y, -Vec3::Y]) {
        let id = b.add_law(law(*k, 1.5)).unwrap();
        let q = b.add_point(dir, PointKind::Bone).unwrap();
        b.add_arc(p, q, id).unwrap();
    }
    let mut s = Solver::new(b.build().unwrap(), SolverConfig::plain());
    let df = Vec3::new(0.03, -0.02, 0.05);
    s.set_external_force(p, df).unwrap();
    s.sweep().unwrap();
    let expect = df / ks.iter().sum::<f32>();
    let got = s.position(p);
    assert!((got - expect).length() < 1.0e-7, "moved {got}, df/K = {expect}");
}

#[test]
fn force_handed_on_along_an_arc_vanishes_when_the_move_is_at_90_degrees() {
    let mut b = NetBuilder::new();
    let l = b.add_law(law(1.0, 1.5)).unwrap();
    let i = b.add_point(Vec3::ZERO, PointKind::Skin).unwrap();
    let j = b.add_point(Vec3::X, PointKind::Skin).unwrap();
    b.add_arc(i, j, l).unwrap();
    let net = b.build().unwrap();
    let force_on_j = |xi: Vec3| {
        let x = [[xi.x, xi.y, xi.z, 0.0], [1.0, 0.0, 0.0, 0.0]];
        net.arc_force(&x, j)
    };
    let d = 1.0e-2;
    let along = force_on_j(Vec3::new(-d, 0.0, 0.0)).length();
    let across = force_on_j(Vec3::new(0.0, d, 0.0)).length();
    // Along the arc the neighbour receives k d; at 90 degrees only the second-order d^2 / 2 term.
    let k_d = law(1.0, 1.5).eval(1.0 + d, 1.0).tension;
    assert!((along - k_d).abs() < 1.0e-6, "along: {along}, k d = {k_d}");
    assert!(across < 0.01 * along, "across: {across} vs along {along}");
    let oblique = force_on_j(Vec3::new(-d * 0.5, d * 0.866, 0.0)).length();
    assert!(
        (oblique - 0.5 * d).abs() < 0.05 * d,
        "at 60 degrees the cosine share: {oblique}"
    );
}

fn centre_displacement(pre_stretch: f32, force: f32) -> (f32, f32) {
    let mut spec = SheetSpec::new(15, 15);
    spec.pre_stretch = pre_stretch;
    spec.muscle = false;
    let sh = sheet(&spec).unwrap();
    let c = sh.centre();
    let mut s = Solver::new(sh.net.clone(), tight());
    s.solve().unwrap();
    let before = s.position(c);
    s.set_external_force(c, Vec3::new(force, 0.0, 0.0)).unwrap();
    let r = s.solve_for(5000).unwrap();
    // Under a huge force the last steps creep towards the limit; ordinary forces converge.
    assert!(r.converged || force > 1.0, "{r:?}");
    let max_stretch = max_arc_stretch_ratio(&s);
    ((s.position(c) - before).length(), max_stretch)
}

/// Largest l / l_limit over all arcs.
fn max_arc_stretch_ratio(s: &Solver) -> f32 {
    let net = s.net();
    let mut worst = 0.0f32;
    for i in 0..net.point_count() {
        for (j, rest, l) in net.row(i) {
            let len = (s.position(i as u32) - s.position(j)).length();
            worst = worst.max(len / net.laws()[l as usize].limit_length(rest));
        }
    }
    worst
}

#[test]
fn masking_stretched_skin_moves_less_and_no_arc_passes_its_limit() {
    let (relaxed, _) = centre_displacement(1.0, 0.05);
    let (stretched, _) = centre_displacement(1.25, 0.05);
    assert!(
        stretched < 0.7 * relaxed,
        "pre-stretched skin moved {stretched}, relaxed {relaxed}"
    );
    // Past its limit an arc's tension goes on along its tangent there, k0 / LIMIT_GUARD^2 = 10^8 k0:
    // a force of 10^4 stretches the sheet's arcs past their limit by a thousandth at most.
    let (_, worst) = centre_displacement(1.25, 1.0e4);
    assert!(worst < 1.002, "an arc passed its limit stretch: l / l_limit = {worst}");
    let (_, worst) = centre_displacement(1.25, 10.0);
    assert!(
        worst < 1.0 + 1.0e-5,
        "an arc passed its limit stretch: l / l_limit = {worst}"
    );
}

#[test]
fn more_increments_converge_to_a_limit() {
    let sh = sheet(&SheetSpec::new(20, 12)).unwrap();
    let m = sh.muscle.unwrap();
    let change = StatusChange::activations([(m, 1.0)]);
    let mut exact = Solver::new(sh.net.clone(), tight());
    exact
        .apply_in_increments(&change, 1, IncrementPolicy::Converge, |_, _| {})
        .unwrap();
    let dist = |s: &Solver| {
        s.positions()
            .iter()
            .zip(exact.positions())
            .map(|(a, b)| (Vec3::from_slice(a) - Vec3::from_slice(b)).length())
            .fold(0.0, f32::max)
    };
    // A fixed relaxation budget per increment (a real-time frame): more increments, closer to equilibrium.
    let mut errs = Vec::new();
    for n in [1u32, 4, 16, 64] {
        let mut s = Solver::new(sh.net.clone(), SolverConfig::plain());
        let frames = s
            .apply_in_increments(&change, n, IncrementPolicy::Sweeps(8), |_, _| {})
            .unwrap();
        assert_eq!(frames.len(), n as usize);
        errs.push(dist(&s));
    }
    for w in errs.windows(2) {
        assert!(w[1] < w[0], "errors must shrink with n: {errs:?}");
    }
    // Solved to equilibrium in every increment, the path does not matter: n = 1 and n = 16 agree.
    let mut s16 = Solver::new(sh.net.clone(), tight());
    s16.apply_in_increments(&change, 16, IncrementPolicy::Converge, |_, _| {})
        .unwrap();
    assert!(dist(&s16) < 1.0e-4, "converged increments differ by {}", dist(&s16));
}

#[test]
fn every_increment_is_a_frame_between_start_and_target() {
    let sh = sheet(&SheetSpec::new(16, 10)).unwrap();
    let m = sh.muscle.unwrap();
    let c = sh.centre();
    let mut s = Solver::new(sh.net, SolverConfig::default());
    let mut xs = Vec::new();
    let mut acts = Vec::new();
    s.apply_in_increments(
        &StatusChange::activations([(m, 0.8)]),
        4,
        IncrementPolicy::Converge,
        |inc, sv| {
            assert!(inc.report.converged);
            xs.push(sv.position(c).x);
            acts.push(sv.activations()[m as usize]);
        },
    )
    .unwrap();
    assert_eq!(acts, vec![0.2, 0.4, 0.6, 0.8]);
    assert!(
        xs.windows(2).all(|w| w[1] > w[0]),
        "the pull grows frame by frame: {xs:?}"
    );
}

#[test]
fn bone_floor_is_never_crossed_under_any_force() {
    let mut spec = SheetSpec::new(12, 12);
    spec.muscle = false;
    let sh = sheet(&spec).unwrap();
    let mut s = Solver::new(sh.net.clone(), SolverConfig::default());
    // Push a patch straight down, hard, and one point sideways and down.
    for ix in 3..9 {
        for iy in 3..9 {
            s.set_external_force(sh.skin(ix, iy), Vec3::new(0.0, 0.0, -50.0))
                .unwrap();
        }
    }
    s.set_external_force(sh.skin(1, 1), Vec3::new(5.0, 0.0, -1.0e3))
        .unwrap();
    for _ in 0..200 {
        s.sweep_with(1.0, 0).unwrap();
        for k in 0..(sh.nx * sh.ny) as u32 {
            let depth = s.position(k).z - s.position(sh.bone_start + k).z;
            assert!(depth >= -1.0e-6, "point {k} is {depth} cm under its bone");
        }
    }
    // And flesh flows over the bone: the pushed points slid sideways rather than stopping dead.
    assert!(s.position(sh.skin(1, 1)).x > s.net().rest_positions()[sh.skin(1, 1) as usize].x);
}

#[test]
fn a_hinge_turns_its_points_rigidly_and_the_flesh_follows() {
    let mut b = NetBuilder::new();
    let l = b.add_law(law(1.0, 2.0)).unwrap();
    let pts: Vec<u32> = [
        Vec3::new(0.0, -1.0, 1.0),
        Vec3::new(1.0, -2.0, 2.0),
        Vec3::new(-1.0, -1.5, 3.0),
    ]
    .iter()
    .map(|&p| b.add_point(p, PointKind::Bone).unwrap())
    .collect();
    let skin = b.add_point(Vec3::new(0.0, -1.0, 1.5), PointKind::Skin).unwrap();
    b.add_arc(pts[0], skin, l).unwrap();
    let hinge = Hinge {
        pivot: Vec3::new(0.0, 0.0, 0.0),
        axis: Vec3::X,
        angle_rad: 0.0,
    };
    let body = b.add_rigid_body("jaw", hinge, pts.clone()).unwrap();
    let net = b.build().unwrap();
    let rest = net.rest_positions().to_vec();
    let mut s = Solver::new(net, tight());
    let angle = 0.3f32;
    s.set_hinge_angle(body, angle).unwrap();
    let rot = Quat::from_axis_angle(Vec3::X, angle);
    for (a, &pa) in pts.iter().enumerate() {
        assert!((s.position(pa) - rot * rest[pa as usize]).length() < 1.0e-6);
        for &pb in &pts[a + 1..] {
            let before = (rest[pa as usize] - rest[pb as usize]).length();
            let after = (s.position(pa) - s.position(pb)).length();
            assert!((before - after).abs() < 1.0e-5, "distance changed {before} -> {after}");
        }
    }
    s.solve().unwrap();
    // The skin point, held by one arc, follows the bone point it hangs on.
    let d = (s.position(skin) - s.position(pts[0])).length();
    assert!((d - 0.5).abs() < 1.0e-3, "skin follows the jaw: {d}");
}

/// Many bodies turned at once by `set_rigid` end where turning them one by one puts them, and a
/// bad angle among them changes none of them.
#[test]
fn several_bodies_turn_at_once_as_one_by_one_and_a_bad_angle_turns_none() {
    let mut b = NetBuilder::new();
    let l = b.add_law(law(1.0, 2.0)).unwrap();
    let mut bodies = Vec::new();
    for k in 0..6 {
        let p = b.add_point(Vec3::new(k as f32, -1.0, 1.0), PointKind::Bone).unwrap();
        let skin = b.add_point(Vec3::new(k as f32, -1.0, 1.5), PointKind::Skin).unwrap();
        b.add_arc(p, skin, l).unwrap();
        let hinge = Hinge {
            pivot: Vec3::new(0.0, 0.1 * k as f32, 0.0),
            axis: Vec3::X,
            angle_rad: 0.0,
        };
        bodies.push(b.add_rigid_body(&format!("body{k}"), hinge, vec![p]).unwrap());
    }
    let net = b.build().unwrap();
    let angles: Vec<(u32, f32)> = bodies.iter().map(|&body| (body, 0.05 * (body + 1) as f32)).collect();
    let mut one_by_one = Solver::new(net.clone(), tight());
    for &(body, a) in &angles {
        one_by_one.set_hinge_angle(body, a).unwrap();
    }
    let mut at_once = Solver::new(net, tight());
    at_once.set_rigid(&angles, &[]).unwrap();
    assert_eq!(at_once.positions(), one_by_one.positions());
    assert_eq!(at_once.hinge_angles(), one_by_one.hinge_angles());
    let before = at_once.positions().to_vec();
    let mut bad = angles.clone();
    bad[3].1 = f32::NAN;
    assert!(at_once.set_rigid(&bad, &[]).is_err(), "a NaN angle is an error");
    assert_eq!(at_once.positions(), &before[..], "and nothing moved");
    assert!(
        at_once.set_rigid(&[(99, 0.1)], &[]).is_err(),
        "an unknown body is an error"
    );
}

/// A strip of bone points on a body (a hinge about x through the origin), skin 0.5 cm above each,
/// tied to it and to its neighbours: a toy jaw.
fn jaw_strip(n: usize) -> (TensionNet, u32, Vec<u32>, Vec<u32>) {
    let mut b = NetBuilder::new();
    let l = b.add_law(law(1.0, 2.0)).unwrap();
    let bones: Vec<u32> = (0..n)
        .map(|k| {
            b.add_point(Vec3::new(k as f32 * 0.3, -1.0, 1.0), PointKind::Bone)
                .unwrap()
        })
        .collect();
    let skins: Vec<u32> = (0..n)
        .map(|k| {
            b.add_point(Vec3::new(k as f32 * 0.3, -1.0, 1.5), PointKind::Skin)
                .unwrap()
        })
        .collect();
    // Each skin point hangs on its own bone point and, slanted, on its neighbours' (so it cannot
    // swing about one bone point like a pendulum), and on its skin neighbours.
    for k in 0..n {
        b.add_arc(bones[k], skins[k], l).unwrap();
        if k > 0 {
            b.add_arc(skins[k - 1], skins[k], l).unwrap();
            b.add_arc(bones[k - 1], skins[k], l).unwrap();
            b.add_arc(bones[k], skins[k - 1], l).unwrap();
        }
    }
    let hinge = Hinge {
        pivot: Vec3::ZERO,
        axis: Vec3::X,
        angle_rad: 0.0,
    };
    let body = b.add_rigid_body("jaw", hinge, bones.clone()).unwrap();
    (b.build().unwrap(), body, bones, skins)
}

#[test]
fn a_glide_slides_and_turns_a_body_rigidly_on_top_of_its_hinge_and_the_flesh_follows() {
    let (net, body, bones, skins) = jaw_strip(6);
    let rest = net.rest_positions().to_vec();
    let mut s = Solver::new(net, tight());
    let angle = 0.2f32;
    s.set_hinge_angle(body, angle).unwrap();
    // A turn of 0.1 rad about a vertical axis through the first bone point, then 0.5 cm forward.
    let centre = rest[bones[0] as usize];
    let mut glide = Glide::turn_about(Vec3::ZERO, centre, Vec3::Y, 0.1);
    glide.translation_cm += Vec3::new(0.0, 0.0, 0.5);
    s.set_glide(body, glide).unwrap();
    assert_eq!(s.glides()[body as usize], glide);
    let hinge = Quat::from_axis_angle(Vec3::X, angle);
    let yaw = Quat::from_rotation_y(0.1);
    for (a, &pa) in bones.iter().enumerate() {
        // The hinge turns first, then the yaw about the (rest) centre, then the slide.
        let turned = hinge * rest[pa as usize];
        let want = centre + yaw * (turned - centre) + Vec3::new(0.0, 0.0, 0.5);
        assert!(
            (s.position(pa) - want).length() < 1.0e-5,
            "bone {a}: {} vs {want}",
            s.position(pa)
        );
        for &pb in &bones[a + 1..] {
            let before = (rest[pa as usize] - rest[pb as usize]).length();
            let after = (s.position(pa) - s.position(pb)).length();
            assert!((before - after).abs() < 1.0e-5, "distance changed {before} -> {after}");
        }
    }
    assert!(s.solve().unwrap().converged);
    for (&bp, &sp) in bones.iter().zip(&skins) {
        let d = (s.position(sp) - s.position(bp)).length();
        assert!((d - 0.5).abs() < 1.0e-3, "skin follows the glide: {d}");
    }
    // Back to no glide: the body is where the hinge alone puts it.
    s.set_glide(body, Glide::NONE).unwrap();
    for &p in &bones {
        assert!((s.position(p) - hinge * rest[p as usize]).length() < 1.0e-5);
    }
}

#[test]
fn glides_and_forces_ramped_in_n_increments_end_where_one_step_does() {
    let (net, body, bones, skins) = jaw_strip(8);
    let push = Vec3::new(0.0, 0.3, 0.2);
    let change = StatusChange {
        hinge_angles: vec![(body, 0.15)],
        glides: vec![(body, Glide::translation(Vec3::new(0.1, 0.0, 0.6)))],
        forces: vec![(skins[3], push), (skins[4], push)],
        ..StatusChange::default()
    };
    let mut one = Solver::new(net.clone(), tight());
    let r = one
        .apply_in_increments(&change, 1, IncrementPolicy::Converge, |_, _| {})
        .unwrap();
    assert!(r[0].report.converged, "{r:?}");
    let mut many = Solver::new(net, tight());
    let mut slides = Vec::new();
    let mut pushes = Vec::new();
    many.apply_in_increments(&change, 5, IncrementPolicy::Converge, |_, s| {
        slides.push(s.glides()[body as usize].translation_cm.z);
        pushes.push(s.applied_force(skins[3]).y);
    })
    .unwrap();
    // Each increment takes a fifth of the way, and the last ends exactly at the targets.
    for (k, (z, f)) in slides.iter().zip(&pushes).enumerate() {
        let t = (k + 1) as f32 / 5.0;
        assert!(
            (z - 0.6 * t).abs() < 1.0e-6 && (f - 0.3 * t).abs() < 1.0e-6,
            "increment {k}: {z} {f}"
        );
    }
    assert_eq!(many.glides()[body as usize], change.glides[0].1);
    assert_eq!(many.applied_force(skins[4]), push);
    let worst = one
        .positions()
        .iter()
        .zip(many.positions())
        .map(|(a, b)| (Vec3::from_slice(a) - Vec3::from_slice(b)).length())
        .fold(0.0f32, f32::max);
    // Both stop within the solver's tolerance of the same equilibrium (a residual move of 1e-6 of
    // the mean arc, some sweeps from the end): 10 um apart is the path, not the stopping rule.
    assert!(worst < 1.0e-3, "5 increments end {worst} cm from one step");
    // The forced skin moved along the push, beyond what the slide carried it.
    let moved = one.position(skins[3]) - one.position(bones[3]);
    assert!(moved.y > 0.05, "the push lifted the skin off its bone: {moved}");
}

#[test]
fn bad_glides_and_forces_are_typed_errors_and_change_nothing() {
    let (net, body, bones, _) = jaw_strip(4);
    let mut s = Solver::new(net, tight());
    let before = s.positions().to_vec();
    let nan = Glide::translation(Vec3::new(f32::NAN, 0.0, 0.0));
    assert!(matches!(s.set_glide(body, nan), Err(NetError::NotFinite { .. })));
    let far = Glide {
        translation_cm: Vec3::ZERO,
        turn_rad: Vec3::new(0.0, 2.0, 0.0),
    };
    assert!(matches!(
        s.set_glide(body, far),
        Err(NetError::GlideOutOfRange { body: 0, .. })
    ));
    assert!(matches!(s.set_glide(9, Glide::NONE), Err(NetError::UnknownId { .. })));
    // The same through a status change: validated before the first increment, nothing moves.
    for change in [
        StatusChange {
            glides: vec![(body, Glide::translation(Vec3::new(0.0, 0.0, 0.5))), (body, nan)],
            ..StatusChange::default()
        },
        StatusChange {
            glides: vec![(body, far)],
            ..StatusChange::default()
        },
        StatusChange {
            forces: vec![(bones[0], Vec3::new(0.0, f32::INFINITY, 0.0))],
            ..StatusChange::default()
        },
        StatusChange {
            forces: vec![(999, Vec3::Y)],
            ..StatusChange::default()
        },
    ] {
        let r = s.apply_in_increments(&change, 3, IncrementPolicy::Converge, |_, _| {});
        assert!(matches!(r, Err(SolveError::Input(_))), "{change:?}: {r:?}");
    }
    assert_eq!(s.positions(), &before[..]);
    assert_eq!(s.glides()[body as usize], Glide::NONE);
}

#[test]
fn same_input_gives_bit_identical_output() {
    for backend in [Backend::Reference, Backend::Parallel] {
        let run = || {
            let sh = sheet(&SheetSpec::new(40, 30)).unwrap();
            let mut s = Solver::new(
                sh.net,
                SolverConfig {
                    backend,
                    ..SolverConfig::default()
                },
            );
            s.set_activation(sh.muscle.unwrap(), 0.7).unwrap();
            s.solve().unwrap();
            s.positions()
                .iter()
                .flat_map(|p| p.map(f32::to_bits))
                .collect::<Vec<u32>>()
        };
        assert_eq!(run(), run(), "{backend:?} is not deterministic");
    }
}

#[test]
fn nan_force_or_activation_is_an_error_and_changes_nothing() {
    let sh = sheet(&SheetSpec::new(10, 10)).unwrap();
    let mut s = Solver::new(sh.net.clone(), SolverConfig::default());
    let c = sh.centre();
    assert!(matches!(
        s.set_external_force(c, Vec3::new(f32::NAN, 0.0, 0.0)),
        Err(NetError::NotFinite { .. })
    ));
    assert!(matches!(
        s.set_activation(0, f32::NAN),
        Err(NetError::ActivationOutOfRange { .. })
    ));
    assert!(matches!(
        s.set_activation(0, 1.5),
        Err(NetError::ActivationOutOfRange { .. })
    ));
    assert!(matches!(s.set_activation(7, 0.5), Err(NetError::UnknownId { .. })));
    // A finite force whose effect overflows: the sweep fails and the state stays finite.
    s.set_external_force(c, Vec3::new(3.0e38, 3.0e38, 0.0)).unwrap();
    let before = s.positions().to_vec();
    assert!(matches!(s.solve(), Err(SolveError::NonFinite { .. })));
    assert_eq!(s.positions(), &before[..]);
}

#[test]
fn hitting_the_sweep_cap_is_reported_as_not_converged() {
    let sh = sheet(&SheetSpec::new(30, 30)).unwrap();
    let mut s = Solver::new(
        sh.net,
        SolverConfig {
            max_sweeps: 3,
            ..SolverConfig::default()
        },
    );
    s.set_activation(sh.muscle.unwrap(), 1.0).unwrap();
    let r = s.solve().unwrap();
    assert!(!r.converged);
    assert_eq!(r.sweeps, 3);
    assert!(r.residual > s.config().tolerance);
}

/// The sheet's muscle at full activation, solved from rest under `config`.
fn pull_sheet(sh: &tension_core::synthetic::Sheet, config: SolverConfig) -> (Solver, SolveReport) {
    let mut s = Solver::new(sh.net.clone(), config);
    s.set_activation(sh.muscle.unwrap(), 1.0).unwrap();
    let r = s.solve().unwrap();
    (s, r)
}

/// The largest distance between the points of two states, cm.
fn farthest(a: &[[f32; 4]], b: &[[f32; 4]]) -> f32 {
    a.iter()
        .zip(b)
        .map(|(p, q)| (Vec3::from_slice(p) - Vec3::from_slice(q)).length())
        .fold(0.0, f32::max)
}

/// The largest displacement of a point of `s` from rest, cm.
fn largest_displacement(s: &Solver) -> f32 {
    s.positions()
        .iter()
        .zip(s.net().rest_positions())
        .map(|(a, b)| (Vec3::from_slice(a) - *b).length())
        .fold(0.0, f32::max)
}

#[test]
fn chebyshev_reaches_the_same_equilibrium_in_fewer_sweeps() {
    let sh = sheet(&SheetSpec::new(40, 40)).unwrap();
    let solve = |config| pull_sheet(&sh, config);
    // The equilibrium itself: solved far past the tolerance below (to the f32 floor).
    let (exact, _) = solve(SolverConfig {
        tolerance: 1.0e-8,
        max_sweeps: 20_000,
        ..SolverConfig::default()
    });
    let (plain, rp) = solve(SolverConfig {
        tolerance: 1.0e-5,
        ..SolverConfig::plain()
    });
    let (fast, rf) = solve(SolverConfig {
        tolerance: 1.0e-5,
        ..SolverConfig::default()
    });
    assert!(rp.converged && rf.converged, "{rp:?} {rf:?}");
    assert!(
        rf.sweeps * 2 < rp.sweeps,
        "chebyshev {} sweeps, plain {}",
        rf.sweeps,
        rp.sweeps
    );
    let error = |s: &Solver| farthest(s.positions(), exact.positions());
    let moved = largest_displacement(&exact);
    // The same stopping tolerance leaves the accelerated solve at least as close to the
    // equilibrium as plain Jacobi, and within 1 % of the largest displacement.
    let (ep, ef) = (error(&plain), error(&fast));
    assert!(ef <= ep, "chebyshev {ef} cm from the equilibrium, plain {ep} cm");
    assert!(ef < 0.01 * moved, "chebyshev {ef} cm off of a {moved} cm displacement");
}

#[test]
fn a_linear_muscle_pulls_skin_towards_its_origin_and_the_pull_spreads_and_fades() {
    let sh = sheet(&SheetSpec::new(30, 15)).unwrap();
    let mut s = Solver::new(sh.net.clone(), SolverConfig::default());
    s.set_activation(sh.muscle.unwrap(), 1.0).unwrap();
    assert!(s.solve().unwrap().converged);
    let moved = |ix: usize, iy: usize| s.position(sh.skin(ix, iy)) - sh.net.rest_positions()[sh.skin(ix, iy) as usize];
    let (cx, cy) = (sh.nx / 2, sh.ny / 2);
    eprintln!("{:?}", (0..sh.nx).map(|i| moved(i, cy).x).collect::<Vec<_>>());
    assert!(moved(cx, cy).x > 0.0, "the origin lies at +x");
    assert!(
        moved(cx, cy).x > moved(cx - 4, cy).x && moved(cx - 4, cy).x > moved(cx - 8, cy).x,
        "the pull fades with distance"
    );
    assert!(moved(cx - 8, cy).x > 0.0, "the pull is reflected across the net");
}

#[test]
fn a_sphincter_tightens_its_ring_within_its_plane() {
    let mut b = NetBuilder::new();
    let skin = b.add_law(law(1.0, 1.6)).unwrap();
    let tissue = b.add_law(law(0.2, 3.0)).unwrap();
    let centre = b.add_point(Vec3::new(0.0, 0.0, -0.5), PointKind::Bone).unwrap();
    let mut fibers = Vec::new();
    let mut ring = Vec::new();
    for k in 0..12 {
        let a = k as f32 / 12.0 * std::f32::consts::TAU;
        let dir = Vec3::new(a.cos(), a.sin(), 0.0);
        let sp = b.add_point(dir * 2.0, PointKind::Skin).unwrap();
        let bone = b.add_point(dir * 2.0 - Vec3::Z, PointKind::Bone).unwrap();
        b.add_arc(sp, bone, tissue).unwrap();
        let mp = b.add_point(dir * 2.0 - Vec3::Z * 0.3, PointKind::Muscle).unwrap();
        fibers.push(Fiber {
            muscle_point: mp,
            anchor: centre,
            heads: vec![sp],
            weight: 1.0,
        });
        ring.push(sp);
    }
    for k in 0..12 {
        b.add_arc(ring[k], ring[(k + 1) % 12], skin).unwrap();
    }
    b.add_muscle(
        Muscle {
            name: "orbicularis".into(),
            kind: MuscleKind::Sphincter { normal: Vec3::Z },
            max_force: 0.1,
            fibers,
        },
        skin,
    )
    .unwrap();
    let mut s = Solver::new(b.build().unwrap(), SolverConfig::default());
    s.set_activation(0, 1.0).unwrap();
    assert!(s.solve().unwrap().converged);
    let forces = s.external_forces().to_vec();
    for f in &s.net().muscles()[0].fibers {
        let pull = Vec3::from_slice(&forces[f.muscle_point as usize]);
        let m = s.position(f.muscle_point);
        assert!(pull.z.abs() < 1.0e-6, "a sphincter pulls within its plane: {pull}");
        assert!(
            pull.dot(-m.truncate().extend(0.0)) > 0.0,
            "and towards its centre: {pull} at {m}"
        );
    }
    for &p in &ring {
        let q = s.position(p);
        assert!(q.truncate().length() < 1.95, "ring point {p} did not move in: {q}");
    }
}

#[test]
fn parallel_backend_matches_the_reference_after_one_sweep_and_at_convergence() {
    let mut spec = SheetSpec::new(37, 29); // not a multiple of the slice width
    spec.pre_stretch = 1.1;
    let sh = sheet(&spec).unwrap();
    let m = sh.muscle.unwrap();
    let make = |backend| {
        let mut s = Solver::new(
            sh.net.clone(),
            SolverConfig {
                backend,
                tolerance: 1.0e-5,
                ..SolverConfig::default()
            },
        );
        s.set_activation(m, 1.0).unwrap();
        s.set_external_force(sh.skin(3, 3), Vec3::new(0.01, 0.02, -0.5))
            .unwrap();
        s
    };
    let (mut r, mut p) = (make(Backend::Reference), make(Backend::Parallel));
    r.sweep().unwrap();
    p.sweep().unwrap();
    let diff = |a: &Solver, b: &Solver| {
        a.positions()
            .iter()
            .zip(b.positions())
            .map(|(x, y)| (Vec3::from_slice(x) - Vec3::from_slice(y)).length())
            .fold(0.0, f32::max)
    };
    let l = sh.net.mean_rest_len();
    assert!(diff(&r, &p) < 1.0e-6 * l, "after one sweep: {}", diff(&r, &p));
    assert!(r.solve().unwrap().converged && p.solve().unwrap().converged);
    // Both stop when their largest move is below tolerance; the states then agree to well under 1% of an arc.
    assert!(diff(&r, &p) < 2.0e-3 * l, "at convergence: {}", diff(&r, &p));
}

#[test]
fn the_one_pass_wave_reflects_outwards_once_and_relaxation_finishes_the_job() {
    let sh = sheet(&SheetSpec::new(24, 12)).unwrap();
    let c = sh.centre();
    let mut s = Solver::new(
        sh.net.clone(),
        SolverConfig {
            mode: ReflectionMode::OnePassWave,
            gamma: 1.0,
            ..SolverConfig::default()
        },
    );
    s.set_external_force(c, Vec3::new(0.05, 0.0, 0.0)).unwrap();
    let wave = s.solve().unwrap();
    assert_eq!(wave.sweeps, 1);
    assert!(!wave.converged, "one pass does not reach equilibrium");
    let moved = |s: &Solver, k: u32| (s.position(k) - sh.net.rest_positions()[k as usize]).length();
    assert!(moved(&s, c) > 0.0);
    let near = moved(&s, sh.skin(sh.nx / 2 - 3, sh.ny / 2));
    assert!(
        near > 0.0 && near < moved(&s, c),
        "the wave spread outwards, fading: {near}"
    );
    let mut cfg = *s.config();
    cfg.mode = ReflectionMode::Relaxation;
    s.set_config(cfg);
    let relaxed = s.solve().unwrap();
    assert!(relaxed.converged && relaxed.residual < wave.residual);
}

#[test]
fn bad_nets_are_typed_errors() {
    let mut b = NetBuilder::new();
    let l = b.add_law(law(1.0, 1.5)).unwrap();
    assert!(matches!(
        b.add_point(Vec3::new(f32::NAN, 0.0, 0.0), PointKind::Skin),
        Err(NetError::NotFinite { .. })
    ));
    let p = b.add_point(Vec3::ZERO, PointKind::Skin).unwrap();
    assert!(matches!(
        b.add_arc(p, 5, l),
        Err(NetError::PointOutOfRange { index: 5, .. })
    ));
    assert!(matches!(b.add_arc(p, p, l), Err(NetError::DegenerateArc { .. })));
    assert!(matches!(
        b.add_law(SpringLaw::new(1.0, 0.9, 0.5)),
        Err(NetError::InvalidSpringLaw { .. })
    ));
    let q = b.add_point(Vec3::X, PointKind::Skin).unwrap();
    assert!(matches!(b.set_floor(p, q, Vec3::Z), Err(NetError::InvalidPoint { .. })));
}

#[test]
fn parallel_backend_matches_the_reference_on_a_net_with_more_than_16_spring_laws() {
    // Each skin row and each tissue column has its own law (the parallel sweep keeps up to 16 laws in
    // registers and gathers the rest from the law table), and its 2 x 17 x 9 points end in a partial slice.
    let (nx, ny) = (17, 9);
    let mut b = NetBuilder::new();
    let rows: Vec<LawId> = (0..ny)
        .map(|r| b.add_law(law(0.6 + 0.15 * r as f32, 1.3 + 0.04 * r as f32)).unwrap())
        .collect();
    let tissue: Vec<LawId> = (0..nx)
        .map(|c| b.add_law(SpringLaw::new(0.04 + 0.005 * c as f32, 3.0, 0.5)).unwrap())
        .collect();
    assert!(rows.len() + tissue.len() + 1 > 16);
    for iy in 0..ny {
        for ix in 0..nx {
            b.add_point(Vec3::new(ix as f32 * 0.2, iy as f32 * 0.2, 0.0), PointKind::Skin)
                .unwrap();
        }
    }
    let bone = b.point_count() as u32;
    for iy in 0..ny {
        for ix in 0..nx {
            b.add_point(Vec3::new(ix as f32 * 0.2, iy as f32 * 0.2, -0.5), PointKind::Bone)
                .unwrap();
        }
    }
    let at = |ix: usize, iy: usize| (iy * nx + ix) as u32;
    for (iy, &row_law) in rows.iter().enumerate() {
        for (ix, &tissue_law) in tissue.iter().enumerate() {
            let p = at(ix, iy);
            if ix + 1 < nx {
                b.add_arc(p, at(ix + 1, iy), row_law).unwrap();
            }
            if iy + 1 < ny {
                b.add_arc(p, at(ix, iy + 1), rows[(iy + 4) % ny]).unwrap();
            }
            if ix + 1 < nx && iy + 1 < ny {
                b.add_arc(p, at(ix + 1, iy + 1), rows[(iy + 2) % ny]).unwrap();
            }
            b.add_arc(p, bone + p, tissue_law).unwrap();
            b.set_floor(p, bone + p, Vec3::Z).unwrap();
        }
    }
    let net = b.build().unwrap();
    let make = |backend| {
        let mut s = Solver::new(
            net.clone(),
            SolverConfig {
                backend,
                tolerance: 1.0e-5,
                ..SolverConfig::default()
            },
        );
        s.set_external_force(at(3, 4), Vec3::new(0.05, 0.02, -0.3)).unwrap();
        s.set_external_force(at(12, 2), Vec3::new(-0.04, 0.03, 0.1)).unwrap();
        s
    };
    let (mut r, mut p) = (make(Backend::Reference), make(Backend::Parallel));
    r.sweep().unwrap();
    p.sweep().unwrap();
    let diff = |a: &Solver, b: &Solver| {
        a.positions()
            .iter()
            .zip(b.positions())
            .map(|(x, y)| (Vec3::from_slice(x) - Vec3::from_slice(y)).length())
            .fold(0.0, f32::max)
    };
    let l = net.mean_rest_len();
    assert!(diff(&r, &p) < 1.0e-6 * l, "after one sweep: {}", diff(&r, &p));
    assert!(r.solve().unwrap().converged && p.solve().unwrap().converged);
    assert!(diff(&r, &p) < 2.0e-3 * l, "at convergence: {}", diff(&r, &p));
}

/// Strain of a hardening arc with shape stiffness `s` under tension `f` along it: the arc's
/// `k0 L0 e / (1 - e / e_max)` plus the shape's `s L0 e`, solved by bisection.
fn shaped_strain(law: &SpringLaw, rest: f32, f: f32) -> f32 {
    let e_max = law.limit_stretch - 1.0;
    let g = |e: f32| law.stiffness * rest * e / (1.0 - e / e_max) + law.shape * rest * e - f;
    let (mut lo, mut hi) = (0.0f32, e_max * 0.999_99);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if g(mid) > 0.0 { hi = mid } else { lo = mid }
    }
    0.5 * (lo + hi)
}

#[test]
fn a_shape_stiffness_is_at_rest_in_the_rest_state_and_adds_a_linear_spring_on_displacement() {
    let shaped = SpringLaw::new(2.0, 1.5, 0.2).with_shape(1.5);
    let mut b = NetBuilder::new();
    let l = b.add_law(shaped).unwrap();
    let bone = b.add_point(Vec3::new(0.3, -0.2, 0.1), PointKind::Bone).unwrap();
    let p = b.add_point(Vec3::new(0.3, 0.8, 0.1), PointKind::Skin).unwrap();
    b.add_arc(bone, p, l).unwrap();
    let net = b.build().unwrap();
    // The preload balances the shape's pull at rest, wherever the net sits.
    assert_eq!(net.preload()[p as usize], [0.0, 1.5, 0.0, 0.0]);
    let mut s = Solver::new(net, tight());
    assert!(
        s.residual() < 1.0e-7,
        "the rest state is not at rest: residual {}",
        s.residual()
    );
    // Along the arc, the two springs add.
    let f = 0.8;
    s.set_external_force(p, Vec3::new(0.0, f, 0.0)).unwrap();
    assert!(s.solve().unwrap().converged);
    let expect = 0.8 + shaped_strain(&shaped, 1.0, f);
    assert!(
        (s.position(p).y - expect).abs() < 1.0e-5,
        "at {}, analytic {expect}",
        s.position(p).y
    );
    // Across it a plain arc has no first-order stiffness and swings round; the shape holds the point
    // near f / s.
    let across = |law: SpringLaw| {
        let mut b = NetBuilder::new();
        let l = b.add_law(law).unwrap();
        let bone = b.add_point(Vec3::ZERO, PointKind::Bone).unwrap();
        let p = b.add_point(Vec3::new(0.0, 1.0, 0.0), PointKind::Skin).unwrap();
        b.add_arc(bone, p, l).unwrap();
        let mut s = Solver::new(b.build().unwrap(), tight());
        s.set_external_force(p, Vec3::new(0.15, 0.0, 0.0)).unwrap();
        s.solve_for(20_000).unwrap();
        s.position(p).x
    };
    let plain = across(SpringLaw::new(2.0, 1.5, 0.2));
    let held = across(shaped);
    assert!(
        plain > 0.5,
        "a plain arc swings round under a sideways force: x = {plain}"
    );
    assert!(
        (held - 0.15 / 1.5).abs() < 0.01,
        "the shaped arc holds at x = {held}, f / s = 0.1"
    );
}

/// The roughness of a sheet's skin displacement: the norm of its grid Laplacian over its norm.
fn sheet_roughness(s: &Solver, sh: &tension_core::synthetic::Sheet) -> f32 {
    let u = |ix: usize, iy: usize| {
        let p = sh.skin(ix, iy);
        s.position(p) - sh.net.rest_positions()[p as usize]
    };
    let (mut lap, mut norm) = (0.0f32, 0.0f32);
    for iy in 1..sh.ny - 1 {
        for ix in 1..sh.nx - 1 {
            let l = u(ix - 1, iy) + u(ix + 1, iy) + u(ix, iy - 1) + u(ix, iy + 1) - 4.0 * u(ix, iy);
            lap += l.length_squared();
            norm += u(ix, iy).length_squared();
        }
    }
    (lap / norm).sqrt()
}

#[test]
fn a_shape_stiffness_spreads_a_pull_out_of_the_sheet_smoothly_instead_of_into_a_spike() {
    let pull = |shape: f32| {
        let mut spec = SheetSpec::new(21, 21);
        spec.muscle = false;
        spec.skin = spec.skin.with_shape(shape);
        let sh = sheet(&spec).unwrap();
        let mut s = Solver::new(sh.net.clone(), tight());
        s.set_external_force(sh.centre(), Vec3::new(0.0, 0.0, 0.05)).unwrap();
        let r = s.solve_for(50_000).unwrap();
        assert!(r.converged, "shape {shape}: {r:?}");
        let c = sh.centre() as usize;
        let peak = (s.position(sh.centre()) - sh.net.rest_positions()[c]).z;
        let ring = (s.position(sh.skin(sh.nx / 2 + 3, sh.ny / 2))
            - sh.net.rest_positions()[sh.skin(sh.nx / 2 + 3, sh.ny / 2) as usize])
            .z;
        (sheet_roughness(&s, &sh), peak, ring)
    };
    let (rough_plain, peak_plain, ring_plain) = pull(0.0);
    let (rough_shaped, peak_shaped, ring_shaped) = pull(0.5);
    eprintln!(
        "plain: roughness {rough_plain}, peak {peak_plain}, ring {ring_plain}; shaped: {rough_shaped}, {peak_shaped}, {ring_shaped}"
    );
    assert!(peak_shaped > 0.0 && ring_shaped > 0.0, "the pull lifts the sheet");
    assert!(
        rough_shaped < 0.7 * rough_plain,
        "roughness {rough_shaped} with shape stiffness, {rough_plain} without"
    );
    assert!(
        ring_shaped / peak_shaped > ring_plain / peak_plain,
        "the shaped sheet carries the lift further out: {} vs {}",
        ring_shaped / peak_shaped,
        ring_plain / peak_plain
    );
}

#[test]
fn a_strong_fiber_near_its_anchor_settles_instead_of_swinging() {
    // A hard pull (force 2) towards an anchor 0.6 cm away on a muscle point held by soft arcs
    // (k 0.02): the pull turns and fades far faster than the arcs resist, so unless the fiber's own
    // spring constant joins the point's sum, dl = df / k throws the point past the anchor and back.
    for backend in [Backend::Reference, Backend::Parallel] {
        let mut b = NetBuilder::new();
        let soft = b.add_law(law(0.02, 3.0)).unwrap();
        let bone = b.add_point(Vec3::new(0.0, 0.0, -1.0), PointKind::Bone).unwrap();
        let skin = b.add_point(Vec3::ZERO, PointKind::Skin).unwrap();
        b.add_arc(skin, bone, soft).unwrap();
        let side = b.add_point(Vec3::new(-1.0, 0.3, -0.5), PointKind::Bone).unwrap();
        let mp = b.add_point(Vec3::new(0.0, 0.0, -0.3), PointKind::Muscle).unwrap();
        b.add_arc(mp, side, soft).unwrap();
        let anchor = b.add_point(Vec3::new(0.5, 0.2, -0.6), PointKind::Bone).unwrap();
        b.add_muscle(
            Muscle {
                name: "hard".into(),
                kind: MuscleKind::Linear,
                max_force: 2.0,
                fibers: vec![Fiber {
                    muscle_point: mp,
                    anchor,
                    heads: vec![skin],
                    weight: 1.0,
                }],
            },
            soft,
        )
        .unwrap();
        let mut s = Solver::new(
            b.build().unwrap(),
            SolverConfig {
                backend,
                ..SolverConfig::default()
            },
        );
        s.set_activation(0, 1.0).unwrap();
        let report = s.solve_for(2_000).unwrap();
        assert!(report.converged, "{backend:?}: {report:?}");
        let a = s.position(anchor);
        let m = s.position(mp);
        let taper = 0.1 * (Vec3::new(0.5, 0.2, -0.6) - Vec3::new(0.0, 0.0, -0.3)).length();
        assert!(
            (m - a).length() < taper,
            "{backend:?}: the muscle point reached its anchor: {m} vs {a}"
        );
    }
}

#[test]
fn a_coarse_correction_takes_out_the_smooth_error_that_the_sweeps_leave() {
    // A sheet large enough that its smooth modes, not its neighbours, set the pace of the sweeps.
    let sh = sheet(&SheetSpec::new(64, 64)).unwrap();
    let solve = |config| pull_sheet(&sh, config);
    let base = SolverConfig {
        backend: Backend::Parallel,
        ..SolverConfig::default()
    };
    let (exact, _) = solve(SolverConfig {
        tolerance: 1.0e-8,
        accuracy: 0.0,
        max_sweeps: 40_000,
        ..base
    });
    let moved = largest_displacement(&exact);
    let error = |s: &Solver| farthest(s.positions(), exact.positions());
    let (sweeps, rs) = solve(base);
    let coarse_config = SolverConfig {
        coarse_every: tension_core::DEFAULT_COARSE_EVERY,
        ..base
    };
    let (coarse, rc) = solve(coarse_config);
    assert!(rs.converged && rc.converged, "{rs:?} {rc:?}");
    // The sweeps alone stop where their estimate, read from the residual, says 1 %; the smooth error
    // of a sheet this size hides from the residual (measured: 2.2 % left). A coarse correction, which
    // must also find almost nothing left before the solve may stop, leaves it within the 1 % (0.36 %
    // measured), in no more sweeps.
    let (es, ec) = (error(&sweeps), error(&coarse));
    assert!(
        ec <= 0.0125 * moved,
        "with coarse corrections {ec} cm from the equilibrium of {moved} cm"
    );
    assert!(
        ec < 0.5 * es,
        "with coarse corrections {ec} cm from the equilibrium, without {es} cm"
    );
    assert!(
        rc.sweeps <= rs.sweeps,
        "with coarse corrections {} sweeps, without {}",
        rc.sweeps,
        rs.sweeps
    );
    // The correction is computed per point and per aggregate in a fixed order: the reference
    // backend lands where the parallel one does.
    let (reference, rr) = solve(SolverConfig {
        backend: Backend::Reference,
        ..coarse_config
    });
    assert_eq!(rr.sweeps, rc.sweeps);
    let l = sh.net.mean_rest_len();
    let diff = farthest(reference.positions(), coarse.positions());
    assert!(diff < 1.0e-4 * l, "reference and parallel differ by {diff} cm");
}

/// bone - A - M - B - bone on a line: two skin points joined through a muscle point whose head
/// arcs follow its activation (relaxed share 0.1), and a fiber of no force (only its stiffness
/// changes). Returns the net, the head law, A and B.
fn toned_chain() -> (TensionNet, LawId, u32, u32) {
    let mut b = NetBuilder::new();
    // Linear at the strains below: the limits far away, no softening in compression.
    let bone_law = b.add_law(SpringLaw::new(1.0, 20.0, 1.0)).unwrap();
    let head_law = b.add_law(SpringLaw::new(10.0, 20.0, 1.0)).unwrap();
    let bone_a = b.add_point(Vec3::new(-1.0, 0.0, 0.0), PointKind::Bone).unwrap();
    let a = b.add_point(Vec3::ZERO, PointKind::Skin).unwrap();
    let m = b.add_point(Vec3::new(1.0, 0.0, 0.0), PointKind::Muscle).unwrap();
    let bb = b.add_point(Vec3::new(2.0, 0.0, 0.0), PointKind::Skin).unwrap();
    let bone_b = b.add_point(Vec3::new(3.0, 0.0, 0.0), PointKind::Bone).unwrap();
    let anchor = b.add_point(Vec3::new(1.0, 5.0, 0.0), PointKind::Bone).unwrap();
    b.add_arc(bone_a, a, bone_law).unwrap();
    b.add_arc(bb, bone_b, bone_law).unwrap();
    let muscle = Muscle {
        name: "tie".into(),
        kind: MuscleKind::Linear,
        max_force: 0.0,
        fibers: vec![Fiber {
            muscle_point: m,
            anchor,
            heads: vec![a, bb],
            weight: 1.0,
        }],
    };
    let id = b.add_muscle(muscle, head_law).unwrap();
    b.tone_law(head_law, id, 0.1).unwrap();
    (b.build().unwrap(), head_law, a, bb)
}

#[test]
fn a_relaxed_muscle_ties_the_skin_it_reaches_less_than_an_active_one() {
    let (net, head, a, bb) = toned_chain();
    let k = |s: &Solver| s.net().laws()[head.0 as usize].stiffness;
    let config = SolverConfig {
        tolerance: 1.0e-7,
        max_sweeps: 100_000,
        ..SolverConfig::default()
    };
    let mut s = Solver::new(net, config);
    assert!((k(&s) - 1.0).abs() < 1.0e-6, "relaxed: {}", k(&s));
    s.set_activation(0, 0.5).unwrap();
    assert!((k(&s) - 5.5).abs() < 1.0e-5, "half active: {}", k(&s));
    // Pushing A along the line moves B through the muscle point: uB = f k_path / (k_b (k_b + k_path))
    // with k_path the series of the two head arcs and B's bone arc (all linear at this strain).
    let f = 1.0e-2;
    let mut moved = Vec::new();
    for (activation, k_head) in [(0.0f32, 1.0f32), (1.0, 10.0)] {
        s.set_activation(0, activation).unwrap();
        s.set_external_force(a, Vec3::new(f, 0.0, 0.0)).unwrap();
        assert!(s.solve().unwrap().converged);
        let k_path = 1.0 / (2.0 / k_head + 1.0);
        let u_b = f * k_path / (1.0 + k_path);
        let got = s.position(bb).x - 2.0;
        assert!(
            (got - u_b).abs() < 0.02 * u_b,
            "activation {activation}: B moved {got}, analytic {u_b}"
        );
        moved.push(got);
    }
    assert!(moved[1] > 1.5 * moved[0], "the active muscle carries more: {moved:?}");
}

#[test]
fn toning_a_law_is_checked() {
    let mut b = NetBuilder::new();
    let plain = b.add_law(SpringLaw::new(1.0, 1.5, 1.0)).unwrap();
    let shaped = b.add_law(SpringLaw::new(1.0, 1.5, 1.0).with_shape(0.5)).unwrap();
    assert!(matches!(b.tone_law(plain, 0, 0.5), Err(NetError::UnknownId { .. })));
    let m = b.add_point(Vec3::ZERO, PointKind::Muscle).unwrap();
    let h = b.add_point(Vec3::X, PointKind::Skin).unwrap();
    let o = b.add_point(Vec3::Y, PointKind::Bone).unwrap();
    let fiber = Fiber {
        muscle_point: m,
        anchor: o,
        heads: vec![h],
        weight: 1.0,
    };
    let id = b
        .add_muscle(
            Muscle {
                name: "m".into(),
                kind: MuscleKind::Linear,
                max_force: 1.0,
                fibers: vec![fiber],
            },
            plain,
        )
        .unwrap();
    for bad in [0.0, -0.1, 1.5, f32::NAN] {
        let e = b.tone_law(plain, id, bad).unwrap_err();
        assert!(e.to_string().contains("relaxed share"), "{e}");
    }
    assert!(b.tone_law(shaped, id, 0.5).unwrap_err().to_string().contains("shape"));
    assert!(b.tone_law(LawId(0), id, 0.5).is_err(), "the null law");
    b.tone_law(plain, id, 0.5).unwrap();
    assert!(b.tone_law(plain, id, 0.5).unwrap_err().to_string().contains("already"));
}

/// Two like fibers of one muscle, each on its own skin point held by a bone arc; the second
/// pulls `w` of the muscle's force.
fn weighted_pair(w: f32) -> Result<(TensionNet, [u32; 2]), NetError> {
    let mut b = NetBuilder::new();
    let law = b.add_law(SpringLaw::new(1.0, 20.0, 1.0)).unwrap();
    let mut fibers = Vec::new();
    let mut skin = [0; 2];
    for (i, weight) in [1.0, w].into_iter().enumerate() {
        let x = 10.0 * i as f32;
        // On one line: the pull stretches the bone arc along itself.
        let bone = b.add_point(Vec3::new(x, -1.0, 0.0), PointKind::Bone).unwrap();
        let s = b.add_point(Vec3::new(x, 0.0, 0.0), PointKind::Skin).unwrap();
        let m = b.add_point(Vec3::new(x, 0.5, 0.0), PointKind::Muscle).unwrap();
        let anchor = b.add_point(Vec3::new(x, 5.0, 0.0), PointKind::Bone).unwrap();
        b.add_arc(bone, s, law).unwrap();
        fibers.push(Fiber {
            muscle_point: m,
            anchor,
            heads: vec![s],
            weight,
        });
        skin[i] = s;
    }
    b.add_muscle(
        Muscle {
            name: "pair".into(),
            kind: MuscleKind::Linear,
            max_force: 0.05,
            fibers,
        },
        law,
    )?;
    Ok((b.build().unwrap(), skin))
}

#[test]
fn a_fiber_pulls_its_weight_of_the_muscles_force() {
    let config = SolverConfig {
        tolerance: 1.0e-7,
        max_sweeps: 100_000,
        ..SolverConfig::default()
    };
    let mut moved = Vec::new();
    for w in [0.4, 0.0] {
        let (net, [a, b]) = weighted_pair(w).unwrap();
        let rest = [net.rest_positions()[a as usize], net.rest_positions()[b as usize]];
        let mut s = Solver::new(net, config);
        s.set_activation(0, 1.0).unwrap();
        assert!(s.solve().unwrap().converged);
        let (da, db) = ((s.position(a) - rest[0]).length(), (s.position(b) - rest[1]).length());
        assert!(da > 1.0e-3, "the full-weight fiber moves its skin: {da}");
        moved.push((da, db));
    }
    // Linear springs at these strains: the skin moves in proportion to the pull.
    let (da, db) = moved[0];
    assert!((db / da - 0.4).abs() < 0.02, "weight 0.4 moves {db} against {da}");
    assert!(moved[1].1 < 1.0e-7, "weight 0 does not pull: {}", moved[1].1);
    for bad in [-0.1, 1.5, f32::NAN, f32::INFINITY] {
        let e = weighted_pair(bad).unwrap_err().to_string();
        assert!(e.contains("fiber 1") && e.contains("weight"), "{e}");
    }
}
