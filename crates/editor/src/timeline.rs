//! The timeline panel: a track per AU and side, events you add, drag, resize and delete, a playhead
//! to scrub, play, pause, loop and the frame rate.
//!
//! The panel does not own the timeline: it draws the project's and hands back [`TimelineAction`]s
//! that the app applies (an edit is one undoable change of the project; a drag shows its preview
//! live and becomes one edit when the button is let go). The time arithmetic of the edits is plain
//! functions ([`moved`], [`with_onset`], [`with_offset`], [`new_event`]) so it is tested on its own.

use egui::{Color32, Pos2, Rect, Sense, Stroke, StrokeKind, Vec2};
use facs::{ActionUnit, Event, Intensity, Laterality, Peak, Timeline};

/// Height of one track, points.
pub const TRACK_HEIGHT: f32 = 22.0;
/// Width of the labels left of the tracks, points.
const LABEL_WIDTH: f32 = 64.0;
/// Height of the time ruler above the tracks, points.
const RULER_HEIGHT: f32 = 18.0;
/// Width of an event's onset and offset handles, points.
const HANDLE_WIDTH: f32 = 7.0;
/// The shortest span the tracks show, seconds.
const MIN_SPAN_S: f64 = 2.0;
/// The shortest rise, apex or fall an edit leaves, seconds.
pub const MIN_PHASE_S: f64 = 0.02;

/// What the panel asks the app to do.
#[derive(Clone, Debug, PartialEq)]
pub enum TimelineAction {
    /// Move the playhead there and pose the face (seconds).
    Scrub(f64),
    /// Replace the project's timeline (one undoable edit).
    Replace(Timeline),
    /// Pose the face at the playhead with this timeline, without editing the project (a drag
    /// under way).
    Preview(Timeline),
    /// Start or stop playing.
    Play(bool),
    /// Start an empty timeline.
    New,
    /// Open the import prompt.
    Import,
}

/// Which part of an event a drag holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Grip {
    /// The whole event: every time shifts.
    Body,
    /// The onset (the rise starts): the rise lengthens or shortens.
    Onset,
    /// The offset (back to neutral): the fall lengthens or shortens.
    Offset,
}

#[derive(Clone, Debug)]
struct Drag {
    event: usize,
    grip: Grip,
    original: Event,
    press_x: f32,
}

/// The panel's own state: selection, a drag under way, playback settings, the new event's fields.
#[derive(Clone, Debug)]
pub struct TimelineEditor {
    /// The selected event (index into the timeline's events).
    pub selected: Option<usize>,
    drag: Option<Drag>,
    /// Start again from 0 at the end.
    pub looping: bool,
    /// Frames per second: playback poses the face at this rate, as `animate --fps` does.
    pub fps: f64,
    /// Where playback is between frames, seconds.
    clock: f64,
    new_au: String,
    new_side: Laterality,
    new_peak: Intensity,
    /// Why the last "Add event" did not add one.
    new_error: Option<String>,
}

impl Default for TimelineEditor {
    fn default() -> Self {
        Self {
            selected: None,
            drag: None,
            looping: true,
            fps: 30.0,
            clock: 0.0,
            new_au: "12".into(),
            new_side: Laterality::Both,
            new_peak: Intensity::C,
            new_error: None,
        }
    }
}

/// `event` shifted by `dt` seconds, no earlier than time 0.
pub fn moved(event: &Event, dt: f64) -> Event {
    let dt = dt.max(-event.onset);
    Event {
        onset: event.onset + dt,
        apex_start: event.apex_start + dt,
        apex_end: event.apex_end + dt,
        offset: event.offset + dt,
        ..*event
    }
}

/// `event` with its onset at `onset` (kept at or after 0 and at least [`MIN_PHASE_S`] before the apex).
pub fn with_onset(event: &Event, onset: f64) -> Event {
    let latest = (event.apex_start - MIN_PHASE_S).max(0.0);
    Event {
        onset: onset.clamp(0.0, latest),
        ..*event
    }
}

/// `event` with its offset at `offset` (at least [`MIN_PHASE_S`] after the apex ends).
pub fn with_offset(event: &Event, offset: f64) -> Event {
    Event {
        offset: offset.max(event.apex_end + MIN_PHASE_S),
        ..*event
    }
}

/// A new event of `au` on `side` peaking at `peak`, starting at `t`: a 0.25 s rise, 0.5 s at the
/// apex and a 0.25 s fall. An error says why the AU cannot be scored so (no such AU, or a side
/// for one that cannot have one).
pub fn new_event(au: &str, side: Laterality, peak: Intensity, t: f64) -> Result<Event, String> {
    let number: u8 = au
        .trim()
        .trim_start_matches(['A', 'a'])
        .trim_start_matches(['U', 'u'])
        .parse()
        .map_err(|_| format!("`{}` is not an AU number", au.trim()))?;
    let unit = ActionUnit::new(number).ok_or_else(|| format!("there is no AU {number}"))?;
    let t = if t.is_finite() { t.max(0.0) } else { 0.0 };
    Event::new(unit, side, Peak::Letter(peak), t, t + 0.25, t + 0.75, t + 1.0).map_err(|e| e.to_string())
}

/// The tracks the events fall on: each AU and side once, in AU order (both sides, then L, R, U).
pub fn tracks(timeline: &Timeline) -> Vec<(ActionUnit, Laterality)> {
    let mut rows: Vec<(ActionUnit, Laterality)> = timeline.events.iter().map(|e| (e.au, e.side)).collect();
    rows.extend(timeline.tracks.iter().map(|t| (t.au, t.side)));
    rows.sort_by_key(|&(au, side)| (au.number(), side_order(side)));
    rows.dedup();
    rows
}

fn side_order(side: Laterality) -> u8 {
    match side {
        Laterality::Both => 0,
        Laterality::Left => 1,
        Laterality::Right => 2,
        Laterality::Unilateral => 3,
    }
}

/// The label of a track, `AU12`, `AU12 L`.
pub fn track_label(au: ActionUnit, side: Laterality) -> String {
    match side {
        Laterality::Both => format!("AU{}", au.number()),
        Laterality::Left => format!("AU{} L", au.number()),
        Laterality::Right => format!("AU{} R", au.number()),
        Laterality::Unilateral => format!("AU{} U", au.number()),
    }
}

/// The accessible label of event `index`: `event 1: AU12 L`.
pub fn event_label(index: usize, event: &Event) -> String {
    format!("event {}: {}", index + 1, track_label(event.au, event.side))
}

impl TimelineEditor {
    /// The playhead's frame: `t` snapped down to the frame grid of [`TimelineEditor::fps`].
    pub fn frame_time(&self, t: f64) -> f64 {
        if self.fps > 0.0 {
            (t * self.fps + 1.0e-9).floor() / self.fps
        } else {
            t
        }
    }

    /// Advances playback by `dt` seconds of wall clock from the playhead `t` over a timeline of
    /// `duration`: the next time to pose (on the frame grid), or `None` when the frame is the same;
    /// at the end it starts again from 0 when looping, else it stops there (and says so).
    pub fn advance(&mut self, t: f64, dt: f64, duration: f64) -> (Option<f64>, bool) {
        if self.clock < t || self.clock - t > 1.0 {
            self.clock = t;
        }
        self.clock += dt.max(0.0);
        let mut keep_playing = true;
        if self.clock > duration {
            if self.looping && duration > 0.0 {
                self.clock = 0.0;
            } else {
                self.clock = duration;
                keep_playing = false;
            }
        }
        let frame = self.frame_time(self.clock).min(duration);
        let changed = (frame - t).abs() > 1.0e-9 || !keep_playing;
        (changed.then_some(frame), keep_playing)
    }

    /// The panel. `timeline` is the project's, `t` the playhead; what to do comes back.
    pub fn ui(&mut self, ui: &mut egui::Ui, timeline: Option<&Timeline>, t: f64, playing: bool) -> Vec<TimelineAction> {
        let mut actions = Vec::new();
        let Some(timeline) = timeline else {
            ui.horizontal(|ui| {
                ui.label("No timeline.");
                if ui.button("New timeline").clicked() {
                    actions.push(TimelineAction::New);
                }
                if ui.button("Import…").clicked() {
                    actions.push(TimelineAction::Import);
                }
            });
            return actions;
        };
        if self.selected.is_some_and(|s| s >= timeline.events.len()) {
            self.selected = None;
        }
        // What is drawn: the drag's preview, or the project's timeline.
        let mut shown = timeline.clone();
        let duration = timeline.duration();
        ui.horizontal(|ui| {
            if ui.button(if playing { "Pause" } else { "Play" }).clicked() {
                actions.push(TimelineAction::Play(!playing));
            }
            ui.checkbox(&mut self.looping, "Loop");
            let l = ui.label("fps");
            ui.add(egui::DragValue::new(&mut self.fps).range(1.0..=240.0).speed(0.5))
                .labelled_by(l.id);
            let mut head = t;
            let l = ui.label("Playhead s");
            let r = ui
                .add(egui::Slider::new(&mut head, 0.0..=duration.max(1.0e-3)))
                .labelled_by(l.id);
            if r.changed() {
                actions.push(TimelineAction::Play(false));
                actions.push(TimelineAction::Scrub(head));
            }
            // Events and sampled curves (an OpenFace CSV's) both fall on the AU-and-side rows.
            let sampled = match timeline.tracks.len() {
                0 => String::new(),
                n => format!(" and {n} sampled curves"),
            };
            ui.label(format!(
                "of {duration:.2} s, {} events{sampled} on {} tracks",
                timeline.events.len(),
                tracks(timeline).len()
            ));
        });
        ui.horizontal(|ui| {
            let l = ui.label("New event AU");
            ui.add(egui::TextEdit::singleline(&mut self.new_au).desired_width(36.0))
                .labelled_by(l.id);
            egui::ComboBox::from_id_salt("new event side")
                .selected_text(match self.new_side {
                    Laterality::Both => "both sides",
                    Laterality::Left => "L",
                    Laterality::Right => "R",
                    Laterality::Unilateral => "U",
                })
                .show_ui(ui, |ui| {
                    ui.selectable_value(&mut self.new_side, Laterality::Both, "both sides");
                    ui.selectable_value(&mut self.new_side, Laterality::Left, "L");
                    ui.selectable_value(&mut self.new_side, Laterality::Right, "R");
                });
            egui::ComboBox::from_id_salt("new event peak")
                .selected_text(format!("peak {:?}", self.new_peak))
                .show_ui(ui, |ui| {
                    for l in [Intensity::A, Intensity::B, Intensity::C, Intensity::D, Intensity::E] {
                        ui.selectable_value(&mut self.new_peak, l, format!("peak {l:?}"));
                    }
                });
            if ui.button("Add event").clicked() {
                match new_event(&self.new_au, self.new_side, self.new_peak, t) {
                    Ok(e) => {
                        self.new_error = None;
                        let mut tl = timeline.clone();
                        tl.push_event(e);
                        self.selected = Some(tl.events.len() - 1);
                        actions.push(TimelineAction::Replace(tl));
                    }
                    Err(why) => self.new_error = Some(why),
                }
            }
            let delete = ui.add_enabled(self.selected.is_some(), egui::Button::new("Delete event"));
            let key = self.selected.is_some()
                && ui.memory(|m| m.focused().is_none())
                && ui.input_mut(|i| i.consume_key(egui::Modifiers::NONE, egui::Key::Delete));
            if (delete.clicked() || key)
                && let Some(s) = self.selected.take()
            {
                let mut tl = timeline.clone();
                tl.events.remove(s);
                actions.push(TimelineAction::Replace(tl));
            }
            if let Some(why) = &self.new_error {
                ui.colored_label(Color32::from_rgb(220, 80, 60), why);
            }
        });
        if let Some(s) = self.selected
            && let Some(e) = shown.events.get(s).copied()
        {
            // The selected event's times and peak, to type exactly.
            let mut ed = e;
            let mut typed = false;
            ui.horizontal(|ui| {
                ui.label(format!("{}:", event_label(s, &e)));
                for (name, v) in [
                    ("onset", &mut ed.onset),
                    ("apex from", &mut ed.apex_start),
                    ("apex to", &mut ed.apex_end),
                    ("offset", &mut ed.offset),
                ] {
                    let l = ui.label(name);
                    typed |= ui
                        .add(egui::DragValue::new(v).range(0.0..=3600.0).speed(0.01).max_decimals(2))
                        .labelled_by(l.id)
                        .changed();
                }
            });
            if typed && ed != e {
                // Keep the order onset <= apex <= offset whatever was typed.
                ed.apex_start = ed.apex_start.max(ed.onset);
                ed.apex_end = ed.apex_end.max(ed.apex_start);
                ed.offset = ed.offset.max(ed.apex_end);
                let mut tl = timeline.clone();
                tl.events[s] = ed;
                actions.push(TimelineAction::Replace(tl));
            }
        }

        // The tracks.
        if let Some(d) = &self.drag
            && let Some(e) = shown.events.get_mut(d.event)
        {
            *e = d.original;
        }
        let rows = tracks(&shown);
        let span = duration.max(MIN_SPAN_S) * 1.05;
        let width = ui.available_width().max(LABEL_WIDTH + 100.0);
        let height = RULER_HEIGHT + TRACK_HEIGHT * rows.len().max(1) as f32;
        let (area, _) = ui.allocate_exact_size(Vec2::new(width, height), Sense::hover());
        let x0 = area.left() + LABEL_WIDTH;
        let scale = (area.right() - x0 - 4.0) / span as f32;
        let x_of = |t: f64| x0 + t as f32 * scale;
        let t_of = |x: f32| f64::from((x - x0) / scale).max(0.0);
        let painter = ui.painter_at(area);
        let visuals = ui.visuals().clone();
        // Ruler: click or drag on it to scrub.
        let ruler = Rect::from_min_max(
            Pos2::new(x0, area.top()),
            Pos2::new(area.right(), area.top() + RULER_HEIGHT),
        );
        let r = ui.interact(ruler, ui.scope_id().with("timeline ruler"), Sense::click_and_drag());
        r.widget_info(|| egui::WidgetInfo::labeled(egui::accesskit::Role::Slider, true, "Timeline ruler"));
        if (r.clicked() || r.dragged())
            && let Some(p) = r.interact_pointer_pos()
        {
            actions.push(TimelineAction::Play(false));
            actions.push(TimelineAction::Scrub(t_of(p.x).min(duration)));
        }
        painter.rect_filled(ruler, 0.0, visuals.extreme_bg_color);
        let step = if span > 20.0 {
            5.0
        } else if span > 5.0 {
            1.0
        } else {
            0.25
        };
        let mut tick = 0.0;
        while tick <= span {
            let x = x_of(tick);
            painter.line_segment(
                [Pos2::new(x, ruler.bottom() - 5.0), Pos2::new(x, ruler.bottom())],
                Stroke::new(1.0, visuals.text_color()),
            );
            if (tick / step).round() as i64 % if step < 1.0 { 4 } else { 1 } == 0 {
                painter.text(
                    Pos2::new(x + 2.0, ruler.top() + 1.0),
                    egui::Align2::LEFT_TOP,
                    format!("{tick:.0}s"),
                    egui::FontId::proportional(10.0),
                    visuals.weak_text_color(),
                );
            }
            tick += step;
        }
        // Rows, their labels and the sampled tracks' curves.
        for (k, &(au, side)) in rows.iter().enumerate() {
            let top = ruler.bottom() + k as f32 * TRACK_HEIGHT;
            let row = Rect::from_min_max(Pos2::new(area.left(), top), Pos2::new(area.right(), top + TRACK_HEIGHT));
            if k % 2 == 1 {
                painter.rect_filled(row, 0.0, visuals.faint_bg_color);
            }
            painter.text(
                Pos2::new(area.left() + 4.0, row.center().y),
                egui::Align2::LEFT_CENTER,
                track_label(au, side),
                egui::FontId::proportional(12.0),
                visuals.text_color(),
            );
            for track in shown.tracks.iter().filter(|tr| tr.au == au && tr.side == side) {
                let pts: Vec<Pos2> = track
                    .times
                    .iter()
                    .zip(&track.values)
                    .map(|(&tt, &v)| Pos2::new(x_of(tt), row.bottom() - 2.0 - v.clamp(0.0, 1.0) * (TRACK_HEIGHT - 4.0)))
                    .collect();
                painter.add(egui::Shape::line(
                    pts,
                    Stroke::new(1.0, Color32::from_rgb(120, 170, 230)),
                ));
            }
        }
        // Events: the rise, apex and fall as a shape, the body and both ends to drag.
        let mut drag_now = self.drag.clone();
        for (i, e) in shown.events.iter().enumerate() {
            let Some(k) = rows.iter().position(|&r| r == (e.au, e.side)) else {
                continue;
            };
            let top = ruler.bottom() + k as f32 * TRACK_HEIGHT + 2.0;
            let bottom = top + TRACK_HEIGHT - 4.0;
            let peak = e.peak.value(&facs::IntensityScale::default()).clamp(0.05, 1.0);
            // At least a third of the row at the apex, so a trace (A) event is still there to grab.
            let high = bottom - (bottom - top) * (0.35 + 0.65 * peak);
            let selected = self.selected == Some(i);
            let fill = if selected {
                Color32::from_rgb(230, 150, 60)
            } else {
                Color32::from_rgb(200, 120, 90)
            };
            painter.add(egui::Shape::convex_polygon(
                vec![
                    Pos2::new(x_of(e.onset), bottom),
                    Pos2::new(x_of(e.apex_start), high),
                    Pos2::new(x_of(e.apex_end), high),
                    Pos2::new(x_of(e.offset), bottom),
                ],
                fill,
                Stroke::new(if selected { 2.0 } else { 1.0 }, visuals.strong_text_color()),
            ));
            let body = Rect::from_min_max(Pos2::new(x_of(e.onset), top), Pos2::new(x_of(e.offset), bottom));
            let handle = |x: f32| {
                Rect::from_min_max(
                    Pos2::new(x - HANDLE_WIDTH * 0.5, top),
                    Pos2::new(x + HANDLE_WIDTH * 0.5, bottom),
                )
            };
            let label = event_label(i, e);
            let parts = [
                (
                    Grip::Body,
                    body.shrink2(Vec2::new(HANDLE_WIDTH * 0.5, 0.0)),
                    label.clone(),
                ),
                (Grip::Onset, handle(body.left()), format!("{label} onset")),
                (Grip::Offset, handle(body.right()), format!("{label} offset")),
            ];
            for (grip, rect, name) in parts {
                if rect.width() <= 0.0 {
                    continue;
                }
                let r = ui.interact(
                    rect,
                    ui.scope_id().with(("timeline event", i, grip as u8)),
                    Sense::click_and_drag(),
                );
                r.widget_info(|| egui::WidgetInfo::labeled(egui::accesskit::Role::Button, true, &name));
                if grip != Grip::Body && (r.hovered() || r.dragged()) {
                    ui.ctx().set_cursor_icon(egui::CursorIcon::ResizeHorizontal);
                    painter.rect_stroke(
                        rect,
                        1.0,
                        Stroke::new(1.0, visuals.strong_text_color()),
                        StrokeKind::Inside,
                    );
                }
                if r.clicked() {
                    self.selected = Some(i);
                }
                if r.drag_started()
                    && let Some(p) = r.interact_pointer_pos()
                {
                    self.selected = Some(i);
                    drag_now = Some(Drag {
                        event: i,
                        grip,
                        original: *e,
                        press_x: p.x,
                    });
                }
                if let Some(d) = drag_now.clone().filter(|d| d.event == i && d.grip == grip)
                    && let Some(p) = r.interact_pointer_pos()
                {
                    let edited = dragged(&d.original, grip, f64::from((p.x - d.press_x) / scale));
                    let mut tl = timeline.clone();
                    tl.events[i] = edited;
                    if r.drag_stopped() {
                        drag_now = None;
                        if edited != d.original {
                            actions.push(TimelineAction::Replace(tl));
                        }
                    } else if r.dragged() {
                        actions.push(TimelineAction::Preview(tl));
                    }
                }
            }
        }
        self.drag = drag_now;
        // The playhead.
        let x = x_of(t);
        painter.line_segment(
            [Pos2::new(x, area.top()), Pos2::new(x, area.bottom())],
            Stroke::new(2.0, Color32::from_rgb(90, 200, 120)),
        );
        actions
    }

    /// Advances playback for one UI frame (the app calls it while playing).
    pub fn play_step(&mut self, ui: &egui::Ui, t: f64, duration: f64) -> Vec<TimelineAction> {
        let dt = ui.input(|i| f64::from(i.stable_dt)).min(0.1);
        let (frame, keep) = self.advance(t, dt, duration);
        let mut out = Vec::new();
        if let Some(f) = frame {
            out.push(TimelineAction::Scrub(f));
        }
        if !keep {
            out.push(TimelineAction::Play(false));
        }
        out
    }
}

/// `event` after a drag of `grip` by `dt` seconds.
pub fn dragged(event: &Event, grip: Grip, dt: f64) -> Event {
    match grip {
        Grip::Body => moved(event, dt),
        Grip::Onset => with_onset(event, event.onset + dt),
        Grip::Offset => with_offset(event, event.offset + dt),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn smile() -> Event {
        new_event("12", Laterality::Left, Intensity::C, 1.0).unwrap()
    }

    #[test]
    fn a_new_event_starts_at_the_playhead_and_rises_falls_in_a_second() {
        let e = smile();
        assert_eq!((e.onset, e.apex_start, e.apex_end, e.offset), (1.0, 1.25, 1.75, 2.0));
        assert_eq!(e.side, Laterality::Left);
        assert!(new_event("AU12", Laterality::Both, Intensity::E, -3.0).unwrap().onset == 0.0);
        assert!(
            new_event("99", Laterality::Both, Intensity::E, 0.0)
                .unwrap_err()
                .contains("99")
        );
        assert!(
            new_event("x", Laterality::Both, Intensity::E, 0.0)
                .unwrap_err()
                .contains("`x`")
        );
        // AU 26 (jaw drop) cannot be scored on one side.
        assert!(new_event("26", Laterality::Left, Intensity::E, 0.0).is_err());
    }

    #[test]
    fn moving_keeps_the_shape_and_stops_at_zero() {
        let e = moved(&smile(), 0.5);
        assert_eq!((e.onset, e.offset), (1.5, 2.5));
        assert!((e.apex_end - e.apex_start - 0.5).abs() < 1e-12);
        let e = moved(&smile(), -5.0);
        assert_eq!((e.onset, e.apex_start, e.offset), (0.0, 0.25, 1.0));
    }

    #[test]
    fn resizing_keeps_onset_apex_offset_in_order() {
        let e = with_onset(&smile(), 1.5);
        assert!(
            (e.onset - (1.25 - MIN_PHASE_S)).abs() < 1e-12,
            "the onset stops short of the apex"
        );
        assert_eq!(with_onset(&smile(), 0.4).onset, 0.4);
        let e = with_offset(&smile(), 0.0);
        assert!((e.offset - (1.75 + MIN_PHASE_S)).abs() < 1e-12);
        assert_eq!(with_offset(&smile(), 3.0).offset, 3.0);
        assert_eq!(dragged(&smile(), Grip::Offset, 1.0).offset, 3.0);
        assert_eq!(dragged(&smile(), Grip::Body, 1.0).onset, 2.0);
    }

    #[test]
    fn tracks_are_one_per_au_and_side_in_order() {
        let mut tl = Timeline::new();
        tl.push_event(new_event("12", Laterality::Right, Intensity::C, 0.0).unwrap());
        tl.push_event(new_event("6", Laterality::Both, Intensity::C, 0.0).unwrap());
        tl.push_event(new_event("12", Laterality::Both, Intensity::C, 2.0).unwrap());
        tl.push_event(new_event("12", Laterality::Right, Intensity::C, 3.0).unwrap());
        let labels: Vec<String> = tracks(&tl).into_iter().map(|(a, s)| track_label(a, s)).collect();
        assert_eq!(labels, ["AU6", "AU12", "AU12 R"]);
    }

    #[test]
    fn playback_steps_on_the_frame_grid_and_loops_or_stops() {
        let mut ed = TimelineEditor {
            fps: 10.0,
            ..TimelineEditor::default()
        };
        // 0.25 s of wall clock from 0 lands on frame 0.2.
        let (f, keep) = ed.advance(0.0, 0.25, 1.0);
        assert!(keep);
        assert!((f.unwrap() - 0.2).abs() < 1e-9, "{f:?}");
        // Less than a frame later nothing new is posed.
        assert_eq!(ed.advance(0.2, 0.04, 1.0).0, None);
        // Past the end it loops to 0 ...
        let (f, keep) = ed.advance(0.9, 0.3, 1.0);
        assert!(keep && f == Some(0.0), "{f:?}");
        // ... or stops at the end.
        ed.looping = false;
        let (f, keep) = ed.advance(0.9, 0.3, 1.0);
        assert!(!keep && f == Some(1.0), "{f:?}");
    }
}
