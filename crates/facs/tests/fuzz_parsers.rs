//! Fuzz targets of the facs parsers (notation, timeline JSON, OpenFace CSV): seeds from the
//! shipped assets and the hostile fixtures, mutated for a fixed budget (see `support/mutate.rs`);
//! every input gives a value or a typed error of bounded length, never a panic.

mod support;

use std::path::Path;

use facs::{AuSet, IntensityScale, OpenFaceRecording, Timeline};
use support::mutate::{budget, fuzz};

fn asset(name: &str) -> Vec<u8> {
    std::fs::read(Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").join(name)).unwrap()
}

#[test]
fn fuzz_notation() {
    let seeds: Vec<Vec<u8>> = [
        "R1+2B+4C+L12E",
        "surprise",
        "AU 12E + 26",
        "1+2+4+5+7+20+26",
        "U14",
        "L6+R12C+25",
    ]
    .iter()
    .map(|s| s.as_bytes().to_vec())
    .collect();
    fuzz("notation", &seeds, budget(20_000), 200, |bytes| {
        let text = String::from_utf8_lossy(bytes);
        match AuSet::parse(&text) {
            Ok(set) => {
                // Canonical printing reads back to the same set.
                let printed = set.to_string();
                let again = AuSet::parse(&printed).map_err(|e| format!("reprint `{printed}` fails: {e}"))?;
                assert_eq!(again, set, "`{printed}` reads back differently");
                Ok(set.len())
            }
            Err(e) => Err(e.to_string()),
        }
    });
}

#[test]
fn fuzz_timeline_json() {
    let seeds = vec![
        asset("assets/facs/smile_then_cheek.timeline.json"),
        asset("crates/animate/tests/fixtures/hostile/offset_1e9.timeline.json"),
        br#"{"version":1,"tracks":[{"au":12,"side":"left","times":[0,0.5,1],"values":[0,1,0]}]}"#.to_vec(),
    ];
    let scale = IntensityScale::default();
    fuzz("timeline", &seeds, budget(4_000), 10_000, |bytes| {
        let text = String::from_utf8_lossy(bytes);
        match Timeline::from_json_str(&text) {
            Ok(tl) => {
                let d = tl.duration();
                assert!(d.is_finite() && d >= 0.0, "duration {d}");
                // Sampling anywhere is defined and bounded.
                for t in [0.0, d * 0.5, d, -1.0, f64::MAX] {
                    let s = tl.sample(t, &scale);
                    for (_, _, v) in s.iter() {
                        assert!(v.is_finite() && (0.0..=1.0).contains(&v), "intensity {v} at {t}");
                    }
                }
                Ok(tl.events.len() + tl.tracks.len())
            }
            Err(e) => Err(e.to_string()),
        }
    });
}

#[test]
fn fuzz_openface_csv() {
    let seeds = vec![
        asset("assets/facs/openface_layout_example.csv"),
        asset("crates/animate/tests/fixtures/hostile/openface_late.csv"),
        b"frame, face_id, timestamp, confidence, success, AU12_r, AU28_c\n1, 0, 0.0, 0.98, 1, 0.0, 0\n2, 0, 0.033, 0.9, 1, 3.0, 1\n"
            .to_vec(),
    ];
    let scale = IntensityScale::default();
    fuzz("openface", &seeds, budget(3_000), 100_000, |bytes| {
        let text = String::from_utf8_lossy(bytes);
        match OpenFaceRecording::from_csv_str(&text) {
            Ok(rec) => {
                let tl = rec.to_timeline(&scale);
                assert!(tl.duration().is_finite());
                Ok(rec.frames.len())
            }
            Err(e) => Err(e.to_string()),
        }
    });
}
