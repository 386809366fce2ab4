//! The threading contract: distinct faces on distinct threads give exactly what one thread gives,
//! one face may be shared by threads (its calls run one after another), and a face may move
//! between threads.

mod common;

use std::sync::{Arc, Barrier};

use common::{Face, TEST_RESOLUTION, corner_rise, ok};
use tension_ffi::*;

const POSES: [&str; 8] = ["6+12E", "1+2D", "4C", "9", "15+17", "R12D", "20+23", "26"];

#[test]
fn eight_threads_each_with_its_own_face_pose_exactly_as_one_thread_does() {
    let alone: Vec<Vec<[f32; 3]>> = POSES
        .iter()
        .map(|aus| {
            let face = Face::default_head(TEST_RESOLUTION);
            ok(face.pose(aus));
            face.positions()
        })
        .collect();
    let start = Arc::new(Barrier::new(POSES.len()));
    let threads: Vec<_> = POSES
        .iter()
        .map(|&aus| {
            let start = Arc::clone(&start);
            std::thread::spawn(move || {
                let face = Face::default_head(TEST_RESOLUTION);
                start.wait();
                ok(face.pose(aus));
                face.positions()
            })
        })
        .collect();
    for ((thread, expected), aus) in threads.into_iter().zip(&alone).zip(POSES) {
        assert!(thread.join().unwrap() == *expected, "{aus} on its own thread");
    }
    // And they are distinct poses, not one face seen eight times.
    assert!(alone.windows(2).all(|w| w[0] != w[1]));
}

#[test]
fn one_face_shared_by_threads_runs_their_calls_one_after_another() {
    let alone = Face::default_head(TEST_RESOLUTION);
    let neutral = alone.landmarks();
    ok(alone.pose("6+12E"));
    let posed = alone.landmarks();
    let highest = corner_rise(&neutral, &posed).into_iter().fold(0.0, f32::max);

    let shared = Arc::new(Face::default_head(TEST_RESOLUTION));
    let start = Arc::new(Barrier::new(6));
    let mut threads = Vec::new();
    // Two threads pose the same expression (the second finds it already there)...
    for _ in 0..2 {
        let (face, start) = (Arc::clone(&shared), Arc::clone(&start));
        threads.push(std::thread::spawn(move || {
            start.wait();
            ok(face.pose("6+12E"));
        }));
    }
    // ...while four read the skin and landmarks: every read is one whole frame, never torn.
    for _ in 0..4 {
        let (face, start, neutral) = (Arc::clone(&shared), Arc::clone(&start), neutral.clone());
        threads.push(std::thread::spawn(move || {
            start.wait();
            for _ in 0..50 {
                let skin = face.positions();
                let marks = face.landmarks();
                assert!(skin.iter().flatten().all(|v| v.is_finite()));
                let mouth = corner_rise(&neutral, &marks);
                assert!(mouth.iter().all(|&r| (-0.05..highest + 0.05).contains(&r)), "{mouth:?}");
            }
        }));
    }
    for t in threads {
        t.join().unwrap();
    }
    // The second pose starts from the first's result and relaxes on from there, so the two agree
    // to the solver's stopping accuracy (its moves end under 1e-4 of the mean arc), not exactly.
    let end = shared.landmarks();
    for (a, b) in end.iter().zip(&posed) {
        for k in 0..3 {
            assert!(
                (a[k] - b[k]).abs() < 5e-3,
                "the shared face ends posed as one thread poses it: {a:?} vs {b:?}"
            );
        }
    }
}

#[test]
fn a_face_made_on_one_thread_is_used_on_another_and_freed_on_a_third() {
    let face = Face::default_head(TEST_RESOLUTION);
    let neutral = face.landmarks();
    let face = std::thread::spawn(move || {
        ok(face.pose("12E"));
        face
    })
    .join()
    .unwrap();
    let rise = corner_rise(&neutral, &face.landmarks());
    assert!(rise[0] > 0.2 && rise[1] > 0.2, "{rise:?}");
    std::thread::spawn(move || drop(face)).join().unwrap();
    // A timeline made here plays on faces on other threads at once.
    let json = std::ffi::CString::new(r#"{"version": 1, "events": [{"au": 12, "peak": "D", "onset": 0.0, "apex_start": 0.2, "apex_end": 0.3, "offset": 0.5}]}"#).unwrap();
    let mut timeline = std::ptr::null_mut();
    // SAFETY: a NUL-terminated string, a writable handle pointer.
    ok(unsafe { tension_timeline_from_json(json.as_ptr(), &mut timeline) });
    let shared = timeline as usize;
    let counts: Vec<usize> = (0..3)
        .map(|_| {
            std::thread::spawn(move || {
                let face = Face::default_head(TEST_RESOLUTION);
                // SAFETY: a live face and timeline (freed only after every thread is joined).
                ok(unsafe { tension_face_play(face.0, shared as *const TensionTimeline, 10.0) });
                face.step_to_end().len()
            })
        })
        .map(|t| t.join().unwrap())
        .collect();
    assert_eq!(counts, [6, 6, 6]);
    // SAFETY: a live timeline, not used again.
    unsafe { tension_timeline_free(timeline) };
}
