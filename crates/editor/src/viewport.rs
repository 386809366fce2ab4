//! The 3D view: the face drawn by `tension-render` into a texture on egui's own wgpu device (no
//! read-back to the CPU), copied into egui's render pass by a paint callback; orbit, pan and zoom
//! with the mouse.
//!
//! The copy is a paint callback rather than an egui image because egui draws an image as a
//! filtered, dithered, alpha-blended textured quad: on a software rasterizer (lavapipe) that cost
//! 17.5 ms of a 28 ms window frame at 1280 x 800 (`benches/editor.rs`). The callback loads one
//! texel a pixel and stores it unblended.

use egui::{Sense, Vec2};
use face::Face;
use face_render::{FaceAssets, FacePose, FaceRenderer, FaceStyle, View};
use glam::{UVec2, Vec3};
use tension_render::{Camera, RenderConfig, RenderError};

/// How the camera is turned, moved and zoomed away from a view preset.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Orbit {
    /// Turn about the vertical axis, radians (positive: the nose towards the image's right).
    pub yaw: f32,
    /// Turn about the horizontal axis, radians (positive: the chin towards the viewer).
    pub pitch: f32,
    /// Distance over the preset's (below 1 is closer).
    pub zoom: f32,
    /// Shift of the target across the view, in units of the camera's distance.
    pub pan: [f32; 2],
}

impl Default for Orbit {
    fn default() -> Self {
        Orbit {
            yaw: 0.0,
            pitch: 0.0,
            zoom: 1.0,
            pan: [0.0, 0.0],
        }
    }
}

impl Orbit {
    /// The preset camera `base` turned, zoomed and moved by this orbit.
    pub fn camera(&self, base: Camera) -> Camera {
        let mut c = base.rotated(self.pitch, self.yaw, 0.0);
        let d = c.distance();
        let zoom = self.zoom.clamp(0.05, 20.0);
        let dir = c.eye - c.target;
        c.eye = c.target + dir * zoom;
        let shift = (c.right() * self.pan[0] + c.image_up() * self.pan[1]) * d;
        c.eye += shift;
        c.target += shift;
        c.near = (c.near * zoom).max(1.0e-3);
        c.far = (c.far * zoom).max(c.near * 2.0);
        c
    }

    /// Applies a mouse drag of `delta` points over a view of `height` points: the primary button
    /// orbits, the secondary (or with shift) pans.
    pub fn drag(&mut self, delta: Vec2, height: f32, pan: bool) {
        let h = height.max(1.0);
        if pan {
            self.pan[0] -= delta.x / h * self.zoom;
            self.pan[1] += delta.y / h * self.zoom;
        } else {
            self.yaw += delta.x / h * std::f32::consts::PI;
            self.pitch = (self.pitch + delta.y / h * std::f32::consts::PI).clamp(-1.5, 1.5);
        }
    }

    /// Applies a scroll of `lines` (positive: away from the user, zooming in).
    pub fn scroll(&mut self, lines: f32) {
        self.zoom = (self.zoom * (-lines * 0.1).exp()).clamp(0.1, 10.0);
    }
}

/// What the skin is coloured by.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Heat {
    /// Its own colours.
    #[default]
    Off,
    /// How far each point moved from rest (blue still, red the most).
    Displacement,
    /// How far each point is from the loaded reference shape (blue on it, red the farthest).
    Error,
    /// The selected muscle's painted insertion weights (blue none, red 1).
    Painted,
}

/// A heat colour for `t` in [0, 1]: blue, cyan, green, yellow, red.
pub fn heat_color(t: f32) -> [f32; 3] {
    let t = t.clamp(0.0, 1.0) * 4.0;
    let stops = [
        [0.05, 0.1, 0.6],
        [0.0, 0.7, 0.9],
        [0.1, 0.8, 0.2],
        [0.95, 0.85, 0.1],
        [0.85, 0.1, 0.05],
    ];
    let i = (t.floor() as usize).min(3);
    let f = t - i as f32;
    let (a, b) = (stops[i], stops[i + 1]);
    [
        a[0] + (b[0] - a[0]) * f,
        a[1] + (b[1] - a[1]) * f,
        a[2] + (b[2] - a[2]) * f,
    ]
}

/// Per-vertex heat colours of how far `skin` moved from `rest`, scaled to the largest move.
pub fn displacement_colors(rest: &[Vec3], skin: &[Vec3]) -> Vec<[f32; 3]> {
    let d: Vec<f32> = rest.iter().zip(skin).map(|(a, b)| (*b - *a).length()).collect();
    let max = d.iter().copied().fold(0.0f32, f32::max).max(1.0e-6);
    d.iter().map(|&v| heat_color(v / max)).collect()
}

/// Per-vertex heat colours of how far `skin` is from `reference`, red at the reference's own
/// largest displacement from `rest` (so a pose on the reference is blue all over, and one at rest
/// is red where the reference moves most).
pub fn error_colors(skin: &[Vec3], reference: &[Vec3], rest: &[Vec3]) -> Vec<[f32; 3]> {
    let scale = reference
        .iter()
        .zip(rest)
        .map(|(r, a)| (*r - *a).length())
        .fold(0.0f32, f32::max)
        .max(1.0e-3);
    skin.iter()
        .zip(reference)
        .map(|(s, r)| heat_color((*s - *r).length() / scale))
        .collect()
}

/// The space left in `ui` (points, at least 16 each way), its pixels per point, and the image
/// size that fills it (pixels, 16-4096 each way).
pub(crate) fn image_size(ui: &egui::Ui) -> (Vec2, f32, UVec2) {
    let avail = ui.available_size().max(Vec2::splat(16.0));
    let ppp = ui.ctx().pixels_per_point();
    let size = UVec2::new(
        ((avail.x * ppp).round() as u32).clamp(16, 4096),
        ((avail.y * ppp).round() as u32).clamp(16, 4096),
    );
    (avail, ppp, size)
}

/// Shows the image in `view` (drawn at `size` pixels, `pixels_per_point` to a point) in `ui`,
/// copied into egui's pass by `blit` (made on first use); the response senses `sense`.
pub(crate) fn show_image(
    ui: &mut egui::Ui,
    render_state: &egui_wgpu::RenderState,
    blit: &mut Option<Blit>,
    view: &wgpu::TextureView,
    size: UVec2,
    pixels_per_point: f32,
    sense: Sense,
) -> egui::Response {
    let points = Vec2::new(size.x as f32, size.y as f32) / pixels_per_point;
    let (rect, response) = ui.allocate_exact_size(points, sense);
    let blit = blit.get_or_insert_with(|| Blit::new(&render_state.device, render_state.target_format));
    ui.painter()
        .add(blit.callback(&render_state.device, view, rect, pixels_per_point));
    response
}

/// The pipeline that copies a viewport's image into egui's pass (`shaders/blit.wgsl`), for
/// egui's target format, one sample a pixel and no depth (as eframe and egui_kittest draw), and
/// the bind group of the image it copies now.
pub(crate) struct Blit {
    pipeline: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
    place: wgpu::Buffer,
    bound: Option<(wgpu::TextureView, wgpu::BindGroup)>,
}

impl Blit {
    fn new(device: &wgpu::Device, target: wgpu::TextureFormat) -> Blit {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("viewport blit"),
            source: wgpu::ShaderSource::Wgsl(include_str!("shaders/blit.wgsl").into()),
        });
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("viewport blit"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: false },
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                    count: None,
                },
            ],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("viewport blit"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("viewport blit"),
            layout: Some(&pipeline_layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_main"),
                compilation_options: Default::default(),
                buffers: &[],
            },
            primitive: wgpu::PrimitiveState::default(),
            depth_stencil: None,
            multisample: wgpu::MultisampleState::default(),
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some(if target.is_srgb() { "fs_linear" } else { "fs_display" }),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format: target,
                    blend: None,
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        });
        let place = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("viewport blit place"),
            size: 16,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        Blit {
            pipeline,
            layout,
            place,
            bound: None,
        }
    }

    /// The paint callback that copies `view` with its top-left corner at `rect.min`.
    fn callback(
        &mut self,
        device: &wgpu::Device,
        view: &wgpu::TextureView,
        rect: egui::Rect,
        pixels_per_point: f32,
    ) -> egui::epaint::PaintCallback {
        let group = match &self.bound {
            Some((v, group)) if v == view => group.clone(),
            _ => {
                let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("viewport blit"),
                    layout: &self.layout,
                    entries: &[
                        wgpu::BindGroupEntry {
                            binding: 0,
                            resource: wgpu::BindingResource::TextureView(view),
                        },
                        wgpu::BindGroupEntry {
                            binding: 1,
                            resource: self.place.as_entire_binding(),
                        },
                    ],
                });
                self.bound = Some((view.clone(), group.clone()));
                group
            }
        };
        // egui rounds the callback's viewport the same way (`ViewportInPixels::from_points`).
        let origin = [
            (rect.min.x * pixels_per_point).round(),
            (rect.min.y * pixels_per_point).round(),
        ];
        egui_wgpu::Callback::new_paint_callback(
            rect,
            BlitCallback {
                pipeline: self.pipeline.clone(),
                group,
                place: self.place.clone(),
                origin,
            },
        )
    }
}

/// One frame's copy of the viewport's image (see [`Blit`]).
struct BlitCallback {
    pipeline: wgpu::RenderPipeline,
    group: wgpu::BindGroup,
    place: wgpu::Buffer,
    origin: [f32; 2],
}

impl egui_wgpu::CallbackTrait for BlitCallback {
    fn prepare(
        &self,
        _device: &wgpu::Device,
        queue: &wgpu::Queue,
        _screen: &egui_wgpu::ScreenDescriptor,
        _encoder: &mut wgpu::CommandEncoder,
        _resources: &mut egui_wgpu::CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        let bytes: Vec<u8> = [self.origin[0], self.origin[1], 0.0, 0.0]
            .iter()
            .flat_map(|v| v.to_le_bytes())
            .collect();
        queue.write_buffer(&self.place, 0, &bytes);
        Vec::new()
    }

    fn paint(
        &self,
        _info: egui::epaint::PaintCallbackInfo,
        pass: &mut wgpu::RenderPass<'static>,
        _resources: &egui_wgpu::CallbackResources,
    ) {
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &self.group, &[]);
        pass.draw(0..3, 0..1);
    }
}

/// The viewport's renderer, its copy into egui's pass and the camera controls.
pub struct Viewport {
    renderer: FaceRenderer,
    blit: Option<Blit>,
    /// The view preset the orbit starts from.
    pub view: View,
    /// How the face is drawn.
    pub style: FaceStyle,
    /// The camera's offsets from the preset.
    pub orbit: Orbit,
    /// What the skin is coloured by.
    pub heat: Heat,
    /// The reference shape [`Heat::Error`] compares with (skin positions in the mesh's order), and
    /// a number that changes when it does.
    reference: Option<(Vec<Vec3>, u64)>,
    /// The painted weights [`Heat::Painted`] shows (one per skin point), and a number that
    /// changes when they do.
    paint: Option<(Vec<f32>, u64)>,
    drawn: Option<DrawnKey>,
    /// A drag picks on the face instead of turning the camera (while placing an origin).
    pub picking: bool,
    /// Frames drawn (for tests and the status line).
    pub frames_drawn: u64,
}

/// What the last drawn frame showed, to skip drawing an unchanged one.
#[derive(Clone, Debug, PartialEq)]
struct DrawnKey {
    size: UVec2,
    view: View,
    style: FaceStyle,
    orbit: Orbit,
    heat: Heat,
    reference: u64,
    paint: u64,
    landmarks: bool,
    pose: u64,
}

impl Viewport {
    /// A viewport for `face` drawing on `device`, multisampled or not (the editor multisamples on
    /// a hardware adapter; on a software one, lavapipe, 4x multisampling halves the frame rate:
    /// 45 ms a 1280 x 800 frame here against 22 ms, see `benches/editor.rs`).
    pub fn new(
        face: &Face,
        assets: FaceAssets,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        msaa: bool,
    ) -> Result<Viewport, RenderError> {
        let config = RenderConfig {
            width: 640,
            height: 640,
            msaa,
        };
        let renderer = FaceRenderer::with_device(face, assets, config, device.clone(), queue.clone())?;
        Ok(Viewport {
            renderer,
            blit: None,
            view: View::Front,
            style: FaceStyle::Shaded,
            orbit: Orbit::default(),
            heat: Heat::Off,
            reference: None,
            paint: None,
            drawn: None,
            picking: false,
            frames_drawn: 0,
        })
    }

    /// Sets the reference shape of [`Heat::Error`] (or none).
    pub fn set_reference(&mut self, reference: Option<Vec<Vec3>>) {
        let n = self.reference.as_ref().map_or(0, |r| r.1) + 1;
        self.reference = reference.map(|r| (r, n));
    }

    /// The size of the image drawn last, pixels.
    pub fn image_size(&self) -> UVec2 {
        self.renderer.size()
    }

    /// Sets the painted weights [`Heat::Painted`] shows (or none).
    pub fn set_paint(&mut self, weights: Option<Vec<f32>>) {
        let n = self.paint.as_ref().map_or(0, |r| r.1) + 1;
        self.paint = weights.map(|w| (w, n));
    }

    /// The skin colours of the heat map for `pose` (none: the skin's own).
    fn heat_colors(&self, pose: &FacePose, rest: &[Vec3]) -> Option<Vec<[f32; 3]>> {
        match self.heat {
            Heat::Off => None,
            Heat::Displacement if rest.len() == pose.skin.len() => Some(displacement_colors(rest, &pose.skin)),
            Heat::Error => match &self.reference {
                Some((r, _)) if r.len() == pose.skin.len() && rest.len() == r.len() => {
                    Some(error_colors(&pose.skin, r, rest))
                }
                _ => None,
            },
            Heat::Painted => match &self.paint {
                Some((w, _)) if w.len() == pose.skin.len() => Some(w.iter().map(|&v| heat_color(v)).collect()),
                _ => None,
            },
            Heat::Displacement => None,
        }
    }

    /// The camera ray through `pos` (a point in the window) of the image shown in `image_rect`,
    /// with `pixels_per_point` pixels a point.
    pub fn ray_at(&self, image_rect: egui::Rect, pos: egui::Pos2, pixels_per_point: f32) -> tension_render::Ray {
        let pixel = (pos - image_rect.min) * pixels_per_point;
        self.camera()
            .ray(glam::Vec2::new(pixel.x, pixel.y), self.renderer.size())
    }

    /// Whether the landmarks are drawn.
    pub fn show_landmarks(&self) -> bool {
        self.renderer.show_landmarks
    }

    /// Draws the landmarks or not.
    pub fn set_show_landmarks(&mut self, on: bool) {
        self.renderer.show_landmarks = on;
    }

    /// Resets the camera to the preset `view`.
    pub fn set_view(&mut self, view: View) {
        self.view = view;
        self.orbit = Orbit::default();
    }

    /// The camera now.
    pub fn camera(&self) -> Camera {
        self.orbit.camera(self.renderer.camera(self.view))
    }

    /// Draws `pose` as the viewport shows it (size, camera, style, heat map) and saves it as a
    /// PNG at `path`, atomically.
    pub fn export_png(&mut self, pose: &FacePose, rest: &[Vec3], path: &std::path::Path) -> Result<(), RenderError> {
        self.renderer.skin_colors = self.heat_colors(pose, rest);
        let camera = self.camera();
        let frame = self.renderer.render_pose_through(pose, &camera, self.style)?;
        // The texture now holds this frame too: the next show need not draw again.
        tension_render::save_png_atomic(&frame.image, path)
    }

    /// Shows the face posed as `pose` (`pose_id` changes when it does) in the space left in
    /// `ui`, drawing a new frame only when something changed; handles the mouse.
    pub fn show(
        &mut self,
        ui: &mut egui::Ui,
        render_state: &egui_wgpu::RenderState,
        pose: &FacePose,
        pose_id: u64,
        rest: &[Vec3],
    ) -> Result<egui::Response, RenderError> {
        let (avail, ppp, size) = image_size(ui);
        let key = DrawnKey {
            size,
            view: self.view,
            style: self.style,
            orbit: self.orbit,
            heat: self.heat,
            reference: self.reference.as_ref().map_or(0, |r| r.1),
            paint: self.paint.as_ref().map_or(0, |r| r.1),
            landmarks: self.renderer.show_landmarks,
            pose: pose_id,
        };
        if self.drawn.as_ref() != Some(&key) {
            if self.renderer.size() != size {
                self.renderer.resize(size.x, size.y)?;
            }
            self.renderer.skin_colors = self.heat_colors(pose, rest);
            let camera = self.camera();
            self.renderer.render_pose_to_texture(pose, &camera, self.style)?;
            self.drawn = Some(key);
            self.frames_drawn += 1;
        }
        let response = show_image(
            ui,
            render_state,
            &mut self.blit,
            self.renderer.texture_view(),
            size,
            ppp,
            Sense::click_and_drag(),
        );
        response.widget_info(|| egui::WidgetInfo::labeled(egui::accesskit::Role::Image, true, "Viewport"));
        if response.dragged() && !self.picking {
            let pan = response.dragged_by(egui::PointerButton::Secondary) || ui.input(|i| i.modifiers.shift);
            self.orbit.drag(response.drag_delta(), avail.y, pan);
        }
        if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                self.orbit.scroll(scroll / 50.0);
            }
        }
        Ok(response)
    }
}
