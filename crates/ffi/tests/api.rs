//! The C ABI as a host sees it: a face posed and stepped through raw pointers, and every refusal
//! (null, short buffer, bad notation, bad file) a code with a message that says where.

mod common;

use std::ffi::{CStr, CString};
use std::path::Path;

use common::{Face, TEST_RESOLUTION, channel, corner_rise, last_error, ok};
use tension_ffi::*;

fn assets() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets"))
}

fn c(text: &str) -> CString {
    CString::new(text).unwrap()
}

#[test]
fn posing_6_12e_raises_both_mouth_corners() {
    let face = Face::default_head(TEST_RESOLUTION);
    let neutral = face.landmarks();
    let mut increments = 0u32;
    let notation = c("6+12E");
    // SAFETY: a live face, a NUL-terminated string, a writable count.
    ok(unsafe { tension_face_pose(face.0, notation.as_ptr(), &mut increments) });
    assert_eq!(increments, 4, "the default increments");
    let posed = face.landmarks();
    let [right, left] = corner_rise(&neutral, &posed);
    assert!(right > 0.2 && left > 0.2, "corners rose {right} and {left} cm");
    // Landmark positions are the skin positions at the landmark vertices (mesh vertex order).
    let mut ids = [0u32; TENSION_LANDMARK_COUNT];
    // SAFETY: `ids` holds 68 indices.
    ok(unsafe { tension_face_landmark_vertices(face.0, ids.as_mut_ptr(), ids.len()) });
    let skin = face.positions();
    for (i, &v) in ids.iter().enumerate() {
        assert_eq!(skin[v as usize], posed[i], "landmark {i}");
    }
}

#[test]
fn the_index_buffer_covers_the_mesh_and_normals_are_unit_and_face_outwards() {
    let face = Face::default_head(TEST_RESOLUTION);
    let n = face.vertex_count();
    let mut triangles = 0usize;
    // SAFETY: a live face, a writable count.
    ok(unsafe { tension_face_triangle_count(face.0, &mut triangles) });
    let mut indices = vec![u32::MAX; 3 * triangles];
    // SAFETY: `indices` holds 3 per triangle.
    ok(unsafe { tension_face_indices(face.0, indices.as_mut_ptr(), indices.len()) });
    assert!(indices.iter().all(|&i| (i as usize) < n));
    let mut used = vec![false; n];
    indices.iter().for_each(|&i| used[i as usize] = true);
    assert!(used.iter().all(|&u| u), "every vertex is in a triangle");
    let mut normals = vec![0.0f32; 3 * n];
    // SAFETY: `normals` holds 3 per vertex.
    ok(unsafe { tension_face_normals(face.0, normals.as_mut_ptr(), normals.len()) });
    for nrm in normals.chunks_exact(3) {
        let len = (nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]).sqrt();
        assert!((len - 1.0).abs() < 1e-3, "normal of length {len}");
    }
    // The nose tip (iBUG 30) looks forward, along +z.
    let mut ids = [0u32; TENSION_LANDMARK_COUNT];
    // SAFETY: `ids` holds 68 indices.
    ok(unsafe { tension_face_landmark_vertices(face.0, ids.as_mut_ptr(), ids.len()) });
    let tip = ids[30] as usize;
    assert!(normals[3 * tip + 2] > 0.5, "nose tip normal z {}", normals[3 * tip + 2]);
}

#[test]
fn a_null_pointer_gives_null_pointer_and_names_the_argument() {
    let notation = c("12");
    // SAFETY: null face and count pointer are what is tested; the string is valid.
    let status = unsafe { tension_face_pose(std::ptr::null_mut(), notation.as_ptr(), std::ptr::null_mut()) };
    assert_eq!(status, TensionStatus::NullPointer);
    assert_eq!(last_error(), "tension_face_pose: `face` is null");
    let face = Face::default_head(TEST_RESOLUTION);
    // SAFETY: a live face, a null notation.
    let status = unsafe { tension_face_pose(face.0, std::ptr::null(), std::ptr::null_mut()) };
    assert_eq!(status, TensionStatus::NullPointer);
    assert!(last_error().contains("`notation` is null"), "{}", last_error());
    // SAFETY: a null output pointer for the new face.
    let status = unsafe { tension_face_new_default(TEST_RESOLUTION, std::ptr::null_mut()) };
    assert_eq!(status, TensionStatus::NullPointer);
    assert!(last_error().contains("`out` is null"), "{}", last_error());
    // SAFETY: a live face, a null buffer.
    let status = unsafe { tension_face_positions(face.0, std::ptr::null_mut(), 1_000_000) };
    assert_eq!(status, TensionStatus::NullPointer);
    // Freeing null is allowed and does nothing.
    // SAFETY: null handles.
    unsafe {
        tension_face_free(std::ptr::null_mut());
        tension_head_free(std::ptr::null_mut());
        tension_layout_free(std::ptr::null_mut());
        tension_timeline_free(std::ptr::null_mut());
    }
}

#[test]
fn a_too_short_buffer_gives_buffer_too_small_and_writes_nothing() {
    let face = Face::default_head(TEST_RESOLUTION);
    let n = face.vertex_count();
    let mut buf = vec![-7.0f32; 3 * n];
    // SAFETY: `buf` holds `3 n` floats; the call is told one fewer.
    let status = unsafe { tension_face_positions(face.0, buf.as_mut_ptr(), 3 * n - 1) };
    assert_eq!(status, TensionStatus::BufferTooSmall);
    assert!(buf.iter().all(|&v| v == -7.0), "nothing written");
    let message = last_error();
    assert!(
        message.contains(&format!("holds {} elements, {} are needed", 3 * n - 1, 3 * n)),
        "{message}"
    );
    let mut ids = [u32::MAX; TENSION_LANDMARK_COUNT];
    // SAFETY: `ids` holds 68; the call is told 67.
    let status = unsafe { tension_face_landmark_vertices(face.0, ids.as_mut_ptr(), 67) };
    assert_eq!(status, TensionStatus::BufferTooSmall);
    assert!(ids.iter().all(|&v| v == u32::MAX));
    let mut status_buf = vec![9.0f32; tension_muscle_channel_count()];
    // SAFETY: the call is told one fewer than the buffer holds.
    let status = unsafe { tension_face_muscle_status(face.0, status_buf.as_mut_ptr(), status_buf.len() - 1) };
    assert_eq!(status, TensionStatus::BufferTooSmall);
    assert!(status_buf.iter().all(|&v| v == 9.0));
}

#[test]
fn a_misaligned_buffer_is_refused() {
    let face = Face::default_head(TEST_RESOLUTION);
    let n = face.vertex_count();
    let mut bytes = vec![0u8; 12 * n + 8];
    let base = bytes.as_mut_ptr();
    let misaligned = base.wrapping_add(if (base as usize).is_multiple_of(4) { 1 } else { 0 });
    // SAFETY: the buffer is large enough; its alignment is what is tested.
    let status = unsafe { tension_face_positions(face.0, misaligned.cast(), 3 * n) };
    assert_eq!(status, TensionStatus::InvalidArgument);
    assert!(last_error().contains("not aligned to 4 bytes"), "{}", last_error());
}

#[test]
fn bad_notation_gives_notation_with_the_position_and_nothing_moves() {
    let face = Face::default_head(TEST_RESOLUTION);
    let before = face.positions();
    assert_eq!(face.pose("6+12X"), TensionStatus::Notation);
    let message = last_error();
    assert!(message.starts_with("tension_face_pose: FACS: "), "{message}");
    assert!(message.contains("`12X` at byte 2"), "{message}");
    assert_eq!(face.positions(), before, "the face did not move");
    let notation = c("6+12X");
    // SAFETY: a live face, a NUL-terminated string.
    let status = unsafe { tension_face_begin_pose(face.0, notation.as_ptr()) };
    assert_eq!(status, TensionStatus::Notation);
    // SAFETY: a live face; a null step is allowed.
    let status = unsafe { tension_face_step(face.0, std::ptr::null_mut()) };
    assert_eq!(status, TensionStatus::NoMotion, "a refused begin starts nothing");
}

#[test]
fn a_string_that_is_not_utf8_is_refused_with_the_offset() {
    let face = Face::default_head(TEST_RESOLUTION);
    let bad = b"12\xff\0";
    // SAFETY: a NUL-terminated byte string.
    let status = unsafe { tension_face_pose(face.0, bad.as_ptr().cast(), std::ptr::null_mut()) };
    assert_eq!(status, TensionStatus::InvalidUtf8);
    assert!(
        last_error().contains("`notation` is not UTF-8 (invalid byte at offset 2)"),
        "{}",
        last_error()
    );
}

#[test]
fn the_last_error_is_per_call_and_copies_into_a_buffer_of_the_right_size() {
    let face = Face::default_head(TEST_RESOLUTION);
    assert_eq!(face.pose("12X"), TensionStatus::Notation);
    let message = last_error();
    let len = tension_last_error_length();
    assert_eq!(len, message.len());
    let mut buf = vec![b'#' as std::ffi::c_char; len + 1];
    // SAFETY: the call is told one byte fewer than the message needs.
    let status = unsafe { tension_last_error_message(buf.as_mut_ptr(), len) };
    assert_eq!(status, TensionStatus::BufferTooSmall);
    assert!(buf.iter().all(|&b| b == b'#' as std::ffi::c_char), "nothing written");
    assert_eq!(last_error(), message, "the getters leave the last error alone");
    // SAFETY: room for the message and its NUL.
    ok(unsafe { tension_last_error_message(buf.as_mut_ptr(), buf.len()) });
    // SAFETY: NUL-terminated by the call.
    assert_eq!(unsafe { CStr::from_ptr(buf.as_ptr()) }.to_str().unwrap(), message);
    // A call that succeeds clears it.
    ok(face.pose("12"));
    assert_eq!(last_error(), "");
    assert_eq!(tension_last_error_length(), 0);
    // The message is per thread.
    assert_eq!(face.pose("12X"), TensionStatus::Notation);
    std::thread::spawn(|| assert_eq!(last_error(), "")).join().unwrap();
    assert!(!last_error().is_empty());
}

#[test]
fn status_names_and_the_abi_version_match_the_header() {
    assert_eq!(tension_abi_version(), TENSION_ABI_VERSION);
    let name = |s: i32| {
        // SAFETY: static NUL-terminated strings.
        unsafe { CStr::from_ptr(tension_status_name(s)) }
            .to_str()
            .unwrap()
            .to_string()
    };
    assert_eq!(name(TensionStatus::Ok as i32), "OK");
    assert_eq!(name(TensionStatus::BufferTooSmall as i32), "BUFFER_TOO_SMALL");
    assert_eq!(name(TensionStatus::Panic as i32), "PANIC");
    assert_eq!(name(-1), "UNKNOWN");
    assert_eq!(name(99), "UNKNOWN");
    let header = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../include/tension.h")).unwrap();
    for code in 0..=TensionStatus::Panic as i32 {
        assert!(
            header.contains(&format!("TENSION_STATUS_{} = {code},", name(code))),
            "code {code}"
        );
    }
    // SAFETY: a static NUL-terminated string.
    let version = unsafe { CStr::from_ptr(tension_version()) }.to_str().unwrap();
    assert_eq!(version, env!("CARGO_PKG_VERSION"));
}

#[test]
fn stepping_a_pose_solves_each_increment_and_ends_where_the_one_shot_pose_does() {
    let one_shot = Face::default_head(TEST_RESOLUTION);
    ok(one_shot.pose("6+12E"));
    let stepped = Face::default_head(TEST_RESOLUTION);
    let notation = c("6+12E");
    // SAFETY: a live face, a NUL-terminated string.
    ok(unsafe { tension_face_begin_pose(stepped.0, notation.as_ptr()) });
    let neutral = stepped.landmarks();
    let zyg = channel("zygomaticus_major_left");
    let mut rise = Vec::new();
    let mut status = Vec::new();
    loop {
        let mut step = std::mem::MaybeUninit::<TensionStep>::uninit();
        // SAFETY: a live face, a writable step.
        ok(unsafe { tension_face_step(stepped.0, step.as_mut_ptr()) });
        // SAFETY: written by the call that succeeded.
        let step = unsafe { step.assume_init() };
        assert_eq!(step.frame as usize, rise.len());
        assert_eq!(step.frames, 4);
        assert!(step.sweeps > 0 && step.converged, "{step:?}");
        rise.push(corner_rise(&neutral, &stepped.landmarks())[1]);
        status.push(stepped.muscle_status()[zyg]);
        if step.finished {
            break;
        }
    }
    assert_eq!(rise.len(), 4);
    assert!(
        rise.windows(2).all(|w| w[1] > w[0]),
        "the corner rises with each increment: {rise:?}"
    );
    assert!(status.windows(2).all(|w| w[1] > w[0]) && status[3] == 1.0, "{status:?}");
    assert_eq!(
        stepped.positions(),
        one_shot.positions(),
        "the same increments as tension_face_pose"
    );
    // SAFETY: a live face; a null step is allowed.
    let status = unsafe { tension_face_step(stepped.0, std::ptr::null_mut()) };
    assert_eq!(status, TensionStatus::NoMotion);
    assert!(last_error().contains("no motion in progress"), "{}", last_error());
}

#[test]
fn the_increment_count_is_the_hosts_and_zero_is_refused() {
    let face = Face::default_head(TEST_RESOLUTION);
    // SAFETY: a live face.
    let status = unsafe { tension_face_set_increments(face.0, 0) };
    assert_eq!(status, TensionStatus::InvalidArgument);
    // SAFETY: a live face.
    ok(unsafe { tension_face_set_increments(face.0, 2) });
    let notation = c("12");
    // SAFETY: a live face, a NUL-terminated string.
    ok(unsafe { tension_face_begin_pose(face.0, notation.as_ptr()) });
    let steps = face.step_to_end();
    assert_eq!(steps.len(), 2);
    assert_eq!(
        (steps[0].time_s, steps[1].time_s),
        (0.5, 1.0),
        "the fraction of the way"
    );
}

#[test]
fn playing_a_timeline_steps_each_frame_as_face_play_does() {
    let path = c(assets().join("facs/smile_then_cheek.timeline.json").to_str().unwrap());
    let mut timeline = std::ptr::null_mut();
    // SAFETY: a NUL-terminated path, a writable handle pointer.
    ok(unsafe { tension_timeline_load(path.as_ptr(), TENSION_PRESENCE_GATES, &mut timeline) });
    let fps = 12.0;
    let mut frames = 0u64;
    // SAFETY: a live timeline, a writable count.
    ok(unsafe { tension_timeline_frame_count(timeline, fps, &mut frames) });
    let mut duration = 0.0;
    // SAFETY: a live timeline, a writable duration.
    ok(unsafe { tension_timeline_duration(timeline, &mut duration) });
    assert_eq!(duration, 3.2);
    assert_eq!(frames, 39, "0, 1/12, ... 38/12 s");

    let face = Face::default_head(TEST_RESOLUTION);
    let neutral = face.landmarks();
    // SAFETY: a live face and timeline.
    ok(unsafe { tension_face_play(face.0, timeline, fps) });
    // The face holds its own reference: the host may free the timeline mid-play.
    // SAFETY: a live timeline, not used again.
    unsafe { tension_timeline_free(timeline) };
    let mut highest = f32::MIN;
    let mut steps = Vec::new();
    loop {
        let mut step = std::mem::MaybeUninit::<TensionStep>::uninit();
        // SAFETY: a live face, a writable step.
        ok(unsafe { tension_face_step(face.0, step.as_mut_ptr()) });
        // SAFETY: written by the call that succeeded.
        let step = unsafe { step.assume_init() };
        highest = highest.max(corner_rise(&neutral, &face.landmarks())[1]);
        steps.push(step);
        if step.finished {
            break;
        }
    }
    assert_eq!(steps.len() as u64, frames);
    for (k, s) in steps.iter().enumerate() {
        assert_eq!((s.frame, s.frames), (k as u64, frames));
        assert_eq!(s.time_s, k as f64 / fps);
    }
    assert!(highest > 0.2, "the smile raised the corner {highest} cm mid-timeline");

    // The same frames as the library's own player, to the bit.
    let head = face::generate_head(&face::HeadParams::default(), TEST_RESOLUTION).unwrap();
    let layout = face::MuscleLayout::default_layout().unwrap();
    let mut rust = face::Face::new(
        face::RigInput::generated(&head),
        &layout,
        &face::RigConfig::default(),
        face::Face::default_solver_config(),
    )
    .unwrap();
    let tl = facs::load_timeline(
        &assets().join("facs/smile_then_cheek.timeline.json"),
        &Default::default(),
    )
    .unwrap();
    assert_eq!(rust.play(&tl, fps, |_, _| {}).unwrap() as u64, frames);
    let expected: Vec<[f32; 3]> = rust.skin_positions().iter().map(|p| p.to_array()).collect();
    assert_eq!(face.positions(), expected);
}

#[test]
fn an_openface_csv_plays_frame_by_frame_and_its_smile_raises_the_corners() {
    let mut csv = String::from("frame, face_id, timestamp, confidence, success, AU06_r, AU12_r, AU06_c, AU12_c\n");
    for k in 0..=10 {
        let t = k as f32 * 0.1;
        let au12 = 4.5 * k as f32 / 10.0;
        csv.push_str(&format!(
            "{}, 0, {t:.1}, 0.98, 1, {:.2}, {au12:.2}, 1, 1\n",
            k + 1,
            au12 * 0.5
        ));
    }
    let text = c(&csv);
    let mut timeline = std::ptr::null_mut();
    // SAFETY: a NUL-terminated string, a writable handle pointer.
    ok(unsafe { tension_timeline_from_openface_csv(text.as_ptr(), TENSION_PRESENCE_GATES, &mut timeline) });
    let face = Face::default_head(TEST_RESOLUTION);
    let neutral = face.landmarks();
    // SAFETY: a live face and timeline.
    ok(unsafe { tension_face_play(face.0, timeline, 10.0) });
    let steps = face.step_to_end();
    assert_eq!(steps.len(), 11);
    let [right, left] = corner_rise(&neutral, &face.landmarks());
    assert!(right > 0.2 && left > 0.2, "corners rose {right} and {left} cm");
    // SAFETY: a live timeline, not used again.
    unsafe { tension_timeline_free(timeline) };

    // OpenFace 2.2's full column layout, from a file.
    let path = c(assets().join("facs/openface_layout_example.csv").to_str().unwrap());
    let mut timeline = std::ptr::null_mut();
    // SAFETY: a NUL-terminated path, a writable handle pointer.
    ok(unsafe { tension_timeline_load(path.as_ptr(), TENSION_PRESENCE_IGNORE, &mut timeline) });
    let mut frames = 0u64;
    // SAFETY: a live timeline, a writable count.
    ok(unsafe { tension_timeline_frame_count(timeline, 30.0, &mut frames) });
    assert!(frames > 1);
    // SAFETY: a live timeline, not used again.
    unsafe { tension_timeline_free(timeline) };
}

#[test]
fn timeline_errors_name_the_line_and_the_rate() {
    let csv = c("frame, face_id, timestamp, confidence, success, AU12_r\n1, 0, 0.0, 0.9, 1, lots\n");
    let mut timeline = std::ptr::null_mut();
    // SAFETY: a NUL-terminated string, a writable handle pointer.
    let status = unsafe { tension_timeline_from_openface_csv(csv.as_ptr(), TENSION_PRESENCE_GATES, &mut timeline) };
    assert_eq!(status, TensionStatus::Format);
    assert!(timeline.is_null());
    assert!(
        last_error().contains("line 2, column `AU12_r`: cannot read `lots`"),
        "{}",
        last_error()
    );
    let json = c(r#"{"version": 1, "events": [{"au": 12, "peak": "C", "onset": 0.0}]}"#);
    // SAFETY: as above.
    let status = unsafe { tension_timeline_from_json(json.as_ptr(), &mut timeline) };
    assert_eq!(status, TensionStatus::Format);
    assert!(last_error().contains("events"), "{}", last_error());
    let json = c(r#"{"version": 1, "events": []}"#);
    // SAFETY: as above.
    ok(unsafe { tension_timeline_from_json(json.as_ptr(), &mut timeline) });
    let face = Face::default_head(TEST_RESOLUTION);
    // SAFETY: a live face and timeline.
    let status = unsafe { tension_face_play(face.0, timeline, f64::NAN) };
    assert_eq!(status, TensionStatus::InvalidArgument);
    assert!(
        last_error().contains("NaN frames per second is not a frame rate"),
        "{}",
        last_error()
    );
    // An empty timeline is one frame at 0 s: the neutral face.
    // SAFETY: a live face and timeline.
    ok(unsafe { tension_face_play(face.0, timeline, 24.0) });
    assert_eq!(face.step_to_end().len(), 1);
    // SAFETY: a live timeline, not used again.
    unsafe { tension_timeline_free(timeline) };
    let missing = c("/nonexistent/smile.timeline.json");
    // SAFETY: a NUL-terminated path, a writable handle pointer.
    let status = unsafe { tension_timeline_load(missing.as_ptr(), TENSION_PRESENCE_GATES, &mut timeline) };
    assert_eq!(status, TensionStatus::Io);
    assert!(
        last_error().contains("/nonexistent/smile.timeline.json: cannot read"),
        "{}",
        last_error()
    );
    // SAFETY: as above, with a presence that is no rule.
    let status = unsafe { tension_timeline_load(missing.as_ptr(), 2, &mut timeline) };
    assert_eq!(status, TensionStatus::InvalidArgument);
}

#[test]
fn setting_muscle_activations_moves_that_side_and_reads_back() {
    let face = Face::default_head(TEST_RESOLUTION);
    let neutral = face.landmarks();
    let mut values = vec![0.0f32; tension_muscle_channel_count()];
    values[channel("zygomaticus_major_left")] = 1.0;
    // SAFETY: a live face, one float per channel.
    ok(unsafe { tension_face_set_muscle_activations(face.0, values.as_ptr(), values.len()) });
    assert_eq!(face.muscle_status(), values, "the status reads back in channel order");
    let [right, left] = corner_rise(&neutral, &face.landmarks());
    assert!(left > 0.2, "the subject's left corner (54) rose {left} cm");
    assert!(left > 2.0 * right.abs(), "the right corner stayed: {right} cm");

    // Out of range: refused, naming the channel, and nothing moves.
    let before = face.positions();
    values[channel("procerus")] = 1.5;
    // SAFETY: as above.
    let status = unsafe { tension_face_set_muscle_activations(face.0, values.as_ptr(), values.len()) };
    assert_eq!(status, TensionStatus::InvalidArgument);
    assert!(
        last_error().contains("(procerus) is 1.5, outside [0, 1]"),
        "{}",
        last_error()
    );
    // SAFETY: as above, told one value fewer.
    let status = unsafe { tension_face_set_muscle_activations(face.0, values.as_ptr(), values.len() - 1) };
    assert_eq!(status, TensionStatus::InvalidArgument);
    assert_eq!(face.positions(), before);

    // Stepped, back to relaxed.
    let relaxed = vec![0.0f32; values.len()];
    // SAFETY: a live face, one float per channel.
    ok(unsafe { tension_face_begin_muscle_activations(face.0, relaxed.as_ptr(), relaxed.len()) });
    assert_eq!(face.step_to_end().len(), 4);
    assert!(face.muscle_status().iter().all(|&v| v == 0.0));
    // Back within the solver's stopping accuracy: each increment stops when the largest move is
    // under 1e-4 of the mean arc, which on the default head leaves the relaxed corner about 0.01 cm
    // short of rest (0.04 cm at 1e-3, 0.001 cm at 1e-5: the net itself keeps no memory of the smile).
    let back = corner_rise(&neutral, &face.landmarks());
    assert!(
        back[1].abs() < 0.02,
        "relaxed, the corner is back within {} cm",
        back[1]
    );
}

#[test]
fn rigid_status_reads_the_jaw_and_relax_returns_to_neutral() {
    let face = Face::default_head(TEST_RESOLUTION);
    let neutral = face.landmarks();
    ok(face.pose("26E"));
    let names: Vec<String> = (0..tension_rigid_field_count())
        .map(|i| {
            // SAFETY: static NUL-terminated names for every index below the count.
            unsafe { CStr::from_ptr(tension_rigid_field_name(i)) }
                .to_str()
                .unwrap()
                .to_string()
        })
        .collect();
    assert!(tension_rigid_field_name(names.len()).is_null());
    assert!(tension_muscle_channel_name(tension_muscle_channel_count()).is_null());
    let mut rigid = vec![0.0f32; names.len()];
    // SAFETY: one float per field.
    ok(unsafe { tension_face_rigid_status(face.0, rigid.as_mut_ptr(), rigid.len()) });
    let jaw = names.iter().position(|n| n == "jaw_open").unwrap();
    assert_eq!(rigid[jaw], 0.5, "AU 26 at E drops the jaw half its gape");
    let chin_drop = neutral[8][1] - face.landmarks()[8][1];
    assert!(chin_drop > 0.3, "the chin (iBUG 8) dropped {chin_drop} cm");
    // SAFETY: a live face.
    ok(unsafe { tension_face_relax(face.0) });
    // SAFETY: as above.
    ok(unsafe { tension_face_rigid_status(face.0, rigid.as_mut_ptr(), rigid.len()) });
    assert!(rigid.iter().all(|&v| v == 0.0));
    let back = (neutral[8][1] - face.landmarks()[8][1]).abs();
    assert!(back < 0.02, "the chin is back within {back} cm");
}

#[test]
fn a_head_from_obj_and_landmarks_json_rigs_and_smiles_in_its_own_vertex_order() {
    let head = face::generate_head(&face::HeadParams::default(), TEST_RESOLUTION).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let obj = dir.path().join("head.obj");
    face::save_obj(&head.mesh, &obj).unwrap();
    let json = dir.path().join("head.landmarks.json");
    let ids: Vec<String> = head.landmarks.0.iter().map(|i| i.to_string()).collect();
    std::fs::write(&json, format!("{{\"landmarks68\": [{}]}}", ids.join(", "))).unwrap();

    let (obj_c, json_c) = (c(obj.to_str().unwrap()), c(json.to_str().unwrap()));
    let mut raw_head = std::ptr::null_mut();
    // SAFETY: NUL-terminated paths, a writable handle pointer.
    ok(unsafe { tension_head_load(obj_c.as_ptr(), json_c.as_ptr(), &mut raw_head) });
    let mut n = 0;
    // SAFETY: a live head, a writable count.
    ok(unsafe { tension_head_vertex_count(raw_head, &mut n) });
    assert_eq!(n, head.mesh.positions.len());
    let mut layout = std::ptr::null_mut();
    // SAFETY: a writable handle pointer.
    ok(unsafe { tension_layout_default(&mut layout) });
    let mut raw_face = std::ptr::null_mut();
    // SAFETY: a live head and layout, a writable handle pointer.
    ok(unsafe { tension_face_new(raw_head, layout, &mut raw_face) });
    // The face needs neither afterwards.
    // SAFETY: live handles, not used again.
    unsafe {
        tension_head_free(raw_head);
        tension_layout_free(layout);
    }
    let face = Face(raw_face);
    let neutral = face.positions();
    for (p, q) in neutral.iter().zip(&head.mesh.positions) {
        let d = (p[0] - q.x).abs().max((p[1] - q.y).abs()).max((p[2] - q.z).abs());
        assert!(d < 0.05, "vertex order and place are the file's: {p:?} vs {q:?}");
    }
    let before = face.landmarks();
    ok(face.pose("6+12E"));
    let [right, left] = corner_rise(&before, &face.landmarks());
    assert!(right > 0.1 && left > 0.1, "corners rose {right} and {left} cm");

    // Without landmarks an OBJ cannot be rigged: refused at load, naming the file.
    // SAFETY: a NUL-terminated path, null landmarks, a writable handle pointer.
    let status = unsafe { tension_head_load(obj_c.as_ptr(), std::ptr::null(), &mut raw_head) };
    assert_eq!(status, TensionStatus::Landmarks);
    assert!(raw_head.is_null());
    assert!(last_error().contains("head.obj: no landmarks"), "{}", last_error());
}

#[test]
fn file_errors_carry_the_file_and_the_place() {
    let dir = tempfile::tempdir().unwrap();
    let mut head = std::ptr::null_mut();
    let missing = c(dir.path().join("missing.obj").to_str().unwrap());
    // SAFETY: a NUL-terminated path, null landmarks, a writable handle pointer.
    let status = unsafe { tension_head_load(missing.as_ptr(), std::ptr::null(), &mut head) };
    assert_eq!(status, TensionStatus::Io);
    assert!(last_error().contains("missing.obj: cannot read:"), "{}", last_error());

    let bad = dir.path().join("bad.obj");
    std::fs::write(&bad, "v 0 0 0\nv 1 0 0\nv 0 1 zero\nf 1 2 3\n").unwrap();
    let bad_c = c(bad.to_str().unwrap());
    // SAFETY: as above.
    let status = unsafe { tension_head_load(bad_c.as_ptr(), std::ptr::null(), &mut head) };
    assert_eq!(status, TensionStatus::Format);
    assert!(last_error().contains("bad.obj: line 3"), "{}", last_error());

    let json = c(r#"{"muscles": [}"#);
    let mut layout = std::ptr::null_mut();
    // SAFETY: a NUL-terminated string, a writable handle pointer.
    let status = unsafe { tension_layout_from_json(json.as_ptr(), &mut layout) };
    assert_eq!(status, TensionStatus::Format);
    assert!(last_error().contains("<string>: line 1, column"), "{}", last_error());
    let text = c(&std::fs::read_to_string(assets().join("face/muscles.json")).unwrap());
    // SAFETY: as above.
    ok(unsafe { tension_layout_from_json(text.as_ptr(), &mut layout) });
    // SAFETY: a live layout, not used again.
    unsafe { tension_layout_free(layout) };

    // SAFETY: a writable handle pointer.
    let status = unsafe { tension_head_generate(10, &mut head) };
    assert_eq!(status, TensionStatus::Head);
    assert!(
        last_error().contains("resolution 10 skin vertices is outside 1000..=2000000"),
        "{}",
        last_error()
    );
}
