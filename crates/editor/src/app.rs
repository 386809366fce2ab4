//! The editor's window: muscles on the left, AUs on the right, the timeline below, the face in
//! the middle. Every edit goes through [`EditorApp::edit`], which records it for undo.

use std::path::{Path, PathBuf};

use egui::{Color32, RichText};
use face::Face;
use face::rig::layout::{Anchor, LayoutKind, MuscleEntry};
use face_render::{FacePose, FaceStyle, View};
use facs::{ActionUnit, AuKind, AuSet, IntensityScale, Muscle, MuscleStatus, MuscleTable, RigidStatus, Side, Timeline};
use glam::Vec3;

use crate::export::{ExportHead, ExportJob, ExportRequest};
use crate::landmarks::{LandmarkPlacer, landmark_hint};
use crate::poser::{HeadSource, Poser, Update};
use crate::project::{HeadChoice, History, PoseAu, PoseSide, Project};
use crate::recent::RecentFiles;
use crate::timeline::{TimelineAction, TimelineEditor};
use crate::viewport::{Heat, Viewport};

/// How the editor starts.
#[derive(Clone, Debug, Default)]
pub struct EditorOptions {
    /// A project to open.
    pub project: Option<PathBuf>,
    /// Vertex count of the default head for a new project.
    pub resolution: Option<usize>,
    /// Save a screenshot of the window here once the face is rigged, posed and drawn, then close
    /// (for CI and documentation).
    pub screenshot: Option<PathBuf>,
    /// Where an untitled project is autosaved (default [`default_autosave_dir`]).
    pub autosave_dir: Option<PathBuf>,
    /// A timeline to import at start (facs JSON or OpenFace CSV), as File > Import timeline does.
    pub timeline: Option<PathBuf>,
    /// Where the playhead starts, seconds (the face is posed there).
    pub playhead: Option<f64>,
    /// Where the recent projects are listed (default [`crate::recent::default_config_dir`]).
    pub config_dir: Option<PathBuf>,
    /// Fill the panels with their colour instead of leaving them to the window's clear colour:
    /// for a painter that does not clear to [`eframe::App::clear_color`] (egui_kittest's clears
    /// to transparent). It costs a software rasterizer about 35 ms a frame at 1280 x 800.
    pub fill_panels: bool,
}

/// Default vertex count of the default head in the editor (posed live on the CPU).
pub const EDITOR_RESOLUTION: usize = 4_000;

/// A path being asked for.
#[derive(Clone, Debug, PartialEq, Eq)]
enum Prompt {
    Open,
    SaveAs,
    ImportTimeline,
    ExportPng,
    LoadReference,
    ExportLayout,
}

/// The editor application.
pub struct EditorApp {
    project: Project,
    path: Option<PathBuf>,
    saved: Option<Project>,
    history: History,
    table: MuscleTable,
    poser: Poser,
    face: Option<Box<Face>>,
    rest: Vec<Vec3>,
    rest_landmarks: [Vec3; 68],
    pose: Option<FacePose>,
    pose_id: u64,
    viewport: Option<Viewport>,
    render_state: Option<egui_wgpu::RenderState>,
    head: HeadSource,
    notation: String,
    notation_error: Option<String>,
    selected_muscle: Option<usize>,
    /// See [`EditorOptions::fill_panels`].
    fill_panels: bool,
    /// The selected entry's name as being typed (entry index, text); it lands on Enter or when
    /// the box loses focus.
    name_edit: Option<(usize, String)>,
    selected_au: Option<ActionUnit>,
    contraction: f32,
    message: Option<String>,
    prompt: Option<(Prompt, String)>,
    timeline_t: f64,
    playing: bool,
    timeline_editor: TimelineEditor,
    /// The window was asked to close with unsaved edits: asking what to do.
    confirm_close: bool,
    /// Close without asking (the user chose to).
    allow_close: bool,
    /// Which side the AU sliders pose.
    slider_side: PoseSide,
    /// The insertion brush, while painting.
    brush: Option<Brush>,
    /// The painting of a drag under way (the project gets it when the drag ends).
    paint_preview: Option<face::rig::PaintedInsertion>,
    /// A project to open once the unsaved changes are discarded.
    confirm_open: Option<PathBuf>,
    /// Placing the landmarks of an imported head that has none.
    placer: Option<LandmarkPlacer>,
    /// The New from head form, while open.
    head_form: Option<HeadForm>,
    /// Clicks and drags on the face place the selected muscle's origin.
    pick_origin: bool,
    /// The last point picked on the face, at rest, cm.
    last_pick: Option<Vec3>,
    /// A shape to compare the pose with (skin positions in the mesh's order).
    reference: Option<Vec<Vec3>>,
    /// The recent projects.
    recent: RecentFiles,
    /// The export form, while open.
    export_form: Option<ExportForm>,
    /// The export under way.
    export: Option<ExportJob>,
    last_sweeps: u32,
    /// Which solver poses the face, and why (from the solver thread).
    solver: String,
    confirm_discard: Option<Prompt>,
    screenshot: Option<PathBuf>,
    idle_frames: u32,
    /// The project as last autosaved.
    autosaved: Option<Project>,
    /// When it was (the UI's clock, seconds).
    autosaved_at: f64,
    /// Where an untitled project is autosaved.
    autosave_dir: PathBuf,
    /// An autosave newer than the file, found at start, that the user may recover.
    recovery: Option<Project>,
}

/// The fields of File > Export timeline.
#[derive(Clone, Debug)]
struct ExportForm {
    frames: String,
    gltf: String,
    width: u32,
    height: u32,
}

impl Default for ExportForm {
    fn default() -> Self {
        Self {
            frames: "frames".into(),
            gltf: "timeline.glb".into(),
            width: 640,
            height: 640,
        }
    }
}

/// The fields of File > New from head.
#[derive(Clone, Debug, Default)]
struct HeadForm {
    mesh: String,
    landmarks: String,
}

/// The insertion brush: where a click or drag on the face paints the selected muscle's insertion.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Brush {
    /// Radius on the skin, cm.
    pub radius_cm: f32,
    /// How much weight one dab adds (or takes) at the centre, falling smoothly to none at the radius.
    pub strength: f32,
    /// Take weight away instead.
    pub erase: bool,
}

impl Default for Brush {
    fn default() -> Self {
        Self {
            radius_cm: 0.8,
            strength: 0.5,
            erase: false,
        }
    }
}

/// How often unsaved changes are autosaved, seconds.
pub const AUTOSAVE_SECONDS: f64 = 30.0;

/// Where the autosave of the project at `path` goes: beside it as `<name>.autosave` (so a crash
/// leaves the edits next to the file they belong to); for an untitled project in `untitled_dir`
/// as `untitled.tension-autosave.json`.
pub fn autosave_path(path: Option<&Path>, untitled_dir: &Path) -> PathBuf {
    match path {
        Some(p) => {
            let mut name = p.file_name().map(|n| n.to_os_string()).unwrap_or_default();
            name.push(".autosave");
            p.with_file_name(name)
        }
        None => untitled_dir.join("untitled.tension-autosave.json"),
    }
}

/// The folder an untitled project is autosaved in by default: `TENSION_EDITOR_AUTOSAVE_DIR`, or
/// the home folder, or the temporary folder.
pub fn default_autosave_dir() -> PathBuf {
    std::env::var_os("TENSION_EDITOR_AUTOSAVE_DIR")
        .or_else(|| std::env::var_os("HOME"))
        .map(PathBuf::from)
        .unwrap_or_else(std::env::temp_dir)
}

fn load_head(choice: &HeadChoice, base: Option<&Path>) -> Result<HeadSource, String> {
    match choice {
        HeadChoice::Default { resolution } => face::generate_head(&face::HeadParams::default(), *resolution)
            .map(|h| HeadSource::Generated(Box::new(h)))
            .map_err(|e| e.to_string()),
        HeadChoice::Mesh { path, landmarks } => {
            let rel = |p: &Path| match base {
                Some(b) if p.is_relative() => b.join(p),
                _ => p.to_path_buf(),
            };
            let mesh_path = rel(path);
            let lm_path = landmarks.as_deref().map(rel);
            let head = face::load_head(&mesh_path, lm_path.as_deref()).map_err(|e| e.to_string())?;
            let landmarks = head
                .landmarks
                .ok_or_else(|| format!("{}: no 68 landmarks (give a landmarks file)", mesh_path.display()))?;
            let colors = head.colors.filter(|c| c.len() == head.mesh.positions.len());
            Ok(HeadSource::Imported {
                mesh: Box::new(head.mesh),
                landmarks: Box::new(landmarks),
                assets: face_render::FaceAssets {
                    colors,
                    parts: Vec::new(),
                },
            })
        }
    }
}

impl EditorApp {
    /// The app, from eframe's creation context (its wgpu device draws the viewport).
    pub fn new(cc: &eframe::CreationContext<'_>, options: EditorOptions) -> EditorApp {
        let mut message = None;
        let (project, path) = match &options.project {
            Some(p) => match Project::load(p) {
                Ok(project) => (project, Some(p.clone())),
                Err(e) => {
                    message = Some(e.to_string());
                    (Self::fallback_project(options.resolution), None)
                }
            },
            None => (Self::fallback_project(options.resolution), None),
        };
        let dir = options.autosave_dir.clone().unwrap_or_else(default_autosave_dir);
        let mut app = Self::with_project(project, path, cc.wgpu_render_state.clone(), dir);
        if message.is_some() {
            app.message = message;
        }
        app.screenshot = options.screenshot.clone();
        app.fill_panels = options.fill_panels;
        app.recent = RecentFiles::load(
            &options
                .config_dir
                .clone()
                .unwrap_or_else(crate::recent::default_config_dir),
        );
        if let Some(p) = &app.path {
            app.remember(&p.clone());
        }
        if let Some(tl) = &options.timeline {
            app.import_timeline(tl);
        }
        if let Some(t) = options.playhead {
            app.scrub(t);
        }
        app
    }

    fn fallback_project(resolution: Option<usize>) -> Project {
        Project::new_default(resolution.unwrap_or(EDITOR_RESOLUTION)).unwrap_or_else(|_| {
            // The shipped layout is compiled in and checked by its tests; this cannot happen.
            unreachable!("the shipped muscle layout does not load")
        })
    }

    /// The app on `project` (saved at `path`), drawing with `render_state` when given, autosaving
    /// an untitled project in `autosave_dir`.
    pub fn with_project(
        project: Project,
        path: Option<PathBuf>,
        render_state: Option<egui_wgpu::RenderState>,
        autosave_dir: PathBuf,
    ) -> EditorApp {
        let base = path.as_deref().and_then(Path::parent).map(Path::to_path_buf);
        let mut message = None;
        let head = match load_head(&project.head, base.as_deref()) {
            Ok(h) => h,
            Err(e) => {
                message = Some(format!("head: {e}; opened the default head instead"));
                load_head(
                    &HeadChoice::Default {
                        resolution: EDITOR_RESOLUTION,
                    },
                    None,
                )
                .unwrap_or_else(|_| unreachable!("the default head always generates"))
            }
        };
        let table = project.table().unwrap_or_default();
        let poser = Poser::start(head.clone(), project.layout.clone(), table.clone());
        let notation = project_notation(&project);
        let saved = path.as_ref().map(|_| project.clone());
        let mut app = EditorApp {
            project,
            path,
            saved,
            history: History::default(),
            table,
            poser,
            face: None,
            rest: Vec::new(),
            rest_landmarks: [Vec3::ZERO; 68],
            pose: None,
            pose_id: 0,
            viewport: None,
            render_state,
            head,
            notation,
            notation_error: None,
            selected_muscle: None,
            name_edit: None,
            selected_au: None,
            contraction: 0.0,
            message,
            prompt: None,
            timeline_t: 0.0,
            playing: false,
            timeline_editor: TimelineEditor::default(),
            confirm_close: false,
            allow_close: false,
            slider_side: PoseSide::Both,
            brush: None,
            paint_preview: None,
            confirm_open: None,
            placer: None,
            head_form: None,
            pick_origin: false,
            last_pick: None,
            reference: None,
            recent: RecentFiles::load(&crate::recent::default_config_dir()),
            export_form: None,
            export: None,
            last_sweeps: 0,
            solver: String::new(),
            confirm_discard: None,
            screenshot: None,
            idle_frames: 0,
            fill_panels: false,
            autosaved: None,
            autosaved_at: 0.0,
            autosave_dir,
            recovery: None,
        };
        // Edits a crash left behind: an autosave that reads and differs from the file.
        if let Ok(found) = Project::load(&autosave_path(app.path.as_deref(), &app.autosave_dir))
            && found != app.project
        {
            app.recovery = Some(found);
        }
        app.request_pose(4);
        app
    }

    /// The wgpu device, queue and egui renderer the app draws with (eframe's), if any.
    pub fn render_state(&self) -> Option<&egui_wgpu::RenderState> {
        self.render_state.as_ref()
    }

    /// How many frames the viewport has drawn of the face (it draws only when something changed).
    pub fn viewport_frames_drawn(&self) -> u64 {
        self.viewport.as_ref().map_or(0, |v| v.frames_drawn)
    }

    /// The project as edited.
    pub fn project(&self) -> &Project {
        &self.project
    }

    /// The pose drawn now (skin, landmarks, fibres), once the head is rigged.
    pub fn pose(&self) -> Option<&FacePose> {
        self.pose.as_ref()
    }

    /// The rest skin of the rigged head.
    pub fn rest(&self) -> &[Vec3] {
        &self.rest
    }

    /// The 68 landmarks of the rigged head at rest.
    pub fn rest_landmarks(&self) -> &[Vec3; 68] {
        &self.rest_landmarks
    }

    /// Whether the solver is still working on an edit.
    pub fn busy(&self) -> bool {
        self.poser.busy() || self.face.is_none()
    }

    /// The notation box's error, if its text does not read.
    pub fn notation_error(&self) -> Option<&str> {
        self.notation_error.as_deref()
    }

    /// The last message shown (an error opening or saving, for example).
    pub fn message(&self) -> Option<&str> {
        self.message.as_deref()
    }

    /// Whether the project differs from what was last saved (or is new).
    pub fn is_dirty(&self) -> bool {
        self.saved.as_ref() != Some(&self.project)
    }

    /// Takes the solver's updates (the UI calls it every frame; tests may too).
    pub fn poll(&mut self) {
        for u in self.poser.poll() {
            match u {
                Update::Rigged { face, solver, .. } => {
                    self.solver = solver;
                    self.rest = face.skin_positions();
                    self.rest_landmarks = face.landmark_positions();
                    if self.viewport.is_none()
                        && let Some(rs) = &self.render_state
                    {
                        // Multisampled edges on a GPU; a software rasteriser draws twice as fast without.
                        let msaa = rs.adapter.get_info().device_type != wgpu::DeviceType::Cpu;
                        match Viewport::new(&face, self.head.assets(), &rs.device, &rs.queue, msaa) {
                            Ok(v) => self.viewport = Some(v),
                            Err(e) => self.message = Some(format!("viewport: {e}")),
                        }
                    }
                    self.face = Some(face);
                }
                Update::Frame { pose, sweeps, .. } => {
                    self.pose = Some(*pose);
                    self.pose_id += 1;
                    self.last_sweeps = sweeps;
                }
                Update::Failed { why, .. } => {
                    if why != "superseded" {
                        self.message = Some(why);
                    }
                }
            }
        }
    }

    /// The muscle and rigid status of the project's pose (and the selected muscle's contraction
    /// slider, which pulls that muscle on both sides at least that much).
    fn status(&self) -> (MuscleStatus, RigidStatus) {
        let (mut m, r) = self.table.status(&self.project.intensities());
        if let Some(e) = self.selected_muscle.and_then(|i| self.project.layout.muscles.get(i))
            && self.contraction > 0.0
        {
            for side in Side::BOTH {
                let now = m.get(e.muscle, side);
                m.set(e.muscle, side, now.max(self.contraction));
            }
        }
        (m, r)
    }

    fn request_pose(&mut self, increments: u32) {
        let (m, r) = self.status();
        self.poser.pose(m, r, increments);
    }

    fn request_rig(&mut self) {
        let (m, r) = self.status();
        self.poser.rig(self.project.layout.clone(), self.table.clone(), m, r);
    }

    /// Applies `change` to the project as one undoable edit; re-rigs when the layout changed and
    /// re-poses otherwise.
    pub fn edit(&mut self, change: impl FnOnce(&mut Project)) {
        let before = self.project.clone();
        change(&mut self.project);
        if self.project == before {
            return;
        }
        self.history.record(before.clone());
        self.after_change(&before, 4);
    }

    fn after_change(&mut self, before: &Project, increments: u32) {
        // A name box shows the project's name again (after an undo, say).
        self.name_edit = None;
        if self.project.table != before.table {
            self.table = self.project.table().unwrap_or_default();
        }
        let names_only = self.project.layout != before.layout && {
            let mut other = self.project.clone();
            other.layout = before.layout.clone();
            other == *before && same_physics(&self.project.layout, &before.layout)
        };
        if names_only {
            // A rename moves nothing: no new rig, no new pose.
        } else if !same_physics(&self.project.layout, &before.layout) {
            self.request_rig();
        } else {
            self.request_pose(increments);
        }
        self.notation = project_notation(&self.project);
        if self.brush.is_some() {
            self.show_paint();
        }
    }

    /// Undoes the last edit.
    pub fn undo(&mut self) {
        if let Some(prev) = self.history.undo(self.project.clone()) {
            let before = std::mem::replace(&mut self.project, prev);
            self.after_change(&before, 4);
        }
    }

    /// Redoes the last undone edit.
    pub fn redo(&mut self) {
        if let Some(next) = self.history.redo(self.project.clone()) {
            let before = std::mem::replace(&mut self.project, next);
            self.after_change(&before, 4);
        }
    }

    /// Poses the face from FACS notation (or an emotion name); an error is kept to show beside
    /// the box and nothing changes.
    pub fn pose_notation(&mut self, text: &str) {
        self.notation = text.to_string();
        if text.trim().is_empty() {
            self.notation_error = None;
            self.edit(|p| p.pose.clear());
            return;
        }
        match AuSet::parse(text) {
            Ok(set) => {
                self.notation_error = None;
                let aus = set.to_intensities(&IntensityScale::default());
                self.edit(|p| p.set_intensities(&aus));
                self.notation = text.to_string();
            }
            Err(e) => self.notation_error = Some(e.to_string()),
        }
    }

    /// Saves to `path` (atomically) and makes it the project's file.
    pub fn save_to(&mut self, path: &Path) {
        match self.project.save(path) {
            Ok(()) => {
                // Saved: the autosaves of the old and the new name are spent.
                let _ = std::fs::remove_file(autosave_path(self.path.as_deref(), &self.autosave_dir));
                let _ = std::fs::remove_file(autosave_path(Some(path), &self.autosave_dir));
                self.path = Some(path.to_path_buf());
                self.saved = Some(self.project.clone());
                self.message = Some(format!("saved {}", path.display()));
                self.remember(path);
            }
            Err(e) => self.message = Some(e.to_string()),
        }
    }

    /// Writes the unsaved project to its autosave file now (atomically), if it changed since the
    /// last autosave; the window does this every [`AUTOSAVE_SECONDS`].
    pub fn autosave_now(&mut self) {
        if !self.is_dirty() || self.autosaved.as_ref() == Some(&self.project) {
            return;
        }
        match self
            .project
            .save(&autosave_path(self.path.as_deref(), &self.autosave_dir))
        {
            Ok(()) => self.autosaved = Some(self.project.clone()),
            Err(e) => self.message = Some(format!("autosave: {e}")),
        }
    }

    /// Whether an autosave with unsaved edits was found when the project opened.
    pub fn recovery_available(&self) -> bool {
        self.recovery.is_some()
    }

    /// Takes the found autosave's edits in (as one undoable edit), or discards them (and the file).
    pub fn recover(&mut self, accept: bool) {
        let Some(found) = self.recovery.take() else { return };
        if accept {
            self.edit(|p| *p = found);
        } else {
            let _ = std::fs::remove_file(autosave_path(self.path.as_deref(), &self.autosave_dir));
        }
    }

    fn autosave_tick(&mut self, ctx: &egui::Context) {
        let now = ctx.input(|i| i.time);
        if now - self.autosaved_at >= AUTOSAVE_SECONDS {
            self.autosaved_at = now;
            if self.recovery.is_none() {
                self.autosave_now();
            }
        }
    }

    fn recovery_window(&mut self, ctx: &egui::Context) {
        if self.recovery.is_none() {
            return;
        }
        let mut answer = None;
        egui::Window::new("Recover unsaved changes")
            .collapsible(false)
            .show(ctx, |ui| {
                ui.label(format!(
                    "{} holds changes that were not saved (the editor closed without saving). Recover them?",
                    autosave_path(self.path.as_deref(), &self.autosave_dir).display()
                ));
                ui.horizontal(|ui| {
                    if ui.button("Recover").clicked() {
                        answer = Some(true);
                    }
                    if ui.button("Discard them").clicked() {
                        answer = Some(false);
                    }
                });
            });
        if let Some(a) = answer {
            self.recover(a);
        }
    }

    /// Puts the selected linear muscle's origin at `at` (a point on the skin at rest, cm; the
    /// rig takes it down onto the bone under it): its offset from its landmarks is rewritten, on
    /// the subject's own side of the entry (a point on the left edits the mirrored entry so that
    /// its left copy lies there). `commit`: one undoable edit; else a preview (a drag under way:
    /// the head is rigged with it, the project is unchanged).
    pub fn place_origin(&mut self, at: Vec3, commit: bool) {
        self.last_pick = Some(at);
        let Some(i) = self.selected_muscle.filter(|&i| i < self.project.layout.muscles.len()) else {
            self.message = Some("select a linear muscle to place its origin".into());
            return;
        };
        let layout = &self.project.layout;
        let entry = &layout.muscles[i];
        let Some(origin) = entry.origin.as_ref().filter(|_| entry.kind == LayoutKind::Linear) else {
            self.message = Some(format!("{} has no origin (a ring)", entry.muscle.name()));
            return;
        };
        let lm = &self.rest_landmarks;
        let scale = (lm[layout.scale.from] - lm[layout.scale.to]).length() / layout.scale.reference_cm;
        let mid_x = (27..31).map(|k| lm[k].x).sum::<f32>() / 4.0;
        let offset = origin_offset(at, &origin.at, lm, scale, !entry.midline && at.x > mid_x);
        let mut edited = self.project.layout.clone();
        if let Some(o) = edited.muscles[i].origin.as_mut() {
            o.offset = offset;
        }
        if commit {
            self.edit(|p| p.layout = edited);
        } else {
            let (m, r) = self.status();
            self.poser.rig(edited, self.table.clone(), m, r);
        }
    }

    /// Turns the insertion brush on (with these settings) or off; the heat map shows the painted
    /// weights while it is on.
    pub fn set_brush(&mut self, brush: Option<Brush>) {
        self.brush = brush;
        self.paint_preview = None;
        if brush.is_some() {
            self.pick_origin = false;
        }
        self.show_paint();
    }

    /// The insertion brush, while painting.
    pub fn brush(&self) -> Option<Brush> {
        self.brush
    }

    /// Shows the selected entry's painting (or the drag's preview) in the viewport's heat map.
    fn show_paint(&mut self) {
        let n = self.rest.len();
        let painted = self.paint_preview.clone().or_else(|| {
            self.selected_muscle
                .and_then(|i| self.project.layout.muscles.get(i))
                .and_then(|e| e.painted.clone())
        });
        let on = self.brush.is_some();
        if let Some(v) = self.viewport.as_mut() {
            if on {
                let mut w = vec![0.0f32; n];
                for (i, x) in painted.iter().flat_map(|p| p.weights.iter()).copied() {
                    if let Some(slot) = w.get_mut(i as usize) {
                        *slot = x;
                    }
                }
                v.set_paint(Some(w));
                v.heat = Heat::Painted;
            } else if v.heat == Heat::Painted {
                v.heat = Heat::Off;
            }
        }
    }

    /// One dab of the brush at `at` (a point on the skin at rest, cm) on the selected linear
    /// muscle's painted insertion: every skin point within the radius gains (or, erasing, loses)
    /// `strength` times a smooth falloff `(1 - (d / r)^2)^2`, weights kept in [0, 1] and those
    /// below 0.01 dropped. A dab on the subject's left paints the mirror image (the entry's own
    /// side; the rig mirrors it). `commit`: one undoable edit (re-rigged); else a preview of a drag.
    pub fn paint_at(&mut self, at: Vec3, commit: bool) {
        self.last_pick = Some(at);
        let Some(brush) = self.brush else { return };
        let Some(i) = self.selected_muscle.filter(|&i| i < self.project.layout.muscles.len()) else {
            self.message = Some("select a linear muscle to paint its insertion".into());
            return;
        };
        let entry = &self.project.layout.muscles[i];
        if entry.kind != LayoutKind::Linear {
            self.message = Some(format!(
                "{} is a ring: only a linear muscle's insertion is painted",
                entry.muscle.name()
            ));
            return;
        }
        let n = self.rest.len();
        let mut map: std::collections::BTreeMap<u32, f32> = self
            .paint_preview
            .clone()
            .or_else(|| entry.painted.clone())
            .filter(|p| p.vertex_count == n)
            .map(|p| p.weights.into_iter().collect())
            .unwrap_or_default();
        let lm = &self.rest_landmarks;
        let mid_x = (27..31).map(|k| lm[k].x).sum::<f32>() / 4.0;
        let at = if !entry.midline && at.x > mid_x {
            Vec3::new(2.0 * mid_x - at.x, at.y, at.z)
        } else {
            at
        };
        let r = brush.radius_cm.max(1.0e-3);
        for (k, p) in self.rest.iter().enumerate() {
            let d = (*p - at).length();
            if d >= r {
                continue;
            }
            let t = d / r;
            let dab = brush.strength * (1.0 - t * t).powi(2);
            let w = map.get(&(k as u32)).copied().unwrap_or(0.0);
            let w = if brush.erase { w - dab } else { w + dab }.clamp(0.0, 1.0);
            if w < 0.01 {
                map.remove(&(k as u32));
            } else {
                map.insert(k as u32, w);
            }
        }
        let painted = (!map.is_empty()).then(|| face::rig::PaintedInsertion {
            vertex_count: n,
            weights: map.into_iter().collect(),
        });
        if commit {
            self.paint_preview = None;
            self.edit(|p| p.layout.muscles[i].painted = painted);
        } else {
            let mut edited = self.project.layout.clone();
            edited.muscles[i].painted = painted.clone();
            self.paint_preview = Some(painted.unwrap_or(face::rig::PaintedInsertion {
                vertex_count: n,
                weights: Vec::new(),
            }));
            let (m, r) = self.status();
            self.poser.rig(edited, self.table.clone(), m, r);
        }
        self.show_paint();
    }

    /// The viewport's camera and image size now (for tests that click where a point is drawn).
    pub fn viewport_camera(&self) -> Option<(tension_render::Camera, glam::UVec2)> {
        self.viewport.as_ref().map(|v| (v.camera(), v.image_size()))
    }

    /// The last point picked on the face (at rest, cm).
    pub fn last_pick(&self) -> Option<Vec3> {
        self.last_pick
    }

    /// Turns origin placing by clicking on the face on or off.
    pub fn set_pick_origin(&mut self, on: bool) {
        self.pick_origin = on;
    }

    /// Whether there are edits that would be lost: for a saved project, changes since the save;
    /// for an untitled one, any edit at all.
    pub fn has_unsaved_edits(&self) -> bool {
        if self.path.is_some() {
            self.is_dirty()
        } else {
            self.history.can_undo()
        }
    }

    /// Opens the project at `path`, first asking whether to discard unsaved edits.
    pub fn request_open(&mut self, path: &Path) {
        if self.has_unsaved_edits() {
            self.confirm_open = Some(path.to_path_buf());
        } else {
            self.open(path);
        }
    }

    /// Whether the editor is asking what to do with unsaved edits before the window closes.
    pub fn asks_before_closing(&self) -> bool {
        self.confirm_close
    }

    /// Holds a close of the window while there are unsaved edits, and asks: save (then close),
    /// close without saving, or keep editing.
    fn close_guard(&mut self, ctx: &egui::Context) {
        if ctx.input(|i| i.viewport().close_requested()) && !self.allow_close && self.has_unsaved_edits() {
            ctx.send_viewport_cmd(egui::ViewportCommand::CancelClose);
            self.confirm_close = true;
        }
        if !self.confirm_close {
            return;
        }
        let mut answer = None;
        egui::Window::new("Close the editor?")
            .collapsible(false)
            .show(ctx, |ui| {
                ui.label("The project has unsaved changes.");
                ui.horizontal(|ui| {
                    if ui.button("Save and close").clicked() {
                        answer = Some(0);
                    }
                    if ui.button("Close without saving").clicked() {
                        answer = Some(1);
                    }
                    if ui.button("Keep editing").clicked() {
                        answer = Some(2);
                    }
                });
            });
        match answer {
            Some(0) => match self.path.clone() {
                Some(p) => {
                    self.save_to(&p);
                    self.confirm_close = false;
                    if !self.is_dirty() {
                        self.allow_close = true;
                        ctx.send_viewport_cmd(egui::ViewportCommand::Close);
                    }
                }
                None => {
                    // Untitled: ask where, as Save as does; the window stays.
                    self.confirm_close = false;
                    self.prompt = Some((Prompt::SaveAs, "project.tension.json".into()));
                }
            },
            Some(1) => {
                self.confirm_close = false;
                self.allow_close = true;
                ctx.send_viewport_cmd(egui::ViewportCommand::Close);
            }
            Some(2) => self.confirm_close = false,
            _ => {}
        }
    }

    /// Whether the editor is asking to discard unsaved edits before opening a project.
    pub fn asks_to_discard(&self) -> bool {
        self.confirm_open.is_some()
    }

    /// Writes the project's layout and AU table into the folder `dir` (made if missing) as
    /// `muscles.json` and `table.json`, each atomically: the files `animate --layout` and
    /// `animate --table` (and `fidelity`) read.
    pub fn export_layout(&mut self, dir: &Path) {
        let write = |name: &str, text: String| -> Result<PathBuf, String> {
            std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
            let path = dir.join(name);
            animate::pipeline::write_atomic(&path, text.as_bytes()).map_err(|e| e.to_string())?;
            Ok(path)
        };
        let result = write("muscles.json", self.project.layout.to_json_string())
            .and_then(|l| write("table.json", self.table.to_json_string()).map(|t| (l, t)));
        self.message = Some(match result {
            Ok((l, t)) => format!(
                "exported {} and {} (animate --layout {} --table {})",
                l.display(),
                t.display(),
                l.display(),
                t.display()
            ),
            Err(e) => format!("export layout: {e}"),
        });
    }

    /// Starts a new project on an imported head: `mesh` (OBJ in cm, glTF) with its 68 landmarks
    /// (`landmarks`, or the glTF's extras), the shipped layout and table. The head is read first:
    /// one that does not load, or has no landmarks, is refused with the reason and nothing changes;
    /// so are unsaved changes (save them, or discard them with File > New, first).
    pub fn new_from_head(&mut self, mesh: &Path, landmarks: Option<&Path>) {
        if self.has_unsaved_edits() {
            self.message =
                Some("the project has unsaved changes: save them first (or File > New to discard them)".into());
            return;
        }
        let head = match face::load_head(mesh, landmarks) {
            Ok(h) => h,
            Err(e) => {
                self.message = Some(e.to_string());
                return;
            }
        };
        if head.landmarks.is_none() {
            // Place them by clicking, where there is a device to draw the mesh on.
            match &self.render_state {
                Some(rs) => match LandmarkPlacer::new(head.mesh, mesh.to_path_buf(), &rs.device, &rs.queue) {
                    Ok(p) => {
                        self.placer = Some(p);
                        self.message = Some(format!(
                            "{}: no landmarks: click the 68 on the face, in the order shown",
                            mesh.display()
                        ));
                    }
                    Err(e) => self.message = Some(format!("landmark view: {e}")),
                },
                None => {
                    self.message = Some(format!(
                        "{}: no 68 landmarks: give a landmarks file ({{\"landmarks68\": [68 vertex ids]}})",
                        mesh.display()
                    ))
                }
            }
            return;
        }
        let absolute = |p: &Path| std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf());
        let mut project = Self::fallback_project(None);
        project.head = HeadChoice::Mesh {
            path: absolute(mesh),
            landmarks: landmarks.map(absolute),
        };
        self.replace_project(project, None);
        self.message = Some(format!("new project on {}", mesh.display()));
    }

    /// The landmark placer, while an imported head's landmarks are being clicked.
    pub fn landmark_placer(&self) -> Option<&LandmarkPlacer> {
        self.placer.as_ref()
    }

    /// Writes the placed landmarks beside the mesh (`<mesh>_landmarks.json`) and starts the
    /// project on the head with them.
    pub fn save_placed_landmarks(&mut self) {
        let Some(placer) = &self.placer else { return };
        let mesh = placer.mesh_path.clone();
        let stem = mesh
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let path = mesh.with_file_name(format!("{stem}_landmarks.json"));
        match placer.save(&path) {
            Ok(()) => {
                self.placer = None;
                self.new_from_head(&mesh, Some(&path));
            }
            Err(e) => self.message = Some(format!("landmarks: {e}")),
        }
    }

    fn placer_panel(&mut self, ui: &mut egui::Ui) {
        let (placed, complete) = match &self.placer {
            Some(p) => (p.placed.len(), p.is_complete()),
            None => return,
        };
        ui.label(RichText::new(format!("{} ({placed} of 68 placed)", landmark_hint(placed))).strong());
        ui.horizontal(|ui| {
            if ui.add_enabled(placed > 0, egui::Button::new("Undo landmark")).clicked()
                && let Some(p) = self.placer.as_mut()
            {
                p.undo();
            }
            if ui
                .add_enabled(complete, egui::Button::new("Save landmarks and rig"))
                .clicked()
            {
                self.save_placed_landmarks();
            }
            if ui.button("Cancel").clicked() {
                self.placer = None;
            }
        });
        if let (Some(p), Some(rs)) = (self.placer.as_mut(), &self.render_state)
            && let Err(e) = p.show(ui, rs)
        {
            self.message = Some(format!("landmark view: {e}"));
        }
    }

    fn head_window(&mut self, ctx: &egui::Context) {
        let Some(mut form) = self.head_form.clone() else { return };
        let mut answer = None;
        egui::Window::new("New project from a head")
            .collapsible(false)
            .show(ctx, |ui| {
                ui.label(
                    "A mesh (OBJ in cm, glTF) and its 68 landmarks (JSON; a glTF written by animate carries them).",
                );
                let l = ui.label("Mesh");
                ui.add(egui::TextEdit::singleline(&mut form.mesh).desired_width(320.0))
                    .labelled_by(l.id);
                let l = ui.label("Landmarks");
                ui.add(egui::TextEdit::singleline(&mut form.landmarks).desired_width(320.0))
                    .labelled_by(l.id);
                if let Some(a) = ok_cancel(ui, "Create", "Cancel") {
                    answer = Some(a);
                }
            });
        match answer {
            Some(true) => {
                self.head_form = None;
                let lm = form.landmarks.trim();
                let lm = (!lm.is_empty()).then(|| PathBuf::from(lm));
                self.new_from_head(Path::new(form.mesh.trim()), lm.as_deref());
            }
            Some(false) => self.head_form = None,
            None => self.head_form = Some(form),
        }
    }

    /// The recent projects, newest first (File > Open recent).
    pub fn recent_files(&self) -> &[PathBuf] {
        self.recent.paths()
    }

    /// Puts `path` first in the recent projects.
    fn remember(&mut self, path: &Path) {
        if let Err(e) = self.recent.add(path) {
            self.message = Some(format!("recent projects: {e}"));
        }
    }

    /// Opens the project at `path` in place of this one (the head is rigged again).
    pub fn open(&mut self, path: &Path) {
        match Project::load(path) {
            Ok(project) => {
                self.replace_project(project, Some(path.to_path_buf()));
                self.remember(path);
            }
            Err(e) => self.message = Some(e.to_string()),
        }
    }

    /// Saves the view as it is drawn now (size, camera, style) as a PNG at `path`.
    pub fn export_png(&mut self, path: &Path) {
        let result = match (&mut self.viewport, &self.pose) {
            (Some(v), Some(pose)) => v.export_png(pose, &self.rest, path).map_err(|e| e.to_string()),
            _ => Err("nothing is drawn yet".to_string()),
        };
        self.message = Some(match result {
            Ok(()) => format!("exported {}", path.display()),
            Err(e) => format!("{}: {e}", path.display()),
        });
    }

    /// Starts exporting the project's timeline as PNG frames in `frames` (replaced whole) and an
    /// exact-playback glTF at `gltf` (either may be left out), `width` x `height`, in the view's
    /// camera and style, at the timeline panel's frame rate, through `animate`'s code on a thread
    /// of its own ([`crate::export`]); [`EditorApp::export_progress`] follows it.
    pub fn export_timeline(
        &mut self,
        frames: Option<PathBuf>,
        gltf: Option<PathBuf>,
        width: u32,
        height: u32,
    ) -> Result<(), String> {
        if self.export.is_some() {
            return Err("an export is already under way".into());
        }
        let timeline = self.timeline().ok_or("the project has no timeline")?;
        let face = self.face.as_deref().ok_or("the head is not rigged yet")?.clone();
        if !(16..=8192).contains(&width) || !(16..=8192).contains(&height) {
            return Err(format!("{width}x{height}: the size must be 16-8192 pixels each way"));
        }
        let (view, style) = self
            .viewport
            .as_ref()
            .map_or((View::Front, FaceStyle::Shaded), |v| (v.view, v.style));
        let head = ExportHead {
            face,
            mesh: self.head.mesh().clone(),
            assets: self.head.assets(),
        };
        let request = ExportRequest {
            timeline,
            table: self.table.clone(),
            fps: self.timeline_editor.fps,
            width,
            height,
            view,
            style,
            png_dir: frames,
            gltf,
        };
        self.export = Some(ExportJob::start(head, request)?);
        self.message = Some("exporting the timeline".into());
        Ok(())
    }

    /// Frames written and in all while an export runs.
    pub fn export_progress(&self) -> Option<(usize, usize)> {
        self.export.as_ref().map(ExportJob::progress)
    }

    /// Takes a finished export's result into the message line (the UI calls it every frame).
    pub fn poll_export(&mut self) {
        if self.export.as_ref().is_some_and(ExportJob::is_finished)
            && let Some(job) = self.export.take()
        {
            self.message = Some(match job.join() {
                Ok(m) => m,
                Err(e) => format!("export failed, nothing written: {e}"),
            });
        }
    }

    fn export_window(&mut self, ctx: &egui::Context) {
        if let Some((done, total)) = self.export_progress() {
            egui::Window::new("Exporting").collapsible(false).show(ctx, |ui| {
                ui.label(format!("frame {done} of {total}"));
                ui.add(egui::ProgressBar::new(done as f32 / total.max(1) as f32).show_percentage());
            });
            ctx.request_repaint();
            return;
        }
        let Some(mut form) = self.export_form.clone() else {
            return;
        };
        let mut answer = None;
        egui::Window::new("Export timeline").collapsible(false).show(ctx, |ui| {
            ui.label("PNG frames and an exact-playback glTF, as `animate --timeline` writes them; leave a field empty to skip it.");
            let l = ui.label("Frames folder");
            ui.add(egui::TextEdit::singleline(&mut form.frames).desired_width(320.0))
                .labelled_by(l.id);
            let l = ui.label("glTF file");
            ui.add(egui::TextEdit::singleline(&mut form.gltf).desired_width(320.0))
                .labelled_by(l.id);
            ui.horizontal(|ui| {
                let l = ui.label("Size");
                ui.add(egui::DragValue::new(&mut form.width).range(16..=8192)).labelled_by(l.id);
                ui.label("x");
                ui.add(egui::DragValue::new(&mut form.height).range(16..=8192));
                ui.label(format!("at {} frames/s", self.timeline_editor.fps));
            });
            if let Some(a) = ok_cancel(ui, "Export", "Cancel") {
                answer = Some(a);
            }
        });
        match answer {
            Some(true) => {
                self.export_form = None;
                let path = |s: &str| (!s.trim().is_empty()).then(|| PathBuf::from(s.trim()));
                if let Err(e) = self.export_timeline(path(&form.frames), path(&form.gltf), form.width, form.height) {
                    self.message = Some(format!("export: {e}"));
                }
            }
            Some(false) => self.export_form = None,
            None => self.export_form = Some(form),
        }
    }

    /// Loads a reference shape (a mesh with the head's vertices in the same order, OBJ in cm or
    /// glTF) to compare the pose with: the heat map then shows how far each point is from it.
    pub fn load_reference(&mut self, path: &Path) {
        let loaded = face::load_head(path, None).map_err(|e| e.to_string()).and_then(|h| {
            let n = self.rest.len();
            if h.mesh.positions.len() == n {
                Ok(h.mesh.positions)
            } else {
                Err(format!(
                    "{} vertices, the head has {n}: a reference shape is the head's own mesh, deformed",
                    h.mesh.positions.len()
                ))
            }
        });
        match loaded {
            Ok(r) => {
                if let Some(v) = self.viewport.as_mut() {
                    v.set_reference(Some(r.clone()));
                    v.heat = Heat::Error;
                }
                self.reference = Some(r);
                self.message = Some(format!("reference shape {}", path.display()));
            }
            Err(e) => self.message = Some(format!("{}: {e}", path.display())),
        }
    }

    /// How the pose compares with the reference shape: the largest and the mean distance of a
    /// skin point from it (cm), and the cosine between the pose's displacement from rest and the
    /// reference's (1: the same direction everywhere, as `fidelity` measures it).
    pub fn reference_error(&self) -> Option<(f32, f32, f32)> {
        let r = self.reference.as_ref()?;
        let pose = self.pose.as_ref()?;
        if r.len() != pose.skin.len() || r.len() != self.rest.len() || r.is_empty() {
            return None;
        }
        let d: Vec<f32> = pose.skin.iter().zip(r).map(|(a, b)| (*a - *b).length()).collect();
        let max = d.iter().copied().fold(0.0f32, f32::max);
        let mean = d.iter().sum::<f32>() / d.len() as f32;
        let all = face::fidelity::Region::all(r.len());
        let cos = face::fidelity::cosine(
            &face::fidelity::displacement(&self.rest, &pose.skin),
            &face::fidelity::displacement(&self.rest, r),
            &all,
        );
        Some((max, mean, cos))
    }

    /// Imports a facs JSON timeline or an OpenFace CSV into the project.
    pub fn import_timeline(&mut self, path: &Path) {
        match facs::load_timeline(path, &IntensityScale::default()) {
            Ok(tl) => {
                self.set_timeline(&tl);
                self.timeline_t = 0.0;
            }
            Err(e) => self.message = Some(format!("{}: {e}", path.display())),
        }
    }

    fn timeline(&self) -> Option<Timeline> {
        let v = self.project.timeline.as_ref()?;
        Timeline::from_json_str(&v.to_string()).ok()
    }

    /// Moves the playhead to `t` seconds and poses the face there (one increment, warm-started
    /// from the frame before, as playback solves it).
    pub fn scrub(&mut self, t: f64) {
        let Some(tl) = self.timeline() else { return };
        self.pose_timeline_at(&tl, t);
    }

    /// Moves the playhead to `t` and poses the face there by `tl` (the project's, or a drag's preview).
    fn pose_timeline_at(&mut self, tl: &Timeline, t: f64) {
        self.timeline_t = if t.is_finite() {
            t.clamp(0.0, tl.duration())
        } else {
            0.0
        };
        let (m, r) = tl.sample_status(self.timeline_t, &self.table, &IntensityScale::default());
        self.poser.pose(m, r, 1);
    }

    fn shortcuts(&mut self, ctx: &egui::Context) {
        let (undo, redo, save) = ctx.input_mut(|i| {
            let redo = i.consume_key(egui::Modifiers::COMMAND | egui::Modifiers::SHIFT, egui::Key::Z)
                || i.consume_key(egui::Modifiers::COMMAND, egui::Key::Y);
            let undo = i.consume_key(egui::Modifiers::COMMAND, egui::Key::Z);
            let save = i.consume_key(egui::Modifiers::COMMAND, egui::Key::S);
            (undo, redo, save)
        });
        if undo {
            self.undo();
        }
        if redo {
            self.redo();
        }
        if save {
            match self.path.clone() {
                Some(p) => self.save_to(&p),
                None => self.prompt = Some((Prompt::SaveAs, "project.tension.json".into())),
            }
        }
    }

    fn menu(&mut self, ui: &mut egui::Ui) {
        egui::MenuBar::new().ui(ui, |ui| {
            ui.menu_button("File", |ui| {
                if ui.button("New").clicked() {
                    if self.is_dirty() {
                        self.confirm_discard = Some(Prompt::Open);
                        self.prompt = None;
                    } else {
                        self.new_project();
                    }
                    ui.close();
                }
                if ui.button("New from head…").clicked() {
                    self.head_form = Some(HeadForm::default());
                    ui.close();
                }
                if ui.button("Open…").clicked() {
                    self.prompt = Some((Prompt::Open, String::new()));
                    ui.close();
                }
                let recent = self.recent.paths().to_vec();
                ui.add_enabled_ui(!recent.is_empty(), |ui| {
                    ui.menu_button("Open recent", |ui| {
                        for p in recent {
                            if ui.button(p.display().to_string()).clicked() {
                                self.request_open(&p);
                                ui.close();
                            }
                        }
                    });
                });
                if ui.button("Save").clicked() {
                    match self.path.clone() {
                        Some(p) => self.save_to(&p),
                        None => self.prompt = Some((Prompt::SaveAs, "project.tension.json".into())),
                    }
                    ui.close();
                }
                if ui.button("Save as…").clicked() {
                    let name = self
                        .path
                        .as_ref()
                        .map(|p| p.display().to_string())
                        .unwrap_or_else(|| "project.tension.json".into());
                    self.prompt = Some((Prompt::SaveAs, name));
                    ui.close();
                }
                if ui.button("Import timeline…").clicked() {
                    self.prompt = Some((Prompt::ImportTimeline, String::new()));
                    ui.close();
                }
                if ui.button("Load reference shape…").clicked() {
                    self.prompt = Some((Prompt::LoadReference, String::new()));
                    ui.close();
                }
                if ui.button("Export layout and table…").clicked() {
                    self.prompt = Some((Prompt::ExportLayout, "layout".into()));
                    ui.close();
                }
                if ui.button("Export PNG…").clicked() {
                    self.prompt = Some((Prompt::ExportPng, "frame.png".into()));
                    ui.close();
                }
                if ui
                    .add_enabled(self.timeline().is_some(), egui::Button::new("Export timeline…"))
                    .clicked()
                {
                    self.export_form = Some(ExportForm::default());
                    ui.close();
                }
            });
            ui.menu_button("Edit", |ui| {
                if ui
                    .add_enabled(self.history.can_undo(), egui::Button::new("Undo"))
                    .clicked()
                {
                    self.undo();
                    ui.close();
                }
                if ui
                    .add_enabled(self.history.can_redo(), egui::Button::new("Redo"))
                    .clicked()
                {
                    self.redo();
                    ui.close();
                }
            });
            ui.separator();
            let name = self
                .path
                .as_ref()
                .and_then(|p| p.file_name())
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_else(|| "untitled".into());
            ui.label(format!("{name}{}", if self.is_dirty() { " *" } else { "" }));
            if let Some(m) = &self.message {
                ui.separator();
                ui.label(m.clone());
            }
        });
    }

    fn new_project(&mut self) {
        self.replace_project(Self::fallback_project(None), None);
    }

    /// This window on `project` (saved at `path`) in place of the one it has: the head rigged
    /// again, the device, the autosave folder and the recent projects kept.
    fn replace_project(&mut self, project: Project, path: Option<PathBuf>) {
        let rs = self.render_state.take();
        let dir = self.autosave_dir.clone();
        let recent = std::mem::replace(&mut self.recent, RecentFiles::load(Path::new("")));
        *self = EditorApp::with_project(project, path, rs, dir);
        self.recent = recent;
    }

    fn prompt_window(&mut self, ctx: &egui::Context) {
        if let Some(path) = self.confirm_open.clone() {
            let mut answer = None;
            egui::Window::new("Unsaved changes").collapsible(false).show(ctx, |ui| {
                ui.label(format!(
                    "The project has unsaved changes. Discard them and open {}?",
                    path.display()
                ));
                if let Some(a) = ok_cancel(ui, "Discard and open", "Keep editing") {
                    answer = Some(a);
                }
            });
            match answer {
                Some(true) => {
                    self.confirm_open = None;
                    self.open(&path);
                }
                Some(false) => self.confirm_open = None,
                None => {}
            }
        }
        if let Some(kind) = self.confirm_discard.clone() {
            let mut close = false;
            egui::Window::new("Unsaved changes").collapsible(false).show(ctx, |ui| {
                ui.label("The project has unsaved changes. Discard them?");
                ui.horizontal(|ui| {
                    if ui.button("Discard").clicked() {
                        close = true;
                        if kind == Prompt::Open {
                            self.new_project();
                        }
                    }
                    if ui.button("Cancel").clicked() {
                        close = true;
                    }
                });
            });
            if close {
                self.confirm_discard = None;
            }
        }
        let Some((kind, mut text)) = self.prompt.clone() else {
            return;
        };
        let title = match kind {
            Prompt::Open => "Open project",
            Prompt::SaveAs => "Save project as",
            Prompt::ImportTimeline => "Import timeline (facs JSON or OpenFace CSV)",
            Prompt::ExportPng => "Export the view as PNG",
            Prompt::LoadReference => "Load a reference shape (OBJ or glTF, the head's vertices in its order, cm)",
            Prompt::ExportLayout => "Export the layout and AU table (a folder: muscles.json and table.json)",
        };
        let mut done = None;
        egui::Window::new(title).collapsible(false).show(ctx, |ui| {
            let label = ui.label("Path");
            let edit = ui
                .add(egui::TextEdit::singleline(&mut text).desired_width(360.0))
                .labelled_by(label.id);
            let enter = edit.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
            ui.horizontal(|ui| {
                if ui.button("OK").clicked() || enter {
                    done = Some(true);
                }
                if ui.button("Cancel").clicked() {
                    done = Some(false);
                }
            });
        });
        match done {
            Some(true) => {
                self.prompt = None;
                let path = PathBuf::from(text.trim());
                match kind {
                    Prompt::Open => self.request_open(&path),
                    Prompt::SaveAs => self.save_to(&path),
                    Prompt::ImportTimeline => self.import_timeline(&path),
                    Prompt::ExportPng => self.export_png(&path),
                    Prompt::LoadReference => self.load_reference(&path),
                    Prompt::ExportLayout => self.export_layout(&path),
                }
            }
            Some(false) => self.prompt = None,
            None => self.prompt = Some((kind, text)),
        }
    }

    fn muscles_panel(&mut self, ui: &mut egui::Ui) {
        ui.heading("Muscles");
        let mut select = None;
        egui::ScrollArea::vertical()
            .id_salt("muscle list")
            .max_height(ui.available_height() * 0.45)
            .show(ui, |ui| {
                for (i, e) in self.project.layout.muscles.iter().enumerate() {
                    let side = match (e.midline, e.side) {
                        (true, _) => "midline",
                        (false, None) => "R+L",
                        (false, Some(face::rig::EntrySide::Right)) => "R",
                        (false, Some(face::rig::EntrySide::Left)) => "L",
                    };
                    let text = match &e.name {
                        Some(n) => format!("{i:2} {n} ({}, {side})", e.muscle.name()),
                        None => format!("{i:2} {} ({side})", e.muscle.name()),
                    };
                    if ui.selectable_label(self.selected_muscle == Some(i), text).clicked() {
                        select = Some(i);
                    }
                }
            });
        if let Some(i) = select {
            self.land_name();
            self.selected_muscle = Some(i);
            self.contraction = 0.0;
            self.paint_preview = None;
            if self.brush.is_some() {
                self.show_paint();
            }
        }
        ui.horizontal(|ui| {
            if ui.button("New muscle").clicked() {
                let entry = new_entry();
                self.edit(|p| p.layout.muscles.push(entry));
                self.selected_muscle = Some(self.project.layout.muscles.len() - 1);
            }
            if ui.button("New ring").clicked() {
                let entry = new_ring();
                self.edit(|p| p.layout.muscles.push(entry));
                self.selected_muscle = Some(self.project.layout.muscles.len() - 1);
            }
            if let Some(i) = self.selected_muscle.filter(|&i| i < self.project.layout.muscles.len()) {
                if ui.button("Duplicate").clicked() {
                    self.edit(|p| {
                        let e = p.layout.muscles[i].clone();
                        p.layout.muscles.insert(i + 1, e);
                    });
                    self.selected_muscle = Some(i + 1);
                }
                if ui.button("Delete").clicked() {
                    self.edit(|p| {
                        p.layout.muscles.remove(i);
                    });
                    self.selected_muscle = None;
                }
            }
        });
        ui.separator();
        let Some(i) = self.selected_muscle.filter(|&i| i < self.project.layout.muscles.len()) else {
            ui.label("Select a muscle to edit it.");
            return;
        };
        let mut e = self.project.layout.muscles[i].clone();
        let mut commit = false;
        let mut clear_paint = false;
        egui::ComboBox::from_label("Muscle")
            .selected_text(e.muscle.name())
            .show_ui(ui, |ui| {
                for &m in Muscle::ALL {
                    if m.is_midline() == e.midline && ui.selectable_value(&mut e.muscle, m, m.name()).changed() {
                        commit = true;
                    }
                }
            });
        self.name_box(ui, i, &mut e, &mut commit);
        if !e.midline {
            let name = |s: Option<face::rig::EntrySide>| match s {
                None => "both sides",
                Some(face::rig::EntrySide::Right) => "right side only",
                Some(face::rig::EntrySide::Left) => "left side only",
            };
            egui::ComboBox::from_label("Sides")
                .selected_text(name(e.side))
                .show_ui(ui, |ui| {
                    for side in [
                        None,
                        Some(face::rig::EntrySide::Right),
                        Some(face::rig::EntrySide::Left),
                    ] {
                        if ui.selectable_value(&mut e.side, side, name(side)).changed() {
                            commit = true;
                        }
                    }
                });
        }
        let mut drag =
            |ui: &mut egui::Ui, label: &str, v: &mut f32, range: std::ops::RangeInclusive<f32>, speed: f64| {
                ui.horizontal(|ui| {
                    let l = ui.label(label);
                    let r = ui
                        .add(egui::DragValue::new(v).range(range).speed(speed).max_decimals(3))
                        .labelled_by(l.id);
                    if r.drag_stopped() || (r.changed() && !r.dragged()) {
                        commit = true;
                    }
                });
            };
        drag(ui, "Max force", &mut e.max_force, 0.0..=50.0, 0.02);
        drag(ui, "Head radius cm", &mut e.head_radius_cm, 0.05..=5.0, 0.01);
        let mut fibers = e.fibers as f32;
        drag(ui, "Fibres", &mut fibers, 1.0..=64.0, 0.1);
        e.fibers = fibers.round().clamp(1.0, 64.0) as u32;
        match e.kind {
            LayoutKind::Linear => {
                drag(ui, "Spread cm", &mut e.spread_cm, 0.0..=10.0, 0.01);
                if e.origin.is_some()
                    && ui
                        .toggle_value(&mut self.pick_origin, "Place origin on the face")
                        .on_hover_text("click or drag on the face: the origin goes onto the bone under that point")
                        .changed()
                    && self.pick_origin
                {
                    self.set_brush(None);
                }
                let mut painting = self.brush.is_some();
                if ui
                    .toggle_value(&mut painting, "Paint insertion")
                    .on_hover_text("click or drag on the face to paint where this muscle pulls the skin")
                    .changed()
                {
                    self.set_brush(painting.then(Brush::default));
                }
                if let Some(mut brush) = self.brush {
                    ui.horizontal(|ui| {
                        let l = ui.label("Brush radius cm");
                        ui.add(egui::DragValue::new(&mut brush.radius_cm).range(0.1..=5.0).speed(0.01))
                            .labelled_by(l.id);
                        let l = ui.label("Strength");
                        ui.add(egui::DragValue::new(&mut brush.strength).range(0.01..=1.0).speed(0.01))
                            .labelled_by(l.id);
                        ui.toggle_value(&mut brush.erase, "Erase");
                    });
                    self.brush = Some(brush);
                    if e.painted.is_some() && ui.button("Clear painting").clicked() {
                        clear_paint = true;
                    }
                    let n = e.painted.as_ref().map_or(0, |p| p.weights.len());
                    ui.label(format!("{n} skin points painted"));
                }
                for (name, a) in [("Insertion", e.insertion.as_mut()), ("Origin", e.origin.as_mut())] {
                    if let Some(a) = a {
                        for (k, axis) in ["x", "y", "z"].iter().enumerate() {
                            drag(ui, &format!("{name} {axis} cm"), &mut a.offset[k], -20.0..=20.0, 0.01);
                        }
                    }
                }
            }
            LayoutKind::Sphincter => {
                if let Some(a) = e.centre.as_mut() {
                    for (k, axis) in ["x", "y", "z"].iter().enumerate() {
                        drag(ui, &format!("Centre {axis} cm"), &mut a.offset[k], -20.0..=20.0, 0.01);
                    }
                }
                if let Some(ax) = e.semi_axes_cm.as_mut() {
                    drag(ui, "Semi-axis x cm", &mut ax[0], 0.1..=20.0, 0.01);
                    drag(ui, "Semi-axis y cm", &mut ax[1], 0.1..=20.0, 0.01);
                }
            }
        }
        if clear_paint {
            e.painted = None;
            commit = true;
        }
        if commit && e != self.project.layout.muscles[i] {
            self.edit(|p| p.layout.muscles[i] = e);
        }
        ui.separator();
        ui.horizontal(|ui| {
            let l = ui.label("Contraction");
            let r = ui
                .add(egui::Slider::new(&mut self.contraction, 0.0..=1.0))
                .labelled_by(l.id);
            if r.changed() {
                self.request_pose(1);
            }
        });
    }

    /// Lands a name still being typed when the selection moves on.
    fn land_name(&mut self) {
        if let Some((k, text)) = self.name_edit.take()
            && let Some(e) = self.project.layout.muscles.get(k)
        {
            let name = typed_name(&text);
            if name != e.name {
                self.edit(|p| p.layout.muscles[k].name = name);
            }
        }
    }

    /// The selected entry's name: typed into a box, landing (one undoable edit) on Enter or when
    /// the box loses focus; emptied, the entry goes by its muscle's name again.
    fn name_box(&mut self, ui: &mut egui::Ui, i: usize, e: &mut MuscleEntry, commit: &mut bool) {
        if self.name_edit.as_ref().is_none_or(|(k, _)| *k != i) {
            self.name_edit = Some((i, e.name.clone().unwrap_or_default()));
        }
        let Some((_, text)) = self.name_edit.as_mut() else {
            return;
        };
        ui.horizontal(|ui| {
            let l = ui.label("Name");
            let r = ui
                .add(
                    egui::TextEdit::singleline(text)
                        .hint_text(e.muscle.name())
                        .char_limit(face::rig::layout::MAX_NAME)
                        .desired_width(180.0),
                )
                .labelled_by(l.id);
            if r.lost_focus() {
                let name = typed_name(text);
                if name != e.name {
                    e.name = name;
                    *commit = true;
                }
            }
        });
    }

    fn aus_panel(&mut self, ui: &mut egui::Ui) {
        ui.heading("Action units");
        let mut text = self.notation.clone();
        ui.horizontal(|ui| {
            let l = ui.label("Notation");
            let r = ui
                .add(egui::TextEdit::singleline(&mut text).desired_width(160.0))
                .labelled_by(l.id);
            let enter = r.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
            if ui.button("Pose").clicked() || enter {
                self.pose_notation(&text.clone());
            } else {
                self.notation = text.clone();
            }
        });
        if let Some(err) = &self.notation_error {
            ui.label(RichText::new(err.clone()).color(Color32::from_rgb(230, 80, 60)));
        }
        ui.separator();
        ui.horizontal(|ui| {
            ui.label("Sliders pose");
            for (side, name) in [
                (PoseSide::Both, "both sides"),
                (PoseSide::Right, "R"),
                (PoseSide::Left, "L"),
            ] {
                ui.selectable_value(&mut self.slider_side, side, name);
            }
        });
        let slider_side = self.slider_side;
        let current = self.project.intensities();
        egui::ScrollArea::vertical()
            .id_salt("au list")
            .max_height(ui.available_height() * 0.55)
            .show(ui, |ui| {
                for info in facs::catalogue() {
                    let Some(au) = ActionUnit::new(info.number) else {
                        continue;
                    };
                    let driven = info.kind == AuKind::Contraction && !self.table.row(au).is_empty();
                    if !driven && !matches!(au.number(), 26 | 27 | 43 | 45) {
                        continue;
                    }
                    ui.horizontal(|ui| {
                        let selected = self.selected_au == Some(au);
                        if ui
                            .selectable_label(selected, format!("AU{} {}", au.number(), info.name))
                            .clicked()
                        {
                            self.selected_au = Some(au);
                        }
                    });
                    // One side where the AU can be scored on one (a bilateral one stays both).
                    let side = if info.unilateral { slider_side } else { PoseSide::Both };
                    let mut both = current.get(au, side.laterality());
                    ui.horizontal(|ui| {
                        let l = ui.label(format!("AU{} intensity", au.number()));
                        let r = ui.add(egui::Slider::new(&mut both, 0.0..=1.0)).labelled_by(l.id);
                        if r.changed() {
                            let v = both;
                            let before = self.project.clone();
                            set_pose_value(&mut self.project, au, side, v);
                            if r.dragged() {
                                // Live while dragging: one increment each move, recorded on release.
                                self.after_change(&before, 1);
                                self.history.record(before);
                            } else {
                                self.history.record(before.clone());
                                self.after_change(&before, 4);
                            }
                        }
                    });
                }
            });
        ui.separator();
        let Some(au) = self.selected_au else {
            ui.label("Select an AU to edit its muscles.");
            return;
        };
        ui.label(format!("AU {} drives:", au.number()));
        let mut row = self.table.row(au).to_vec();
        let mut changed = false;
        for w in &mut row {
            ui.horizontal(|ui| {
                let l = ui.label(w.muscle.name());
                let r = ui.add(egui::Slider::new(&mut w.weight, 0.0..=1.0)).labelled_by(l.id);
                if r.drag_stopped() || (r.changed() && !r.dragged()) {
                    changed = true;
                }
            });
        }
        if changed {
            let mut table = self.table.clone();
            table.set_row(au, row);
            self.edit(|p| p.set_table(&table));
        }
    }

    fn timeline_panel(&mut self, ui: &mut egui::Ui) {
        let tl = self.timeline();
        let mut actions = self.timeline_editor.ui(ui, tl.as_ref(), self.timeline_t, self.playing);
        if self.playing
            && let Some(tl) = &tl
        {
            actions.extend(self.timeline_editor.play_step(ui, self.timeline_t, tl.duration()));
            ui.ctx().request_repaint();
        }
        for action in actions {
            self.timeline_action(action);
        }
    }

    /// Applies what the timeline panel asked for.
    pub fn timeline_action(&mut self, action: TimelineAction) {
        match action {
            TimelineAction::Scrub(t) => self.scrub(t),
            TimelineAction::Replace(tl) => {
                self.set_timeline(&tl);
                self.scrub(self.timeline_t);
            }
            TimelineAction::Preview(tl) => self.pose_timeline_at(&tl, self.timeline_t),
            TimelineAction::Play(on) => self.playing = on,
            TimelineAction::New => self.set_timeline(&Timeline::new()),
            TimelineAction::Import => self.prompt = Some((Prompt::ImportTimeline, String::new())),
        }
    }

    /// Replaces the project's timeline (one undoable edit).
    pub fn set_timeline(&mut self, tl: &Timeline) {
        let value = serde_json::from_str(&tl.to_json_string()).unwrap_or(serde_json::Value::Null);
        self.edit(|p| p.timeline = Some(value));
    }

    /// The project's timeline, if it has one that reads.
    pub fn project_timeline(&self) -> Option<Timeline> {
        self.timeline()
    }

    /// The playhead, seconds.
    pub fn playhead(&self) -> f64 {
        self.timeline_t
    }

    /// The timeline panel's state (selection, playback settings).
    pub fn timeline_editor(&self) -> &TimelineEditor {
        &self.timeline_editor
    }

    fn view_bar(&mut self, ui: &mut egui::Ui) {
        let has_reference = self.reference.is_some();
        let reference_error = self.reference_error();
        let Some(v) = self.viewport.as_mut() else { return };
        ui.horizontal(|ui| {
            for view in View::ALL {
                if ui.selectable_label(v.view == view, view.name()).clicked() {
                    v.set_view(view);
                }
            }
            ui.separator();
            for style in FaceStyle::ALL {
                if ui.selectable_label(v.style == style, style.name()).clicked() {
                    v.style = style;
                }
            }
            ui.separator();
            let mut lm = v.show_landmarks();
            if ui.checkbox(&mut lm, "Landmarks").changed() {
                v.set_show_landmarks(lm);
            }
            let mut heat = v.heat == Heat::Displacement;
            if ui.checkbox(&mut heat, "Heat map").changed() {
                v.heat = if heat { Heat::Displacement } else { Heat::Off };
            }
            let mut error = v.heat == Heat::Error;
            if ui
                .add_enabled(has_reference, egui::Checkbox::new(&mut error, "Error"))
                .changed()
            {
                v.heat = if error { Heat::Error } else { Heat::Off };
            }
        });
        if let Some((max, mean, cos)) = reference_error {
            ui.label(format!(
                "reference: largest {max:.3} cm, mean {mean:.3} cm from it; cosine of the displacements {cos:.3}"
            ));
        }
    }
}

/// The notation of the project's pose (intensity letters where a value is one of A-E).
fn project_notation(p: &Project) -> String {
    p.intensities()
        .to_au_set(&IntensityScale::default())
        .map(|s| s.to_string())
        .unwrap_or_default()
}

fn set_pose_value(p: &mut Project, au: ActionUnit, side: PoseSide, v: f32) {
    p.pose.retain(|x| !(x.au == au.number() && x.side == side));
    if v > 0.0 {
        p.pose.push(PoseAu {
            au: au.number(),
            side,
            value: v,
        });
    }
}

/// A typed entry name as the layout keeps it: control characters dropped, trimmed, none if
/// blank.
fn typed_name(text: &str) -> Option<String> {
    let kept: String = text.chars().filter(|c| !c.is_control()).collect();
    let kept = kept.trim();
    (!kept.is_empty()).then(|| kept.to_string())
}

/// Whether two layouts pull the same way: equal but for the entries' names and notes (which
/// need no new rig).
fn same_physics(a: &face::rig::MuscleLayout, b: &face::rig::MuscleLayout) -> bool {
    let bare = |l: &face::rig::MuscleLayout| {
        let mut l = l.clone();
        for e in &mut l.muscles {
            e.name = None;
            e.note = None;
        }
        l
    };
    a.muscles.len() == b.muscles.len() && bare(a) == bare(b)
}

/// A new linear muscle on the right cheek (mirrored): from below the eye to the mouth corner.
fn new_entry() -> MuscleEntry {
    MuscleEntry {
        muscle: Muscle::ZygomaticusMinor,
        name: None,
        kind: LayoutKind::Linear,
        origin: Some(Anchor {
            at: vec![41],
            offset: [-0.5, -1.0, -0.8],
        }),
        insertion: Some(Anchor {
            at: vec![48],
            offset: [0.0, 0.3, 0.0],
        }),
        centre: None,
        semi_axes_cm: None,
        normal: None,
        arc_deg: None,
        fibers: 2,
        spread_cm: 0.5,
        head_radius_cm: 0.45,
        max_force: 0.5,
        midline: false,
        side: None,
        note: Some("added in the editor".into()),
        painted: None,
    }
}

/// A new sphincter entry: a ring round the right eye (mirrored to the left), whole, 8 fibres.
fn new_ring() -> MuscleEntry {
    MuscleEntry {
        muscle: Muscle::OrbicularisOculiPalpebral,
        name: None,
        kind: LayoutKind::Sphincter,
        origin: None,
        insertion: None,
        centre: Some(Anchor {
            at: vec![36, 37, 38, 39, 40, 41],
            offset: [0.0, 0.0, 0.0],
        }),
        semi_axes_cm: Some([2.2, 1.6]),
        normal: None,
        arc_deg: None,
        fibers: 8,
        spread_cm: 0.0,
        head_radius_cm: 0.4,
        max_force: 0.4,
        midline: false,
        side: None,
        note: Some("added in the editor".into()),
        painted: None,
    }
}

impl eframe::App for EditorApp {
    /// The panels' colour: the panels themselves are left unfilled (see `ui`).
    fn clear_color(&self, visuals: &egui::Visuals) -> [f32; 4] {
        visuals.panel_fill.to_normalized_gamma_f32()
    }

    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let ctx = ui.ctx().clone();
        self.poll();
        self.shortcuts(&ctx);
        // The panels are not filled: the window is cleared to their colour (`clear_color`)
        // instead, which costs a software rasterizer (lavapipe) nothing, where filling them
        // shaded a million pixels a frame, more than half of painting the window.
        let (mut side, mut central) = (
            egui::Frame::side_top_panel(ui.style()),
            egui::Frame::central_panel(ui.style()),
        );
        if !self.fill_panels {
            side = side.fill(egui::Color32::TRANSPARENT);
            central = central.fill(egui::Color32::TRANSPARENT);
        }
        egui::Panel::top("menu").frame(side).show(ui, |ui| self.menu(ui));
        egui::Panel::left("muscles")
            .frame(side)
            .default_size(260.0)
            .show(ui, |ui| self.muscles_panel(ui));
        egui::Panel::right("aus")
            .frame(side)
            .default_size(280.0)
            .show(ui, |ui| self.aus_panel(ui));
        egui::Panel::bottom("timeline")
            .frame(side)
            .show(ui, |ui| self.timeline_panel(ui));
        egui::CentralPanel::default().frame(central).show(ui, |ui| {
            if self.placer.is_some() {
                self.placer_panel(ui);
                return;
            }
            self.view_bar(ui);
            let on = match self.face.as_ref().map(|f| f.solver().config().backend) {
                Some(tension_core::Backend::Gpu) => "the GPU",
                _ => "the CPU",
            };
            let status = if self.busy() {
                format!("solving on {on}…")
            } else {
                format!("solved on {on} ({} sweeps in the last increment)", self.last_sweeps)
            };
            ui.label(status).on_hover_text(&self.solver);
            let mut picked = None;
            match (&mut self.viewport, &self.pose, &self.render_state) {
                (Some(v), Some(pose), Some(rs)) => {
                    let picking = self.pick_origin || self.brush.is_some();
                    v.picking = picking;
                    match v.show(ui, rs, pose, self.pose_id, &self.rest) {
                        Ok(r) if picking && (r.clicked() || r.dragged() || r.drag_stopped()) => {
                            let done = r.clicked() || r.drag_stopped();
                            let hit = match (r.interact_pointer_pos(), self.face.as_deref()) {
                                (Some(p), Some(face)) => {
                                    let ray = v.ray_at(r.rect, p, ui.ctx().pixels_per_point());
                                    pick_rest_point(&pose.skin, &self.rest, face.triangles(), &ray)
                                }
                                _ => None,
                            };
                            // A release where the pointer has gone commits the point the drag reached.
                            picked = hit.or(if done { self.last_pick } else { None }).map(|h| (h, done));
                        }
                        Ok(_) => {}
                        Err(e) => self.message = Some(format!("viewport: {e}")),
                    }
                }
                (_, _, None) => {
                    ui.label("No wgpu device: the editor needs eframe's wgpu renderer.");
                }
                _ => {
                    ui.label("Rigging the head…");
                }
            }
            if let Some((at, done)) = picked {
                if self.brush.is_some() {
                    self.paint_at(at, done);
                } else {
                    self.place_origin(at, done);
                }
            }
        });
        self.prompt_window(&ctx);
        self.recovery_window(&ctx);
        self.poll_export();
        self.export_window(&ctx);
        self.head_window(&ctx);
        self.close_guard(&ctx);
        self.autosave_tick(&ctx);
        if self.busy() {
            ctx.request_repaint();
        }
        self.take_screenshot(&ctx);
    }
}

impl EditorApp {
    /// With `--screenshot`: once the face is solved and drawn and a few frames have settled the
    /// layout, asks for a screenshot, saves it as PNG and closes the window.
    fn take_screenshot(&mut self, ctx: &egui::Context) {
        let Some(path) = self.screenshot.clone() else { return };
        let drawn = self.viewport.as_ref().is_some_and(|v| v.frames_drawn > 0);
        if self.busy() || !drawn {
            self.idle_frames = 0;
            ctx.request_repaint();
            return;
        }
        self.idle_frames += 1;
        if self.idle_frames == 3 {
            // A screenshot run closes without asking about unsaved edits (an imported timeline).
            self.allow_close = true;
            let c = ctx.clone();
            ctx.request_screenshot(move |image| {
                let [w, h] = image.size;
                let pixels: Vec<u8> = image.pixels.iter().flat_map(|p| p.to_array()).collect();
                let saved = image::RgbaImage::from_raw(w as u32, h as u32, pixels)
                    .ok_or_else(|| "the screenshot has the wrong size".to_string())
                    .and_then(|img| tension_render::save_png_atomic(&img, &path).map_err(|e| e.to_string()));
                match saved {
                    Ok(()) => eprintln!("editor: saved the window to {}", path.display()),
                    Err(e) => {
                        eprintln!("editor: error: {}: {e}", path.display());
                        std::process::exit(1);
                    }
                }
                c.send_viewport_cmd(egui::ViewportCommand::Close);
                c.request_repaint();
            });
        }
        ctx.request_repaint();
    }
}

/// A row of two buttons; `Some(true)` when the first is clicked, `Some(false)` for the second.
fn ok_cancel(ui: &mut egui::Ui, ok: &str, cancel: &str) -> Option<bool> {
    ui.horizontal(|ui| {
        if ui.button(ok).clicked() {
            Some(true)
        } else if ui.button(cancel).clicked() {
            Some(false)
        } else {
            None
        }
    })
    .inner
}

/// The point at rest under `ray` on the skin drawn at `skin` (same triangles): the hit on the drawn
/// skin, carried to the rest mesh by its barycentric weights.
pub fn pick_rest_point(
    skin: &[Vec3],
    rest: &[Vec3],
    triangles: &[[u32; 3]],
    ray: &tension_render::Ray,
) -> Option<Vec3> {
    if rest.len() != skin.len() {
        return None;
    }
    let hit = tension_render::pick_triangle(&tension_render::MeshInput::new(skin, triangles), ray)?;
    let t = triangles.get(hit.triangle)?;
    let b = hit.barycentric;
    Some(rest[t[0] as usize] * b.x + rest[t[1] as usize] * b.y + rest[t[2] as usize] * b.z)
}

/// The layout offset (cm at the reference scale) that puts an anchor on landmarks `at` at `point`
/// on a head with landmarks `lm` and layout scale `scale`; `mirror`: the point is on the subject's
/// left, so the offset is the one whose mirrored copy lies there (as the rig mirrors entries).
pub fn origin_offset(point: Vec3, at: &[usize], lm: &[Vec3; 68], scale: f32, mirror: bool) -> [f32; 3] {
    if at.is_empty() || scale.is_nan() || scale <= 0.0 {
        return [0.0; 3];
    }
    let ids = at
        .iter()
        .map(|&i| if mirror { face::Landmarks68::mirror(i) } else { i });
    let base = ids.map(|i| lm[i.min(67)]).sum::<Vec3>() / at.len() as f32;
    let mut off = (point - base) / scale;
    if mirror {
        off.x = -off.x;
    }
    off.to_array()
}
