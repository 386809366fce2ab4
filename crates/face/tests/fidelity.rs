//! The skin-quality and fidelity measures (DESIGN.md): their definitions on hand-made fields, and
//! what they say about the rig on the default head and, when `TENSION_FACES_DIR` is set, on the ICT
//! scan head against its own scan-derived shapes.

use face::Mesh;
use face::fidelity::{
    Adjacency, COMBINATIONS, Measurer, Region, cosine, displacement, folded_fraction, load_references, norm, roughness,
    single_aus,
};
use face::rig::{Face, MuscleLayout, RigConfig, RigInput};
use facs::AuSet;
use glam::Vec3;

/// A flat `n x n` grid of unit squares, two triangles each, in the z = 0 plane.
fn grid(n: usize) -> Mesh {
    let mut pos = Vec::new();
    for y in 0..n {
        for x in 0..n {
            pos.push(Vec3::new(x as f32, y as f32, 0.0));
        }
    }
    let mut tris = Vec::new();
    for y in 0..n - 1 {
        for x in 0..n - 1 {
            let i = (y * n + x) as u32;
            let n = n as u32;
            tris.push([i, i + 1, i + n + 1]);
            tris.push([i, i + n + 1, i + n]);
        }
    }
    Mesh::new(pos, tris)
}

#[test]
fn a_rigid_shift_is_perfectly_smooth_and_a_spike_is_rough() {
    let m = grid(9);
    let n = m.positions.len();
    let adj = Adjacency::new(n, &m.triangles);
    let region = Region::all(n);
    let shift = vec![Vec3::new(0.1, 0.2, 0.3); n];
    assert!(
        roughness(&shift, &adj, &region) < 1.0e-6,
        "a uniform displacement has no Laplacian"
    );
    let mut spike = vec![Vec3::ZERO; n];
    spike[40] = Vec3::Z;
    let r = roughness(&spike, &adj, &region);
    // (L d) is 1 at the spike and -1/deg at each of its neighbours.
    assert!(r > 1.0 && r < 1.2, "a one-vertex spike: {r}");
    // A smooth bump is far smoother than the spike.
    let bump: Vec<Vec3> = m
        .positions
        .iter()
        .map(|p| Vec3::Z * (-((p.x - 4.0).powi(2) + (p.y - 4.0).powi(2)) / 8.0).exp())
        .collect();
    assert!(roughness(&bump, &adj, &region) < 0.3 * r);
}

#[test]
fn folds_cosine_and_amplitude_follow_their_definitions() {
    let m = grid(5);
    let n = m.positions.len();
    let region = Region::all(n);
    // Mirroring the sheet through x turns every triangle over.
    let mirrored: Vec<Vec3> = m.positions.iter().map(|p| Vec3::new(-p.x, p.y, p.z)).collect();
    assert_eq!(folded_fraction(&m.positions, &mirrored, &m.triangles, &region), 1.0);
    // Lifting it keeps every normal.
    let lifted: Vec<Vec3> = m.positions.iter().map(|p| *p + Vec3::Z).collect();
    assert_eq!(folded_fraction(&m.positions, &lifted, &m.triangles, &region), 0.0);
    let d = displacement(&m.positions, &lifted);
    let twice: Vec<Vec3> = d.iter().map(|v| *v * 2.0).collect();
    assert!((cosine(&d, &twice, &region) - 1.0).abs() < 1.0e-6);
    assert!((norm(&twice, &region) / norm(&d, &region) - 2.0).abs() < 1.0e-5);
    let sideways = vec![Vec3::X; n];
    assert!(cosine(&d, &sideways, &region).abs() < 1.0e-6);
    // Measures stay inside the region.
    let half = Region::first(n / 2, n);
    assert!(norm(&d, &half) < norm(&d, &region));
}

/// The default head at `resolution` vertices, rigged with the shipped layout.
fn default_face_at(resolution: usize) -> Face {
    face::rig::default_face(resolution).expect("default face").1
}

/// The default head at `resolution` vertices, rigged with the shipped layout, measured everywhere.
fn default_measurer_at(resolution: usize) -> Measurer {
    let face = default_face_at(resolution);
    let n = face.vertex_count();
    Measurer::new(face, Region::all(n))
}

fn default_measurer() -> Measurer {
    default_measurer_at(5000)
}

#[test]
fn default_head_keeps_flesh_over_bone_and_closes_the_eyes() {
    let m = default_measurer();
    for aus in ["12E", "4E", "6E+12E", "1E+2E+5E+27E", "43E", "45E"] {
        let set = AuSet::parse(aus).expect("notation");
        let got = m.measure(&set, None).expect("pose");
        assert!(got.converged, "{aus}: not converged");
        assert_eq!(got.quality.under_bone, 0, "{aus}: skin under bone");
        // The skin's resting tension folds it smoothly: at most 0.2 % of the triangles turn over
        // (1E+2E+5E+27E: 0.16 %).
        assert!(
            got.quality.folded_pct <= 0.2,
            "{aus}: {} % of the triangles folded",
            got.quality.folded_pct
        );
        if aus.starts_with('4') && aus.len() == 3 {
            // 43E and 45E close both eyes.
            for g in got.quality.eye_gap_ratio {
                assert!(g < 0.1, "{aus}: eye gap {g} of neutral");
            }
        }
    }
}

/// The ICT scan head's folder, mesh and rig (shipped layout and defaults), or `None` (with a note
/// that the test skipped) where `TENSION_FACES_DIR` is not set.
fn ict_face() -> Option<(std::path::PathBuf, Mesh, Face)> {
    let Some(dir) = std::env::var_os("TENSION_FACES_DIR") else {
        eprintln!("skipped: TENSION_FACES_DIR is not set (the ICT head lives in the shared faces folder)");
        return None;
    };
    let dir = std::path::PathBuf::from(dir).join("ict-facekit");
    let mesh = face::load_obj(&dir.join("ict_skin_face_headneck.obj")).expect("ICT head");
    let lm = face::load_landmarks_json(&dir.join("landmarks.json"), mesh.positions.len()).expect("landmarks");
    let layout = MuscleLayout::default_layout().expect("shipped layout");
    let face = Face::new(
        RigInput::new(&mesh, &lm),
        &layout,
        &RigConfig::default(),
        Face::default_solver_config(),
    )
    .expect("rig ICT");
    Some((dir, mesh, face))
}

#[test]
fn ict_head_moves_like_its_scans_where_the_rig_is_fitted() {
    let Some((dir, mesh, face)) = ict_face() else {
        return;
    };
    let refs = load_references(
        &dir.join("expressions"),
        &dir.join("expressions/map.json"),
        &mesh.positions,
    )
    .expect("ICT reference shapes");
    let m = Measurer::new(face, Region::first(9409, mesh.positions.len()));
    // The jaw opens the mouth as the scan does (the chin carried, the upper lip held, the corners
    // unfolding, the neck stretching), without tearing: 27E reached cosine 0.88 with 1.9 % of the
    // face's triangles folded in the second round (7.3 % before), 0.907 and 0.79 % with the skin's
    // resting tension, the neck bound to the jaw over 1 cm and the jaw's tissue 2x (not 6x) firmer.
    let jaw = refs.iter().find(|r| r.key == "27").expect("27 in map.json");
    let got = m.measure(&jaw.aus, Some(&jaw.displacement)).expect("pose 27E");
    let c = got.cosine.unwrap_or(0.0);
    assert!(c > 0.88, "27E: cosine to the scan jawOpen {c}");
    assert!(
        got.quality.folded_pct < 1.0,
        "27E folds {} % of the face",
        got.quality.folded_pct
    );
    for key in ["12", "20", "27", "45"] {
        let r = refs.iter().find(|r| r.key == key).expect("reference in map.json");
        let got = m.measure(&r.aus, Some(&r.displacement)).expect("pose");
        let (c, a) = (got.cosine.unwrap_or(0.0), got.amplitude.unwrap_or(0.0));
        assert!(c > 0.6, "AU {key}: cosine to the scan {c}");
        assert!((0.35..2.0).contains(&a), "AU {key}: amplitude ratio {a}");
        assert_eq!(got.quality.under_bone, 0, "AU {key}: skin under bone");
        if key != "27" {
            // Smooth, not crumpled: few folds (12E 0.48 %, 20E 0.09 %, 45E 0.19 %).
            let folded = got.quality.folded_pct;
            assert!(folded < 0.6, "AU {key}: {folded} % of the face folded");
        }
        if key != "45" {
            // As smooth as the scan shapes (0.016-0.094): 12E 0.033, 20E 0.034, 27E 0.038.
            let rough = got.quality.roughness;
            assert!(rough < 0.1, "AU {key}: roughness {rough}");
        }
        if key == "45" {
            for g in got.quality.eye_gap_ratio {
                assert!(g < 0.1, "45E closes both eyes: gap {g} of neutral");
            }
        }
    }
    // Over every reference, sides included: the shipped layout, fitted on the bilateral ten, gives
    // mean cosine 0.807 and amplitude 0.91 (0.775 and 0.89 with the hand-placed layout before it).
    let (mut cos, mut amp) = (0.0, 0.0);
    for r in &refs {
        let got = m.measure(&r.aus, Some(&r.displacement)).expect("pose");
        cos += got.cosine.unwrap_or(0.0) / refs.len() as f32;
        amp += got.amplitude.unwrap_or(0.0) / refs.len() as f32;
    }
    assert!(cos > 0.8, "mean cosine to the ICT scans {cos}");
    assert!((0.7..1.4).contains(&amp), "mean amplitude ratio {amp}");
}

/// Issue 9's quality bar on the ICT scan head, for every AU the face shows at E and every combination
/// of `COMBINATIONS`: at most 0.2 % of the face's triangles fold, roughness at most 0.1 (the scan
/// shapes' 0.016-0.094), no arc at its limit, no skin under bone, 43 and 45 close both eyes to under a
/// tenth of the neutral gap. Measured at the end of the seventh round: worst folds 0.18 % (27E, the
/// skin under the chin bunching as the jaw opens), worst roughness 0.090.
#[test]
fn ict_head_every_au_and_combination_folds_smoothly_without_tearing() {
    let Some((_, mesh, face)) = ict_face() else {
        return;
    };
    let mut sets = single_aus(&face);
    assert!(sets.len() >= 30, "the ICT face shows {} AUs", sets.len());
    sets.extend(COMBINATIONS.iter().map(|s| s.to_string()));
    let m = Measurer::new(face, Region::first(9409, mesh.positions.len()));
    assert_quality_bar(&m, &sets);
}

/// The default head at 7,000 vertices (the fidelity tool's default), every AU at E and every
/// combination: folds at most 0.2 % (worst measured 0.16 %, 16E), no arc at its limit, no skin under
/// bone, 43 and 45 close both eyes, roughness at most 0.1 (worst measured 0.096, 38E; the nostril
/// compressor 39E, which moves a patch of the nose's side about 1 cm across, 0.093 with heads of
/// 1.7 cm, 0.103 with 1.4 cm).
#[test]
fn default_head_every_au_and_combination_folds_smoothly_without_tearing() {
    let m = default_measurer_at(7000);
    let mut sets = single_aus(&default_face_at(2000));
    assert!(sets.len() >= 30, "the default face shows {} AUs", sets.len());
    sets.extend(COMBINATIONS.iter().map(|s| s.to_string()));
    assert_quality_bar(&m, &sets);
}

/// Issue 9's quality bar on every set: converged, folds at most 0.2 %, roughness at most 0.1, no arc
/// at its limit, nothing under bone, and 43/45 close both eyes to under 10 % of the neutral gap.
/// Fails with every set that misses it.
fn assert_quality_bar(m: &Measurer, sets: &[String]) {
    let mut failures = Vec::new();
    for aus in sets {
        let set = AuSet::parse(aus).expect("notation");
        let got = m.measure(&set, None).expect("pose");
        let q = got.quality;
        if !got.converged {
            failures.push(format!("{aus}: not converged"));
        }
        if q.folded_pct > 0.2 {
            failures.push(format!("{aus}: {} % of the measured region folded", q.folded_pct));
        }
        if q.roughness > 0.1 {
            failures.push(format!("{aus}: roughness {}", q.roughness));
        }
        if q.arcs_past_limit > 0 || q.under_bone > 0 {
            failures.push(format!(
                "{aus}: {} arcs at their limit, {} points under bone",
                q.arcs_past_limit, q.under_bone
            ));
        }
        if aus == "43E" || aus == "45E" {
            for g in q.eye_gap_ratio {
                if g >= 0.1 {
                    failures.push(format!("{aus}: eye gap {g} of neutral"));
                }
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} sets fail:\n{}",
        failures.len(),
        sets.len(),
        failures.join("\n")
    );
}

/// The default head's displacement, AU by AU, at two resolutions, compared on the coarse head's
/// vertices (each matched to the nearest vertex of the fine head's neutral skin).
#[test]
fn a_head_at_2000_and_at_12000_vertices_takes_the_same_shape() {
    let (coarse, fine) = (default_measurer_at(2000), default_measurer_at(12_000));
    let (rest_c, rest_f) = (coarse.rest(), fine.rest());
    assert!(
        rest_f.len() > 5 * rest_c.len(),
        "{} vs {} vertices",
        rest_c.len(),
        rest_f.len()
    );
    let nearest: Vec<usize> = rest_c
        .iter()
        .map(|p| {
            (0..rest_f.len())
                .min_by(|&a, &b| {
                    (rest_f[a] - *p)
                        .length_squared()
                        .total_cmp(&(rest_f[b] - *p).length_squared())
                })
                .expect("fine head has vertices")
        })
        .collect();
    let all = Region::all(rest_c.len());
    for aus in ["12E", "4E", "R6E", "27E"] {
        let set = AuSet::parse(aus).expect("notation");
        let pose = |m: &Measurer| {
            let (face, _, converged, _) = m.pose(&set).expect("pose");
            assert!(converged, "{aus}: not converged");
            displacement(m.rest(), &face.skin_positions())
        };
        let (dc, df) = (pose(&coarse), pose(&fine));
        let sampled: Vec<Vec3> = nearest.iter().map(|&j| df[j]).collect();
        let c = cosine(&dc, &sampled, &all);
        let a = norm(&sampled, &all) / norm(&dc, &all);
        // Measured at the end of the second round, against 20,000 vertices: the shape agrees from
        // 1,500 vertices up (cosine 0.92-0.99), the amplitude of the smile does not yet (0.67-1.07 of
        // the coarse head's), which is issue 9's target; this guards the shape and bounds the spread.
        assert!(c > 0.9, "{aus}: cosine between the resolutions {c}");
        assert!((0.7..1.4).contains(&a), "{aus}: amplitude ratio fine / coarse {a}");
    }
}
