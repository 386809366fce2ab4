//! Skin quality and fidelity: the measures of DESIGN.md, one definition shared by the tests, the
//! `fidelity` binary and the README, plus a runner that poses a rigged [`Face`] AU by AU.
//!
//! On a deformed copy `V` of a rest mesh `N` (same vertices and triangles), displacement `d = V - N`:
//! - folded triangles: the share of triangles whose normal turns by more than 90 degrees;
//! - roughness: `|L d| / |d|`, `L` the uniform graph Laplacian, `(L d)_i = d_i - mean_j d_j` over the
//!   edge neighbours `j` of `i`;
//! - cosine to a reference displacement `r`: `(d . r) / (|d| |r|)`; amplitude ratio `|d| / |r|`.
//!
//! Every measure is taken over a region of the mesh: a set of vertices (a triangle counts when all
//! three of its vertices are in it). ICT-FaceKit's face region is vertices 0-9408.

use crate::mesh::compute_normals;
use crate::rig::{Face, RigError};
use facs::AuSet;
use glam::Vec3;
use std::time::Instant;

/// The vertices measures are taken over.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Region {
    inside: Vec<bool>,
}

impl Region {
    /// Every vertex of a mesh of `vertex_count` vertices.
    pub fn all(vertex_count: usize) -> Self {
        Self {
            inside: vec![true; vertex_count],
        }
    }
    /// Vertices `0..first` of a mesh of `vertex_count` vertices (ICT-FaceKit's face is `0..9409`).
    pub fn first(first: usize, vertex_count: usize) -> Self {
        Self {
            inside: (0..vertex_count).map(|i| i < first).collect(),
        }
    }
    /// The vertices for which `keep` is true.
    pub fn from_mask(inside: Vec<bool>) -> Self {
        Self { inside }
    }
    /// Whether vertex `i` is in the region.
    #[inline]
    pub fn contains(&self, i: usize) -> bool {
        self.inside.get(i).copied().unwrap_or(false)
    }
    /// Number of vertices the region was made for.
    pub fn vertex_count(&self) -> usize {
        self.inside.len()
    }
    /// Number of vertices inside.
    pub fn len(&self) -> usize {
        self.inside.iter().filter(|b| **b).count()
    }
    /// Whether no vertex is inside.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// A mesh's vertex adjacency (unique edge neighbours of each vertex), for the Laplacian.
#[derive(Debug, Clone)]
pub struct Adjacency {
    start: Vec<u32>,
    neighbours: Vec<u32>,
}

impl Adjacency {
    /// The adjacency of `triangles` over `vertex_count` vertices (out-of-range indices are skipped).
    pub fn new(vertex_count: usize, triangles: &[[u32; 3]]) -> Self {
        let mut pairs: Vec<(u32, u32)> = Vec::with_capacity(triangles.len() * 6);
        for t in triangles {
            if t.iter().any(|&v| v as usize >= vertex_count) {
                continue;
            }
            for k in 0..3 {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                if a != b {
                    pairs.push((a, b));
                    pairs.push((b, a));
                }
            }
        }
        pairs.sort_unstable();
        pairs.dedup();
        let mut start = vec![0u32; vertex_count + 1];
        for &(a, _) in &pairs {
            start[a as usize + 1] += 1;
        }
        for i in 0..vertex_count {
            start[i + 1] += start[i];
        }
        Self {
            start,
            neighbours: pairs.into_iter().map(|p| p.1).collect(),
        }
    }
    /// The edge neighbours of vertex `i`.
    pub fn of(&self, i: usize) -> &[u32] {
        &self.neighbours[self.start[i] as usize..self.start[i + 1] as usize]
    }
}

fn triangles_in<'a>(triangles: &'a [[u32; 3]], region: &'a Region) -> impl Iterator<Item = &'a [u32; 3]> + 'a {
    triangles
        .iter()
        .filter(move |t| t.iter().all(|&v| region.contains(v as usize)))
}

/// Share of the region's triangles (0-1) whose normal turns by more than 90 degrees from `rest` to
/// `deformed`. Triangles degenerate at rest are not counted.
pub fn folded_fraction(rest: &[Vec3], deformed: &[Vec3], triangles: &[[u32; 3]], region: &Region) -> f32 {
    let (mut total, mut folded) = (0usize, 0usize);
    for t in triangles_in(triangles, region) {
        let [a, b, c] = t.map(|v| v as usize);
        if a >= deformed.len() || b >= deformed.len() || c >= deformed.len() {
            continue;
        }
        let n0 = (rest[b] - rest[a]).cross(rest[c] - rest[a]);
        if n0.length_squared() <= 0.0 {
            continue;
        }
        let n1 = (deformed[b] - deformed[a]).cross(deformed[c] - deformed[a]);
        total += 1;
        if n0.dot(n1) < 0.0 {
            folded += 1;
        }
    }
    if total == 0 { 0.0 } else { folded as f32 / total as f32 }
}

/// Displacement `deformed - rest` per vertex.
pub fn displacement(rest: &[Vec3], deformed: &[Vec3]) -> Vec<Vec3> {
    rest.iter().zip(deformed).map(|(a, b)| *b - *a).collect()
}

/// Roughness `|L d| / |d|` of a displacement field over the region (0 for no displacement).
pub fn roughness(d: &[Vec3], adjacency: &Adjacency, region: &Region) -> f32 {
    let (mut num, mut den) = (0.0f64, 0.0f64);
    for (i, di) in d.iter().enumerate() {
        if !region.contains(i) {
            continue;
        }
        let nb = adjacency.of(i);
        den += di.length_squared() as f64;
        if nb.is_empty() {
            continue;
        }
        let mean = nb.iter().map(|&j| d[j as usize]).sum::<Vec3>() / nb.len() as f32;
        num += (*di - mean).length_squared() as f64;
    }
    if den <= 0.0 { 0.0 } else { (num / den).sqrt() as f32 }
}

/// Norm `|d|` over the region, cm.
pub fn norm(d: &[Vec3], region: &Region) -> f32 {
    d.iter()
        .enumerate()
        .filter(|(i, _)| region.contains(*i))
        .map(|(_, v)| v.length_squared() as f64)
        .sum::<f64>()
        .sqrt() as f32
}

/// Cosine `(d . r) / (|d| |r|)` over the region (0 when either is zero).
pub fn cosine(d: &[Vec3], r: &[Vec3], region: &Region) -> f32 {
    let (mut dot, mut dd, mut rr) = (0.0f64, 0.0f64, 0.0f64);
    for (i, (a, b)) in d.iter().zip(r).enumerate() {
        if region.contains(i) {
            dot += a.dot(*b) as f64;
            dd += a.length_squared() as f64;
            rr += b.length_squared() as f64;
        }
    }
    if dd <= 0.0 || rr <= 0.0 {
        0.0
    } else {
        (dot / (dd.sqrt() * rr.sqrt())) as f32
    }
}

/// Largest strain `l / L0 - 1` of the mesh edges inside the region.
pub fn max_edge_strain(rest: &[Vec3], deformed: &[Vec3], adjacency: &Adjacency, region: &Region) -> f32 {
    worst_edge(rest, deformed, adjacency, region).0
}

/// The most stretched mesh edge inside the region: its strain `l / L0 - 1` and its two vertices.
pub fn worst_edge(rest: &[Vec3], deformed: &[Vec3], adjacency: &Adjacency, region: &Region) -> (f32, [u32; 2]) {
    let mut worst = (0.0f32, [0u32, 0u32]);
    for i in 0..rest.len().min(deformed.len()) {
        if !region.contains(i) {
            continue;
        }
        for &j in adjacency.of(i) {
            let j = j as usize;
            if j <= i || !region.contains(j) {
                continue;
            }
            let l0 = (rest[j] - rest[i]).length();
            if l0 > 0.0 {
                let e = (deformed[j] - deformed[i]).length() / l0 - 1.0;
                if e > worst.0 {
                    worst = (e, [i as u32, j as u32]);
                }
            }
        }
    }
    worst
}

/// The eye gap of the [right, left] eye: its palpebral fissure's height, the mean of the upper
/// lid landmarks (37, 38 / 43, 44) to the mean of the lower ones (41, 40 / 47, 46) across the line
/// of the eye's corners (36-39 / 42-45), cm. The part along that line is left out, as a fissure's
/// height is measured: a lower lid that slides towards the nose as the eye closes (a blink's lower
/// lid moves mostly nasally) does not open the eye.
pub fn eye_gaps(landmarks: &[Vec3; 68]) -> [f32; 2] {
    let gap = |o: usize| {
        let d = ((landmarks[37 + o] + landmarks[38 + o]) - (landmarks[40 + o] + landmarks[41 + o])) * 0.5;
        let along = (landmarks[39 + o] - landmarks[36 + o]).normalize_or_zero();
        (d - along * d.dot(along)).length()
    };
    [gap(0), gap(6)]
}

/// Skin that moves less than this (cm) is taken as still: its roughness is reported as 0.
pub const STILL_CM: f32 = 1.0e-3;

/// The quality of one posed state against the rest state.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct SkinQuality {
    /// Share of folded triangles, percent.
    pub folded_pct: f32,
    /// Roughness `|L d| / |d|` (0 where no skin moves more than [`STILL_CM`]).
    pub roughness: f32,
    /// Largest mesh-edge strain, `l / L0 - 1`.
    pub max_edge_strain: f32,
    /// The vertices of that edge.
    pub worst_edge: [u32; 2],
    /// Arcs of the net (any kind) at or past their limit stretch.
    pub arcs_past_limit: usize,
    /// Skin points under their bone floor by more than 1 micrometre.
    pub under_bone: usize,
    /// Largest displacement, cm.
    pub max_displacement_cm: f32,
    /// Eye gaps over the neutral ones, [right, left].
    pub eye_gap_ratio: [f32; 2],
}

/// One AU set measured on a face.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct AuMeasure {
    /// The AU set, in canonical notation.
    pub aus: String,
    /// Skin quality of the pose.
    pub quality: SkinQuality,
    /// Wall time of the solve from neutral, ms.
    pub solve_ms: f64,
    /// Sweeps of the solve (all increments).
    pub sweeps: u32,
    /// Whether every increment converged.
    pub converged: bool,
    /// Cosine to the reference displacement, when one is given.
    pub cosine: Option<f32>,
    /// Amplitude ratio `|d| / |r|`, when a reference is given.
    pub amplitude: Option<f32>,
}

/// Measures a face posed from its current (neutral) state: the rest skin, adjacency and region
/// are computed once and reused for every AU set.
#[derive(Debug, Clone)]
pub struct Measurer {
    neutral: Face,
    rest: Vec<Vec3>,
    rest_landmarks: [Vec3; 68],
    adjacency: Adjacency,
    region: Region,
}

impl Measurer {
    /// A measurer for `neutral` (posed as it is now) over `region`.
    pub fn new(neutral: Face, region: Region) -> Self {
        let rest = neutral.skin_positions();
        let adjacency = Adjacency::new(rest.len(), neutral.triangles());
        Self {
            rest_landmarks: neutral.landmark_positions(),
            rest,
            adjacency,
            region,
            neutral,
        }
    }

    /// The neutral skin, cm.
    pub fn rest(&self) -> &[Vec3] {
        &self.rest
    }
    /// The region measured.
    pub fn region(&self) -> &Region {
        &self.region
    }
    /// The mesh adjacency.
    pub fn adjacency(&self) -> &Adjacency {
        &self.adjacency
    }

    /// The quality of `face` (a posed copy of the neutral face) against the neutral.
    pub fn quality(&self, face: &Face) -> SkinQuality {
        let skin = face.skin_positions();
        let d = displacement(&self.rest, &skin);
        let tris = face.triangles();
        let solver = face.solver();
        let net = solver.net();
        let x = solver.positions();
        let mut past = 0usize;
        for i in 0..net.point_count() {
            let xi = Vec3::from_slice(&x[i]);
            for (j, rest, law) in net.row(i) {
                if (j as usize) <= i {
                    continue;
                }
                let l = (Vec3::from_slice(&x[j as usize]) - xi).length();
                if l >= net.laws()[law as usize].limit_length(rest) {
                    past += 1;
                }
            }
        }
        let floors = solver.floors();
        let under = (0..face.vertex_count())
            .filter(|&i| {
                let f = &floors[i];
                f.anchor != tension_core::NO_FLOOR
                    && (Vec3::from_slice(&x[i]) - Vec3::from_slice(&x[f.anchor as usize]))
                        .dot(Vec3::from_array(f.normal))
                        < -1.0e-4
            })
            .count();
        let worst = worst_edge(&self.rest, &skin, &self.adjacency, &self.region);
        let max_displacement_cm = d
            .iter()
            .enumerate()
            .filter(|(i, _)| self.region.contains(*i))
            .map(|(_, v)| v.length())
            .fold(0.0, f32::max);
        let gaps0 = eye_gaps(&self.rest_landmarks);
        let gaps = eye_gaps(&face.landmark_positions());
        SkinQuality {
            folded_pct: 100.0 * folded_fraction(&self.rest, &skin, tris, &self.region),
            // Below a micrometre scale the displacement is the solver's tolerance, not a shape.
            roughness: if max_displacement_cm < STILL_CM {
                0.0
            } else {
                roughness(&d, &self.adjacency, &self.region)
            },
            max_edge_strain: worst.0,
            worst_edge: worst.1,
            arcs_past_limit: past,
            under_bone: under,
            max_displacement_cm,
            eye_gap_ratio: [0, 1].map(|e| if gaps0[e] > 0.0 { gaps[e] / gaps0[e] } else { 1.0 }),
        }
    }

    /// Poses a copy of the neutral face to `aus` and returns it.
    pub fn pose(&self, aus: &AuSet) -> Result<(Face, u32, bool, f64), RigError> {
        let mut face = self.neutral.clone();
        let (m, r) = face.status_for(aus);
        let t0 = Instant::now();
        let reports = face.apply_status(&m, &r, |_, _| {})?;
        let ms = t0.elapsed().as_secs_f64() * 1.0e3;
        let sweeps = reports.iter().map(|r| r.report.sweeps).sum();
        let converged = reports.iter().all(|r| r.report.converged);
        Ok((face, sweeps, converged, ms))
    }

    /// Poses and measures `aus`, against `reference` (a displacement per vertex) when given.
    pub fn measure(&self, aus: &AuSet, reference: Option<&[Vec3]>) -> Result<AuMeasure, RigError> {
        let (face, sweeps, converged, solve_ms) = self.pose(aus)?;
        let quality = self.quality(&face);
        let (cosine, amplitude) = match reference {
            Some(r) => {
                let d = displacement(&self.rest, &face.skin_positions());
                let rn = norm(r, &self.region);
                (
                    Some(cosine(&d, r, &self.region)),
                    Some(if rn > 0.0 { norm(&d, &self.region) / rn } else { 0.0 }),
                )
            }
            None => (None, None),
        };
        Ok(AuMeasure {
            aus: aus.to_string(),
            quality,
            solve_ms,
            sweeps,
            converged,
            cosine,
            amplitude,
        })
    }
}

/// The AU combinations measured besides every single AU: the Fig. 4 sets and those of issue 9.
pub const COMBINATIONS: &[&str] = &[
    "R1E",
    "R2E",
    "R6E",
    "2E+4E",
    "4E+6E",
    "6E+12E",
    "1E+2E+5E+27E",
    "4E+7E+9E+10E",
    "12E+25E+26E",
    "18E+25E",
    "10E+15E+17E",
    "28E",
    "33E",
    "34E",
];

/// Every AU of the catalogue this face's tables move (a muscle or a rigid channel), each at E.
pub fn single_aus(face: &Face) -> Vec<String> {
    let mut out = Vec::new();
    for info in facs::catalogue() {
        let notation = format!("{}E", info.number);
        let Ok(set) = AuSet::parse(&notation) else { continue };
        let (m, r) = face.status_for(&set);
        let moves_muscle = face.rig().muscles.keys().any(|&(mu, side)| m.get(mu, side) > 0.0);
        let moves_rigid = r != facs::RigidStatus::default();
        if moves_muscle || moves_rigid {
            out.push(notation);
        }
    }
    out
}

/// Vertex normals of `positions` (helper for callers that draw measured poses).
pub fn normals(positions: &[Vec3], triangles: &[[u32; 3]]) -> Vec<Vec3> {
    let mut n = vec![Vec3::Z; positions.len()];
    compute_normals(positions, triangles, &mut n);
    n
}

/// Reference shapes that cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum ReferenceError {
    /// The map file could not be read.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: std::path::PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// The map is not JSON of the expected shape.
    #[error("{path}: {message}")]
    Map {
        /// The file.
        path: std::path::PathBuf,
        /// What is wrong, naming the field.
        message: String,
    },
    /// A key of the map is not FACS notation.
    #[error("{path}: key \"{key}\": {source}")]
    Notation {
        /// The file.
        path: std::path::PathBuf,
        /// The key.
        key: String,
        /// Why.
        #[source]
        source: facs::NotationError,
    },
    /// A shape could not be read.
    #[error("reference shape {name}: {source}")]
    Shape {
        /// The shape's name.
        name: String,
        /// Why.
        #[source]
        source: Box<crate::ImportError>,
    },
    /// A shape has another vertex count than the neutral.
    #[error("reference shape {name} has {got} vertices; the neutral has {expected}")]
    VertexCount {
        /// The shape's name.
        name: String,
        /// Its vertex count.
        got: usize,
        /// The neutral's.
        expected: usize,
    },
}

/// One reference: an AU set (at E) and the displacement from the neutral that shows it.
#[derive(Debug, Clone, PartialEq)]
pub struct Reference {
    /// The map's key, e.g. `"L12"`.
    pub key: String,
    /// The AU set it stands for, each AU at E.
    pub aus: AuSet,
    /// The names of the shapes summed.
    pub shapes: Vec<String>,
    /// The displacement per vertex, cm.
    pub displacement: Vec<Vec3>,
}

/// Reads `map` (`{"aus": {"L12": ["mouthSmile_L"], ...}}`) and the OBJ shapes it names from `dir`
/// (`<dir>/<name>.obj`), each as a displacement from `neutral`. Keys are AUs in FACS notation
/// without intensity (`"12"`, `"L12"`, `"1+2"`), taken at E.
pub fn load_references(
    dir: &std::path::Path,
    map: &std::path::Path,
    neutral: &[Vec3],
) -> Result<Vec<Reference>, ReferenceError> {
    let text = std::fs::read_to_string(map).map_err(|source| ReferenceError::Io {
        path: map.to_path_buf(),
        source,
    })?;
    let bad = |message: String| ReferenceError::Map {
        path: map.to_path_buf(),
        message,
    };
    let json: serde_json::Value = serde_json::from_str(&text).map_err(|e| bad(e.to_string()))?;
    let aus = json
        .get("aus")
        .and_then(|v| v.as_object())
        .ok_or_else(|| bad("expected an object \"aus\": {\"<AU>\": [\"<shape>\", ...]}".into()))?;
    let mut cache: std::collections::BTreeMap<String, Vec<Vec3>> = Default::default();
    let mut out = Vec::new();
    for (key, names) in aus {
        let notation: String = key
            .split('+')
            .map(|t| format!("{}E", t.trim()))
            .collect::<Vec<_>>()
            .join("+");
        let set = AuSet::parse(&notation).map_err(|source| ReferenceError::Notation {
            path: map.to_path_buf(),
            key: key.clone(),
            source,
        })?;
        let names = names
            .as_array()
            .ok_or_else(|| bad(format!("aus.{key}: expected a list of shape names")))?;
        let mut d = vec![Vec3::ZERO; neutral.len()];
        let mut shapes = Vec::new();
        for name in names {
            let name = name
                .as_str()
                .ok_or_else(|| bad(format!("aus.{key}: shape names must be strings")))?;
            if name.is_empty() || name.contains(['/', '\\']) || name.starts_with('.') {
                return Err(bad(format!(
                    "aus.{key}: \"{name}\" is not a file name in the shapes folder"
                )));
            }
            if !cache.contains_key(name) {
                let mesh = crate::load_obj(&dir.join(format!("{name}.obj"))).map_err(|e| ReferenceError::Shape {
                    name: name.to_string(),
                    source: Box::new(e),
                })?;
                if mesh.positions.len() != neutral.len() {
                    return Err(ReferenceError::VertexCount {
                        name: name.to_string(),
                        got: mesh.positions.len(),
                        expected: neutral.len(),
                    });
                }
                cache.insert(name.to_string(), displacement(neutral, &mesh.positions));
            }
            for (a, b) in d.iter_mut().zip(&cache[name]) {
                *a += *b;
            }
            shapes.push(name.to_string());
        }
        out.push(Reference {
            key: key.clone(),
            aus: set,
            shapes,
            displacement: d,
        });
    }
    Ok(out)
}

/// Reads every `<dir>/<name>.obj` whose name is an ARKit-52 blendshape (`mouthSmileLeft`, ...) as a
/// reference for the AUs that facs maps it to (at full weight), each as a displacement from `neutral`.
pub fn load_arkit_references(dir: &std::path::Path, neutral: &[Vec3]) -> Result<Vec<Reference>, ReferenceError> {
    let entries = std::fs::read_dir(dir).map_err(|source| ReferenceError::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    let mut names: Vec<(String, facs::Blendshape)> = Vec::new();
    for entry in entries.flatten() {
        let path = entry.path();
        if path.extension().and_then(|e| e.to_str()) != Some("obj") {
            continue;
        }
        let Some(stem) = path.file_stem().and_then(|s| s.to_str()) else {
            continue;
        };
        if let Ok(shape) = stem.parse::<facs::Blendshape>() {
            names.push((stem.to_string(), shape));
        }
    }
    names.sort_by(|a, b| a.0.cmp(&b.0));
    let mut out = Vec::new();
    for (name, shape) in names {
        let intensities = facs::aus_from_blendshapes([(shape, 1.0)]);
        let Ok(aus) = intensities.to_au_set(&facs::IntensityScale::default()) else {
            continue;
        };
        if aus.is_empty() {
            continue;
        }
        let mesh = crate::load_obj(&dir.join(format!("{name}.obj"))).map_err(|e| ReferenceError::Shape {
            name: name.clone(),
            source: Box::new(e),
        })?;
        if mesh.positions.len() != neutral.len() {
            return Err(ReferenceError::VertexCount {
                name,
                got: mesh.positions.len(),
                expected: neutral.len(),
            });
        }
        out.push(Reference {
            key: name.clone(),
            aus,
            shapes: vec![name],
            displacement: displacement(neutral, &mesh.positions),
        });
    }
    Ok(out)
}

/// What a fit did, reference by reference.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FitReport {
    /// `(reference key, cosine, amplitude)` before the fit.
    pub before: Vec<(String, f32, f32)>,
    /// The same after.
    pub after: Vec<(String, f32, f32)>,
    /// Each muscle's force factor, `(snake_case name, factor)`.
    pub factors: Vec<(String, f32)>,
}

impl FitReport {
    /// Mean cosine and amplitude of `before` or `after`.
    pub fn means(rows: &[(String, f32, f32)]) -> (f32, f32) {
        let n = rows.len().max(1) as f32;
        (
            rows.iter().map(|r| r.1).sum::<f32>() / n,
            rows.iter().map(|r| r.2).sum::<f32>() / n,
        )
    }
}

/// Fits each muscle's peak force in `layout` by analysis by synthesis: every round poses each
/// reference's AUs, and every muscle those AUs drive is scaled by the geometric mean (over the
/// references it takes part in, weighted by its activation) of `1 / amplitude`, damped, so the
/// simulated displacements reach the references' size. `rig` rigs a head with a layout.
pub fn fit_forces(
    layout: &mut crate::rig::MuscleLayout,
    references: &[Reference],
    region: &Region,
    rounds: usize,
    mut rig: impl FnMut(&crate::rig::MuscleLayout) -> Result<Face, RigError>,
    mut progress: impl FnMut(&str),
) -> Result<FitReport, RigError> {
    use std::collections::BTreeMap;
    let mut total: BTreeMap<facs::Muscle, f32> = BTreeMap::new();
    let measure = |face: Face| -> Result<Vec<(String, f32, f32)>, RigError> {
        let m = Measurer::new(face, region.clone());
        let mut rows = Vec::new();
        for r in references {
            let got = m.measure(&r.aus, Some(&r.displacement))?;
            rows.push((r.key.clone(), got.cosine.unwrap_or(0.0), got.amplitude.unwrap_or(0.0)));
        }
        Ok(rows)
    };
    let before = measure(rig(layout)?)?;
    let mut rows = before.clone();
    for round in 0..rounds {
        let face = rig(layout)?;
        let mut logs: BTreeMap<facs::Muscle, (f32, f32)> = BTreeMap::new();
        for (r, row) in references.iter().zip(&rows) {
            if row.2 <= 0.0 {
                continue;
            }
            let (status, _) = face.status_for(&r.aus);
            for (channel, a) in status.iter() {
                if a > 0.0 {
                    let e = logs.entry(channel.muscle).or_insert((0.0, 0.0));
                    e.0 += a * (-row.2.ln());
                    e.1 += a;
                }
            }
        }
        for entry in &mut layout.muscles {
            if let Some(&(sum, w)) = logs.get(&entry.muscle)
                && w > 0.0
            {
                let f = (0.8 * sum / w).exp().clamp(0.25, 4.0);
                entry.max_force *= f;
            }
        }
        for (m, &(sum, w)) in &logs {
            if w > 0.0 {
                *total.entry(*m).or_insert(1.0) *= (0.8 * sum / w).exp().clamp(0.25, 4.0);
            }
        }
        rows = measure(rig(layout)?)?;
        let (c, a) = FitReport::means(&rows);
        progress(&format!(
            "round {}: mean cosine {c:.3}, mean amplitude {a:.3}",
            round + 1
        ));
    }
    Ok(FitReport {
        before,
        after: rows,
        factors: total.into_iter().map(|(m, f)| (m.name().to_string(), f)).collect(),
    })
}
