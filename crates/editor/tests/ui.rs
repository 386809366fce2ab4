//! The editor driven through its accessibility tree (egui_kittest), drawn on a wgpu device
//! (lavapipe in CI): the notation box, AU sliders, the AU table, muscles, undo and redo, saving
//! and reopening, and the viewport's image.

use editor::{EditorApp, EditorOptions, Project};
mod common;

use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;

/// Vertex count of the test head: small, so each pose solves in a moment in a debug build.
const RESOLUTION: usize = 2_000;

fn gpu_available() -> bool {
    let ok = tension_render_probe();
    if !ok {
        assert!(
            std::env::var_os("TENSION_REQUIRE_GPU").is_none(),
            "TENSION_REQUIRE_GPU is set but no wgpu adapter (lavapipe) is available"
        );
        eprintln!("skipped: no wgpu adapter (install mesa-vulkan-drivers for lavapipe)");
    }
    ok
}

fn tension_render_probe() -> bool {
    tension_render::Renderer::new(tension_render::RenderConfig {
        width: 8,
        height: 8,
        msaa: false,
    })
    .is_ok()
}

/// The editor on `project` (or a new one), autosaving untitled work in `autosave_dir`.
fn harness_in(project: Option<std::path::PathBuf>, autosave_dir: &std::path::Path) -> Harness<'static, EditorApp> {
    let options = EditorOptions {
        project,
        resolution: Some(RESOLUTION),
        screenshot: None,
        autosave_dir: Some(autosave_dir.to_path_buf()),
        config_dir: Some(autosave_dir.join("config")),
        // The harness clears to transparent, not to the app's clear colour.
        fill_panels: true,
        ..EditorOptions::default()
    };
    let mut h = Harness::builder()
        .with_size([1280.0, 800.0])
        .wgpu()
        .build_eframe(move |cc| EditorApp::new(cc, options));
    settle(&mut h);
    h
}

/// The editor with its untitled autosaves in a fresh folder of its own (the folder lives as long
/// as the test process, so no test sees another's).
fn harness(project: Option<std::path::PathBuf>) -> Harness<'static, EditorApp> {
    let dir = tempfile::tempdir().expect("temp dir").keep();
    harness_in(project, &dir)
}

/// Steps the UI until the solver has finished every edit (bounded, so a hang fails the test).
fn settle(h: &mut Harness<'static, EditorApp>) {
    for _ in 0..20_000 {
        h.step();
        if !h.state().busy() {
            h.step();
            h.step();
            return;
        }
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    panic!("the solver did not finish");
}

fn skin_moved(app: &EditorApp) -> f32 {
    let pose = app.pose().expect("a pose");
    app.rest()
        .iter()
        .zip(&pose.skin)
        .map(|(a, b)| (*b - *a).length())
        .fold(0.0, f32::max)
}

fn type_notation(h: &mut Harness<'static, EditorApp>, text: &str) {
    let field = h.get_by_role_and_label(Role::TextInput, "Notation");
    field.focus();
    field.type_text(text);
    h.run_steps(2);
    h.get_by_label("Pose").click();
    h.run_steps(2);
    settle(h);
}

#[test]
fn a_bad_notation_shows_its_error_where_it_is_and_a_good_one_poses_the_face() {
    if !gpu_available() {
        return;
    }
    let mut h = harness(None);
    assert!(skin_moved(h.state()) < 1.0e-4, "the new face starts at rest");
    type_notation(&mut h, "12X");
    let err = h.state().notation_error().expect("an error for 12X").to_string();
    assert!(
        err.contains("12X") || err.contains("byte 0"),
        "error names the term: {err}"
    );
    assert!(
        h.query_by_label_contains(&err).is_some(),
        "the error is shown in the window: {err}"
    );
    assert!(skin_moved(h.state()) < 1.0e-4, "a bad notation moves nothing");

    // Replace the text with a smile.
    let field = h.get_by_role_and_label(Role::TextInput, "Notation");
    field.focus();
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::A);
    h.run_steps(1);
    type_notation(&mut h, "12E");
    assert!(h.state().notation_error().is_none());
    let app = h.state();
    let pose = app.pose().expect("pose");
    // The mouth corners rise (landmarks 48 and 54, y up).
    let rest_lm = app.rest_landmarks();
    for k in [48, 54] {
        assert!(
            pose.landmarks[k].y - rest_lm[k].y > 0.1,
            "landmark {k} rose {} cm",
            pose.landmarks[k].y - rest_lm[k].y
        );
    }
    assert_eq!(app.project().pose.len(), 1);
}

#[test]
fn an_au_slider_and_its_table_magnitudes_move_the_face() {
    if !gpu_available() {
        return;
    }
    let mut h = harness(None);
    h.get_by_role_and_label(Role::Slider, "AU4 intensity")
        .set_value_accesskit(1.0);
    h.run_steps(2);
    settle(&mut h);
    let full = skin_moved(h.state());
    assert!(full > 0.05, "4E moves the brows: {full} cm");
    // Select AU 4 and turn its corrugator down to nothing: the brows move less.
    h.get_by_label("AU4 Brow Lowerer").click();
    h.run_steps(2);
    h.get_by_role_and_label(Role::Slider, "corrugator_supercilii")
        .set_value_accesskit(0.0);
    h.run_steps(2);
    settle(&mut h);
    let weaker = skin_moved(h.state());
    assert!(
        weaker < 0.8 * full,
        "without the corrugator 4E moves {weaker} cm (with it {full})"
    );
    let table = h.state().project().table().expect("table");
    assert_eq!(
        table.row(facs::ActionUnit::new(4).expect("AU 4"))[0].weight,
        0.0,
        "the table row is edited"
    );
}

#[test]
fn undo_and_redo_step_through_edits_and_a_new_muscle_moves_the_skin() {
    if !gpu_available() {
        return;
    }
    let mut h = harness(None);
    let n0 = h.state().project().layout.muscles.len();
    h.get_by_label("New muscle").click();
    h.run_steps(2);
    settle(&mut h);
    assert_eq!(h.state().project().layout.muscles.len(), n0 + 1);
    // Its contraction slider pulls the skin.
    h.get_by_role_and_label(Role::Slider, "Contraction")
        .set_value_accesskit(1.0);
    h.run_steps(2);
    settle(&mut h);
    assert!(skin_moved(h.state()) > 0.02, "the new muscle moves the skin");

    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run_steps(2);
    settle(&mut h);
    assert_eq!(
        h.state().project().layout.muscles.len(),
        n0,
        "undo removes the new muscle"
    );
    h.key_press_modifiers(egui::Modifiers::COMMAND | egui::Modifiers::SHIFT, egui::Key::Z);
    h.run_steps(2);
    settle(&mut h);
    assert_eq!(h.state().project().layout.muscles.len(), n0 + 1, "redo brings it back");
}

#[test]
fn a_saved_project_reopens_with_everything_and_bad_files_say_why() {
    if !gpu_available() {
        return;
    }
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("smile.tension.json");
    let mut h = harness(None);
    type_notation(&mut h, "R12D+6B");
    h.state_mut().edit(|p| p.layout.muscles[0].max_force *= 1.5);
    settle(&mut h);
    assert!(h.state().is_dirty());
    h.state_mut().save_to(&path);
    assert!(!h.state().is_dirty(), "saved: {:?}", h.state().message());
    let saved = h.state().project().clone();
    drop(h);

    let h2 = harness(Some(path.clone()));
    assert_eq!(h2.state().project(), &saved, "the reopened project is the saved one");
    assert!(skin_moved(h2.state()) > 0.05, "and its pose is posed again");
    assert_eq!(Project::load(&path).expect("load"), saved);

    // A damaged file is refused with its place; the file is left as it was.
    std::fs::write(&path, "{\"format\": \"tension-editor-project/1\", \"head\": 3}").expect("write");
    let e = Project::load(&path).expect_err("bad project");
    assert!(e.to_string().contains("line 1"), "{e}");
}

#[test]
fn the_viewport_draws_the_face_on_the_gpu() {
    if !gpu_available() {
        return;
    }
    let mut h = harness(None);
    let image = h.render().expect("render the window");
    // The middle of the window (the viewport) holds skin, not the background or a blank frame.
    let (skin, total) = common::skin_in_middle(&image);
    assert!(
        skin * 3 > total,
        "{skin} of {total} pixels in the viewport's middle are skin-coloured"
    );
    // File > Export PNG saves the view as drawn: a picture of the face.
    let dir = tempfile::tempdir().expect("temp dir");
    let png = dir.path().join("view.png");
    h.state_mut().export_png(&png);
    let view = image::open(&png).expect("the export is a PNG").to_rgba8();
    assert!(
        view.width() > 200 && view.height() > 200,
        "{}x{}",
        view.width(),
        view.height()
    );
    let (warm, n) = common::skin_in(&view, (1.0 / 3.0, 2.0 / 3.0), (1.0 / 3.0, 2.0 / 3.0));
    assert!(
        warm * 3 > n,
        "{warm} of {n} pixels of the exported view's middle are skin-coloured ({skin} of {total} in the window)"
    );
}

#[test]
fn edits_left_by_a_crash_are_offered_back_from_the_autosave() {
    if !gpu_available() {
        return;
    }
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("face.tension.json");
    let mut h = harness(None);
    h.state_mut().save_to(&path);
    let saved = h.state().project().clone();
    type_notation(&mut h, "4E");
    h.state_mut().autosave_now();
    let edited = h.state().project().clone();
    assert_ne!(edited, saved);
    assert!(
        editor::autosave_path(Some(&path), dir.path()).exists(),
        "the autosave is beside the project"
    );
    // The editor goes away without saving (as in a crash).
    drop(h);

    let mut h = harness(Some(path.clone()));
    assert_eq!(h.state().project(), &saved, "the file itself is untouched");
    assert!(h.state().recovery_available(), "the unsaved edits are offered");
    h.get_by_label("Recover").click();
    h.run_steps(2);
    settle(&mut h);
    assert_eq!(h.state().project().pose, edited.pose, "the edits are back");
    assert!(h.state().is_dirty(), "and not yet saved");
    // Saving spends the autosave.
    h.state_mut().save_to(&path);
    assert!(!editor::autosave_path(Some(&path), dir.path()).exists());
}

/// A click at `pos`: the pointer there, pressed and let go, a UI step between each.
fn click_at(h: &mut Harness<'static, EditorApp>, pos: egui::Pos2) {
    h.hover_at(pos);
    h.run_steps(1);
    h.drag_at(pos);
    h.run_steps(1);
    h.drop_at(pos);
    h.run_steps(1);
}

/// Presses at `from`, moves in steps to `to` and lets go there, stepping the UI between.
fn drag(h: &mut Harness<'static, EditorApp>, from: egui::Pos2, to: egui::Pos2) {
    h.hover_at(from);
    h.run_steps(1);
    h.drag_at(from);
    h.run_steps(1);
    for k in 1..=8 {
        h.hover_at(from + (to - from) * (k as f32 / 8.0));
        h.run_steps(1);
    }
    h.drop_at(to);
    h.run_steps(2);
}

fn events(app: &EditorApp) -> Vec<facs::Event> {
    app.project_timeline().map(|t| t.events).unwrap_or_default()
}

#[test]
fn a_timeline_event_is_added_dragged_resized_scrubbed_undone_and_deleted() {
    if !gpu_available() {
        return;
    }
    let mut h = harness(None);
    h.get_by_label("New timeline").click();
    // The bottom panel grows to hold the tracks over a few frames.
    h.run_steps(6);
    h.get_by_label("Add event").click();
    h.run_steps(6);
    settle(&mut h);
    let added = events(h.state());
    assert_eq!(added.len(), 1, "one event");
    assert_eq!(added[0].au.number(), 12, "of the AU in the box (12 by default)");
    assert_eq!(
        (added[0].onset, added[0].offset),
        (0.0, 1.0),
        "at the playhead, a second long"
    );

    // Drag the event to the right: every time shifts by the same amount.
    let body = h.get_by_label("event 1: AU12").rect();
    drag(&mut h, body.center(), body.center() + egui::vec2(120.0, 0.0));
    settle(&mut h);
    let moved = events(h.state())[0];
    assert!(moved.onset > 0.2, "the drag moved the onset to {}", moved.onset);
    assert!(
        ((moved.offset - moved.onset) - 1.0).abs() < 1e-6,
        "and kept its length: {moved:?}"
    );

    // Drag its offset handle further right: the fall lengthens, the onset stays.
    let end = h.get_by_label("event 1: AU12 offset").rect();
    drag(&mut h, end.center(), end.center() + egui::vec2(80.0, 0.0));
    settle(&mut h);
    let resized = events(h.state())[0];
    assert_eq!(resized.onset, moved.onset, "resizing the end keeps the onset");
    assert!(
        resized.offset > moved.offset + 0.2,
        "{} -> {}",
        moved.offset,
        resized.offset
    );

    // Scrub into the apex: the face smiles; before the onset it is at rest.
    let apex = 0.5 * (resized.apex_start + resized.apex_end);
    h.state_mut().scrub(apex);
    h.run_steps(2);
    settle(&mut h);
    assert!(
        (h.state().playhead() - apex).abs() < 1e-9,
        "playhead {} apex {apex} {resized:?}",
        h.state().playhead()
    );
    let smiling = skin_moved(h.state());
    assert!(smiling > 0.05, "at the apex the skin moved {smiling} cm");
    // Clicking the ruler left of the onset scrubs there.
    let ruler = h.get_by_label("Timeline ruler").rect();
    h.get_by_label("Timeline ruler").hover();
    h.run_steps(1);
    h.drag_at(egui::pos2(ruler.left() + 2.0, ruler.center().y));
    h.run_steps(1);
    h.drop_at(egui::pos2(ruler.left() + 2.0, ruler.center().y));
    h.run_steps(2);
    settle(&mut h);
    assert!(
        h.state().playhead() < moved.onset,
        "the playhead is at {}",
        h.state().playhead()
    );
    assert!(
        skin_moved(h.state()) < 0.1 * smiling,
        "before the onset the face is at rest"
    );

    // Undo takes back the resize, then the move; redo restores the move.
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run_steps(2);
    assert_eq!(events(h.state())[0], moved, "undo takes back the resize");
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run_steps(2);
    assert_eq!(events(h.state())[0], added[0], "and then the move");
    h.key_press_modifiers(egui::Modifiers::COMMAND | egui::Modifiers::SHIFT, egui::Key::Z);
    h.run_steps(2);
    assert_eq!(events(h.state())[0], moved, "redo moves it again");

    // Select it and delete it.
    h.get_by_label("event 1: AU12").click();
    h.run_steps(2);
    h.get_by_label("Delete event").click();
    h.run_steps(2);
    settle(&mut h);
    assert!(events(h.state()).is_empty(), "deleted");
    // A bad AU in the box says so and adds nothing.
    let field = h.get_by_role_and_label(Role::TextInput, "New event AU");
    field.focus();
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::A);
    h.run_steps(1);
    h.get_by_role_and_label(Role::TextInput, "New event AU").type_text("99");
    h.run_steps(2);
    h.get_by_label("Add event").click();
    h.run_steps(2);
    assert!(
        h.query_by_label_contains("there is no AU 99").is_some(),
        "the error is shown"
    );
    assert!(events(h.state()).is_empty());
}

#[test]
fn a_timeline_exports_as_png_frames_and_a_gltf_through_animates_code() {
    if !gpu_available() {
        return;
    }
    let mut h = harness(None);
    let mut tl = facs::Timeline::new();
    tl.push_event(
        facs::Event::new(
            facs::ActionUnit::new(12).expect("AU 12"),
            facs::Laterality::Both,
            facs::Peak::Letter(facs::Intensity::E),
            0.0,
            0.2,
            0.4,
            0.5,
        )
        .expect("event"),
    );
    h.state_mut().set_timeline(&tl);
    h.run_steps(2);
    settle(&mut h);
    let dir = tempfile::tempdir().expect("temp dir");
    let frames = dir.path().join("frames");
    let glb = dir.path().join("smile.glb");
    // A frames "folder" that is a file is refused before anything is written, the file kept.
    let taken = dir.path().join("taken");
    std::fs::write(&taken, "mine").expect("write");
    h.state_mut()
        .export_timeline(Some(taken.clone()), Some(glb.clone()), 64, 64)
        .expect("starts");
    wait_export(&mut h);
    let msg = h.state().message().unwrap_or_default().to_string();
    assert!(msg.contains("export failed") && msg.contains("not a folder"), "{msg}");
    assert_eq!(std::fs::read_to_string(&taken).expect("read"), "mine");
    assert!(!glb.exists(), "nothing half-written");

    h.state_mut()
        .export_timeline(Some(frames.clone()), Some(glb.clone()), 96, 96)
        .expect("starts");
    assert!(h.state().export_progress().is_some(), "the export shows its progress");
    wait_export(&mut h);
    let msg = h.state().message().unwrap_or_default().to_string();
    assert!(msg.starts_with("exported"), "{msg}");
    // 0.5 s at the panel's 30 frames/s: frames 0 .. 15, the last at the end itself.
    let pngs: Vec<_> = (0..16).map(|k| frames.join(format!("frame_{k:04}.png"))).collect();
    for p in &pngs {
        assert!(p.is_file(), "{} written", p.display());
    }
    assert!(!frames.join("frame_0016.png").exists());
    assert!(frames.join("landmarks2d.json").is_file());
    // The apex frame shows the smile: it differs from the first (neutral) frame.
    let first = image::open(&pngs[0]).expect("png").to_rgba8();
    let apex = image::open(&pngs[9]).expect("png").to_rgba8();
    let differ = first.pixels().zip(apex.pixels()).filter(|(a, b)| a != b).count();
    assert!(differ > 50, "{differ} pixels differ between neutral and apex");
    // The glTF reads, plays the 16 frames and holds the skin.
    let (doc, _, _) = gltf::import(&glb).expect("a glTF");
    let anim = doc.animations().next().expect("an animation");
    assert!(anim.channels().count() > 0);
    assert!(doc.meshes().any(|m| m.name() == Some("head")), "the skin mesh");
}

fn wait_export(h: &mut Harness<'static, EditorApp>) {
    for _ in 0..20_000 {
        h.step();
        if h.state().export_progress().is_none() {
            return;
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    panic!("the export did not finish");
}

#[test]
fn a_saved_project_is_offered_under_open_recent_and_opens_from_there() {
    if !gpu_available() {
        return;
    }
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("recent.tension.json");
    let mut h = harness_in(None, dir.path());
    assert!(
        h.state().recent_files().is_empty(),
        "a fresh configuration lists nothing"
    );
    type_notation(&mut h, "R12D");
    h.state_mut().save_to(&path);
    let saved = h.state().project().clone();
    drop(h);

    // A later editor with the same configuration lists it, and opens it from the menu.
    let mut h = harness_in(None, dir.path());
    let listed = h.state().recent_files().to_vec();
    assert_eq!(
        listed,
        [path.canonicalize().expect("canonical")],
        "the saved project is listed"
    );
    h.get_by_label("File").click();
    h.run_steps(2);
    h.get_by_label("Open recent").hover();
    h.run_steps(3);
    h.get_by_label("Open recent").click();
    h.run_steps(3);
    h.get_by_label(&listed[0].display().to_string()).click();
    h.run_steps(2);
    settle(&mut h);
    assert_eq!(h.state().project(), &saved, "the recent project is open");
    assert!(!h.state().is_dirty());
}

/// Pixels of `image` in the heat map's red (the farthest from the reference).
fn red_pixels(image: &image::RgbaImage) -> usize {
    image
        .pixels()
        .filter(|p| p[0] > 150 && u32::from(p[1]) * 5 < u32::from(p[0]) * 3 && u32::from(p[2]) * 2 < u32::from(p[0]))
        .count()
}

#[test]
fn a_reference_shape_colours_the_error_and_measures_it() {
    if !gpu_available() {
        return;
    }
    let dir = tempfile::tempdir().expect("temp dir");
    let mut h = harness(None);
    type_notation(&mut h, "12E");
    // The smile, saved as an OBJ of the head's own mesh: the reference.
    let head = face::generate_head(&face::HeadParams::default(), RESOLUTION).expect("head");
    let smile = face::Mesh::new(
        h.state().pose().expect("pose").skin.clone(),
        head.mesh.triangles.clone(),
    );
    let obj = dir.path().join("smile.obj");
    face::save_obj(&smile, &obj).expect("obj");
    // Back to neutral, then compare with the smile.
    h.state_mut().pose_notation("");
    h.run_steps(2);
    settle(&mut h);
    h.state_mut().load_reference(&obj);
    h.run_steps(3);
    let (max, _, _) = h.state().reference_error().expect("an error against the reference");
    assert!(max > 0.1, "neutral is {max} cm from the smile at most");
    let far = h.render().expect("render");
    assert!(
        red_pixels(&far) > 100,
        "the heat map shows where the pose is farthest from the reference"
    );
    assert!(
        h.query_by_label_contains("reference: largest").is_some(),
        "the numbers are shown"
    );
    // Posed as the reference, the error vanishes and the displacement points the same way.
    type_notation(&mut h, "12E");
    let (max, mean, cos) = h.state().reference_error().expect("error");
    assert!(max < 0.01 && mean < 0.002, "the same pose: {max} / {mean} cm");
    assert!(cos > 0.99, "cosine {cos}");
    let near = h.render().expect("render");
    assert!(
        red_pixels(&near) * 10 < red_pixels(&far),
        "on the reference nothing is red: {} vs {} pixels",
        red_pixels(&near),
        red_pixels(&far)
    );
    // A mesh of another size is refused with the counts.
    let other = face::generate_head(&face::HeadParams::default(), RESOLUTION * 2).expect("head");
    let bad = dir.path().join("other.obj");
    face::save_obj(&other.mesh, &bad).expect("obj");
    h.state_mut().load_reference(&bad);
    assert!(
        h.state().message().unwrap_or_default().contains("vertices"),
        "{:?}",
        h.state().message()
    );
}

#[test]
fn a_click_on_the_face_places_the_selected_muscles_origin_there_on_either_side() {
    if !gpu_available() {
        return;
    }
    let mut h = harness(None);
    let layout = h.state().project().layout.clone();
    let i = layout
        .muscles
        .iter()
        .position(|e| e.muscle == facs::Muscle::ZygomaticusMajor)
        .expect("a zygomaticus");
    let before = layout.muscles[i].origin.clone().expect("an origin");
    let entry = format!("{i:2} zygomaticus_major (R+L)");
    // The list scrolls: select the entry through its accessibility action, not a click at a place.
    h.get_by_label(&entry).click_accesskit();
    h.run_steps(2);
    h.get_by_label("Place origin on the face").click();
    h.run_steps(2);
    let view = h.get_by_label("Viewport").rect();
    let lm = *h.state().rest_landmarks();
    let scale = (lm[layout.scale.from] - lm[layout.scale.to]).length() / layout.scale.reference_cm;
    let base = |ids: &[usize]| ids.iter().map(|&k| lm[k]).sum::<glam::Vec3>() / ids.len() as f32;
    for (fx, left) in [(0.40, false), (0.60, true)] {
        // The front view: the image's left half is the subject's right.
        let at = egui::pos2(view.left() + fx * view.width(), view.top() + 0.62 * view.height());
        click_at(&mut h, at);
        h.run_steps(1);
        settle(&mut h);
        let picked = h.state().last_pick().expect("a point on the face");
        let origin = h.state().project().layout.muscles[i].origin.clone().expect("origin");
        assert_ne!(origin.offset, before.offset, "the origin moved");
        let placed = if left {
            let ids: Vec<usize> = origin.at.iter().map(|&k| face::Landmarks68::mirror(k)).collect();
            let o = glam::Vec3::from_array(origin.offset);
            base(&ids) + glam::Vec3::new(-o.x, o.y, o.z) * scale
        } else {
            base(&origin.at) + glam::Vec3::from_array(origin.offset) * scale
        };
        assert!(
            (placed - picked).length() < 1e-3,
            "the {} side's origin is at the click: {placed} vs {picked}",
            if left { "left" } else { "right" }
        );
        assert_eq!(
            picked.x > lm[30].x,
            left,
            "the click is on the side it was made: {picked}"
        );
    }
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run_steps(1);
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run_steps(2);
    assert_eq!(
        h.state().project().layout.muscles[i].origin.as_ref().map(|o| o.offset),
        Some(before.offset),
        "undo puts it back"
    );
}

#[test]
fn a_new_project_on_an_imported_head_rigs_it_and_a_head_without_landmarks_is_refused() {
    if !gpu_available() {
        return;
    }
    let dir = tempfile::tempdir().expect("temp dir");
    // A head from elsewhere: an OBJ (cm) and its landmarks file.
    let params = face::HeadParams {
        nose_length: face::HeadParams::default().nose_length * 1.15,
        ..face::HeadParams::default()
    };
    let head = face::generate_head(&params, 1_500).expect("head");
    let obj = dir.path().join("long.obj");
    face::save_obj(&head.mesh, &obj).expect("obj");
    let lm = dir.path().join("long_landmarks.json");
    std::fs::write(&lm, format!("{{\"landmarks68\": {:?}}}", head.landmarks.0)).expect("landmarks");
    let mut h = harness(None);
    // Without landmarks the project stays and the landmarks are asked for, by clicking.
    let before = h.state().project().clone();
    h.state_mut().new_from_head(&obj, None);
    h.run_steps(2);
    assert!(
        h.state().message().unwrap_or_default().contains("landmarks"),
        "{:?}",
        h.state().message()
    );
    assert_eq!(h.state().project(), &before);
    assert!(h.state().landmark_placer().is_some(), "the landmark view is open");
    h.get_by_label("Cancel").click();
    h.run_steps(2);
    assert!(h.state().landmark_placer().is_none());
    // With them, the project is on that head, rigged and posable.
    h.state_mut().new_from_head(&obj, Some(&lm));
    h.run_steps(2);
    settle(&mut h);
    assert!(
        matches!(&h.state().project().head, editor::HeadChoice::Mesh { path, .. } if path.ends_with("long.obj")),
        "{:?}",
        h.state().project().head
    );
    assert_eq!(
        h.state().rest().len(),
        head.mesh.positions.len(),
        "the imported mesh is the skin"
    );
    type_notation(&mut h, "12E");
    assert!(skin_moved(h.state()) > 0.05, "and it smiles");
}

#[test]
fn the_68_landmarks_of_an_imported_head_are_placed_by_clicking_and_the_head_is_rigged() {
    if !gpu_available() {
        return;
    }
    let dir = tempfile::tempdir().expect("temp dir");
    let head = face::generate_head(&face::HeadParams::default(), 1_500).expect("head");
    let obj = dir.path().join("bare.obj");
    face::save_obj(&head.mesh, &obj).expect("obj");
    let mut h = harness(None);
    h.state_mut().new_from_head(&obj, None);
    h.run_steps(3);
    assert!(
        h.query_by_label_contains("landmark 0: jaw line, 1 of 17").is_some(),
        "the first is asked for"
    );
    // Click where each true landmark is drawn, in order.
    for k in 0..68 {
        let view = h.get_by_label("Landmark view").rect();
        let placer = h.state().landmark_placer().expect("placer");
        let at = head.mesh.positions[head.landmarks.0[k] as usize];
        let px = placer.camera().project(at, placer.image_size()).expect("in view");
        let pos = view.min + egui::vec2(px.x, px.y);
        click_at(&mut h, pos);
        assert_eq!(
            h.state().landmark_placer().expect("placer").placed.len(),
            k + 1,
            "landmark {k} placed"
        );
    }
    let placed = h.state().landmark_placer().expect("placer").placed.clone();
    let exact = placed.iter().zip(head.landmarks.0).filter(|(a, b)| **a == *b).count();
    let far = placed
        .iter()
        .zip(head.landmarks.0)
        .map(|(a, b)| (head.mesh.positions[*a as usize] - head.mesh.positions[b as usize]).length())
        .fold(0.0f32, f32::max);
    let off: Vec<usize> = (0..68).filter(|&k| placed[k] != head.landmarks.0[k]).collect();
    // Clicked where each is drawn, most land on the very vertex; the others on a neighbour, where
    // the skin is seen edge-on (the jaw line's ends) or behind the lips (the inner lip points).
    assert!(exact >= 64, "{exact} of 68 on the very vertex; off: {off:?}");
    assert!(far < 0.3, "every one within {far} cm of its vertex; off: {off:?}");
    // Undo takes the last back; placing it again completes the set.
    h.get_by_label("Undo landmark").click();
    h.run_steps(2);
    assert_eq!(h.state().landmark_placer().expect("placer").placed.len(), 67);
    assert!(h.query_by_label_contains("landmark 67: inner lips, 8 of 8").is_some());
    let view = h.get_by_label("Landmark view").rect();
    let placer = h.state().landmark_placer().expect("placer");
    let px = placer
        .camera()
        .project(head.mesh.positions[head.landmarks.0[67] as usize], placer.image_size())
        .expect("in view");
    let pos = view.min + egui::vec2(px.x, px.y);
    click_at(&mut h, pos);
    h.run_steps(1);
    h.get_by_label("Save landmarks and rig").click();
    h.run_steps(2);
    settle(&mut h);
    assert!(h.state().landmark_placer().is_none(), "{:?}", h.state().message());
    let saved = dir.path().join("bare_landmarks.json");
    assert!(saved.is_file(), "the landmarks are written beside the mesh");
    let loaded = face::load_head(&obj, Some(&saved)).expect("reads back");
    assert_eq!(loaded.landmarks.expect("landmarks").0.len(), 68);
    assert_eq!(h.state().rest().len(), head.mesh.positions.len(), "the head is rigged");
    type_notation(&mut h, "12E");
    assert!(skin_moved(h.state()) > 0.05, "and it smiles");
}

#[test]
fn the_layout_and_table_export_as_animates_files_and_opening_asks_before_edits_are_lost() {
    if !gpu_available() {
        return;
    }
    let dir = tempfile::tempdir().expect("temp dir");
    let mut h = harness(None);
    h.state_mut().edit(|p| p.layout.muscles[0].max_force *= 1.25);
    settle(&mut h);
    h.state_mut().export_layout(&dir.path().join("out"));
    let layout =
        face::rig::MuscleLayout::load(&dir.path().join("out/muscles.json")).expect("animate --layout reads it");
    assert_eq!(layout, h.state().project().layout, "the edited layout");
    let table = facs::MuscleTable::load(&dir.path().join("out/table.json")).expect("animate --table reads it");
    assert_eq!(Some(table), h.state().project().table().ok(), "and the table");

    // Opening another project with edits unsaved asks first; keeping them changes nothing.
    let other = dir.path().join("other.tension.json");
    Project::new_default(RESOLUTION)
        .expect("project")
        .save(&other)
        .expect("save");
    let edited = h.state().project().clone();
    h.state_mut().request_open(&other);
    h.run_steps(2);
    assert!(h.state().asks_to_discard(), "it asks");
    h.get_by_label("Keep editing").click();
    h.run_steps(2);
    assert_eq!(h.state().project(), &edited, "the edits are kept");
    h.state_mut().request_open(&other);
    h.run_steps(2);
    h.get_by_label("Discard and open").click();
    h.run_steps(2);
    settle(&mut h);
    assert_eq!(
        h.state().project(),
        &Project::load(&other).expect("load"),
        "the other project is open"
    );
}

#[test]
fn a_muscle_is_painted_with_the_brush_and_pulls_the_painted_skin() {
    if !gpu_available() {
        return;
    }
    let mut h = harness(None);
    let i = select_zygomaticus(&mut h);
    h.get_by_label("Paint insertion").click();
    h.run_steps(2);
    assert!(h.state().brush().is_some(), "the brush is on");
    // Dab the right temple, beside the brow's outer end (far from where the muscle inserts).
    let lm = *h.state().rest_landmarks();
    let target = lm[17] + glam::Vec3::new(-0.3, 0.8, 0.3);
    let (camera, size) = h.state().viewport_camera().expect("a viewport");
    let px = camera.project(target, size).expect("in view");
    let view = h.get_by_label("Viewport").rect();
    click_at(&mut h, view.min + egui::vec2(px.x, px.y));
    h.run_steps(1);
    settle(&mut h);
    let painted = h.state().project().layout.muscles[i]
        .painted
        .clone()
        .expect("a painting");
    let rest = h.state().rest().to_vec();
    let picked = h.state().last_pick().expect("a dab");
    assert!(painted.weights.len() >= 3, "{} points painted", painted.weights.len());
    assert!(
        painted
            .weights
            .iter()
            .all(|&(v, w)| (rest[v as usize] - picked).length() < 0.8 && w > 0.0 && w <= 1.0),
        "only points within the brush's radius, weights in (0, 1]"
    );
    // Contracting the muscle now pulls the painted temple.
    let top = painted
        .weights
        .iter()
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map(|&(v, _)| v as usize)
        .expect("a point");
    h.get_by_role_and_label(Role::Slider, "Contraction")
        .set_value_accesskit(1.0);
    h.run_steps(2);
    settle(&mut h);
    let moved = (h.state().pose().expect("pose").skin[top] - rest[top]).length();
    assert!(moved > 0.03, "the painted point moves {moved} cm");
    // Erasing there takes the weight away; undo brings the painting back.
    h.get_by_label("Erase").click();
    h.run_steps(2);
    for _ in 0..3 {
        click_at(&mut h, view.min + egui::vec2(px.x, px.y));
        h.run_steps(1);
    }
    settle(&mut h);
    let left = h.state().project().layout.muscles[i]
        .painted
        .as_ref()
        .map_or(0, |p| p.weights.len());
    assert!(
        left < painted.weights.len(),
        "erased: {left} of {} points left",
        painted.weights.len()
    );
    for _ in 0..3 {
        h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
        h.run_steps(1);
    }
    h.run_steps(1);
    assert_eq!(
        h.state().project().layout.muscles[i].painted.as_ref(),
        Some(&painted),
        "undo brings it back"
    );
}

/// The window as drawn on lavapipe, compared with the snapshots in `tests/snapshots/` (egui_kittest's
/// image diff; `UPDATE_SNAPSHOTS=1 cargo test -p editor --test ui` writes new ones after a change
/// that is meant to show).
#[test]
fn the_window_looks_as_its_snapshots_at_rest_and_smiling() {
    if !gpu_available() {
        return;
    }
    let mut h = harness(None);
    h.remove_cursor();
    h.run_steps(2);
    h.snapshot("editor_neutral");
    type_notation(&mut h, "12E");
    h.remove_cursor();
    h.run_steps(2);
    h.snapshot("editor_12E");
}

#[test]
fn sliders_pose_one_side_and_a_new_ring_tightens_the_skin_it_circles() {
    if !gpu_available() {
        return;
    }
    let mut h = harness(None);
    h.get_by_label("R").click();
    h.run_steps(2);
    h.get_by_role_and_label(Role::Slider, "AU12 intensity")
        .set_value_accesskit(1.0);
    h.run_steps(2);
    settle(&mut h);
    let pose = &h.state().project().pose;
    assert_eq!(pose.len(), 1);
    assert_eq!(
        pose[0].side,
        editor::project::PoseSide::Right,
        "the right side is posed"
    );
    let app = h.state();
    let lm = app.pose().expect("pose").landmarks;
    let rest = app.rest_landmarks();
    let (right, left) = (lm[48].y - rest[48].y, lm[54].y - rest[54].y);
    assert!(
        right > 0.1 && right > 5.0 * left.abs(),
        "R12: right corner {right} cm, left {left} cm"
    );

    // A new ring: a sphincter entry round the eye whose contraction moves the skin it circles.
    let n0 = h.state().project().layout.muscles.len();
    h.get_by_label("New ring").click();
    h.run_steps(2);
    settle(&mut h);
    let layout = &h.state().project().layout;
    assert_eq!(layout.muscles.len(), n0 + 1);
    assert_eq!(layout.muscles[n0].kind, face::rig::layout::LayoutKind::Sphincter);
    let before = h.state().pose().expect("pose").skin.clone();
    h.get_by_role_and_label(Role::Slider, "Contraction")
        .set_value_accesskit(1.0);
    h.run_steps(2);
    settle(&mut h);
    let after = &h.state().pose().expect("pose").skin;
    let moved = before
        .iter()
        .zip(after)
        .map(|(a, b)| (*b - *a).length())
        .fold(0.0f32, f32::max);
    assert!(moved > 0.02, "the ring pulls the skin {moved} cm");
}

#[test]
fn closing_the_window_with_unsaved_edits_asks_first() {
    if !gpu_available() {
        return;
    }
    let mut h = harness(None);
    let close = |h: &mut Harness<'static, EditorApp>| {
        h.input_mut()
            .viewports
            .entry(egui::ViewportId::ROOT)
            .or_default()
            .events
            .push(egui::ViewportEvent::Close);
        h.run_steps(2);
    };
    // Nothing edited: no question.
    close(&mut h);
    assert!(!h.state().asks_before_closing());
    type_notation(&mut h, "4E");
    close(&mut h);
    assert!(h.state().asks_before_closing(), "an edit is unsaved: it asks");
    h.get_by_label("Keep editing").click();
    h.run_steps(2);
    assert!(!h.state().asks_before_closing());
    assert_eq!(h.state().project().pose.len(), 1, "and the edit is still there");
}

#[test]
fn a_muscle_is_renamed_in_its_name_box_and_keeps_the_name_through_undo_save_and_reopen() {
    if !gpu_available() {
        return;
    }
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("named.tension.json");
    let mut h = harness(None);
    let i = select_zygomaticus(&mut h);
    type_name(&mut h, "smile puller");
    let entry = &h.state().project().layout.muscles[i];
    assert_eq!(entry.name.as_deref(), Some("smile puller"), "Enter lands the name");
    assert_eq!(
        entry.muscle,
        facs::Muscle::ZygomaticusMajor,
        "the muscle it drives is kept"
    );
    assert!(!h.state().busy(), "a name alone asks for no new rig");
    // The list shows the name with the muscle it is.
    let shown = format!("{i:2} smile puller (zygomaticus_major, R+L)");
    assert!(h.query_by_label(&shown).is_some(), "the list shows {shown:?}");

    // Undo takes it back to the muscle's name, redo brings it again.
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run_steps(2);
    assert_eq!(h.state().project().layout.muscles[i].name, None, "undo");
    h.key_press_modifiers(egui::Modifiers::COMMAND | egui::Modifiers::SHIFT, egui::Key::Z);
    h.run_steps(2);
    assert_eq!(
        h.state().project().layout.muscles[i].name.as_deref(),
        Some("smile puller"),
        "redo"
    );

    h.state_mut().save_to(&path);
    assert!(!h.state().is_dirty(), "saved: {:?}", h.state().message());
    drop(h);
    let h2 = harness(Some(path.clone()));
    assert_eq!(
        h2.state().project().layout.muscles[i].name.as_deref(),
        Some("smile puller"),
        "the reopened project has the name"
    );
    // The saved layout is what animate reads: the name is part of it, and it loads.
    let text = std::fs::read_to_string(&path).expect("read");
    assert!(text.contains("\"name\": \"smile puller\""), "saved as a layout field");
}

/// Types `text` over the selected entry's name and presses Enter.
fn type_name(h: &mut Harness<'static, EditorApp>, text: &str) {
    let field = h.get_by_role_and_label(Role::TextInput, "Name");
    field.focus();
    field.type_text(text);
    h.run_steps(2);
    h.key_press(egui::Key::Enter);
    h.run_steps(3);
}

/// Selects the zygomaticus major's entry in the muscle list (through its accessibility action:
/// the list scrolls) and returns its index.
fn select_zygomaticus(h: &mut Harness<'static, EditorApp>) -> usize {
    let i = h
        .state()
        .project()
        .layout
        .muscles
        .iter()
        .position(|e| e.muscle == facs::Muscle::ZygomaticusMajor)
        .expect("a zygomaticus");
    h.get_by_label(&format!("{i:2} zygomaticus_major (R+L)"))
        .click_accesskit();
    h.run_steps(2);
    i
}
