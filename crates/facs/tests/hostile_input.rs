//! Hostile input to the facs parsers (issue 14): huge headers and fields, long notations; each
//! gives one typed error with the input clipped, decided without quadratic work.

use facs::{AuSet, NotationError, OpenFaceError, OpenFaceRecording};

#[test]
fn a_header_of_200k_columns_is_refused_by_the_column_limit() {
    let header: Vec<String> = (0..200_000).map(|i| format!("c{i}")).collect();
    let csv = format!("timestamp,{}\n0.0,{}\n", header.join(","), vec!["0"; 200_000].join(","));
    let err = OpenFaceRecording::from_csv_str(&csv).unwrap_err();
    assert!(
        matches!(
            err,
            OpenFaceError::TooManyColumns {
                found: 200_001,
                limit: 10_000
            }
        ),
        "{err:?}"
    );
}

#[test]
fn a_duplicate_among_thousands_of_columns_is_named() {
    let mut header: Vec<String> = (0..9_000).map(|i| format!("c{i}")).collect();
    header.push("c4321".into());
    let csv = format!("timestamp,{}\n", header.join(","));
    let err = OpenFaceRecording::from_csv_str(&csv).unwrap_err();
    assert!(
        matches!(&err, OpenFaceError::DuplicateColumn { column } if column == "c4321"),
        "{err:?}"
    );
}

#[test]
fn a_5_mb_field_is_not_echoed_whole() {
    let field = "9".repeat(5 << 20) + "x";
    let csv = format!("frame, face_id, timestamp, AU12_r\n1, 0, 0.0, {field}\n");
    let err = OpenFaceRecording::from_csv_str(&csv).unwrap_err();
    let text = err.to_string();
    assert!(text.contains("AU12_r") && text.len() < 300, "{} bytes", text.len());
}

#[test]
fn a_10k_term_notation_is_refused_by_length_and_a_long_term_is_clipped() {
    let long = vec!["12"; 10_000].join("+");
    let err = AuSet::parse(&long).unwrap_err();
    assert!(
        matches!(err, NotationError::TooLong { bytes, limit: 4096 } if bytes == long.len()),
        "{err:?}"
    );
    let term = format!("1+{}", "Q".repeat(4000));
    let text = AuSet::parse(&term).unwrap_err().to_string();
    assert!(text.len() < 200 && text.contains("4000 bytes in all"), "{text}");
}

#[cfg(unix)]
#[test]
fn devices_and_folders_are_never_read_as_timelines_or_recordings() {
    use std::path::Path;
    for path in ["/dev/zero", "/dev/urandom", "/"] {
        let err = facs::Timeline::load(Path::new(path)).unwrap_err();
        assert!(err.to_string().contains("not a regular file"), "{path}: {err}");
        let err = OpenFaceRecording::load(Path::new(path)).unwrap_err();
        assert!(err.to_string().contains("not a regular file"), "{path}: {err}");
    }
}
