//! Calling the C ABI from Rust tests as a C host would: raw pointers, status codes, buffers.
#![allow(dead_code, unreachable_pub)]

use std::ffi::{CStr, CString};

use tension_ffi::*;

/// The resolution the tests rig the default head at: the default head itself (smaller heads
/// solve some poses far more slowly: at 2000 vertices AU 9 runs each increment to the sweep cap).
pub const TEST_RESOLUTION: usize = TENSION_DEFAULT_RESOLUTION;

/// The calling thread's last error as a Rust string.
pub fn last_error() -> String {
    // SAFETY: never null, NUL-terminated, valid until the next call on this thread.
    unsafe { CStr::from_ptr(tension_last_error()) }
        .to_str()
        .unwrap()
        .to_string()
}

/// Asserts `status` is OK, with the last error otherwise.
#[track_caller]
pub fn ok(status: TensionStatus) {
    assert_eq!(status, TensionStatus::Ok, "{}", last_error());
}

/// An owned face handle, freed on drop.
pub struct Face(pub *mut TensionFace);

// SAFETY: the library documents faces as Send and Sync (a mutex inside); the tests rely on it.
unsafe impl Send for Face {}
// SAFETY: as above.
unsafe impl Sync for Face {}

impl Drop for Face {
    fn drop(&mut self) {
        // SAFETY: made by the library, freed once here.
        unsafe { tension_face_free(self.0) };
    }
}

impl Face {
    /// The default head at `resolution`, rigged with the default layout.
    pub fn default_head(resolution: usize) -> Face {
        let mut raw = std::ptr::null_mut();
        // SAFETY: `raw` is writable.
        ok(unsafe { tension_face_new_default(resolution, &mut raw) });
        assert!(!raw.is_null());
        Face(raw)
    }

    pub fn vertex_count(&self) -> usize {
        let mut n = 0;
        // SAFETY: a live face, a writable count.
        ok(unsafe { tension_face_vertex_count(self.0, &mut n) });
        n
    }

    pub fn positions(&self) -> Vec<[f32; 3]> {
        let n = self.vertex_count();
        let mut flat = vec![0.0f32; 3 * n];
        // SAFETY: `flat` holds `3 n` floats.
        ok(unsafe { tension_face_positions(self.0, flat.as_mut_ptr(), flat.len()) });
        flat.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect()
    }

    pub fn landmarks(&self) -> Vec<[f32; 3]> {
        let mut flat = vec![0.0f32; 3 * TENSION_LANDMARK_COUNT];
        // SAFETY: `flat` holds 3 x 68 floats.
        ok(unsafe { tension_face_landmark_positions(self.0, flat.as_mut_ptr(), flat.len()) });
        flat.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect()
    }

    pub fn pose(&self, notation: &str) -> TensionStatus {
        let c = CString::new(notation).unwrap();
        // SAFETY: a live face and a NUL-terminated string; the count pointer may be null.
        unsafe { tension_face_pose(self.0, c.as_ptr(), std::ptr::null_mut()) }
    }

    pub fn muscle_status(&self) -> Vec<f32> {
        let mut v = vec![0.0; tension_muscle_channel_count()];
        // SAFETY: `v` holds one float per channel.
        ok(unsafe { tension_face_muscle_status(self.0, v.as_mut_ptr(), v.len()) });
        v
    }

    /// Steps the motion in progress to its end, returning every step.
    pub fn step_to_end(&self) -> Vec<TensionStep> {
        let mut steps = Vec::new();
        loop {
            let mut step = std::mem::MaybeUninit::<TensionStep>::uninit();
            // SAFETY: a live face, a writable step.
            ok(unsafe { tension_face_step(self.0, step.as_mut_ptr()) });
            // SAFETY: written by the call that succeeded.
            let step = unsafe { step.assume_init() };
            steps.push(step);
            if step.finished {
                return steps;
            }
            assert!(steps.len() < 100_000, "a motion that never finishes");
        }
    }
}

/// The index of a muscle channel by name.
pub fn channel(name: &str) -> usize {
    (0..tension_muscle_channel_count())
        .find(|&i| {
            // SAFETY: static NUL-terminated names for every index below the count.
            unsafe { CStr::from_ptr(tension_muscle_channel_name(i)) }
                .to_str()
                .unwrap()
                == name
        })
        .unwrap_or_else(|| panic!("no muscle channel `{name}`"))
}

/// How far the mouth corners (iBUG 48, the subject's right, and 54, the left) rose from
/// `neutral` to `posed`, cm (y up).
pub fn corner_rise(neutral: &[[f32; 3]], posed: &[[f32; 3]]) -> [f32; 2] {
    [posed[48][1] - neutral[48][1], posed[54][1] - neutral[54][1]]
}
