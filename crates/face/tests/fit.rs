//! The layout fit: analysis by synthesis finds a muscle's placement again from the shape it makes.

use face::fidelity::{Measurer, Reference, Region, displacement};
use face::fit::{FitOptions, fit_layout};
use face::rig::{MuscleLayout, RigConfig, RigInput};
use face::{Face, HeadParams, generate_head};
use facs::{AuSet, Muscle, MuscleTable};

/// A smile made by the shipped layout is the reference; the fit starts from a layout whose
/// zygomaticus major inserts 0.3 cm too low and pulls from 0.5 cm too far in, and must find the
/// shipped placement's shape again (and move those offsets back towards it), while the skin keeps
/// the quality limits.
#[test]
fn the_fit_finds_a_misplaced_zygomaticus_again_from_its_smile() {
    let head = generate_head(&HeadParams::default(), 2_000).expect("default head");
    let rig = |layout: &MuscleLayout| {
        Face::new(
            RigInput::generated(&head),
            layout,
            &RigConfig::default(),
            Face::default_solver_config(),
        )
    };
    let shipped = MuscleLayout::default_layout().expect("shipped layout");
    let neutral = rig(&shipped).expect("rig");
    let n = neutral.vertex_count();
    let region = Region::all(n);
    let m = Measurer::new(neutral, region.clone());
    let aus = AuSet::parse("12E").expect("notation");
    let (smile, ..) = m.pose(&aus).expect("pose 12E");
    let reference = Reference {
        key: "12".into(),
        aus: aus.clone(),
        shapes: vec!["shipped 12E".into()],
        displacement: displacement(m.rest(), &smile.skin_positions()),
    };

    let zyg = shipped
        .muscles
        .iter()
        .position(|e| e.muscle == Muscle::ZygomaticusMajor)
        .expect("zygomaticus major in the layout");
    let mut layout = shipped.clone();
    let truth_ins_y = shipped.muscles[zyg].insertion.as_ref().expect("insertion").offset[1];
    let truth_org_x = shipped.muscles[zyg].origin.as_ref().expect("origin").offset[0];
    layout.muscles[zyg].insertion.as_mut().expect("insertion").offset[1] -= 0.3;
    layout.muscles[zyg].origin.as_mut().expect("origin").offset[0] += 0.5;
    let mut table = MuscleTable::default();
    let options = FitOptions {
        passes: 2,
        ..FitOptions::default()
    };
    let fit = fit_layout(&mut layout, &mut table, &[reference], &region, &options, rig, |_| {}).expect("fit");

    let (before, after) = (fit.report.before[0].1, fit.report.after[0].1);
    assert!(
        before < 0.995,
        "the misplaced muscle should change the smile: cosine {before}"
    );
    assert!(
        after > before,
        "the fit made the smile no closer: cosine {before} -> {after}"
    );
    assert!(
        after > 0.99,
        "cosine to the shipped smile after the fit: {after} (before {before})"
    );
    let amp = fit.report.after[0].2;
    assert!((0.9..1.1).contains(&amp), "amplitude after the fit {amp}");
    let ins_y = layout.muscles[zyg].insertion.as_ref().expect("insertion").offset[1];
    let org_x = layout.muscles[zyg].origin.as_ref().expect("origin").offset[0];
    assert!(
        (ins_y - truth_ins_y).abs() < 0.3 - 1.0e-3 || (org_x - truth_org_x).abs() < 0.5 - 1.0e-3,
        "neither offset moved back: insertion y {ins_y} (truth {truth_ins_y}), origin x {org_x} (truth {truth_org_x})"
    );
    // Only what the reference shows is touched: no other muscle's entry changed.
    for (i, (a, b)) in layout.muscles.iter().zip(&shipped.muscles).enumerate() {
        if i != zyg {
            assert_eq!(a, b, "entry {i} ({}) changed", a.muscle.name());
        }
    }
    assert!(fit.moved.iter().all(|(what, ..)| what.starts_with("zygomaticus_major")));
    // The fitted layout is still a valid layout file.
    MuscleLayout::from_json_str(&layout.to_json_string(), "fitted").expect("fitted layout reads back");
}
