//! The rigged face: posing by notation, stepping increments and timeline frames, setting muscle
//! activations, and copying skin, indices, landmarks and status into caller buffers.

use std::ffi::{CString, c_char};
use std::sync::{Arc, Mutex, MutexGuard, OnceLock};

use face::rig::{MuscleLayout, RigConfig, StatusSteps};
use face::{Face, Landmarks68};
use facs::{Channel, MuscleStatus, RigidStatus, Side, Timeline};
use glam::Vec3;
use tension_core::Increment;

use crate::error::{Error, TensionStatus, guard, guard_void};
use crate::head::{TensionHead, TensionLayout};
use crate::ptr;
use crate::timeline::{TensionTimeline, check_fps};

/// Number of iBUG-68 landmarks.
pub const TENSION_LANDMARK_COUNT: usize = 68;
const _: () = assert!(TENSION_LANDMARK_COUNT == Landmarks68::COUNT);

/// A rigged face. Opaque; made by `tension_face_new` or `tension_face_new_default`, freed by
/// `tension_face_free`.
///
/// Each face guards its state with a mutex: any call may be made on one face from several
/// threads at once, and the calls run one after another (a reader never sees a half-solved
/// frame). Distinct faces share nothing and run in parallel. A face may be made on one thread and
/// used or freed on another.
pub struct TensionFace {
    state: Mutex<FaceState>,
}

struct FaceState {
    face: Face,
    motion: Option<Motion>,
    positions: Vec<Vec3>,
    normals: Vec<Vec3>,
}

/// What `tension_face_step` advances.
enum Motion {
    /// A change of status in the face's increments (a pose or muscle activations).
    Steps(Box<StatusSteps>),
    /// A timeline, one increment per frame.
    Play {
        timeline: Arc<Timeline>,
        times: Box<dyn Iterator<Item = f64> + Send>,
        next: u64,
        frames: u64,
    },
}

/// What one `tension_face_step` did.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TensionStep {
    /// The 0-based index of the frame just solved: the increment of a pose (0 to `frames` - 1),
    /// or the frame of a timeline.
    pub frame: u64,
    /// Frames in the whole motion: the pose's increments, or the timeline's frames at its rate.
    pub frames: u64,
    /// The timeline time of the frame, seconds (for a pose: the fraction of the way, (frame+1)/frames).
    pub time_s: f64,
    /// Solver sweeps this frame took.
    pub sweeps: u32,
    /// Largest move of the last sweep, cm.
    pub largest_move_cm: f32,
    /// Whether the solver converged (false: it stopped at its sweep cap).
    pub converged: bool,
    /// Whether this was the motion's last frame (the motion is over; the next step returns
    /// `TENSION_STATUS_NO_MOTION`).
    pub finished: bool,
}

// The handles cross threads: the face (solver, tables, status) must be Send for the mutex to be
// Sync, and heads, layouts and timelines are shared read-only.
const _: () = {
    const fn send<T: Send>() {}
    const fn send_sync<T: Send + Sync>() {}
    send::<Face>();
    send_sync::<TensionFace>();
    send_sync::<TensionHead>();
    send_sync::<TensionLayout>();
    send_sync::<TensionTimeline>();
};

impl TensionFace {
    fn new(face: Face) -> TensionFace {
        let n = face.vertex_count();
        TensionFace {
            state: Mutex::new(FaceState {
                face,
                motion: None,
                positions: vec![Vec3::ZERO; n],
                normals: vec![Vec3::ZERO; n],
            }),
        }
    }

    fn lock(&self) -> Result<MutexGuard<'_, FaceState>, Error> {
        self.state.lock().map_err(|_| {
            Error::new(
                TensionStatus::Panic,
                "an earlier call panicked while using this face: its state is unknown, free it",
            )
        })
    }
}

/// Runs `f` on the locked state of the face behind `face`.
///
/// # Safety
///
/// `face` is null or a live face.
unsafe fn with_face<R>(
    face: *const TensionFace,
    f: impl FnOnce(&mut FaceState) -> Result<R, Error>,
) -> Result<R, Error> {
    // SAFETY: null or a live face, as the caller guarantees.
    let face = unsafe { ptr::handle(face, "face") }?;
    let mut state = face.lock()?;
    f(&mut state)
}

fn rig(head: &TensionHead, layout: &MuscleLayout) -> Result<Face, Error> {
    Ok(Face::new(
        head.rig_input(),
        layout,
        &RigConfig::default(),
        Face::default_solver_config(),
    )?)
}

/// Rigs `head` with `layout` (null: the default layout), the default rig settings and the CPU
/// solver, and relaxes it to its neutral rest. Neither `head` nor `layout` is needed afterwards.
///
/// Returns `TENSION_STATUS_LANDMARKS` when the landmarks do not describe a face on the mesh and
/// `TENSION_STATUS_RIG` when the mesh cannot be rigged (the message says why).
///
/// # Safety
///
/// `head` is a live head or null; `layout` is a live layout or null; `out` is valid for writing
/// one pointer and receives the new face (null on failure).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn tension_face_new(
    head: *const TensionHead,
    layout: *const TensionLayout,
    out: *mut *mut TensionFace,
) -> TensionStatus {
    guard("tension_face_new", || {
        // SAFETY: `out` is writable, as the caller guarantees.
        unsafe { ptr::clear_out(out, "out") }?;
        // SAFETY: null or live, as the caller guarantees.
        let head = unsafe { ptr::handle(head, "head") }?;
        // SAFETY: null or live, as the caller guarantees.
        let face = match unsafe { layout.as_ref() } {
            Some(layout) => rig(head, &layout.inner)?,
            None => rig(head, &MuscleLayout::default_layout()?)?,
        };
        // SAFETY: checked at the start.
        unsafe { ptr::give(out, TensionFace::new(face)) };
        Ok(())
    })
}

/// The default head at `resolution` skin vertices (`TENSION_DEFAULT_RESOLUTION` is the usual),
/// rigged with the default layout: `tension_head_generate` and `tension_face_new` in one call.
///
/// # Safety
///
/// `out` is valid for writing one pointer; it receives the new face (null on failure).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn tension_face_new_default(resolution: usize, out: *mut *mut TensionFace) -> TensionStatus {
    guard("tension_face_new_default", || {
        // SAFETY: `out` is writable, as the caller guarantees.
        unsafe { ptr::clear_out(out, "out") }?;
        let head = TensionHead::generated(crate::head::generate(resolution)?);
        let face = rig(&head, &MuscleLayout::default_layout()?)?;
        // SAFETY: checked at the start.
        unsafe { ptr::give(out, TensionFace::new(face)) };
        Ok(())
    })
}

/// Frees a face (null is ignored).
///
/// # Safety
///
/// `face` is null or a live face not used again afterwards, and no other thread is using it
/// (or will: the mutex guards calls, not the handle's lifetime).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn tension_face_free(face: *mut TensionFace) {
    guard_void("tension_face_free", || {
        // SAFETY: null or a live face used by no one else, as the caller guarantees.
        unsafe { ptr::free(face) }
    });
}

/// Writes the number of skin vertices (the mesh's) to `out`. Positions and normals take 3 floats
/// per vertex.
///
/// # Safety
///
/// `face` is a live face or null; `out` is valid for writing one `size_t`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn tension_face_vertex_count(face: *const TensionFace, out: *mut usize) -> TensionStatus {
    guard("tension_face_vertex_count", || {
        // SAFETY: null or live, as the caller guarantees.
        let n = unsafe { with_face(face, |s| Ok(s.face.vertex_count())) }?;
        // SAFETY: writable, as the caller guarantees.
        unsafe { ptr::write_out(out, n, "out") }
    })
}

/// Writes the number of triangles to `out`. The index buffer takes 3 indices per triangle.
///
/// # Safety
///
/// `face` is a live face or null; `out` is valid for writing one `size_t`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn tension_face_triangle_count(face: *const TensionFace, out: *mut usize) -> TensionStatus {
    guard("tension_face_triangle_count", || {
        // SAFETY: null or live, as the caller guarantees.
        let n = unsafe { with_face(face, |s| Ok(s.face.triangles().len())) }?;
        // SAFETY: writable, as the caller guarantees.
        unsafe { ptr::write_out(out, n, "out") }
    })
}

/// Copies the index buffer (3 vertex indices per triangle, counter-clockwise seen from outside)
/// into `out`, which holds `len` indices: at least 3 x `tension_face_triangle_count`, else
/// `TENSION_STATUS_BUFFER_TOO_SMALL` and nothing is written.
///
/// # Safety
///
/// `face` is a live face or null; `out` is null or valid for writing `len` `uint32_t`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn tension_face_indices(face: *const TensionFace, out: *mut u32, len: usize) -> TensionStatus {
    guard("tension_face_indices", || {
        // SAFETY: null or live, as the caller guarantees.
        unsafe {
            with_face(face, |s| {
                let triangles = s.face.triangles();
                // SAFETY: `out` is writable for `len` indices, as the caller guarantees.
                let dst = ptr::out_slice(out, len, triangles.len() * 3, "out")?;
                for (d, t) in dst.chunks_exact_mut(3).zip(triangles) {
                    d.copy_from_slice(t);
                }
                Ok(())
            })
        }
    })
}

fn copy_vec3(dst: &mut [f32], src: &[Vec3]) {
    for (d, p) in dst.chunks_exact_mut(3).zip(src) {
        d.copy_from_slice(&p.to_array());
    }
}

/// Copies the skin positions now (cm, x y z per vertex, mesh vertex order; +y up, the face
/// looking along +z) into `out`, which holds `len` floats: at least 3 x `tension_face_vertex_count`,
/// else `TENSION_STATUS_BUFFER_TOO_SMALL` and nothing is written.
///
/// # Safety
///
/// `face` is a live face or null; `out` is null or valid for writing `len` floats.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn tension_face_positions(face: *const TensionFace, out: *mut f32, len: usize) -> TensionStatus {
    guard("tension_face_positions", || {
        // SAFETY: null or live, as the caller guarantees.
        unsafe {
            with_face(face, |s| {
                // SAFETY: `out` is writable for `len` floats, as the caller guarantees.
                let dst = ptr::out_slice(out, len, s.positions.len() * 3, "out")?;
                s.face.write_skin_positions(&mut s.positions);
                copy_vec3(dst, &s.positions);
                Ok(())
            })
        }
    })
}

/// Copies area-weighted unit skin normals of the positions now (x y z per vertex, mesh vertex
/// order) into `out`, which holds `len` floats: at least 3 x `tension_face_vertex_count`, else
/// `TENSION_STATUS_BUFFER_TOO_SMALL` and nothing is written.
///
/// # Safety
///
/// `face` is a live face or null; `out` is null or valid for writing `len` floats.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn tension_face_normals(face: *const TensionFace, out: *mut f32, len: usize) -> TensionStatus {
    guard("tension_face_normals", || {
        // SAFETY: null or live, as the caller guarantees.
        unsafe {
            with_face(face, |s| {
                // SAFETY: `out` is writable for `len` floats, as the caller guarantees.
                let dst = ptr::out_slice(out, len, s.normals.len() * 3, "out")?;
                let FaceState {
                    face,
                    positions,
                    normals,
                    ..
                } = s;
                face.write_skin_positions(positions);
                face.write_skin_normals(positions, normals);
                copy_vec3(dst, normals);
                Ok(())
            })
        }
    })
}

/// Copies the vertex index of each of the 68 iBUG landmarks into `out`, which holds `len`
/// indices (at least `TENSION_LANDMARK_COUNT`).
///
/// # Safety
///
/// `face` is a live face or null; `out` is null or valid for writing `len` `uint32_t`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn tension_face_landmark_vertices(
    face: *const TensionFace,
    out: *mut u32,
    len: usize,
) -> TensionStatus {
    guard("tension_face_landmark_vertices", || {
        // SAFETY: null or live, as the caller guarantees.
        unsafe {
            with_face(face, |s| {
                // SAFETY: `out` is writable for `len` indices, as the caller guarantees.
                let dst = ptr::out_slice(out, len, TENSION_LANDMARK_COUNT, "out")?;
                dst.copy_from_slice(&s.face.landmarks().0);
                Ok(())
            })
        }
    })
}

/// Copies the positions now of the 68 iBUG landmarks (cm, x y z each; 48 and 54 are the mouth
/// corners) into `out`, which holds `len` floats (at least 3 x `TENSION_LANDMARK_COUNT`).
///
/// # Safety
///
/// `face` is a live face or null; `out` is null or valid for writing `len` floats.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn tension_face_landmark_positions(
    face: *const TensionFace,
    out: *mut f32,
    len: usize,
) -> TensionStatus {
    guard("tension_face_landmark_positions", || {
        // SAFETY: null or live, as the caller guarantees.
        unsafe {
            with_face(face, |s| {
                // SAFETY: `out` is writable for `len` floats, as the caller guarantees.
                let dst = ptr::out_slice(out, len, TENSION_LANDMARK_COUNT * 3, "out")?;
                copy_vec3(dst, &s.face.landmark_positions());
                Ok(())
            })
        }
    })
}

/// Sets how many increments a change (a pose, muscle activations, relaxing) is applied in
/// (Platt & Badler's n; default 4). A timeline frame is always one increment. A stepped change
/// already under way keeps its count.
///
/// Returns `TENSION_STATUS_INVALID_ARGUMENT` for 0.
///
/// # Safety
///
/// `face` is a live face or null.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn tension_face_set_increments(face: *mut TensionFace, increments: u32) -> TensionStatus {
    guard("tension_face_set_increments", || {
        if increments == 0 {
            return Err(Error::invalid("0 increments: a change takes at least 1"));
        }
        // SAFETY: null or live, as the caller guarantees.
        unsafe {
            with_face(face, |s| {
                s.face.set_increments(increments);
                Ok(())
            })
        }
    })
}

/// Notation parsed as `Face::pose` parses it (its errors read `FACS: ...`).
fn parse_notation(notation: &str) -> Result<facs::AuSet, Error> {
    facs::AuSet::parse(notation).map_err(|e| face::RigError::Facs(e).into())
}

/// Reads the muscle status a caller gives: one activation in [0, 1] per channel, in channel order.
fn muscle_status(values: &[f32]) -> Result<MuscleStatus, Error> {
    let count = channel_count();
    if values.len() != count {
        return Err(Error::invalid(format!(
            "{} activations given, the muscle status has {count} channels (tension_muscle_channel_count)",
            values.len()
        )));
    }
    let mut status = MuscleStatus::new();
    for (i, (channel, &v)) in Channel::all().zip(values).enumerate() {
        if !(0.0..=1.0).contains(&v) {
            return Err(Error::invalid(format!(
                "activation {i} ({}) is {v}, outside [0, 1]",
                channel.name()
            )));
        }
        status.set(channel.muscle, channel.side.unwrap_or(Side::Left), v);
    }
    Ok(status)
}

/// Poses the face to an AU set in FACS notation (`6+12E`, `R1+2B+4C`) or an emotion name
/// (`happiness`), from where it is now, in the face's increments, solving each. Any motion in
/// progress is dropped first. Writes the number of increments solved to `increments` unless it
/// is null.
///
/// Returns `TENSION_STATUS_NOTATION` for notation that does not parse (the message quotes the
/// token and its byte offset) and `TENSION_STATUS_SOLVER` if the solver fails.
///
/// # Safety
///
/// `face` is a live face or null; `notation` is a NUL-terminated UTF-8 string or null;
/// `increments` is null or valid for writing one `uint32_t`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn tension_face_pose(
    face: *mut TensionFace,
    notation: *const c_char,
    increments: *mut u32,
) -> TensionStatus {
    guard("tension_face_pose", || {
        let write_count = ptr::check_out_opt(increments, "increments")?;
        // SAFETY: a NUL-terminated string or null, as the caller guarantees.
        let notation = unsafe { ptr::read_str(notation, "notation") }?;
        let aus = parse_notation(notation)?;
        // SAFETY: null or live, as the caller guarantees.
        let done = unsafe {
            with_face(face, |s| {
                s.motion = None;
                let (m, r) = s.face.status_for(&aus);
                Ok(s.face.apply_status(&m, &r, |_, _| {})?.len())
            })
        }?;
        if write_count {
            // SAFETY: non-null and aligned, so writable, as the caller guarantees.
            unsafe { ptr::write_out(increments, done as u32, "increments") }?;
        }
        Ok(())
    })
}

/// Relaxes every muscle and the jaw, lids, head and eyes back to neutral, in the face's
/// increments. Any motion in progress is dropped first.
///
/// # Safety
///
/// `face` is a live face or null.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn tension_face_relax(face: *mut TensionFace) -> TensionStatus {
    guard("tension_face_relax", || {
        // SAFETY: null or live, as the caller guarantees.
        unsafe {
            with_face(face, |s| {
                s.motion = None;
                Ok(s.face.relax()?)
            })
        }
    })
}

/// Sets the muscle activations directly: `values` holds `len` activations in [0, 1], one per
/// muscle channel in channel order (`tension_muscle_channel_name`; `len` must equal
/// `tension_muscle_channel_count`). The face moves there in its increments, jaw, lids, head and
/// eyes kept where they are. Any motion in progress is dropped first.
///
/// Returns `TENSION_STATUS_INVALID_ARGUMENT` (and nothing moves) for a wrong `len` or a value
/// outside [0, 1] or NaN; the message names the channel.
///
/// # Safety
///
/// `face` is a live face or null; `values` is null or valid for reading `len` floats.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn tension_face_set_muscle_activations(
    face: *mut TensionFace,
    values: *const f32,
    len: usize,
) -> TensionStatus {
    guard("tension_face_set_muscle_activations", || {
        // SAFETY: readable for `len` floats, as the caller guarantees.
        let status = muscle_status(unsafe { ptr::in_slice(values, len, "values") }?)?;
        // SAFETY: null or live, as the caller guarantees.
        unsafe {
            with_face(face, |s| {
                s.motion = None;
                let rigid = *s.face.rigid_status();
                s.face.apply_status(&status, &rigid, |_, _| {})?;
                Ok(())
            })
        }
    })
}

/// Begins posing to an AU set in FACS notation (as `tension_face_pose`) without solving
/// anything yet: each `tension_face_step` then solves one increment. Replaces any motion in
/// progress. Bad notation is refused here and nothing changes.
///
/// # Safety
///
/// `face` is a live face or null; `notation` is a NUL-terminated UTF-8 string or null.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn tension_face_begin_pose(face: *mut TensionFace, notation: *const c_char) -> TensionStatus {
    guard("tension_face_begin_pose", || {
        // SAFETY: a NUL-terminated string or null, as the caller guarantees.
        let notation = unsafe { ptr::read_str(notation, "notation") }?;
        let aus = parse_notation(notation)?;
        // SAFETY: null or live, as the caller guarantees.
        unsafe {
            with_face(face, |s| {
                s.motion = None;
                let (m, r) = s.face.status_for(&aus);
                s.motion = Some(Motion::Steps(Box::new(s.face.begin_status(&m, &r)?)));
                Ok(())
            })
        }
    })
}

/// Begins moving to muscle activations (as `tension_face_set_muscle_activations`) without
/// solving anything yet: each `tension_face_step` then solves one increment. Replaces any
/// motion in progress.
///
/// # Safety
///
/// `face` is a live face or null; `values` is null or valid for reading `len` floats.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn tension_face_begin_muscle_activations(
    face: *mut TensionFace,
    values: *const f32,
    len: usize,
) -> TensionStatus {
    guard("tension_face_begin_muscle_activations", || {
        // SAFETY: readable for `len` floats, as the caller guarantees.
        let status = muscle_status(unsafe { ptr::in_slice(values, len, "values") }?)?;
        // SAFETY: null or live, as the caller guarantees.
        unsafe {
            with_face(face, |s| {
                s.motion = None;
                let rigid = *s.face.rigid_status();
                s.motion = Some(Motion::Steps(Box::new(s.face.begin_status(&status, &rigid)?)));
                Ok(())
            })
        }
    })
}

/// Begins playing `timeline` at `fps` frames per second: each `tension_face_step` then solves
/// the next frame (frame k at k / fps seconds, through the timeline's end; one warm-started
/// increment each, as the library's `Face::play`). Replaces any motion in progress. The face keeps
/// its own reference to the timeline, which may be freed meanwhile.
///
/// Returns `TENSION_STATUS_INVALID_ARGUMENT` for an `fps` that is not finite and positive.
///
/// # Safety
///
/// `face` is a live face or null; `timeline` is a live timeline or null.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn tension_face_play(
    face: *mut TensionFace,
    timeline: *const TensionTimeline,
    fps: f64,
) -> TensionStatus {
    guard("tension_face_play", || {
        // SAFETY: null or live, as the caller guarantees.
        let timeline = unsafe { ptr::handle(timeline, "timeline") }?;
        let fps = check_fps(fps)?;
        let times = timeline.inner.frame_times(fps);
        let frames = times.size_hint().0 as u64;
        // SAFETY: null or live, as the caller guarantees.
        unsafe {
            with_face(face, |s| {
                s.motion = Some(Motion::Play {
                    timeline: Arc::clone(&timeline.inner),
                    times: Box::new(times),
                    next: 0,
                    frames,
                });
                Ok(())
            })
        }
    })
}

fn step_record(inc: Option<Increment>, frame: u64, frames: u64, time_s: f64, finished: bool) -> TensionStep {
    let report = inc.map(|i| i.report);
    TensionStep {
        frame,
        frames,
        time_s,
        sweeps: report.map_or(0, |r| r.sweeps),
        largest_move_cm: report.map_or(0.0, |r| r.largest_move_cm),
        converged: report.is_none_or(|r| r.converged),
        finished,
    }
}

impl FaceState {
    /// Solves the next frame of the motion in progress; the motion ends after its last frame or
    /// on an error.
    fn step(&mut self) -> Result<TensionStep, Error> {
        let mut motion = self.motion.take().ok_or_else(|| {
            Error::new(
                TensionStatus::NoMotion,
                "no motion in progress: begin one with tension_face_begin_pose, \
                 tension_face_begin_muscle_activations or tension_face_play",
            )
        })?;
        let record = match &mut motion {
            Motion::Steps(steps) => {
                let inc = self.face.step_status(steps)?;
                let (frame, frames) = (u64::from(steps.done().max(1) - 1), u64::from(steps.of()));
                let progress = steps.done() as f64 / steps.of() as f64;
                step_record(inc, frame, frames, progress, steps.is_finished())
            }
            Motion::Play {
                timeline,
                times,
                next,
                frames,
            } => {
                let Some(t) = times.next() else {
                    return Err(Error::new(TensionStatus::NoMotion, "the timeline has no frames left"));
                };
                let mut steps = self.face.begin_timeline_frame(timeline, t)?;
                let inc = self.face.step_status(&mut steps)?;
                let frame = *next;
                *next += 1;
                step_record(inc, frame, *frames, t, *next >= *frames)
            }
        };
        if !record.finished {
            self.motion = Some(motion);
        }
        Ok(record)
    }
}

/// Solves the next frame of the motion in progress (an increment of a pose or of muscle
/// activations, or a timeline frame) and writes what it did to `out` unless `out` is null; read
/// the skin with `tension_face_positions` and friends between steps. After the motion's last
/// frame (`finished` set) the motion is over.
///
/// Returns `TENSION_STATUS_NO_MOTION` when no motion is in progress, and `TENSION_STATUS_SOLVER`
/// if the solver fails (which also ends the motion).
///
/// # Safety
///
/// `face` is a live face or null; `out` is null or valid for writing one `TensionStep`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn tension_face_step(face: *mut TensionFace, out: *mut TensionStep) -> TensionStatus {
    guard("tension_face_step", || {
        let write_step = ptr::check_out_opt(out, "out")?;
        // SAFETY: null or live, as the caller guarantees.
        let record = unsafe { with_face(face, FaceState::step) }?;
        if write_step {
            // SAFETY: non-null, so writable, as the caller guarantees.
            unsafe { ptr::write_out(out, record, "out") }?;
        }
        Ok(())
    })
}

/// Drops the motion in progress, if any; the face stays where the last step left it.
///
/// # Safety
///
/// `face` is a live face or null.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn tension_face_stop(face: *mut TensionFace) -> TensionStatus {
    guard("tension_face_stop", || {
        // SAFETY: null or live, as the caller guarantees.
        unsafe {
            with_face(face, |s| {
                s.motion = None;
                Ok(())
            })
        }
    })
}

/// Copies the muscle status now (one activation in [0, 1] per channel, in channel order; during a
/// stepped change, the status of the last increment) into `out`, which holds `len` floats (at
/// least `tension_muscle_channel_count`).
///
/// # Safety
///
/// `face` is a live face or null; `out` is null or valid for writing `len` floats.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn tension_face_muscle_status(
    face: *const TensionFace,
    out: *mut f32,
    len: usize,
) -> TensionStatus {
    guard("tension_face_muscle_status", || {
        // SAFETY: null or live, as the caller guarantees.
        unsafe {
            with_face(face, |s| {
                // SAFETY: `out` is writable for `len` floats, as the caller guarantees.
                let dst = ptr::out_slice(out, len, channel_count(), "out")?;
                for (d, (_, v)) in dst.iter_mut().zip(s.face.muscle_status().iter()) {
                    *d = v;
                }
                Ok(())
            })
        }
    })
}

/// Copies the rigid status now (jaw, lips, head, eyes, lids, cheeks, tongue: one value per field
/// in field order, `tension_rigid_field_name`) into `out`, which holds `len` floats (at least
/// `tension_rigid_field_count`).
///
/// # Safety
///
/// `face` is a live face or null; `out` is null or valid for writing `len` floats.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn tension_face_rigid_status(
    face: *const TensionFace,
    out: *mut f32,
    len: usize,
) -> TensionStatus {
    guard("tension_face_rigid_status", || {
        // SAFETY: null or live, as the caller guarantees.
        unsafe {
            with_face(face, |s| {
                // SAFETY: `out` is writable for `len` floats, as the caller guarantees.
                let dst = ptr::out_slice(out, len, rigid_names().len(), "out")?;
                for (d, (_, v)) in dst.iter_mut().zip(s.face.rigid_status().fields()) {
                    *d = v;
                }
                Ok(())
            })
        }
    })
}

fn channel_names() -> &'static [CString] {
    static NAMES: OnceLock<Vec<CString>> = OnceLock::new();
    NAMES.get_or_init(|| {
        Channel::all()
            .map(|c| CString::new(c.name()).unwrap_or_default())
            .collect()
    })
}

fn channel_count() -> usize {
    channel_names().len()
}

fn rigid_names() -> &'static [CString] {
    static NAMES: OnceLock<Vec<CString>> = OnceLock::new();
    NAMES.get_or_init(|| {
        RigidStatus::default()
            .fields()
            .iter()
            .map(|(n, _)| CString::new(*n).unwrap_or_default())
            .collect()
    })
}

/// The number of muscle channels: one per muscle and side, one for each midline muscle.
#[unsafe(no_mangle)]
pub extern "C" fn tension_muscle_channel_count() -> usize {
    channel_count()
}

/// The name of muscle channel `index` (`zygomaticus_major_left`, `procerus`, ...: the subject's
/// left and right), or null past the last. The string is static: never free it.
#[unsafe(no_mangle)]
pub extern "C" fn tension_muscle_channel_name(index: usize) -> *const c_char {
    channel_names().get(index).map_or(std::ptr::null(), |n| n.as_ptr())
}

/// The number of rigid status fields.
#[unsafe(no_mangle)]
pub extern "C" fn tension_rigid_field_count() -> usize {
    rigid_names().len()
}

/// The name of rigid status field `index` (`jaw_open`, `eyelid_closure_left`, ...), or null past
/// the last. The string is static: never free it.
#[unsafe(no_mangle)]
pub extern "C" fn tension_rigid_field_name(index: usize) -> *const c_char {
    rigid_names().get(index).map_or(std::ptr::null(), |n| n.as_ptr())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_face_poisoned_by_a_panic_refuses_later_calls_with_the_panic_code() {
        let mut raw = std::ptr::null_mut();
        // SAFETY: `raw` is a writable pointer.
        let made = unsafe { tension_face_new_default(face::MIN_RESOLUTION, &mut raw) };
        assert_eq!(made, TensionStatus::Ok);
        // A panic while the face is locked, caught by the guard as in every exported function.
        let status = guard("tension_test", || {
            // SAFETY: `raw` is live.
            unsafe { with_face(raw, |_| -> Result<(), Error> { panic!("mid-solve") }) }
        });
        assert_eq!(status, TensionStatus::Panic);
        let mut n = 0usize;
        // SAFETY: `raw` is live, `n` writable.
        let status = unsafe { tension_face_vertex_count(raw, &mut n) };
        assert_eq!(status, TensionStatus::Panic);
        let message = crate::error::with_last_error(|m| m.to_str().unwrap().to_string());
        assert!(message.contains("an earlier call panicked"), "{message}");
        assert_eq!(n, 0, "nothing written");
        // SAFETY: `raw` is live and used by no one else.
        unsafe { tension_face_free(raw) };
    }

    #[test]
    fn activations_are_read_in_channel_order_and_checked() {
        let mut values = vec![0.0; channel_count()];
        let zyg = Channel::all()
            .position(|c| c.muscle == facs::Muscle::ZygomaticusMajor && c.side == Some(Side::Left))
            .unwrap();
        values[zyg] = 0.75;
        let status = muscle_status(&values).unwrap();
        assert_eq!(status.get(facs::Muscle::ZygomaticusMajor, Side::Left), 0.75);
        assert_eq!(status.get(facs::Muscle::ZygomaticusMajor, Side::Right), 0.0);
        values[zyg] = f32::NAN;
        let e = muscle_status(&values).unwrap_err();
        assert!(e.message.contains("zygomaticus_major_left"), "{}", e.message);
        assert_eq!(
            muscle_status(&values[1..]).unwrap_err().status,
            TensionStatus::InvalidArgument
        );
    }
}
