//! Drawing a [`Face`] with `tension-render`: shaded skin in the head's vertex colours with its
//! eyeballs and mouth interior, the arc-lines view, the muscles overlay and the landmarks overlay, through camera
//! presets framed on the face region (the 68 landmarks' bounds enlarged to take in the
//! forehead), with the head AUs' rigid rotation applied. Used by the `animate` binary and meant for
//! the vision and editor crates too.
//!
//! A [`FacePose`] is a snapshot of what is drawn (skin, landmarks, muscles, head and eye
//! rotation), so that solving and drawing can run on different threads; [`FaceRenderer::render`]
//! takes the [`Face`] directly.

use face::parts::{HeadPart, PartPose, generated_parts};
use face::{Face, GeneratedHead};
use glam::{Quat, UVec2, Vec2, Vec3};
use image::RgbaImage;
use tension_render::wgpu;
use tension_render::{
    Bounds, Camera, Layer, LineInput, MeshInput, Overlays, PointInput, RenderConfig, RenderError, Renderer, Scene,
    Style,
};

/// Where the camera stands (the render crate's presets).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum View {
    /// From the front: the subject's right on the image's left.
    #[default]
    Front,
    /// From the subject's right: the nose points to the image's right.
    Profile,
    /// From in front and 60 degrees below, looking up at the chin (the paper's Fig. 4m/4n).
    Chin,
    /// Turned 45 degrees towards the subject's right, raised 10 degrees.
    ThreeQuarter,
}

impl View {
    /// Every preset, in the order a command line lists them.
    pub const ALL: [View; 4] = [View::Front, View::Profile, View::Chin, View::ThreeQuarter];

    /// The lower-case name used on the command line and in file names.
    pub fn name(self) -> &'static str {
        match self {
            View::Front => "front",
            View::Profile => "profile",
            View::Chin => "chin",
            View::ThreeQuarter => "three-quarter",
        }
    }

    /// One line on where the camera stands, for a command line's help or an editor's tooltip.
    pub fn description(self) -> &'static str {
        match self {
            View::Front => "From the front: the subject's right on the image's left",
            View::Profile => "From the subject's right: the nose points to the image's right",
            View::Chin => "From in front and 60 degrees below, looking up at the chin (the paper's Fig. 4m/4n)",
            View::ThreeQuarter => "Turned 45 degrees towards the subject's right, raised 10 degrees",
        }
    }
}

/// How a face is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum FaceStyle {
    /// Lit skin in the head's colours, with its eyeballs.
    #[default]
    Shaded,
    /// The skin's arcs only, light on dark (the paper's vector display).
    Arcs,
    /// Shaded skin with the muscle fibres on top, coloured by activation (dark red relaxed,
    /// yellow fully contracted).
    Muscles,
}

impl FaceStyle {
    /// Every style, in the order a command line lists them.
    pub const ALL: [FaceStyle; 3] = [FaceStyle::Shaded, FaceStyle::Arcs, FaceStyle::Muscles];

    /// The lower-case name used on the command line.
    pub fn name(self) -> &'static str {
        match self {
            FaceStyle::Shaded => "shaded",
            FaceStyle::Arcs => "arcs",
            FaceStyle::Muscles => "muscles",
        }
    }

    /// One line on how the face is drawn, for a command line's help or an editor's tooltip.
    pub fn description(self) -> &'static str {
        match self {
            FaceStyle::Shaded => "Lit skin in the head's colours, with its eyeballs",
            FaceStyle::Arcs => "The skin's arcs only, light on dark (the paper's vector display)",
            FaceStyle::Muscles => {
                "Shaded skin with the muscle fibres on top, coloured by activation (dark red relaxed, yellow fully \
                 contracted)"
            }
        }
    }

    fn render_style(self) -> Style {
        match self {
            FaceStyle::Shaded => Style::Shaded,
            FaceStyle::Arcs => Style::Arcs,
            FaceStyle::Muscles => Style::Muscles,
        }
    }
}

/// A view or style name that is not one of [`View::ALL`] or [`FaceStyle::ALL`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnknownName {
    /// The name given.
    pub name: String,
    /// The names that would have been understood.
    pub expected: Vec<&'static str>,
}

impl std::fmt::Display for UnknownName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "`{}` is not one of {}", self.name, self.expected.join(", "))
    }
}

impl std::error::Error for UnknownName {}

/// The choice among `all` whose `name` is `s`.
fn parse_named<T: Copy>(s: &str, all: &[T], name: fn(T) -> &'static str) -> Result<T, UnknownName> {
    all.iter().copied().find(|&v| name(v) == s).ok_or_else(|| UnknownName {
        name: s.to_string(),
        expected: all.iter().map(|&v| name(v)).collect(),
    })
}

impl std::str::FromStr for View {
    type Err = UnknownName;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        parse_named(s, &View::ALL, View::name)
    }
}

impl std::str::FromStr for FaceStyle {
    type Err = UnknownName;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        parse_named(s, &FaceStyle::ALL, FaceStyle::name)
    }
}

/// What a head brings for drawing beyond its skin: vertex colours and its rigid parts
/// (eyeballs, teeth, tongue, mouth cavity), placed each frame by the face's rigid status.
#[derive(Clone, Debug, Default)]
pub struct FaceAssets {
    /// Per-vertex skin colours (linear RGB, 0..1, as glTF's `COLOR_0`), or `None` for the renderer's skin tone.
    pub colors: Option<Vec<[f32; 3]>>,
    /// The rigid parts; none for most imported heads.
    pub parts: Vec<HeadPart>,
}

impl FaceAssets {
    /// The generated head's vertex colours, eyeballs and mouth interior.
    pub fn from_generated(head: &GeneratedHead) -> Self {
        FaceAssets {
            colors: Some(head.colors.clone()),
            parts: generated_parts(head),
        }
    }
}

/// A snapshot of a face for drawing: skin, landmarks and muscle fibres (before the head
/// rotation), the muscles' activations, and the head and eye rotations.
#[derive(Clone, Debug)]
pub struct FacePose {
    /// Skin positions in the mesh's vertex order, cm.
    pub skin: Vec<Vec3>,
    /// The 68 landmarks, cm.
    pub landmarks: [Vec3; 68],
    /// Muscle fibre segments (muscle point to anchor and to each head), cm.
    pub muscle_segments: Vec<[Vec3; 2]>,
    /// Activation (0..1) of the muscle each segment belongs to.
    pub muscle_activation: Vec<f32>,
    /// The head AUs' rotation (51-58), applied about the head's pivot.
    pub head_rotation: Quat,
    /// The rig's gaze rotation for the eye AUs (61-66), as `Face::eye_rotation` gives it; the
    /// eyeballs are drawn from [`FacePose::parts`].
    pub eye_rotation: Quat,
    /// Where the rigid status puts the parts (jaw, gaze, tongue).
    pub parts: PartPose,
}

impl FacePose {
    /// Takes the pose of `face` now.
    pub fn capture(face: &Face) -> Self {
        let status = face.muscle_status();
        let mut activation_of = vec![0.0f32; face.solver().net().muscles().len()];
        for (&(muscle, side), &id) in &face.rig().muscles {
            if let Some(a) = activation_of.get_mut(id as usize) {
                *a = status.get(muscle, side).clamp(0.0, 1.0);
            }
        }
        let (muscle_segments, muscle_activation) = face
            .muscle_segments()
            .into_iter()
            .map(|(s, m)| (s, activation_of.get(m as usize).copied().unwrap_or(0.0)))
            .unzip();
        FacePose {
            skin: face.skin_positions(),
            landmarks: face.landmark_positions(),
            muscle_segments,
            muscle_activation,
            head_rotation: face.head_rotation(),
            eye_rotation: face.eye_rotation(),
            parts: PartPose::of(face),
        }
    }
}

/// One drawn frame: the image and where each of the 68 landmarks is in it (pixels, origin
/// top-left, `None` where a landmark is behind the camera).
#[derive(Clone, Debug)]
pub struct RenderedFrame {
    /// The image, top row first.
    pub image: RgbaImage,
    /// The 68 landmarks' pixel positions ([`Camera::project`], the rasteriser's own mapping).
    pub landmarks_px: Vec<Option<Vec2>>,
}

/// Draws one face many times: holds the renderer, the face's topology, colours, eyeballs and the
/// framing, and reuses its buffers from frame to frame. `Send`, so it can live on a render thread.
pub struct FaceRenderer {
    renderer: Renderer,
    triangles: Vec<[u32; 3]>,
    arcs: Vec<[u32; 2]>,
    assets: FaceAssets,
    pivot: Vec3,
    landmarks0: [Vec3; 68],
    /// Draw the 68 landmarks on top (green dots).
    pub show_landmarks: bool,
    /// Per-vertex skin colours to draw instead of the head's own (a heat map), when one per
    /// skin vertex.
    pub skin_colors: Option<Vec<[f32; 3]>>,
    skin: Vec<Vec3>,
    /// The parts' positions this frame, one after the other.
    eyes: Vec<Vec3>,
    landmarks: Vec<Vec3>,
    segments: Vec<[Vec3; 2]>,
    segment_colors: Vec<[f32; 3]>,
    muscle_points: Vec<Vec3>,
    normals: Vec<Vec3>,
    visible_arcs: Vec<[u32; 2]>,
}

/// The skin arcs that are edges of the mesh (the bending and tissue arcs left out), so the
/// arc-lines view reads as the net over the surface.
fn mesh_edge_arcs(face: &Face) -> Vec<[u32; 2]> {
    let mut edges = std::collections::HashSet::new();
    for t in face.triangles() {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            edges.insert((a.min(b), a.max(b)));
        }
    }
    face.skin_arcs()
        .into_iter()
        .filter(|&[a, b]| edges.contains(&(a.min(b), a.max(b))))
        .collect()
}

/// The colour of a muscle fibre at `activation`: dark red relaxed to yellow fully contracted.
pub fn muscle_color(activation: f32) -> [f32; 3] {
    let t = activation.clamp(0.0, 1.0).sqrt();
    let (a, b) = ([0.62, 0.04, 0.04], [1.0, 0.93, 0.15]);
    [
        a[0] + (b[0] - a[0]) * t,
        a[1] + (b[1] - a[1]) * t,
        a[2] + (b[2] - a[2]) * t,
    ]
}

/// The sphere the camera presets frame for `view`: the face region of `landmarks` (jaw line,
/// brows, chin), raised to include most of the forehead; as deep as the face for the profile.
pub fn face_framing(landmarks: &[Vec3; 68], view: View) -> Bounds {
    let (mut lo, mut hi) = (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN));
    for &p in landmarks {
        lo = lo.min(p);
        hi = hi.max(p);
    }
    let brow_to_chin = (hi.y - lo.y).max(1e-3);
    // The forehead above the brows is about half the brow-to-chin height; show most of it.
    let top = hi.y + 0.42 * brow_to_chin;
    let bottom = lo.y - 0.06 * brow_to_chin;
    let half_h = 0.5 * (top - bottom);
    let half_w = 0.5 * (hi.x - lo.x);
    let half_d = 0.5 * (hi.z - lo.z) * 1.15;
    let centre = Vec3::new(0.5 * (lo.x + hi.x), 0.5 * (top + bottom), 0.5 * (lo.z + hi.z));
    if view == View::Chin {
        // From below, the brows recede behind the nose and cheeks: aim higher and step back.
        let c = centre + Vec3::Y * (0.25 * half_h);
        return Bounds::new(c, 1.1 * half_h.max(half_w));
    }
    let radius = match view {
        View::Front | View::Chin => half_h.max(half_w),
        // Turned views see the near cheek closer than the centre: step back a little.
        View::ThreeQuarter => 1.15 * half_h.max(half_w).max(half_d),
        View::Profile => 1.15 * half_h.max(half_d),
    };
    Bounds::new(centre, radius)
}

impl FaceRenderer {
    /// A renderer of `config`'s size for `face` (framed on its landmarks now, normally neutral)
    /// with `assets` (colours must have one entry per skin vertex, or are ignored).
    pub fn new(face: &Face, assets: FaceAssets, config: RenderConfig) -> Result<Self, RenderError> {
        Self::with_renderer(face, assets, Renderer::new(config)?)
    }

    /// [`FaceRenderer::new`] on a device the host already has (egui's, in the editor), so the
    /// image can be shown from [`FaceRenderer::texture_view`] without leaving the GPU.
    pub fn with_device(
        face: &Face,
        assets: FaceAssets,
        config: RenderConfig,
        device: wgpu::Device,
        queue: wgpu::Queue,
    ) -> Result<Self, RenderError> {
        Self::with_renderer(face, assets, Renderer::with_device(device, queue, config)?)
    }

    fn with_renderer(face: &Face, mut assets: FaceAssets, renderer: Renderer) -> Result<Self, RenderError> {
        if assets.colors.as_ref().is_some_and(|c| c.len() != face.vertex_count()) {
            assets.colors = None;
        }
        let landmarks = face.landmark_positions();
        let framing = face_framing(&landmarks, View::Front);
        // Head AUs turn the head about a point inside it behind the face: the landmarks' centre,
        // moved back to the skin's depth centre.
        let skin = face.skin_positions();
        let (zmin, zmax) = skin
            .iter()
            .fold((f32::MAX, f32::MIN), |(a, b), p| (a.min(p.z), b.max(p.z)));
        let pivot = Vec3::new(framing.center.x, framing.center.y, 0.5 * (zmin + zmax));
        Ok(FaceRenderer {
            renderer,
            triangles: face.triangles().to_vec(),
            arcs: mesh_edge_arcs(face),
            assets,
            pivot,
            landmarks0: landmarks,
            show_landmarks: false,
            skin_colors: None,
            skin: Vec::new(),
            eyes: Vec::new(),
            landmarks: Vec::new(),
            segments: Vec::new(),
            segment_colors: Vec::new(),
            muscle_points: Vec::new(),
            normals: Vec::new(),
            visible_arcs: Vec::new(),
        })
    }

    /// Another renderer of the same face, size and framing on its own device (for drawing
    /// frames on several threads at once).
    pub fn duplicate(&self) -> Result<Self, RenderError> {
        Ok(FaceRenderer {
            renderer: Renderer::new(self.renderer.config())?,
            triangles: self.triangles.clone(),
            arcs: self.arcs.clone(),
            assets: self.assets.clone(),
            pivot: self.pivot,
            landmarks0: self.landmarks0,
            show_landmarks: self.show_landmarks,
            skin_colors: self.skin_colors.clone(),
            skin: Vec::new(),
            eyes: Vec::new(),
            landmarks: Vec::new(),
            segments: Vec::new(),
            segment_colors: Vec::new(),
            muscle_points: Vec::new(),
            normals: Vec::new(),
            visible_arcs: Vec::new(),
        })
    }

    /// The underlying renderer (adapter name, size).
    pub fn renderer(&self) -> &Renderer {
        &self.renderer
    }

    /// The image size, pixels.
    pub fn size(&self) -> UVec2 {
        self.renderer.size()
    }

    /// The sphere the preset of `view` frames (the face region of the landmarks at creation).
    pub fn framing(&self, view: View) -> Bounds {
        face_framing(&self.landmarks0, view)
    }

    /// The camera of `view`, framed on the face region.
    pub fn camera(&self, view: View) -> Camera {
        let b = self.framing(view);
        match view {
            View::Front => Camera::front(b),
            View::Profile => Camera::profile(b),
            View::Chin => Camera::chin(b),
            View::ThreeQuarter => Camera::three_quarter(b),
        }
    }

    /// Draws `face` as it is now.
    pub fn render(&mut self, face: &Face, view: View, style: FaceStyle) -> Result<RenderedFrame, RenderError> {
        self.render_pose(&FacePose::capture(face), view, style)
    }

    /// Draws a captured pose.
    pub fn render_pose(&mut self, pose: &FacePose, view: View, style: FaceStyle) -> Result<RenderedFrame, RenderError> {
        let mut image = RgbaImage::new(0, 0);
        let landmarks_px = self.render_pose_into(pose, view, style, &mut image)?;
        Ok(RenderedFrame { image, landmarks_px })
    }

    /// Draws a captured pose into `image` (reusing its allocation) and returns the landmarks'
    /// pixel positions.
    pub fn render_pose_into(
        &mut self,
        pose: &FacePose,
        view: View,
        style: FaceStyle,
        image: &mut RgbaImage,
    ) -> Result<Vec<Option<Vec2>>, RenderError> {
        let camera = self.camera(view);
        self.draw(pose, &camera, style, Some(image))?;
        let size = self.renderer.size();
        Ok(self.landmarks.iter().map(|&p| camera.project(p, size)).collect())
    }

    /// Draws a captured pose through any `camera` (an editor's orbit) and reads the image back.
    pub fn render_pose_through(
        &mut self,
        pose: &FacePose,
        camera: &Camera,
        style: FaceStyle,
    ) -> Result<RenderedFrame, RenderError> {
        let mut image = RgbaImage::new(0, 0);
        self.draw(pose, camera, style, Some(&mut image))?;
        let size = self.renderer.size();
        let landmarks_px = self.landmarks.iter().map(|&p| camera.project(p, size)).collect();
        Ok(RenderedFrame { image, landmarks_px })
    }

    /// Draws a captured pose through any `camera` into the renderer's texture, with no read-back
    /// ([`FaceRenderer::texture_view`] shows it on the same device): an editor's viewport.
    pub fn render_pose_to_texture(
        &mut self,
        pose: &FacePose,
        camera: &Camera,
        style: FaceStyle,
    ) -> Result<(), RenderError> {
        self.draw(pose, camera, style, None)
    }

    /// The texture [`FaceRenderer::render_pose_to_texture`] draws into ([`Renderer::texture_view`]).
    pub fn texture_view(&self) -> &wgpu::TextureView {
        self.renderer.texture_view()
    }

    /// Changes the image size (a viewport that was resized).
    pub fn resize(&mut self, width: u32, height: u32) -> Result<(), RenderError> {
        self.renderer.resize(width, height)
    }

    fn draw(
        &mut self,
        pose: &FacePose,
        camera: &Camera,
        style: FaceStyle,
        image: Option<&mut RgbaImage>,
    ) -> Result<(), RenderError> {
        let (pivot, rot) = (self.pivot, pose.head_rotation);
        let turn = |p: Vec3| rot * (p - pivot) + pivot;
        self.skin.clear();
        self.skin.extend(pose.skin.iter().map(|&p| turn(p)));
        self.landmarks.clear();
        self.landmarks.extend(pose.landmarks.iter().map(|&p| turn(p)));
        self.eyes.clear();
        let mut placed = Vec::new();
        for part in &self.assets.parts {
            part.place_into(&pose.parts, &mut placed);
            self.eyes.extend(placed.iter().map(|&p| turn(p)));
        }
        self.segments.clear();
        self.segment_colors.clear();
        self.muscle_points.clear();
        if style == FaceStyle::Muscles {
            for (s, &a) in pose.muscle_segments.iter().zip(&pose.muscle_activation) {
                self.segments.push([turn(s[0]), turn(s[1])]);
                self.segment_colors.push(muscle_color(a));
                self.muscle_points.push(turn(s[0]));
            }
        }

        let mut scene = Scene::new().with_overlays(Overlays {
            landmarks: self.show_landmarks,
            ..Overlays::default()
        });
        let mut skin = MeshInput::new(&self.skin, &self.triangles);
        let n = self.skin.len();
        if let Some(c) = self.skin_colors.as_ref().filter(|c| c.len() == n) {
            skin = skin.with_colors(c);
        } else if let Some(c) = &self.assets.colors {
            skin = skin.with_colors(c);
        }
        scene = scene.with_mesh(skin);
        let mut start = 0;
        for part in &self.assets.parts {
            let n = part.mesh.positions.len();
            let mut m = MeshInput::new(&self.eyes[start..start + n], &part.mesh.triangles);
            if let Some(c) = part.colors.as_ref().filter(|c| c.len() == n) {
                m = m.with_colors(c);
            }
            scene = scene.with_mesh(m);
            start += n;
        }
        if style == FaceStyle::Arcs {
            // The vector display shows the near side of the net: arcs with an end facing the camera.
            self.normals.resize(self.skin.len(), Vec3::ZERO);
            face::compute_normals(&self.skin, &self.triangles, &mut self.normals);
            let (skin, normals) = (&self.skin, &self.normals);
            let faces = |i: u32| {
                let p = skin[i as usize];
                normals[i as usize].dot(camera.eye - p) > 0.0
            };
            self.visible_arcs.clear();
            self.visible_arcs
                .extend(self.arcs.iter().copied().filter(|&[a, b]| faces(a) || faces(b)));
        }
        if style == FaceStyle::Arcs {
            scene = scene.with_lines(
                LineInput::indexed(&self.skin, &self.visible_arcs, Layer::Arcs).with_color([0.55, 0.85, 0.6]),
            );
        }
        if style == FaceStyle::Muscles && !self.segments.is_empty() {
            scene = scene
                .with_lines(LineInput::segments(&self.segments, Layer::Muscles).with_colors(&self.segment_colors))
                .with_points(
                    PointInput::new(&self.muscle_points, Layer::Muscles)
                        .with_color([1.0, 0.85, 0.2])
                        .with_radius_px(1.6),
                );
        }
        if self.show_landmarks {
            scene = scene.with_points(PointInput::new(&self.landmarks, Layer::Landmarks));
        }
        match image {
            Some(image) => self.renderer.render_into(&scene, camera, style.render_style(), image),
            None => self.renderer.render_to_texture(&scene, camera, style.render_style()),
        }
    }
}
