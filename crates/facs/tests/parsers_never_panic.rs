//! Property tests: arbitrary input never panics the notation, timeline, table, scale, status
//! and OpenFace parsers; it either reads or returns an error.

use facs::{AuSet, IntensityScale, MuscleStatus, MuscleTable, OpenFaceRecording, Timeline};
use proptest::prelude::*;

fn lossy(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn notation_parser_never_panics_on_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..64)) {
        let _ = AuSet::parse(&lossy(&bytes));
    }

    #[test]
    fn notation_parser_never_panics_on_notation_like_text(text in "[LRUlruAaBbCcEeFf0-9+ é\t]{0,24}") {
        if let Ok(set) = AuSet::parse(&text) {
            // Whatever parses prints canonically and parses back.
            let canonical = set.to_string();
            prop_assert_eq!(AuSet::parse(&canonical).ok(), Some(set));
        }
    }

    #[test]
    fn timeline_reader_never_panics_on_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..256)) {
        let _ = Timeline::from_json_str(&lossy(&bytes));
    }

    #[test]
    fn timeline_reader_never_panics_on_json_like_text(
        au in -5i64..300,
        side in "(both|left|right|unilateral|up)",
        peak in "(\"[A-F]\"|-?[0-9]\\.[0-9]|1e9)",
        t in proptest::collection::vec(-2.0f64..1e6, 4),
        t_sample in proptest::num::f64::ANY,
    ) {
        let text = format!(
            r#"{{"events": [{{"au": {au}, "side": "{side}", "peak": {peak}, "onset": {}, "apex_start": {}, "apex_end": {}, "offset": {}}}]}}"#,
            t[0], t[1], t[2], t[3]
        );
        if let Ok(tl) = Timeline::from_json_str(&text) {
            let scale = IntensityScale::default();
            for (_, _, v) in tl.sample(t_sample, &scale).iter() {
                prop_assert!((0.0..=1.0).contains(&v));
            }
            let _ = tl.sample_status(t_sample, &MuscleTable::default(), &scale);
        }
    }

    #[test]
    fn openface_reader_never_panics_on_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..256)) {
        let text = lossy(&bytes);
        let _ = OpenFaceRecording::from_csv_str(&text);
        if let Ok((rec, _)) = OpenFaceRecording::from_csv_str_lenient(&text) {
            let _ = rec.to_timeline(&IntensityScale::default());
        }
    }

    #[test]
    fn openface_reader_never_panics_on_csv_like_text(
        rows in proptest::collection::vec("[0-9., a-z_-]{0,30}", 0..6),
    ) {
        let text = format!("frame, timestamp, success, AU12_r, AU28_c\n{}", rows.join("\n"));
        if let Ok((rec, _)) = OpenFaceRecording::from_csv_str_lenient(&text) {
            let tl = rec.to_timeline(&IntensityScale::default());
            let _ = tl.sample(0.5, &IntensityScale::default());
        }
    }

    #[test]
    fn table_scale_and_status_readers_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..128)) {
        let text = lossy(&bytes);
        let _ = MuscleTable::from_json_str(&text);
        let _ = IntensityScale::from_json_str(&text);
        let _ = MuscleStatus::from_csv_row(&text);
        let _ = serde_json::from_str::<MuscleStatus>(&text);
    }
}
