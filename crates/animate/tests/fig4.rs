//! `animate` with no arguments reproduces the paper's Fig. 4 series into `./out/`: every panel
//! and the sheet exist, and each AU panel differs from neutral where the AU acts and little
//! elsewhere; the unilateral ones (R1, R2, R6) only on the subject's right, the image's left.

mod common;

use common::*;

#[test]
fn no_arguments_writes_fig4_where_each_au_acts() {
    if !gpu_available() {
        return;
    }
    let dir = scratch("fig4");
    let out = animate(&dir, &[]);
    assert!(out.status.success(), "{}", text(&out));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("fig4.png"), "it says what it wrote:\n{stdout}");
    let o = dir.join("out");
    for p in animate::fig4::PANELS {
        let f = o.join(format!("{}.png", p.stem));
        assert!(f.is_file(), "missing {}", f.display());
        assert!(stdout.contains(p.stem), "{} not reported", p.stem);
    }
    let sheet = load(&o.join("fig4.png"));
    let neutral = load(&o.join("fig4a_neutral.png"));
    assert!(sheet.width() > neutral.width(), "the sheet holds several panels");
    // No temporary files are left behind.
    for f in files_under(&o) {
        let name = f.file_name().unwrap().to_string_lossy().into_owned();
        assert!(!name.starts_with('.') && !name.contains("tmp"), "left over: {name}");
    }

    let (w, h, frames) = read_landmarks(&o.join("fig4_landmarks2d.json"));
    assert_eq!(frames.len(), animate::fig4::PANELS.len());
    let lm = &frames[0].1;
    assert_eq!(lm.len(), 68);
    let right_brow = box_around(lm, &[17, 18, 19, 20, 21], 18.0 * w as f32 / 512.0, w, h);
    let left_brow = box_around(lm, &[22, 23, 24, 25, 26], 18.0 * w as f32 / 512.0, w, h);
    let mouth = box_around(lm, &(48..60).collect::<Vec<_>>(), 12.0 * w as f32 / 512.0, w, h);
    let right_cheek = box_around(lm, &[1, 2, 3, 31, 36, 39, 48], 0.0, w, h);
    let left_cheek = box_around(lm, &[15, 14, 13, 35, 45, 42, 54], 0.0, w, h);
    // The image's halves, leaving a strip at the midline.
    let strip = w / 40;
    let image_left = [0, 0, w / 2 - strip, h];
    let image_right = [w / 2 + strip, 0, w, h];

    let panel = |stem: &str| load(&o.join(format!("{stem}.png")));
    let d = |stem: &str, r: Box2| mean_diff(&neutral, &panel(stem), r);
    let acts = |stem: &str, r: Box2, what: &str| {
        let v = d(stem, r);
        assert!(v > 1.5, "{stem}: {what} should change, mean difference {v:.2}");
        v
    };
    let quiet = |stem: &str, r: Box2, what: &str, than: f64| {
        let v = d(stem, r);
        // The skin sheet carries a little of a one-sided pull across the midline (a grey level or two
        // over the other brow under the skin's resting tension: 9 % of the acting brow's change, where
        // ICT-FaceKit's scan of a one-sided inner brow raise moves the other half by 8 % of the
        // acting half's displacement); "barely" is under a quarter of the acting side and 2.5 grey
        // levels.
        assert!(
            v < 2.5 && v < than / 4.0,
            "{stem}: {what} should barely change, mean difference {v:.2} (acting region {than:.2})"
        );
    };

    // Brow actions: the brows move, the mouth does not.
    for stem in ["fig4e_1E", "fig4g_2E", "fig4h_4E", "fig4i_2E_4E"] {
        let r = acts(stem, right_brow, "the right brow");
        acts(stem, left_brow, "the left brow");
        quiet(stem, mouth, "the mouth", r);
    }
    // Unilateral actions on the subject's right: the image's left changes, its right barely.
    for stem in ["fig4d_R1E", "fig4f_R2E"] {
        let r = acts(stem, right_brow, "the right brow");
        quiet(stem, left_brow, "the left brow", r);
        quiet(stem, mouth, "the mouth", r);
    }
    for stem in ["fig4d_R1E", "fig4f_R2E", "fig4j_R6E"] {
        let l = d(stem, image_left);
        let r = d(stem, image_right);
        // The skin's resting tension (its shape stiffness) carries a one-sided pull a little across
        // the nose and the philtrum: R6E shades the other half at 1/7.6 of the acting half (under
        // 1/8 without it). ICT-FaceKit's scan of cheekSquint_L moves the other half 2.7 % as much as
        // its own, so this bound is looser than the scan.
        assert!(l > 0.2 && r < l / 7.0, "{stem}: image left {l:.3}, image right {r:.3}");
    }
    // Cheek raiser: the right cheek (R6), both cheeks with 4 (4+6).
    let r = acts("fig4j_R6E", right_cheek, "the right cheek");
    quiet("fig4j_R6E", left_cheek, "the left cheek", r);
    acts("fig4k_4E_6E", right_cheek, "the right cheek");
    acts("fig4k_4E_6E", left_cheek, "the left cheek");
    acts("fig4k_4E_6E", right_brow, "the right brow");

    // The chin view of 4 differs from the chin view of neutral.
    let chin0 = panel("fig4l_chin_neutral");
    let chin4 = panel("fig4m_chin_4E");
    assert!(mean_diff(&chin0, &chin4, [0, 0, w, h]) > 0.05, "4 shows from below");
    // The muscles overlay draws on the face: the front muscles panel differs from neutral.
    assert!(d("fig4b_neutral_muscles", [0, 0, w, h]) > 1.0);
}
