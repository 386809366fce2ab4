//! The rig's inputs and outputs: layout files and their errors, bad hints, bad notation, timeline
//! playback with the muscle status saved per frame as CSV, and the embedding calls.

use face::rig::layout::LayoutError;
use face::rig::{Face, MuscleLayout, RigConfig, RigError, RigInput};
use face::{HeadParams, generate_head};
use glam::Vec3;

fn small_face() -> Face {
    face::rig::default_face(2500).expect("default face").1
}

fn assets() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets")
}

#[test]
fn the_shipped_layout_loads_from_its_file_and_round_trips() {
    let from_file = MuscleLayout::load(&assets().join("face/muscles.json")).expect("file");
    assert_eq!(from_file, MuscleLayout::default_layout().expect("compiled in"));
    let again = MuscleLayout::from_json_str(&from_file.to_json_string(), "<round trip>").expect("re-read");
    assert_eq!(again, from_file);
}

#[test]
fn bad_layouts_are_typed_errors_that_say_where() {
    let good = MuscleLayout::default_layout().expect("layout").to_json_string();
    // An unknown field: serde names it, with line and column.
    let typo = good.replacen("\"head_radius_cm\"", "\"head_radius\"", 1);
    match MuscleLayout::from_json_str(&typo, "typo.json") {
        Err(LayoutError::Json {
            file, line, message, ..
        }) => {
            assert_eq!(file, "typo.json");
            assert!(line > 1 && message.contains("head_radius"), "{line}: {message}");
        }
        other => panic!("expected a JSON error, got {other:?}"),
    }
    // A landmark that does not exist.
    let mut l = MuscleLayout::default_layout().expect("layout");
    l.muscles[3].origin.as_mut().expect("linear").at = vec![70];
    let text = l.to_json_string();
    match MuscleLayout::from_json_str(&text, "lm.json") {
        Err(LayoutError::Invalid { entry, why, .. }) => assert!(entry == 3 && why.contains("0-67"), "{entry}: {why}"),
        other => panic!("expected an invalid entry, got {other:?}"),
    }
    // A paired muscle marked as midline.
    let mut l = MuscleLayout::default_layout().expect("layout");
    let zyg = l
        .muscles
        .iter()
        .position(|m| m.muscle == facs::Muscle::ZygomaticusMajor)
        .expect("zygomaticus");
    l.muscles[zyg].midline = true;
    assert!(
        matches!(MuscleLayout::from_json_str(&l.to_json_string(), "m.json"), Err(LayoutError::Invalid { entry, .. }) if entry == zyg)
    );
    // A part of a ring that runs backwards.
    let mut l = MuscleLayout::default_layout().expect("layout");
    let orb = l
        .muscles
        .iter()
        .position(|m| m.muscle == facs::Muscle::OrbicularisOculiOrbital)
        .expect("orbital ring");
    l.muscles[orb].arc_deg = Some([340.0, 200.0]);
    match MuscleLayout::from_json_str(&l.to_json_string(), "arc.json") {
        Err(LayoutError::Invalid { entry, why, .. }) => {
            assert!(entry == orb && why.contains("arc_deg"), "{entry}: {why}")
        }
        other => panic!("expected an invalid arc, got {other:?}"),
    }
    // An entry's name is kept through a save, and a blank or multi-line one is refused there.
    let mut l = MuscleLayout::default_layout().expect("layout");
    l.muscles[zyg].name = Some("upper smile fibres".into());
    let named = MuscleLayout::from_json_str(&l.to_json_string(), "named.json").expect("a named entry");
    assert_eq!(named.muscles[zyg].name.as_deref(), Some("upper smile fibres"));
    for bad in ["  ", "two\nlines"] {
        l.muscles[zyg].name = Some(bad.into());
        match MuscleLayout::from_json_str(&l.to_json_string(), "name.json") {
            Err(LayoutError::Invalid { entry, why, .. }) => {
                assert!(entry == zyg && why.contains("name"), "{entry}: {why}")
            }
            other => panic!("expected an invalid name for {bad:?}, got {other:?}"),
        }
    }
    // Negative force, wrong format tag, missing file.
    let neg = good.replacen("\"max_force\": 1.6", "\"max_force\": -1.0", 1);
    assert!(matches!(
        MuscleLayout::from_json_str(&neg, "n.json"),
        Err(LayoutError::Invalid { .. })
    ));
    let fmt = good.replacen("tension-muscle-layout/1", "something-else/9", 1);
    assert!(matches!(
        MuscleLayout::from_json_str(&fmt, "f.json"),
        Err(LayoutError::Invalid { .. })
    ));
    assert!(matches!(
        MuscleLayout::load(std::path::Path::new("/no/such/layout.json")),
        Err(LayoutError::Io { .. })
    ));
}

#[test]
fn the_fascia_is_set_by_name_and_off_at_zero() {
    let head = generate_head(&HeadParams::default(), 2500).expect("head");
    let layout = MuscleLayout::default_layout().expect("layout");
    let build = |cfg: &RigConfig| {
        Face::new(RigInput::generated(&head), &layout, cfg, Face::default_solver_config()).expect("face")
    };
    let mut off = RigConfig::default();
    off.set("muscle_fascia", 0.0).expect("0 turns the fascia off");
    let (with, without) = (build(&RigConfig::default()), build(&off));
    let arcs = |f: &Face| f.solver().net().arc_count();
    let muscle_points = with
        .solver()
        .net()
        .kinds()
        .iter()
        .filter(|k| **k == tension_core::PointKind::Muscle)
        .count();
    // Each muscle point is bound to the bone under at most FASCIA_ARCS of its heads.
    let extra = arcs(&with) - arcs(&without);
    assert!(
        extra >= muscle_points && extra <= face::rig::build::FASCIA_ARCS * muscle_points,
        "{extra} fascia arcs for {muscle_points} muscle points"
    );
    for bad in [-0.01, f32::NAN, f32::INFINITY] {
        assert!(
            off.set("muscle_fascia", bad).is_err(),
            "muscle_fascia = {bad} is refused"
        );
    }
    assert!(off.set("tissue_shear", 0.0).is_err(), "only the fascia may be 0");
}

#[test]
fn hints_that_do_not_fit_the_mesh_are_errors() {
    let head = generate_head(&HeadParams::default(), 2500).expect("head");
    let layout = MuscleLayout::default_layout().expect("layout");
    let short = vec![0.5f32; 10];
    let mut input = RigInput::generated(&head);
    input.tissue_depth_cm = Some(&short);
    assert!(matches!(
        Face::new(input, &layout, &RigConfig::default(), Face::default_solver_config()),
        Err(RigError::Hint(_))
    ));
    let bad = vec![f32::NAN; head.mesh.positions.len()];
    let mut input = RigInput::generated(&head);
    input.tissue_depth_cm = Some(&bad);
    assert!(matches!(
        Face::new(input, &layout, &RigConfig::default(), Face::default_solver_config()),
        Err(RigError::Hint(_))
    ));
}

#[test]
fn bad_notation_is_an_error_and_the_face_stays_as_it_was() {
    let mut f = small_face();
    let before = f.skin_positions();
    match f.pose("1+3+12") {
        Err(RigError::Facs(e)) => assert!(e.to_string().contains('3'), "{e}"),
        other => panic!("expected a FACS error, got {other:?}"),
    }
    assert_eq!(f.skin_positions(), before);
}

#[test]
fn a_timeline_plays_frame_by_frame_and_the_muscle_status_saves_as_csv() {
    let mut f = small_face();
    let tl = facs::Timeline::load(&assets().join("facs/smile_then_cheek.timeline.json")).expect("timeline");
    let fps = 10.0;
    let expected = tl.frame_times(fps).count();
    let mut csv = vec![facs::muscle_status_csv_header()];
    let mut zyg = Vec::new();
    let mut corner = Vec::new();
    let n = f
        .play(&tl, fps, |face, frame| {
            csv.push(frame.muscles.csv_row());
            zyg.push(frame.muscles.get(facs::Muscle::ZygomaticusMajor, facs::Side::Left));
            corner.push(face.landmark_positions()[54].y);
            assert!(frame.increment.report.converged);
        })
        .expect("play");
    assert_eq!(n, expected);
    assert_eq!(csv.len(), n + 1);
    // Every row reads back as the status it was written from.
    for row in &csv[1..] {
        facs::MuscleStatus::from_csv_row(row).expect("a saved row reads back");
    }
    // The smile rises and the corner follows it.
    let peak = zyg.iter().cloned().fold(0.0, f32::max);
    assert!(peak >= 0.5, "the timeline smiles: {peak}");
    let at_peak = zyg.iter().position(|&z| z == peak).expect("peak");
    assert!(
        corner[at_peak] > corner[0] + 0.1,
        "the left corner rose: {} -> {}",
        corner[0],
        corner[at_peak]
    );
}

#[test]
fn an_embedding_engine_reads_positions_and_normals_into_its_own_buffers() {
    let mut f = small_face();
    let n = f.vertex_count();
    let mut positions = vec![Vec3::ZERO; n];
    let mut normals = vec![Vec3::ZERO; n];
    f.pose("6+12").expect("smile");
    f.write_skin_positions(&mut positions);
    f.write_skin_normals(&positions, &mut normals);
    assert!(positions.iter().all(|p| p.is_finite()));
    let nose_tip = f.landmarks().0[30] as usize;
    assert!(
        normals[nose_tip].z > 0.7,
        "the nose tip faces the viewer: {}",
        normals[nose_tip]
    );
    assert!(
        normals
            .iter()
            .all(|v| (v.length() - 1.0).abs() < 1.0e-3 || *v == Vec3::ZERO)
    );
    // State persists: relaxing returns the mouth towards neutral.
    let smiling = f.landmark_positions()[48];
    f.relax().expect("relax");
    assert!(f.landmark_positions()[48].y < smiling.y);
}

#[test]
fn every_increment_is_reported_as_its_own_frame() {
    let mut f = small_face();
    f.set_increments(4);
    let aus = facs::AuSet::parse("12E").expect("notation");
    let (m, r) = f.status_for(&aus);
    let mut corner = Vec::new();
    let mut zyg = Vec::new();
    f.apply_status(&m, &r, |face, frame| {
        assert_eq!(frame.increment.of, 4);
        assert_eq!(frame.increment.step as usize, frame.index + 1);
        corner.push(face.landmark_positions()[54].y);
        zyg.push(
            face.muscle_status()
                .get(facs::Muscle::ZygomaticusMajor, facs::Side::Left),
        );
    })
    .expect("pose");
    assert_eq!(corner.len(), 4);
    assert!(
        corner.windows(2).all(|w| w[1] > w[0]),
        "the corner rises frame by frame: {corner:?}"
    );
    assert!(zyg.windows(2).all(|w| w[1] > w[0]), "the status ramps: {zyg:?}");
}

fn largest_gap(a: &[Vec3], b: &[Vec3]) -> f32 {
    a.iter().zip(b).map(|(p, q)| (*p - *q).length()).fold(0.0, f32::max)
}

/// `Face::settle_status`, the bake's way to a pose where only the end matters: it lands as close
/// to the pose's equilibrium as the four increments of `apply_status` do, in fewer sweeps (over a
/// set of poses), and
/// leaves the face as `apply_status` would (its status, its solver settings).
#[test]
fn settling_lands_at_the_equilibrium_in_fewer_sweeps_than_four_increments() {
    let neutral = small_face();
    let config = *neutral.solver().config();
    let base = neutral.skin_positions();
    let mut totals = [0u32; 2];
    for notation in ["R12E", "L4E", "26E", "R20E"] {
        let (m, r) = neutral.status_for(&facs::AuSet::parse(notation).expect("notation"));
        // The equilibrium, as near as f32 gets in one increment.
        let mut reference = neutral.clone();
        reference.set_solver_config(tension_core::SolverConfig {
            tolerance: 2e-6,
            max_sweeps: 5_000,
            ..config
        });
        reference.set_increments(1);
        reference.apply_status(&m, &r, |_, _| {}).expect("reference");
        let exact = reference.skin_positions();
        let moved = largest_gap(&exact, &base);
        assert!(moved > 0.1, "{notation} moves the skin {moved} cm");

        let mut settled = neutral.clone();
        let report = settled.settle_status(&m, &r).expect("settles");
        let mut stepped = neutral.clone();
        let steps = stepped.apply_status(&m, &r, |_, _| {}).expect("four increments");
        let stepped_sweeps: u32 = steps.iter().map(|i| i.report.sweeps).sum();

        let settled_error = largest_gap(&settled.skin_positions(), &exact) / moved;
        let stepped_error = largest_gap(&stepped.skin_positions(), &exact) / moved;
        eprintln!(
            "{notation}: settled {:.1} % in {} sweeps, four increments {:.1} % in {stepped_sweeps}",
            100.0 * settled_error,
            report.sweeps,
            100.0 * stepped_error
        );
        assert!(report.converged, "{notation}: the last increment converges");
        assert!(
            settled_error <= 0.08 && settled_error <= stepped_error + 0.01,
            "{notation}: settled {:.1} % off the equilibrium, four increments {:.1} %",
            100.0 * settled_error,
            100.0 * stepped_error
        );
        totals[0] += report.sweeps;
        totals[1] += stepped_sweeps;
        // The face ends in the pose's status with its own solver settings.
        assert_eq!(settled.muscle_status(), stepped.muscle_status(), "{notation}");
        assert_eq!(settled.rigid_status(), stepped.rigid_status(), "{notation}");
        assert_eq!(settled.solver().config().tolerance, config.tolerance, "{notation}");
    }
    // One pose may take longer (the brow's did once, 261 sweeps against 231); together they take
    // well under the four increments' sweeps.
    assert!(
        totals[0] * 10 < totals[1] * 8,
        "settling took {} sweeps in all, four increments {}",
        totals[0],
        totals[1]
    );
}
