//! The files shipped in `assets/facs/` load and behave as their names say.

use std::path::PathBuf;

use facs::{ActionUnit, IntensityScale, Laterality, Muscle, MuscleTable, OpenFaceRecording, Side, Timeline};

fn asset(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../assets/facs")
        .join(name)
}

fn au(n: u8) -> ActionUnit {
    ActionUnit::new(n).expect("known AU")
}

#[test]
fn smile_then_cheek_timeline_smiles_first_and_raises_the_cheek_later() {
    let tl = Timeline::load(&asset("smile_then_cheek.timeline.json")).expect("asset loads");
    let scale = IntensityScale::default();
    let table = MuscleTable::default();
    let early = tl.sample(0.8, &scale);
    assert!(early.get(au(12), Laterality::Both) > 0.0);
    assert_eq!(early.get(au(6), Laterality::Both), 0.0);
    let (both, _) = tl.sample_status(2.0, &table, &scale);
    assert!(both.get(Muscle::ZygomaticusMajor, Side::Left) > 0.0);
    assert!(both.get(Muscle::OrbicularisOculiOrbital, Side::Right) > 0.0);
    assert!(tl.duration() > 3.0);
    let (end, rigid) = tl.sample_status(tl.duration(), &table, &scale);
    assert!(end.is_relaxed());
    assert_eq!(rigid.eyelid_closure.left, 0.0);
}

#[test]
fn openface_layout_example_loads_into_a_timeline() {
    let rec = OpenFaceRecording::load(&asset("openface_layout_example.csv")).expect("asset loads");
    assert!(rec.frames.len() >= 5);
    assert_eq!(rec.intensity_aus.len(), 17);
    assert_eq!(rec.presence_aus.len(), 18);
    let scale = IntensityScale::default();
    let tl = rec.to_timeline(&scale);
    let peak = tl
        .frame_times(30.0)
        .map(|t| tl.sample(t, &scale).get(au(12), Laterality::Both))
        .fold(0.0, f32::max);
    assert!(peak > 0.5, "the example smiles: peak AU 12 = {peak}");
}

#[test]
fn timeline_json_written_back_loads_the_same() {
    let tl = Timeline::load(&asset("smile_then_cheek.timeline.json")).expect("asset loads");
    assert_eq!(Timeline::from_json_str(&tl.to_json_string()).expect("reloads"), tl);
}
