//! `load_timeline`: the facs JSON and the OpenFace CSV of the assets load by extension or
//! content, and what cannot be read is a typed error naming the file, never a panic.

use std::io::ErrorKind;
use std::path::{Path, PathBuf};

use facs::{IntensityScale, LoadError, MAX_TIMELINE_FILE_BYTES, load_timeline};

fn asset(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../assets/facs")
        .join(name)
}

fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("facs-load");
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn json_and_openface_timelines_load_by_extension_or_content() {
    let scale = IntensityScale::default();
    let json = load_timeline(&asset("smile_then_cheek.timeline.json"), &scale).expect("json timeline");
    assert!(json.duration() > 0.0);
    let csv = load_timeline(&asset("openface_layout_example.csv"), &scale).expect("openface csv");
    assert!(csv.duration() > 0.0);
    // The same CSV without its extension is still read as OpenFace (its first line starts `frame`).
    let renamed = scratch("recording.txt");
    std::fs::copy(asset("openface_layout_example.csv"), &renamed).unwrap();
    let again = load_timeline(&renamed, &scale).expect("csv by content");
    assert_eq!(again.duration(), csv.duration());
}

#[test]
fn unreadable_and_malformed_files_are_typed_errors_that_name_the_file() {
    let scale = IntensityScale::default();
    let missing = scratch("nope.json");
    match load_timeline(&missing, &scale) {
        Err(LoadError::Io { path, source }) => {
            assert_eq!(path, missing);
            assert_eq!(source.kind(), ErrorKind::NotFound);
        }
        other => panic!("expected an I/O error, got {other:?}"),
    }
    let folder = scratch("a-folder.json");
    std::fs::create_dir_all(&folder).unwrap();
    let err = load_timeline(&folder, &scale).unwrap_err();
    assert!(err.to_string().contains("a-folder.json"), "{err}");
    assert!(
        std::error::Error::source(&err)
            .unwrap()
            .to_string()
            .contains("not a regular file"),
        "{err:?}"
    );
    let broken = scratch("broken.timeline.json");
    std::fs::write(&broken, "{\"version\": 1, \"events\": [").unwrap();
    assert!(matches!(load_timeline(&broken, &scale), Err(LoadError::Json { .. })));
    let bad_csv = scratch("bad.csv");
    std::fs::write(&bad_csv, "frame, timestamp, timestamp\n1, 0.0, 0.0\n").unwrap();
    assert!(matches!(
        load_timeline(&bad_csv, &scale),
        Err(LoadError::OpenFace { .. })
    ));
    assert_eq!(MAX_TIMELINE_FILE_BYTES, 256 << 20);
}
