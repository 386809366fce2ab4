//! Each AU moves its region the FACS way, on the generated default head and on the ICT head:
//! measured at landmarks and regions against the neutral face. Also laterality, masking,
//! interaction, the bone floor, the jaw's glide (29, 30) and the air in the cheeks (33, 34).

use face::rig::{Face, MuscleLayout, RigConfig, RigInput};
use face::{Landmarks68, generate_head};
use glam::Vec3;
use std::sync::OnceLock;
use tension_core::SolverConfig;

fn solver() -> SolverConfig {
    Face::default_solver_config()
}

fn default_face() -> Face {
    static FACE: OnceLock<Face> = OnceLock::new();
    FACE.get_or_init(|| {
        let head = generate_head(&face::HeadParams::default(), 5000).expect("default head");
        let layout = MuscleLayout::default_layout().expect("shipped layout");
        Face::new(RigInput::generated(&head), &layout, &RigConfig::default(), solver()).expect("rig")
    })
    .clone()
}

/// The ICT head from `TENSION_FACES_DIR`, or `None` (with a note) when the variable is unset.
fn ict_face() -> Option<Face> {
    static FACE: OnceLock<Option<Face>> = OnceLock::new();
    FACE.get_or_init(|| {
        let Some(dir) = std::env::var_os("TENSION_FACES_DIR") else {
            eprintln!("skipped: TENSION_FACES_DIR is not set (the ICT head lives in the shared faces folder)");
            return None;
        };
        let dir = std::path::PathBuf::from(dir).join("ict-facekit");
        let mesh = face::load_obj(&dir.join("ict_skin_face_headneck.obj"))
            .expect("ICT head must load when TENSION_FACES_DIR is set");
        let lm = face::load_landmarks_json(&dir.join("landmarks.json"), mesh.positions.len()).expect("ICT landmarks");
        let layout = MuscleLayout::default_layout().expect("shipped layout");
        Some(Face::new(RigInput::new(&mesh, &lm), &layout, &RigConfig::default(), solver()).expect("rig ICT"))
    })
    .clone()
}

/// Landmark displacements and the whole skin after posing `aus` from neutral.
struct Posed {
    lm0: [Vec3; 68],
    lm: [Vec3; 68],
    skin0: Vec<Vec3>,
    skin: Vec<Vec3>,
    face: Face,
}

impl Posed {
    fn d(&self, i: usize) -> Vec3 {
        self.lm[i] - self.lm0[i]
    }
    fn scale(&self) -> f32 {
        (self.lm0[36] - self.lm0[45]).length() / 9.6
    }
    /// Mean displacement of the front-facing skin within `r` cm of `centre` as seen from the front.
    fn region(&self, centre: Vec3, r: f32) -> Vec3 {
        let (mut sum, mut n) = (Vec3::ZERO, 0);
        let mut n0 = vec![Vec3::ZERO; self.skin0.len()];
        self.face.write_skin_normals(&self.skin0, &mut n0);
        for ((a, b), nrm) in self.skin0.iter().zip(&self.skin).zip(&n0) {
            if (a.truncate() - centre.truncate()).length() < r && nrm.z > 0.2 && a.z > centre.z - 3.0 * r {
                sum += *b - *a;
                n += 1;
            }
        }
        assert!(n > 0, "no skin near {centre}");
        sum / n as f32
    }
    /// The palpebral fissure's height, as the fidelity tool measures it.
    fn fissure(lm: &[Vec3; 68], right: bool) -> f32 {
        face::fidelity::eye_gaps(lm)[usize::from(!right)]
    }
}

fn pose(mut f: Face, aus: &str) -> Posed {
    let lm0 = f.landmark_positions();
    let skin0 = f.skin_positions();
    let reports = f.pose(aus).unwrap_or_else(|e| panic!("{aus}: {e}"));
    assert!(
        reports.iter().all(|r| r.report.converged),
        "{aus}: not converged: {reports:?}"
    );
    Posed {
        lm: f.landmark_positions(),
        skin: f.skin_positions(),
        lm0,
        skin0,
        face: f,
    }
}

fn check_1_inner_brow_up(f: Face) {
    let p = pose(f, "1E");
    for i in [21, 22] {
        assert!(p.d(i).y > 0.15 * p.scale(), "inner brow L{i} must rise: {}", p.d(i));
    }
    assert!(
        p.d(21).y > p.d(17).y + 0.05,
        "inner more than outer: {} vs {}",
        p.d(21),
        p.d(17)
    );
}

fn check_2_outer_brow_up(f: Face) {
    let p = pose(f, "2E");
    for i in [17, 18, 25, 26] {
        assert!(p.d(i).y > 0.08 * p.scale(), "outer brow L{i} must rise: {}", p.d(i));
    }
    assert!(p.d(18).y > p.d(21).y, "outer more than inner");
}

fn check_4_brows_down_together_glabella_bulge(f: Face) {
    let p = pose(f, "4E");
    assert!(
        p.d(21).y < -0.08 * p.scale() && p.d(22).y < -0.08 * p.scale(),
        "inner brows lower: {} {}",
        p.d(21),
        p.d(22)
    );
    let gap0 = (p.lm0[21] - p.lm0[22]).length();
    let gap = (p.lm[21] - p.lm[22]).length();
    assert!(gap < gap0 - 0.05, "brows drawn together: {gap0} -> {gap}");
    // Out-of-surface displacement (bulge or furrow) between the brows.
    let g = (p.lm0[21] + p.lm0[22]) * 0.5;
    let mut n0 = vec![Vec3::ZERO; p.skin0.len()];
    p.face.write_skin_normals(&p.skin0, &mut n0);
    let out_of_surface = p
        .skin0
        .iter()
        .zip(&p.skin)
        .zip(&n0)
        .filter(|((a, _), _)| (**a - g).length() < 1.2 * p.scale())
        .map(|((a, b), n)| (*b - *a).dot(*n).abs())
        .fold(0.0, f32::max);
    assert!(out_of_surface > 0.03, "glabella bulge/furrow: {out_of_surface} cm");
}

fn check_5_upper_lid_up(f: Face) {
    let p = pose(f, "5E");
    for i in [37, 38, 43, 44] {
        assert!(p.d(i).y > 0.05 * p.scale(), "upper lid L{i} rises: {}", p.d(i));
    }
}

fn check_6_cheek_up_eye_narrower(f: Face) {
    let p = pose(f, "6E");
    let s = p.scale();
    let cheek = p.region(p.lm0[41] - Vec3::Y * 1.6 * s, 0.8 * s);
    assert!(cheek.y > 0.04, "cheek rises: {cheek}");
    // The cheek raiser is mostly the ring's lower-lateral sector; its weaker upper fibres draw the
    // brow down a little (the ICT scans' cheekSquint lowers it 0.09 cm there while the cheek rises
    // 0.41 cm, 0.23 of it), never up.
    let brow = p.region(p.lm0[19] + Vec3::Y * 0.3 * s, 0.6 * s);
    assert!(
        brow.y < 0.1 * cheek.y && brow.y.abs() < 0.35 * cheek.y,
        "the brow comes down a little while the cheek rises: {brow} vs {cheek}"
    );
    let (f0, f1) = (Posed::fissure(&p.lm0, true), Posed::fissure(&p.lm, true));
    assert!(f1 < f0 - 0.02, "eye narrower: {f0} -> {f1}");
}

fn check_7_lids_tighten(f: Face) {
    let p = pose(f, "7E");
    assert!(p.d(41).y > 0.05 * p.scale(), "lower lid rises: {}", p.d(41));
    assert!(Posed::fissure(&p.lm, false) < Posed::fissure(&p.lm0, false) - 0.05);
}

fn check_9_nose_wrinkles_upper_lip_up(f: Face) {
    let p = pose(f, "9E");
    let s = p.scale();
    // The ala is drawn up towards the nasion: the side of the nose bunches (wrinkles).
    assert!(
        p.d(31).y > 0.03 && p.d(31).y > p.d(27).y + 0.03,
        "the ala rises towards the nasion: {} vs {}",
        p.d(31),
        p.d(27)
    );
    assert!(p.d(51).y > 0.05 * s, "upper lip up: {}", p.d(51));
}

fn check_10_upper_lip_up(f: Face) {
    let p = pose(f, "10E");
    for i in [50, 51, 52] {
        assert!(p.d(i).y > 0.08 * p.scale(), "upper lip L{i} up: {}", p.d(i));
    }
    assert!(p.d(57).y.abs() < 0.5 * p.d(51).y, "lower lip stays");
}

fn check_12_corners_up_and_out(f: Face) {
    let p = pose(f, "12E");
    let s = p.scale();
    assert!(
        p.d(48).y > 0.15 * s && p.d(48).x < -0.05 * s,
        "right corner up and out: {}",
        p.d(48)
    );
    assert!(
        p.d(54).y > 0.15 * s && p.d(54).x > 0.05 * s,
        "left corner up and out: {}",
        p.d(54)
    );
}

fn check_15_corners_down(f: Face) {
    let p = pose(f, "15E");
    assert!(
        p.d(48).y < -0.08 * p.scale() && p.d(54).y < -0.08 * p.scale(),
        "corners down: {} {}",
        p.d(48),
        p.d(54)
    );
}

fn check_16_lower_lip_down(f: Face) {
    let p = pose(f, "16E");
    assert!(p.d(57).y < -0.15 * p.scale(), "lower lip down: {}", p.d(57));
    assert!(p.d(51).y.abs() < 0.3 * p.d(57).y.abs(), "upper lip stays: {}", p.d(51));
}

fn check_17_chin_up(f: Face) {
    let p = pose(f, "17E");
    let chin = p.region(p.lm0[8] + Vec3::Y * 1.0 * p.scale(), 0.8 * p.scale());
    assert!(chin.y > 0.08, "chin boss pushed up: {chin}");
}

fn mouth_width(lm: &[Vec3; 68]) -> f32 {
    (lm[48] - lm[54]).length()
}

fn check_18_lips_pucker(f: Face) {
    let p = pose(f, "18E");
    assert!(
        mouth_width(&p.lm) < mouth_width(&p.lm0) - 0.15,
        "mouth narrows: {} -> {}",
        mouth_width(&p.lm0),
        mouth_width(&p.lm)
    );
}

fn check_20_corners_out(f: Face) {
    let p = pose(f, "20E");
    assert!(
        mouth_width(&p.lm) > mouth_width(&p.lm0) + 0.15,
        "mouth widens: {} -> {}",
        mouth_width(&p.lm0),
        mouth_width(&p.lm)
    );
}

fn check_23_24_lips_tighten_and_press(f: Face) {
    let t = pose(f.clone(), "23E");
    assert!(mouth_width(&t.lm) < mouth_width(&t.lm0) - 0.1, "23 narrows the mouth");
    let pr = pose(f, "24E");
    assert!(
        pr.d(62).y < 0.0 && pr.d(66).y > 0.0,
        "24 presses the lips towards each other: {} {}",
        pr.d(62),
        pr.d(66)
    );
    assert!(
        pr.d(62).y - pr.d(66).y < -0.02,
        "by a visible amount: {} {}",
        pr.d(62),
        pr.d(66)
    );
}

fn gap(lm: &[Vec3; 68]) -> f32 {
    (lm[62] - lm[66]).length()
}

fn check_25_26_27_mouth_opens(f: Face) {
    let p25 = pose(f.clone(), "25E");
    assert!(
        gap(&p25.lm) > gap(&p25.lm0) + 0.1,
        "25 parts the lips: {} -> {}",
        gap(&p25.lm0),
        gap(&p25.lm)
    );
    let p26 = pose(f.clone(), "26E");
    let chin = (p26.lm[57] + p26.lm[8] - p26.lm0[57] - p26.lm0[8]) * 0.5;
    assert!(chin.y < -0.4 * p26.scale(), "26 drops the jaw: {chin}");
    let p27 = pose(f, "27E");
    let chin27 = (p27.lm[57] + p27.lm[8] - p27.lm0[57] - p27.lm0[8]) * 0.5;
    assert!(
        chin27.y < chin.y - 0.3 * p27.scale(),
        "27 drops the jaw further than 26: {chin27} vs {chin}"
    );
    assert!(
        gap(&p27.lm) > gap(&p26.lm),
        "27 opens the mouth wider than 26: {} vs {}",
        gap(&p27.lm),
        gap(&p26.lm)
    );
}

fn check_43_45_eyes_close(f: Face) {
    for aus in ["43E", "45E"] {
        let p = pose(f.clone(), aus);
        for right in [true, false] {
            let (f0, f1) = (Posed::fissure(&p.lm0, right), Posed::fissure(&p.lm, right));
            assert!(f1 < 0.25 * f0, "{aus}: the eye closes: {f0} -> {f1}");
        }
    }
}

fn check_unilateral_moves_only_its_side(f: Face) {
    let p = pose(f, "R12E");
    let right = p.d(48).length();
    let left = p.d(54).length();
    assert!(right > 0.2 * p.scale(), "the right corner moves: {right}");
    assert!(left < 0.2 * right, "the left corner barely moves: {left} vs {right}");
    // Far from the midline on the left, nothing moves.
    let far_left = p
        .region(p.lm0[54] + Vec3::X * 1.5 * p.scale(), 0.6 * p.scale())
        .length();
    assert!(far_left < 0.1 * right, "left cheek still: {far_left}");
}

/// Masking by stretch (the paper's hardening skin): the smile's corner rises less and less per unit
/// of intensity as its skin stretches, so the last fifth of the range (D to E) lifts it far less
/// per unit than the range from A to C.
fn check_masking_the_stretched_smile_saturates(f: Face) {
    let lift = |aus: &str| pose(f.clone(), aus).d(48).y;
    let (a, c, d, e) = (lift("12A"), lift("12C"), lift("12D"), lift("12E"));
    let scale = facs::IntensityScale::default();
    let v = |l: char| scale.value(facs::Intensity::from_letter(l));
    let early = (c - a) / (v('C') - v('A'));
    let late = (e - d) / (v('E') - v('D'));
    assert!(early > 0.0, "the smile lifts the corner: A {a}, C {c}");
    // The ICT head's equilibrium (solved to 1e-5 and 1e-6 of the mean arc) gains 0.50 as much per
    // unit from D to E as from A to C, the default head's less; at the faces' 1e-4 stop 0.52 (it
    // passed under 0.5 only while the solver stopped E further short of its equilibrium).
    assert!(
        late < 0.6 * early,
        "the stretched smile resists: D to E lifts {late} cm per unit, A to C {early}"
    );
}

fn check_interaction_2_plus_4_is_not_the_sum(f: Face) {
    let both = pose(f.clone(), "2E+4E");
    let two = pose(f.clone(), "2E");
    let four = pose(f, "4E");
    let worst = (17..27)
        .map(|i| (both.d(i) - (two.d(i) + four.d(i))).length())
        .fold(0.0, f32::max);
    assert!(worst > 0.01, "2+4 must differ from 2 plus 4: {worst}");
}

fn check_nothing_passes_through_bone(f: Face) {
    for aus in ["26E+12E", "4E+9E+17E", "27E+20E", "45E+6E"] {
        let p = pose(f.clone(), aus);
        let s = p.face.solver();
        let x = s.positions();
        for (i, fl) in s.floors().iter().enumerate() {
            if fl.anchor == tension_core::NO_FLOOR {
                continue;
            }
            let depth =
                (Vec3::from_slice(&x[i]) - Vec3::from_slice(&x[fl.anchor as usize])).dot(Vec3::from_array(fl.normal));
            assert!(depth > -1.0e-4, "{aus}: point {i} is {depth} cm under its bone");
        }
    }
}

/// The share of the skin's triangles that fold (turn by more than 90 degrees) from neutral.
fn folded(p: &Posed) -> f32 {
    let all = face::fidelity::Region::all(p.skin0.len());
    face::fidelity::folded_fraction(&p.skin0, &p.skin, p.face.triangles(), &all)
}

/// The deepest any flesh point lies under its bone floor, cm (negative: under).
fn deepest_under_bone(f: &Face) -> f32 {
    let s = f.solver();
    let x = s.positions();
    s.floors()
        .iter()
        .enumerate()
        .filter(|(_, fl)| fl.anchor != tension_core::NO_FLOOR)
        .map(|(i, fl)| {
            (Vec3::from_slice(&x[i]) - Vec3::from_slice(&x[fl.anchor as usize])).dot(Vec3::from_array(fl.normal))
        })
        .fold(f32::INFINITY, f32::min)
}

/// AU 29: the jaw slides forward by its protrusion and carries the chin and lower lip with it; the
/// upper lip, on the skull, stays.
fn check_29_jaw_thrust_moves_the_chin_and_lower_lip_forward(f: Face) {
    let p = pose(f, "29E");
    let thrust = face::rig::jaw::JAW_THRUST_CM * p.face.rig().scale;
    let (chin, lower, upper) = (p.d(8), p.d(57), p.d(51));
    eprintln!(
        "29E: chin {chin}, lower lip {lower}, upper lip {upper} (protrusion {thrust} cm); folded {:.4} %",
        100.0 * folded(&p)
    );
    // The chin's soft tissue follows its bone most of the way (the default head 96 %, the ICT
    // head 78 %).
    assert!(
        chin.z > 0.7 * thrust && chin.z < 1.2 * thrust,
        "the chin comes forward by about the protrusion: {chin} for {thrust}"
    );
    assert!(chin.y < 0.0, "and down the eminence: {chin}");
    assert!(chin.x.abs() < 0.05 * thrust, "and not sideways: {chin}");
    assert!(lower.z > 0.6 * thrust, "the lower lip comes forward: {lower}");
    assert!(upper.z.abs() < 0.3 * thrust, "the upper lip stays: {upper}");
    assert!(folded(&p) < 0.001, "29E folds {} of the skin", folded(&p));
    assert!(deepest_under_bone(&p.face) > -1.0e-4, "29E: flesh under bone");
    // A thrust is a pure slide: every bone point of the jaw, and of the bone under the jaw line
    // that follows it, moves by the same vector.
    let s = p.face.solver();
    let rig = p.face.rig();
    let jaw = rig.jaw_body.expect("a jaw") as usize;
    let slide = s.glides()[jaw].translation_cm;
    assert!((slide.z - thrust).abs() < 1.0e-5, "{slide}");
    let bodies = s.net().bodies();
    for &b in std::iter::once(&(jaw as u32)).chain(&rig.jaw_followers) {
        for &q in &bodies[b as usize].points {
            let moved = s.position(q) - s.net().rest_positions()[q as usize];
            assert!(
                (moved - slide).length() < 1.0e-4,
                "bone point {q} of body {b} moved {moved}, not {slide}"
            );
        }
    }
}

/// AU 30: L30 and R30 take the lower lip and chin to opposite sides by the same amount (a turn
/// about the condyle of the side they move to, so also a little forward), and leave the upper lip
/// and the face above.
fn check_30_jaw_sideways_moves_the_chin_to_its_side_symmetrically(f: Face) {
    let (l, r) = (pose(f.clone(), "L30E"), pose(f, "R30E"));
    let side = face::rig::jaw::JAW_SIDEWAYS_CM * l.face.rig().scale;
    let (cl, cr) = (l.d(8), r.d(8));
    let (ll, lr) = (l.d(57), r.d(57));
    eprintln!(
        "L30E chin {cl} lower lip {ll}, R30E chin {cr} lower lip {lr} (excursion {side} cm at the incisors); folded {:.4} % / {:.4} %",
        100.0 * folded(&l),
        100.0 * folded(&r)
    );
    // The chin follows its bone most of the way (the default head 65 % of the incisors' travel,
    // nearer the condyles than they are; the ICT head 62 %); the lower lip, tied to the upper one
    // at the corners, less on the ICT head (39 %).
    assert!(
        cl.x > 0.5 * side && cl.x < 1.2 * side,
        "L30 takes the chin to the subject's left: {cl}"
    );
    assert!(cr.x < -0.5 * side && cr.x > -1.2 * side, "R30 to the right: {cr}");
    assert!(ll.x > 0.3 * side && lr.x < -0.3 * side, "and the lower lip: {ll}, {lr}");
    assert!(
        cl.z > 0.0 && cr.z > 0.0,
        "a turn about a condyle brings the chin a little forward: {cl}, {cr}"
    );
    let mirrored = |d: Vec3| Vec3::new(-d.x, d.y, d.z);
    assert!(
        (cl - mirrored(cr)).length() < 0.1 * side,
        "the two are mirror images: {cl} vs {cr}"
    );
    assert!(
        (ll - mirrored(lr)).length() < 0.1 * side,
        "the two are mirror images: {ll} vs {lr}"
    );
    for p in [&l, &r] {
        assert!(p.d(51).length() < 0.2 * side, "the upper lip stays: {}", p.d(51));
        assert!(p.d(30).length() < 0.05 * side, "the nose stays: {}", p.d(30));
        assert!(folded(p) < 0.001, "30E folds {} of the skin", folded(p));
        assert!(deepest_under_bone(&p.face) > -1.0e-4, "30E: flesh under bone");
    }
}

/// The cheek's outward bulge on side `side` (0 right, 1 left): the displacement along the rest
/// normal, averaged over the skin the air presses, weighted by how hard it presses there.
fn cheek_bulge(p: &Posed, side: usize) -> f32 {
    let mut n0 = vec![Vec3::ZERO; p.skin0.len()];
    p.face.write_skin_normals(&p.skin0, &mut n0);
    let (mut sum, mut weight) = (0.0, 0.0);
    for &(i, a) in &p.face.cheek_air().sides[side] {
        let i = i as usize;
        sum += (p.skin[i] - p.skin0[i]).dot(n0[i]) * a.length();
        weight += a.length();
    }
    assert!(weight > 0.0, "no cheek skin on side {side}");
    sum / weight
}

/// AU 33/34: the air in the closed mouth pushes the cheeks out along their normals, far more than
/// it moves the lips, which stay shut; one-sided puffs stay on their side.
fn check_33_34_air_puffs_the_cheeks_out_and_the_lips_stay_shut(f: Face) {
    let p = pose(f.clone(), "34E");
    let (right, left) = (cheek_bulge(&p, 0), cheek_bulge(&p, 1));
    let lips = [48, 51, 54, 57]
        .map(|i| p.d(i).length())
        .into_iter()
        .fold(0.0f32, f32::max);
    eprintln!(
        "34E: cheek bulge right {right} cm, left {left} cm; lips move at most {lips} cm; gap {} -> {}; folded {:.4} %",
        gap(&p.lm0),
        gap(&p.lm),
        100.0 * folded(&p)
    );
    for b in [right, left] {
        assert!(b > 0.25 * p.scale(), "the cheeks bulge out: {b}");
        assert!(b > 2.0 * lips, "the cheeks move more than the lips: {b} vs {lips}");
    }
    assert!(
        (right - left).abs() < 0.15 * right,
        "both cheeks alike: {right} vs {left}"
    );
    assert!(
        gap(&p.lm) < gap(&p.lm0) + 0.05 * p.scale(),
        "the lips stay shut: {} -> {}",
        gap(&p.lm0),
        gap(&p.lm)
    );
    assert!(folded(&p) < 0.001, "34E folds {} of the skin", folded(&p));
    assert!(deepest_under_bone(&p.face) > -1.0e-4, "34E: flesh under bone");
    let one = pose(f.clone(), "R33E");
    let (r1, l1) = (cheek_bulge(&one, 0), cheek_bulge(&one, 1));
    assert!(
        r1 > 0.25 * one.scale() && l1.abs() < 0.1 * r1,
        "R33 puffs the right cheek only: {r1} vs {l1}"
    );
}

macro_rules! au_tests {
    ($($name:ident),* $(,)?) => {
        mod default_head {
            $( #[test] fn $name() { super::$name(super::default_face()); } )*
        }
        mod ict_head {
            $( #[test] fn $name() { if let Some(f) = super::ict_face() { super::$name(f); } } )*
        }
    };
}

au_tests!(
    check_1_inner_brow_up,
    check_2_outer_brow_up,
    check_4_brows_down_together_glabella_bulge,
    check_5_upper_lid_up,
    check_6_cheek_up_eye_narrower,
    check_7_lids_tighten,
    check_9_nose_wrinkles_upper_lip_up,
    check_10_upper_lip_up,
    check_12_corners_up_and_out,
    check_15_corners_down,
    check_16_lower_lip_down,
    check_17_chin_up,
    check_18_lips_pucker,
    check_20_corners_out,
    check_23_24_lips_tighten_and_press,
    check_25_26_27_mouth_opens,
    check_43_45_eyes_close,
    check_unilateral_moves_only_its_side,
    check_masking_the_stretched_smile_saturates,
    check_interaction_2_plus_4_is_not_the_sum,
    check_nothing_passes_through_bone,
    check_29_jaw_thrust_moves_the_chin_and_lower_lip_forward,
    check_30_jaw_sideways_moves_the_chin_to_its_side_symmetrically,
    check_33_34_air_puffs_the_cheeks_out_and_the_lips_stay_shut,
);

#[test]
fn the_shipped_layout_has_every_muscle_the_au_table_names() {
    let layout = MuscleLayout::default_layout().expect("shipped layout");
    let table = facs::MuscleTable::default();
    let jaw: Vec<facs::Muscle> = layout.jaw.drivers.clone();
    for (au, row) in table.rows() {
        for w in row {
            let laid = layout.muscles.iter().any(|m| m.muscle == w.muscle) || jaw.contains(&w.muscle);
            assert!(
                laid,
                "AU {} names {} but the layout has no such muscle",
                au.number(),
                w.muscle.name()
            );
        }
    }
    let _ = Landmarks68::NOSE_TIP;
}

/// The head and eye AUs turn the way their names say, in the face's frame (it looks along +z, y up,
/// the subject's left at +x): 53 lifts the nose, 54 lowers it, 51 turns it to the subject's left,
/// 55 tilts the crown to the left; 63 turns the gaze up, 61 to the left.
#[test]
fn head_and_eye_turns_go_where_their_names_say() {
    let turned = |aus: &str, head: bool, v: Vec3| {
        let mut f = default_face();
        f.pose(aus).unwrap_or_else(|e| panic!("{aus}: {e}"));
        if head {
            f.head_rotation() * v
        } else {
            f.eye_rotation() * v
        }
    };
    let (front, up) = (Vec3::Z, Vec3::Y);
    assert!(turned("53E", true, front).y > 0.3, "53 head up lifts the nose");
    assert!(turned("54E", true, front).y < -0.3, "54 head down lowers the nose");
    assert!(
        turned("51E", true, front).x > 0.3,
        "51 turns the head to the subject's left"
    );
    assert!(
        turned("55E", true, up).x > 0.3,
        "55 tilts the crown to the subject's left"
    );
    assert!(turned("63E", false, front).y > 0.3, "63 eyes up");
    assert!(turned("61E", false, front).x > 0.3, "61 eyes left");
}

/// The jaw's glide and the air are ramped with the muscles: however many increments, the change
/// ends where one step does (to the solver's stopping accuracy), and each increment's jaw sits
/// between the start and the target.
#[test]
fn the_jaw_glide_and_the_cheek_air_end_where_one_step_does_in_any_number_of_increments() {
    let aus = "29E+L30C+34E";
    let mut one = default_face();
    one.set_increments(1);
    one.pose(aus).unwrap();
    let mut many = default_face();
    many.set_increments(5);
    let jaw = many.rig().jaw_body.expect("the default head has a jaw") as usize;
    let (m, r) = many.status_for(&facs::AuSet::parse(aus).unwrap());
    let mut forward = Vec::new();
    many.apply_status(&m, &r, |f, _| forward.push(f.solver().glides()[jaw].translation_cm.z))
        .unwrap();
    assert!(
        forward.windows(2).all(|w| w[1] > w[0]),
        "the jaw comes forward step by step: {forward:?}"
    );
    assert_eq!(one.solver().glides()[jaw], many.solver().glides()[jaw]);
    let worst = one
        .skin_positions()
        .iter()
        .zip(many.skin_positions())
        .map(|(a, b)| (*a - b).length())
        .fold(0.0f32, f32::max);
    eprintln!("1 vs 5 increments: {worst} cm");
    // The face's solver stops at a residual move of 1e-4 of the mean arc, a few hundredths of a
    // millimetre from the equilibrium (measured: 0.002 cm apart).
    assert!(worst < 0.01, "5 increments end {worst} cm from one step");
}

/// A rigid status that is not a number (an embedding's bug) is a typed error, and the face does
/// not move.
#[test]
fn a_nan_jaw_thrust_or_cheek_puff_is_a_typed_error_and_moves_nothing() {
    let mut f = default_face();
    let before = f.skin_positions();
    for bad in [
        facs::RigidStatus {
            jaw_thrust: f32::NAN,
            ..Default::default()
        },
        facs::RigidStatus {
            jaw_sideways: f32::NAN,
            ..Default::default()
        },
        facs::RigidStatus {
            cheek_puff: facs::PerSide {
                left: f32::NAN,
                right: 0.0,
            },
            ..Default::default()
        },
    ] {
        let r = f.apply_status(&facs::MuscleStatus::new(), &bad, |_, _| {});
        assert!(
            matches!(
                r,
                Err(face::rig::RigError::Net(tension_core::NetError::NotFinite { .. }))
            ),
            "{bad:?}: {r:?}"
        );
    }
    assert_eq!(f.skin_positions(), before);
}

/// The air presses per unit area, as every stiffness of the rig is per unit area: the same head
/// at a quarter and at twice the default resolution puffs its cheeks as far.
#[test]
fn the_cheeks_puff_as_far_at_any_mesh_resolution() {
    let layout = MuscleLayout::default_layout().expect("shipped layout");
    let bulge = |vertices: usize| {
        let head = generate_head(&face::HeadParams::default(), vertices).expect("head");
        let f = Face::new(RigInput::generated(&head), &layout, &RigConfig::default(), solver()).expect("rig");
        let p = pose(f, "34E");
        (cheek_bulge(&p, 0) + cheek_bulge(&p, 1)) * 0.5
    };
    let (coarse, fine) = (bulge(2500), bulge(10000));
    eprintln!("34E cheek bulge: {coarse} cm at 2,500 vertices, {fine} cm at 10,000");
    assert!(coarse > 0.25 && fine > 0.25, "{coarse}, {fine}");
    assert!((coarse - fine).abs() < 0.15 * fine, "{coarse} vs {fine}");
}

/// Showing the tongue (AU 19) drops the jaw a little and parts the lips, and the tongue comes out
/// between them: its tip ends in front of the lips, and what is in front of the lips lies in the
/// opening between the upper and the lower lip (it does not pass through closed lips).
#[test]
fn the_tongue_comes_out_between_parted_lips() {
    let head = generate_head(&face::HeadParams::default(), 5000).expect("default head");
    let tongue = face::parts::generated_parts(&head)
        .into_iter()
        .find(|p| p.name == "tongue")
        .expect("the default head has a tongue");
    let p = pose(default_face(), "19E");
    let s = p.scale();
    assert!(
        gap(&p.lm) > gap(&p.lm0) + 0.6 * s,
        "19E parts the lips: {} -> {} cm",
        gap(&p.lm0),
        gap(&p.lm)
    );
    let at = tongue.placed(&face::parts::PartPose::of(&p.face));
    let (upper, lower) = (p.lm[62], p.lm[66]);
    let lips_z = upper.z.max(lower.z);
    let tip = at.iter().map(|q| q.z).fold(f32::MIN, f32::max);
    eprintln!(
        "19E: lip gap {} -> {} cm, tongue tip {} cm in front of the lips",
        gap(&p.lm0),
        gap(&p.lm),
        tip - lips_z
    );
    assert!(
        tip > lips_z + 0.5 * s,
        "the tongue's tip {tip} must pass the lips at {lips_z}"
    );
    // The opening seen from the front: the inner lip contour (landmarks 60-67), corner to corner.
    let mouth: Vec<Vec3> = (60..68).map(|i| p.lm[i]).collect();
    let inside = |q: &Vec3| {
        let mut inside = false;
        for k in 0..mouth.len() {
            let (a, b) = (mouth[k], mouth[(k + 1) % mouth.len()]);
            if (a.y > q.y) != (b.y > q.y) && q.x < a.x + (q.y - a.y) / (b.y - a.y) * (b.x - a.x) {
                inside = !inside;
            }
        }
        inside
    };
    let outside: Vec<&Vec3> = at.iter().filter(|q| q.z > lips_z).collect();
    assert!(!outside.is_empty());
    for q in outside {
        assert!(
            inside(q),
            "tongue point {q} in front of the lips must lie in the opening between them ({} < y < {} at the midline)",
            lower.y,
            upper.y
        );
    }
}
