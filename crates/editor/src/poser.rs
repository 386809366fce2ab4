//! The solver's own thread: the face is rigged and posed there, increment by increment, so the
//! window stays live while the tension net relaxes. The newest request wins: a pose asked for
//! while another is being solved takes over from the increment reached (the net's state persists,
//! as the paper's animation has it), and a re-rig drops any pose still queued before it.

use std::sync::mpsc::{Receiver, Sender, TryRecvError, channel};
use std::thread::JoinHandle;

use face::rig::{MuscleLayout, RigConfig, RigInput};
use face::{Face, GeneratedHead, Landmarks68, Mesh};
use face_render::{FaceAssets, FacePose};
use facs::{MuscleStatus, MuscleTable, RigidStatus};
use tension_core::{Backend, BackendChoice};

/// The head being edited, with what rigging it needs.
#[derive(Clone, Debug)]
pub enum HeadSource {
    /// The generated default head (its tissue depths, jaw weights, lids and eyes are known).
    Generated(Box<GeneratedHead>),
    /// An imported mesh with its 68 landmarks.
    Imported {
        /// The skin.
        mesh: Box<Mesh>,
        /// Its landmarks.
        landmarks: Box<Landmarks68>,
        /// Its colours and parts, for drawing.
        assets: FaceAssets,
    },
}

impl HeadSource {
    /// Rigs the head with `layout` (the default rig settings and solver) and sets `table`.
    pub fn rig(&self, layout: &MuscleLayout, table: &MuscleTable) -> Result<Face, face::RigError> {
        self.rig_on(layout, table, Backend::Parallel)
    }

    /// The same, solved on `backend` (the poser's thread uses the GPU on a hardware adapter).
    pub fn rig_on(&self, layout: &MuscleLayout, table: &MuscleTable, backend: Backend) -> Result<Face, face::RigError> {
        let input = match self {
            HeadSource::Generated(head) => RigInput::generated(head),
            HeadSource::Imported { mesh, landmarks, .. } => RigInput::new(mesh, landmarks),
        };
        let solver = tension_core::SolverConfig {
            backend,
            ..Face::default_solver_config()
        };
        let mut face = Face::new(input, layout, &RigConfig::default(), solver)?;
        face.set_table(table.clone());
        Ok(face)
    }

    /// The skin mesh.
    pub fn mesh(&self) -> &face::Mesh {
        match self {
            HeadSource::Generated(head) => &head.mesh,
            HeadSource::Imported { mesh, .. } => mesh,
        }
    }

    /// What the head brings for drawing beyond its skin.
    pub fn assets(&self) -> FaceAssets {
        match self {
            HeadSource::Generated(head) => FaceAssets::from_generated(head),
            HeadSource::Imported { assets, .. } => assets.clone(),
        }
    }
}

/// What the solver thread is asked to do.
enum Request {
    /// Rig again with a layout and table (after a muscle or table edit), then pose the status.
    Rig {
        id: u64,
        layout: Box<MuscleLayout>,
        table: Box<MuscleTable>,
        muscles: MuscleStatus,
        rigid: RigidStatus,
    },
    /// Move to a status in `increments` increments.
    Pose {
        id: u64,
        muscles: MuscleStatus,
        rigid: RigidStatus,
        increments: u32,
    },
}

impl Request {
    fn id(&self) -> u64 {
        match self {
            Request::Rig { id, .. } | Request::Pose { id, .. } => *id,
        }
    }
}

/// What the solver thread reports.
#[derive(Debug)]
pub enum Update {
    /// The head was rigged: the face at rest (for the renderer's topology and framing).
    Rigged {
        /// The request.
        id: u64,
        /// The rigged face, neutral.
        face: Box<Face>,
        /// Which solver poses it, and why ("the GPU solver", or the CPU's with the reason).
        solver: String,
    },
    /// One increment of a pose was solved (every increment is a valid frame).
    Frame {
        /// The request.
        id: u64,
        /// The pose reached.
        pose: Box<FacePose>,
        /// Increments taken so far.
        done: u32,
        /// Of how many.
        of: u32,
        /// Solver sweeps of this increment.
        sweeps: u32,
    },
    /// A request failed; the face stays as it was.
    Failed {
        /// The request.
        id: u64,
        /// Why.
        why: String,
    },
}

/// The handle of the solver thread.
pub struct Poser {
    tx: Option<Sender<Request>>,
    rx: Receiver<Update>,
    next_id: u64,
    /// The newest request sent.
    pub sent: u64,
    /// The newest request finished (its last frame, its rig, or its failure).
    pub finished: u64,
    thread: Option<JoinHandle<()>>,
}

impl Poser {
    /// Starts the thread for `head`, rigged with `layout` and `table`; the first update is
    /// [`Update::Rigged`] (or [`Update::Failed`]). It solves on the GPU on a hardware adapter and
    /// on the CPU otherwise (tension-core's [`BackendChoice::Auto`]: a software adapter's compute
    /// is slower than the CPU sweep).
    pub fn start(head: HeadSource, layout: MuscleLayout, table: MuscleTable) -> Poser {
        Poser::start_on(head, layout, table, BackendChoice::Auto)
    }

    /// The same on the solver `choice` (a GPU asked for and not found falls back to the CPU,
    /// saying so in [`Update::Rigged`]).
    pub fn start_on(head: HeadSource, layout: MuscleLayout, table: MuscleTable, choice: BackendChoice) -> Poser {
        let (tx, requests) = channel();
        let (updates, rx) = channel();
        let thread = std::thread::Builder::new()
            .name("tension-editor solver".into())
            .spawn(move || solver_thread(head, choice, requests, updates))
            .ok();
        let mut poser = Poser {
            tx: Some(tx),
            rx,
            next_id: 0,
            sent: 0,
            finished: 0,
            thread,
        };
        poser.rig(layout, table, MuscleStatus::new(), RigidStatus::default());
        poser
    }

    fn send(&mut self, make: impl FnOnce(u64) -> Request) -> u64 {
        self.next_id += 1;
        let id = self.next_id;
        self.sent = id;
        if let Some(tx) = &self.tx
            && tx.send(make(id)).is_err()
        {
            // The thread is gone (it panicked): nothing will come back.
            self.finished = id;
        }
        id
    }

    /// Rigs again with `layout` and `table`, then poses `muscles` and `rigid`.
    pub fn rig(&mut self, layout: MuscleLayout, table: MuscleTable, muscles: MuscleStatus, rigid: RigidStatus) -> u64 {
        self.send(|id| Request::Rig {
            id,
            layout: Box::new(layout),
            table: Box::new(table),
            muscles,
            rigid,
        })
    }

    /// Poses `muscles` and `rigid` in `increments` increments from wherever the face is.
    pub fn pose(&mut self, muscles: MuscleStatus, rigid: RigidStatus, increments: u32) -> u64 {
        self.send(|id| Request::Pose {
            id,
            muscles,
            rigid,
            increments: increments.max(1),
        })
    }

    /// Whether requests are still being solved.
    pub fn busy(&self) -> bool {
        self.finished < self.sent
    }

    /// The updates that have arrived, oldest first.
    pub fn poll(&mut self) -> Vec<Update> {
        let mut out = Vec::new();
        while let Ok(u) = self.rx.try_recv() {
            match &u {
                Update::Rigged { .. } => {}
                Update::Frame { id, done, of, .. } => {
                    if done == of {
                        self.finished = self.finished.max(*id);
                    }
                }
                Update::Failed { id, .. } => self.finished = self.finished.max(*id),
            }
            out.push(u);
        }
        if self.thread.as_ref().is_some_and(|t| t.is_finished()) {
            // A thread that ended has answered everything it will.
            self.finished = self.sent;
        }
        out
    }
}

impl Drop for Poser {
    fn drop(&mut self) {
        drop(self.tx.take());
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

/// The backend for `choice` and how to say it.
fn solver_backend(choice: BackendChoice) -> (Backend, String) {
    match choice.resolve() {
        Ok((Backend::Gpu, _)) => (Backend::Gpu, "the GPU solver".into()),
        Ok((backend, notice)) => (backend, notice.unwrap_or_else(|| "using the CPU solver".into())),
        Err(e) => (Backend::Parallel, format!("using the CPU solver: {e}")),
    }
}

fn solver_thread(head: HeadSource, choice: BackendChoice, requests: Receiver<Request>, updates: Sender<Update>) {
    let (mut backend, mut solver) = solver_backend(choice);
    let mut face: Option<Face> = None;
    let mut queue: Vec<Request> = Vec::new();
    loop {
        if queue.is_empty() {
            match requests.recv() {
                Ok(r) => queue.push(r),
                Err(_) => return,
            }
        }
        loop {
            match requests.try_recv() {
                Ok(r) => queue.push(r),
                Err(TryRecvError::Empty) => break,
                Err(TryRecvError::Disconnected) => return,
            }
        }
        // Newest wins: the last rig (if any), then the last pose after it.
        let last_rig = queue.iter().rposition(|r| matches!(r, Request::Rig { .. }));
        let last_pose = queue.iter().rposition(|r| matches!(r, Request::Pose { .. }));
        let mut keep: Vec<usize> = Vec::new();
        match (last_rig, last_pose) {
            (Some(r), Some(p)) if p > r => keep.extend([r, p]),
            (Some(r), _) => keep.push(r),
            (None, Some(p)) => keep.push(p),
            (None, None) => {}
        }
        let mut kept = Vec::new();
        for (i, r) in queue.drain(..).enumerate() {
            if keep.contains(&i) {
                kept.push(r);
            } else {
                let _ = updates.send(Update::Failed {
                    id: r.id(),
                    why: "superseded".into(),
                });
            }
        }
        let mut kept = kept.into_iter();
        let Some(request) = kept.next() else { continue };
        queue.extend(kept);
        let id = request.id();
        match request {
            Request::Rig {
                layout,
                table,
                muscles,
                rigid,
                ..
            } => match head.rig_on(&layout, &table, backend).or_else(|e| {
                if backend == Backend::Parallel {
                    return Err(e);
                }
                // A GPU that cannot take this rig: the CPU can.
                solver = format!("using the CPU solver: the GPU solver could not rig the head ({e})");
                backend = Backend::Parallel;
                head.rig_on(&layout, &table, backend)
            }) {
                Ok(f) => {
                    let _ = updates.send(Update::Rigged {
                        id,
                        face: Box::new(f.clone()),
                        solver: solver.clone(),
                    });
                    face = Some(f);
                    if queue.is_empty() {
                        // Pose the same status on the new rig.
                        queue.push(Request::Pose {
                            id,
                            muscles,
                            rigid,
                            increments: 4,
                        });
                    }
                }
                Err(e) => {
                    let _ = updates.send(Update::Failed { id, why: e.to_string() });
                }
            },
            Request::Pose {
                muscles,
                rigid,
                increments,
                ..
            } => {
                let Some(f) = face.as_mut() else {
                    let _ = updates.send(Update::Failed {
                        id,
                        why: "the head is not rigged".into(),
                    });
                    continue;
                };
                if let Some(next) = pose(f, id, &muscles, &rigid, increments, &requests, &updates) {
                    queue.push(next);
                }
            }
        }
    }
}

/// Solves one pose increment by increment, sending each frame; returns a newer request that
/// arrived meanwhile (the pose then stops at the frame reached). The increments before the last
/// stop on the residual alone (the solver's accuracy rule is for the last): they are previews on
/// the way, shown early so a change is visible at once, and the last goes on from them to within
/// the accuracy, as `Face::settle_status` does.
fn pose(
    f: &mut Face,
    id: u64,
    muscles: &MuscleStatus,
    rigid: &RigidStatus,
    increments: u32,
    requests: &Receiver<Request>,
    updates: &Sender<Update>,
) -> Option<Request> {
    let base = *f.solver().config();
    let next = pose_steps(f, base, id, muscles, rigid, increments, requests, updates);
    f.set_solver_config(base);
    next
}

#[allow(clippy::too_many_arguments)]
fn pose_steps(
    f: &mut Face,
    base: tension_core::SolverConfig,
    id: u64,
    muscles: &MuscleStatus,
    rigid: &RigidStatus,
    increments: u32,
    requests: &Receiver<Request>,
    updates: &Sender<Update>,
) -> Option<Request> {
    f.set_increments(increments);
    let mut steps = match f.begin_status(muscles, rigid) {
        Ok(s) => s,
        Err(e) => {
            let _ = updates.send(Update::Failed { id, why: e.to_string() });
            return None;
        }
    };
    let of = steps.of();
    if of == 0 {
        let _ = updates.send(Update::Frame {
            id,
            pose: Box::new(FacePose::capture(f)),
            done: 0,
            of: 0,
            sweeps: 0,
        });
        return None;
    }
    loop {
        let last = steps.done() + 1 >= of;
        f.set_solver_config(tension_core::SolverConfig {
            accuracy: if last { base.accuracy } else { 0.0 },
            ..base
        });
        match f.step_status(&mut steps) {
            Ok(Some(inc)) => {
                let done = steps.done();
                let _ = updates.send(Update::Frame {
                    id,
                    pose: Box::new(FacePose::capture(f)),
                    done,
                    of,
                    sweeps: inc.report.sweeps,
                });
                if done >= of {
                    return None;
                }
                // A newer request takes over from this valid frame.
                if let Ok(next) = requests.try_recv() {
                    let _ = updates.send(Update::Failed {
                        id,
                        why: "superseded".into(),
                    });
                    return Some(next);
                }
            }
            Ok(None) => {
                let _ = updates.send(Update::Frame {
                    id,
                    pose: Box::new(FacePose::capture(f)),
                    done: of,
                    of,
                    sweeps: 0,
                });
                return None;
            }
            Err(e) => {
                let _ = updates.send(Update::Failed { id, why: e.to_string() });
                return None;
            }
        }
    }
}
