//! What to draw, borrowed from the caller: meshes (skin, eyeballs), lines (arcs, muscle fibres),
//! points (landmarks, muscle points), grouped in a [`Scene`], and the [`Style`] to draw them in.
//! Plain slices only, so any crate can hand its data over without conversion or copies.

use glam::Vec3;

use crate::bounds::Bounds;
use crate::error::RenderError;

/// Skin colour used for mesh vertices without colours (linear RGB, 0..1; sRGB 0.86, 0.67, 0.56).
pub const DEFAULT_SKIN: [f32; 3] = [0.712, 0.406, 0.274];

/// A triangle mesh: skin, an eyeball, teeth. Normals are recomputed every frame (area-weighted)
/// when `normals` is `None`; vertices without `colors` get [`DEFAULT_SKIN`].
#[derive(Clone, Copy, Debug)]
pub struct MeshInput<'a> {
    /// Vertex positions, world cm.
    pub positions: &'a [Vec3],
    /// Per-vertex normals (any length > 0; normalised in the shader), or `None` to compute them.
    pub normals: Option<&'a [Vec3]>,
    /// Per-vertex linear RGB in 0..1 (lips, brows, eyes), or `None` for skin; lit in linear
    /// light and encoded to sRGB in the image.
    pub colors: Option<&'a [[f32; 3]]>,
    /// Triangles as indices into `positions`. Either winding; both sides are lit.
    pub triangles: &'a [[u32; 3]],
}

impl<'a> MeshInput<'a> {
    /// A skin-coloured mesh whose normals are computed each frame.
    pub fn new(positions: &'a [Vec3], triangles: &'a [[u32; 3]]) -> Self {
        Self {
            positions,
            normals: None,
            colors: None,
            triangles,
        }
    }

    /// The same mesh with given per-vertex normals.
    pub fn with_normals(self, normals: &'a [Vec3]) -> Self {
        Self {
            normals: Some(normals),
            ..self
        }
    }

    /// The same mesh with per-vertex colours.
    pub fn with_colors(self, colors: &'a [[f32; 3]]) -> Self {
        Self {
            colors: Some(colors),
            ..self
        }
    }
}

/// Which overlay a line or point set belongs to; [`Style`] and [`Overlays`] decide which are drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Layer {
    /// The tension net's arcs (the paper's vector display).
    Arcs,
    /// Muscle fibres and muscle points.
    Muscles,
    /// The 68 landmarks or other marks.
    Landmarks,
}

impl Layer {
    /// The colour lines and points of this layer get unless told otherwise.
    pub fn default_color(self) -> [f32; 3] {
        match self {
            Layer::Arcs => [0.92, 0.95, 1.0],
            Layer::Muscles => [0.85, 0.12, 0.10],
            Layer::Landmarks => [0.15, 0.95, 0.30],
        }
    }
}

/// Where a line set's segments come from.
#[derive(Clone, Copy, Debug)]
pub enum LineGeometry<'a> {
    /// Each segment's two ends, world cm.
    Segments(&'a [[Vec3; 2]]),
    /// Pairs of indices into shared positions (a net's points and its arcs).
    Indexed {
        /// The points, world cm.
        positions: &'a [Vec3],
        /// Each segment as two indices into `positions`.
        pairs: &'a [[u32; 2]],
    },
}

impl LineGeometry<'_> {
    /// How many segments.
    pub fn len(&self) -> usize {
        match self {
            LineGeometry::Segments(s) => s.len(),
            LineGeometry::Indexed { pairs, .. } => pairs.len(),
        }
    }

    /// True when there are no segments.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// Line segments drawn one pixel wide (GPU line primitives), on top of the meshes unless
/// [`Overlays::hide_occluded`].
#[derive(Clone, Copy, Debug)]
pub struct LineInput<'a> {
    /// The segments.
    pub geometry: LineGeometry<'a>,
    /// Colour of every segment (display RGB, 0..1), unless `colors` is given.
    pub color: [f32; 3],
    /// One colour per segment (e.g. muscle activation), overriding `color`.
    pub colors: Option<&'a [[f32; 3]]>,
    /// Which overlay these lines are.
    pub layer: Layer,
}

impl<'a> LineInput<'a> {
    /// Segments given by their ends, in the layer's default colour.
    pub fn segments(segments: &'a [[Vec3; 2]], layer: Layer) -> Self {
        Self {
            geometry: LineGeometry::Segments(segments),
            color: layer.default_color(),
            colors: None,
            layer,
        }
    }

    /// Segments as index pairs into `positions`, in the layer's default colour.
    pub fn indexed(positions: &'a [Vec3], pairs: &'a [[u32; 2]], layer: Layer) -> Self {
        Self {
            geometry: LineGeometry::Indexed { positions, pairs },
            color: layer.default_color(),
            colors: None,
            layer,
        }
    }

    /// The same lines in one colour.
    pub fn with_color(self, color: [f32; 3]) -> Self {
        Self { color, ..self }
    }

    /// The same lines with one colour per segment.
    pub fn with_colors(self, colors: &'a [[f32; 3]]) -> Self {
        Self {
            colors: Some(colors),
            ..self
        }
    }
}

/// Points drawn as round dots of a fixed size in pixels (whatever the distance), on top of
/// everything else unless [`Overlays::hide_occluded`].
#[derive(Clone, Copy, Debug)]
pub struct PointInput<'a> {
    /// Where the dots are, world cm.
    pub positions: &'a [Vec3],
    /// Colour of every dot (display RGB, 0..1), unless `colors` is given.
    pub color: [f32; 3],
    /// One colour per dot, overriding `color`.
    pub colors: Option<&'a [[f32; 3]]>,
    /// Dot radius in pixels (> 0). A dot covers the pixels whose centres are within this
    /// distance of the projected point.
    pub radius_px: f32,
    /// Which overlay these points are.
    pub layer: Layer,
}

impl<'a> PointInput<'a> {
    /// Dots of 2.5 px radius in the layer's default colour.
    pub fn new(positions: &'a [Vec3], layer: Layer) -> Self {
        Self {
            positions,
            color: layer.default_color(),
            colors: None,
            radius_px: 2.5,
            layer,
        }
    }

    /// The same dots in one colour.
    pub fn with_color(self, color: [f32; 3]) -> Self {
        Self { color, ..self }
    }

    /// The same dots with one colour each.
    pub fn with_colors(self, colors: &'a [[f32; 3]]) -> Self {
        Self {
            colors: Some(colors),
            ..self
        }
    }

    /// The same dots with another radius, pixels.
    pub fn with_radius_px(self, radius_px: f32) -> Self {
        Self { radius_px, ..self }
    }
}

/// How a frame looks.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum Style {
    /// Lit skin; overlays only as toggled in [`Scene::overlays`].
    #[default]
    Shaded,
    /// No surfaces: the [`Layer::Arcs`] lines (plus toggled overlays) light on dark, like the
    /// paper's vector display.
    Arcs,
    /// Lit skin with the [`Layer::Muscles`] lines and points on top (plus toggled overlays).
    Muscles,
}

impl Style {
    /// Whether meshes are drawn in this style.
    pub fn draws_meshes(self) -> bool {
        !matches!(self, Style::Arcs)
    }

    /// The background colour (display RGB) unless the scene names one: neutral grey behind
    /// skin, near-black behind the vector display.
    pub fn default_background(self) -> [f32; 3] {
        match self {
            Style::Arcs => [0.04, 0.05, 0.07],
            Style::Shaded | Style::Muscles => [0.42, 0.43, 0.45],
        }
    }
}

/// Which overlays are drawn in addition to those the [`Style`] always draws.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub struct Overlays {
    /// The arcs layer.
    pub arcs: bool,
    /// The muscles layer.
    pub muscles: bool,
    /// The landmarks layer.
    pub landmarks: bool,
    /// Hide overlay lines and points that skin is in front of (depth-tested against the meshes,
    /// nudged a little towards the camera so marks on the surface stay visible). Off by default:
    /// overlays are drawn on top of everything, x-ray, as the paper's display shows muscles.
    pub hide_occluded: bool,
}

impl Overlays {
    /// Whether `layer` is drawn in `style` with these toggles.
    pub fn shows(&self, layer: Layer, style: Style) -> bool {
        match (style, layer) {
            (Style::Arcs, Layer::Arcs) | (Style::Muscles, Layer::Muscles) => true,
            (_, Layer::Arcs) => self.arcs,
            (_, Layer::Muscles) => self.muscles,
            (_, Layer::Landmarks) => self.landmarks,
        }
    }
}

/// Everything in one frame. Borrowed, so building one per frame costs next to nothing.
///
/// ```
/// use tension_render::{Layer, MeshInput, PointInput, Scene};
/// use glam::Vec3;
/// let positions = [Vec3::ZERO, Vec3::X, Vec3::Y];
/// let triangles = [[0, 1, 2]];
/// let scene = Scene::new()
///     .with_mesh(MeshInput::new(&positions, &triangles))
///     .with_points(PointInput::new(&positions, Layer::Landmarks));
/// assert!(scene.validate().is_ok());
/// ```
#[derive(Clone, Debug, Default)]
pub struct Scene<'a> {
    /// Triangle meshes (skin, eyeballs, ...).
    pub meshes: Vec<MeshInput<'a>>,
    /// Line sets (arcs, muscle fibres).
    pub lines: Vec<LineInput<'a>>,
    /// Point sets (landmarks, muscle points).
    pub points: Vec<PointInput<'a>>,
    /// Extra overlays to draw beyond those of the style.
    pub overlays: Overlays,
    /// Background colour (display RGB) instead of the style's default.
    pub background: Option<[f32; 3]>,
}

impl<'a> Scene<'a> {
    /// An empty scene.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a mesh.
    pub fn with_mesh(mut self, mesh: MeshInput<'a>) -> Self {
        self.meshes.push(mesh);
        self
    }

    /// Adds a line set.
    pub fn with_lines(mut self, lines: LineInput<'a>) -> Self {
        self.lines.push(lines);
        self
    }

    /// Adds a point set.
    pub fn with_points(mut self, points: PointInput<'a>) -> Self {
        self.points.push(points);
        self
    }

    /// Sets which extra overlays are drawn.
    pub fn with_overlays(mut self, overlays: Overlays) -> Self {
        self.overlays = overlays;
        self
    }

    /// The background colour used for `style`.
    pub fn background_for(&self, style: Style) -> [f32; 3] {
        self.background.unwrap_or_else(|| style.default_background())
    }

    /// A sphere around every mesh vertex, line end and point (for framing the presets), or
    /// `None` for an empty scene.
    pub fn bounds(&self) -> Option<Bounds> {
        let meshes = self.meshes.iter().flat_map(|m| m.positions.iter().copied());
        let lines = self.lines.iter().flat_map(|l| {
            let (segs, pos): (&[[Vec3; 2]], &[Vec3]) = match l.geometry {
                LineGeometry::Segments(s) => (s, &[]),
                LineGeometry::Indexed { positions, .. } => (&[], positions),
            };
            segs.iter().flatten().copied().chain(pos.iter().copied())
        });
        let points = self.points.iter().flat_map(|p| p.positions.iter().copied());
        Bounds::from_points(meshes.chain(lines).chain(points))
    }

    /// Checks every index is in range and every position, normal, colour and radius is finite,
    /// and that optional per-element arrays have the right length. The renderer calls this
    /// before touching the GPU.
    pub fn validate(&self) -> Result<(), RenderError> {
        for (item, m) in self.meshes.iter().enumerate() {
            validate_mesh(item, m)?;
        }
        for (item, l) in self.lines.iter().enumerate() {
            validate_lines(item, l)?;
        }
        for (item, p) in self.points.iter().enumerate() {
            validate_points(item, p)?;
        }
        Ok(())
    }
}

fn finite3(v: [f32; 3]) -> bool {
    v.iter().all(|c| c.is_finite())
}

fn check_finite(
    input: &'static str,
    item: usize,
    field: &'static str,
    mut ok: impl Iterator<Item = bool>,
) -> Result<(), RenderError> {
    match ok.position(|f| !f) {
        Some(element) => Err(RenderError::NonFinite {
            input,
            item,
            field,
            element,
        }),
        None => Ok(()),
    }
}

fn check_len(
    input: &'static str,
    item: usize,
    field: &'static str,
    expected: usize,
    found: usize,
) -> Result<(), RenderError> {
    if expected == found {
        Ok(())
    } else {
        Err(RenderError::LengthMismatch {
            input,
            item,
            field,
            expected,
            found,
        })
    }
}

/// The first index `>= len` among `indices` (grouped per element), as an error.
fn check_indices<const N: usize>(
    input: &'static str,
    item: usize,
    elements: &[[u32; N]],
    len: usize,
) -> Result<(), RenderError> {
    for (element, e) in elements.iter().enumerate() {
        if let Some(&index) = e.iter().find(|&&i| i as usize >= len) {
            return Err(RenderError::IndexOutOfRange {
                input,
                item,
                element,
                index,
                len,
            });
        }
    }
    Ok(())
}

fn validate_mesh(item: usize, m: &MeshInput<'_>) -> Result<(), RenderError> {
    const INPUT: &str = "mesh";
    let n = m.positions.len();
    check_finite(INPUT, item, "position", m.positions.iter().map(|p| p.is_finite()))?;
    if let Some(normals) = m.normals {
        check_len(INPUT, item, "normals", n, normals.len())?;
        check_finite(INPUT, item, "normal", normals.iter().map(|p| p.is_finite()))?;
    }
    if let Some(colors) = m.colors {
        check_len(INPUT, item, "colors", n, colors.len())?;
        check_finite(INPUT, item, "colour", colors.iter().map(|&c| finite3(c)))?;
    }
    check_indices(INPUT, item, m.triangles, n)
}

fn validate_lines(item: usize, l: &LineInput<'_>) -> Result<(), RenderError> {
    const INPUT: &str = "lines";
    check_finite(INPUT, item, "colour", std::iter::once(finite3(l.color)))?;
    if let Some(colors) = l.colors {
        check_len(INPUT, item, "colors", l.geometry.len(), colors.len())?;
        check_finite(INPUT, item, "colour", colors.iter().map(|&c| finite3(c)))?;
    }
    match l.geometry {
        LineGeometry::Segments(segs) => check_finite(
            INPUT,
            item,
            "segment",
            segs.iter().map(|[a, b]| a.is_finite() && b.is_finite()),
        ),
        LineGeometry::Indexed { positions, pairs } => {
            check_finite(INPUT, item, "position", positions.iter().map(|p| p.is_finite()))?;
            check_indices(INPUT, item, pairs, positions.len())
        }
    }
}

fn validate_points(item: usize, p: &PointInput<'_>) -> Result<(), RenderError> {
    const INPUT: &str = "points";
    check_finite(INPUT, item, "position", p.positions.iter().map(|p| p.is_finite()))?;
    check_finite(INPUT, item, "colour", std::iter::once(finite3(p.color)))?;
    if let Some(colors) = p.colors {
        check_len(INPUT, item, "colors", p.positions.len(), colors.len())?;
        check_finite(INPUT, item, "colour", colors.iter().map(|&c| finite3(c)))?;
    }
    if p.radius_px.is_finite() && p.radius_px > 0.0 {
        Ok(())
    } else {
        Err(RenderError::InvalidRadius {
            item,
            radius_px: p.radius_px,
        })
    }
}
