//! What an animation is made of before it is solved: per-frame times and AU intensities, from a
//! ramp from neutral to an AU set (or an emotion), a facs JSON timeline or an OpenFace CSV; and
//! the default face.

use std::path::Path;

use face::{Face, GeneratedHead};
use facs::{AuIntensities, AuSet, IntensityScale, MuscleTable, Timeline};

use crate::error::AnimateError;
use crate::pipeline::{FrameJob, FrameSink};
use face_render::{FacePose, FaceStyle, View};

/// Vertex count of the default head used for animation (about 7k: fast to solve and bake).
pub const DEFAULT_RESOLUTION: usize = 7_000;

/// Most frames an animation may have (the `--frames` limit too): a timeline that would sample
/// more is refused before any work.
pub const MAX_FRAMES: usize = 100_000;

/// Largest timeline file (JSON or OpenFace CSV) read, bytes.
pub const MAX_TIMELINE_FILE_BYTES: u64 = facs::MAX_TIMELINE_FILE_BYTES;

/// Frames to solve: their times (s) and AU intensities.
#[derive(Clone, Debug, Default)]
pub struct FramePlan {
    /// Time of each frame, seconds.
    pub times: Vec<f64>,
    /// AU intensities of each frame.
    pub intensities: Vec<AuIntensities>,
}

impl FramePlan {
    /// Number of frames.
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// Whether there are no frames.
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// From neutral (frame 0) to `set` (the last frame) in `frames` frames, linear in intensity,
    /// frame `i` at `i / fps` seconds. One frame is the apex alone.
    pub fn ramp(set: &AuSet, scale: &IntensityScale, frames: usize, fps: f64) -> FramePlan {
        let apex = set.to_intensities(scale);
        let frames = frames.max(1);
        let mut plan = FramePlan::default();
        for i in 0..frames {
            let t = if frames == 1 {
                1.0
            } else {
                i as f32 / (frames - 1) as f32
            };
            let mut at = AuIntensities::new();
            for (au, lat, v) in apex.iter() {
                at.set(au, lat, v * t);
            }
            plan.times.push(i as f64 / fps);
            plan.intensities.push(at);
        }
        plan
    }

    /// A timeline sampled at `fps` from 0 to its end, at most `max_frames` frames: frame k at
    /// k / fps, and the last frame at the end itself where the end falls between two frames.
    ///
    /// Without `max_frames` a timeline longer than [`MAX_FRAMES`] frames at `fps` is an
    /// [`AnimateError::FrameLimit`], decided before any frame is sampled; with it, the first
    /// `max_frames` frames are sampled however long the timeline (an end at 1e308 s included).
    pub fn timeline(
        timeline: &Timeline,
        scale: &IntensityScale,
        fps: f64,
        max_frames: Option<usize>,
    ) -> Result<FramePlan, AnimateError> {
        if !(fps.is_finite() && fps > 0.0) {
            return Err(AnimateError::FrameLimit(format!(
                "{fps} frames per second is not a frame rate"
            )));
        }
        let duration = timeline.duration();
        // Frames 0, 1/fps, ... and the end itself: the last frame is the timeline's end, also where
        // the end falls between two frames (3.2 s at 24 frames/s ends 3.1667, 3.2), so a glTF's last
        // key is the offset of the last event. That is ceil(duration * fps) + 1 frames, within
        // rounding (infinite for an end past f64).
        let steps = duration * fps;
        let whole = if (steps - steps.round()).abs() <= 1e-9 * steps.max(1.0) {
            steps.round()
        } else {
            steps.ceil()
        } + 1.0;
        let count = match max_frames {
            Some(m) if !(whole.is_finite() && whole <= m as f64) => m,
            _ if whole.is_finite() && whole <= MAX_FRAMES as f64 => whole as usize,
            Some(m) => m,
            None => {
                let frames = if whole.is_finite() {
                    format!("{whole:.0}")
                } else {
                    "more than 1e308".into()
                };
                return Err(AnimateError::FrameLimit(format!(
                    "the timeline ends at {} s: at {fps} frames/s that is {frames} frames, more than the limit \
                     of {MAX_FRAMES}; give --frames N (at most {MAX_FRAMES}) or a lower --fps",
                    if duration < 1e6 {
                        format!("{duration}")
                    } else {
                        format!("{duration:e}")
                    }
                )));
            }
        };
        let mut plan = FramePlan::default();
        for k in 0..count {
            let t = (k as f64 / fps).min(duration);
            plan.times.push(t);
            plan.intensities.push(timeline.sample(t, scale));
        }
        Ok(plan)
    }
}

/// Parses FACS notation or an emotion name (`R1+2B+4C`, `surprise`).
pub fn parse_aus(notation: &str) -> Result<AuSet, AnimateError> {
    AuSet::parse(notation).map_err(|source| AnimateError::Notation {
        what: format!("--aus `{}`", facs::clip(notation)),
        source,
    })
}

/// Reads a timeline: an OpenFace CSV (by a `.csv` extension or a first line starting `frame`)
/// or the facs JSON timeline ([`facs::load_timeline`]); in an OpenFace CSV presence gates
/// intensity (OpenFace's convention).
pub fn load_timeline(path: &Path, scale: &IntensityScale) -> Result<Timeline, AnimateError> {
    load_timeline_with(path, scale, facs::Presence::Gates)
}

/// [`load_timeline`] with the given rule for an OpenFace CSV's presence (`AUxx_c`) columns.
pub fn load_timeline_with(
    path: &Path,
    scale: &IntensityScale,
    presence: facs::Presence,
) -> Result<Timeline, AnimateError> {
    facs::load_timeline_with(path, scale, presence).map_err(AnimateError::Timeline)
}

/// The default head at `resolution` vertices and its rigged face.
pub fn default_face(resolution: usize) -> Result<(GeneratedHead, Face), AnimateError> {
    face::rig::default_face(resolution).map_err(|e| match e {
        face::RigError::Head(e) => AnimateError::Head(e),
        e => AnimateError::from(e),
    })
}

/// Solves `plan` on `face` frame by frame (each change in the face's configured increments,
/// warm-started from the last frame) and sends each frame to `sink` as `frame_0000.png`, ...
pub fn solve_plan(
    face: &mut Face,
    plan: &FramePlan,
    table: &MuscleTable,
    view: View,
    style: FaceStyle,
    sink: &mut FrameSink,
) -> Result<(), AnimateError> {
    for (index, intens) in plan.intensities.iter().enumerate() {
        let (muscles, rigid) = intens.to_status(table);
        face.apply_status(&muscles, &rigid, |_, _| {})?;
        let job = FrameJob {
            index,
            name: format!("frame_{index:04}.png"),
            view,
            style,
            pose: FacePose::capture(face),
            muscles,
            rigid,
        };
        if !sink.send(job) {
            break;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn three_point_two_seconds() -> Timeline {
        Timeline::from_json_str(
            r#"{"version": 1, "events": [{"au": 12, "peak": "E", "onset": 0.0, "apex_start": 1.0,
                "apex_end": 2.0, "offset": 3.2}]}"#,
        )
        .unwrap()
    }

    #[test]
    fn a_timeline_plan_ends_on_the_timelines_end_at_any_rate() {
        let tl = three_point_two_seconds();
        let scale = IntensityScale::default();
        for (fps, frames) in [(24.0, 78), (30.0, 97), (25.0, 81), (7.0, 24)] {
            let plan = FramePlan::timeline(&tl, &scale, fps, None).unwrap();
            assert_eq!(plan.len(), frames, "{fps} frames/s");
            assert_eq!(*plan.times.last().unwrap(), 3.2, "{fps} frames/s ends at the offset");
            // Uniform steps of 1/fps up to the last, which is no longer than one step.
            for w in plan.times.windows(2) {
                assert!(w[1] > w[0] && w[1] - w[0] <= 1.0 / fps + 1e-12);
            }
            assert!(
                plan.intensities.last().unwrap().is_empty()
                    || plan
                        .intensities
                        .last()
                        .unwrap()
                        .get(facs::ActionUnit::new(12).unwrap(), facs::Laterality::Both)
                        == 0.0
            );
        }
    }
}
