//! The offscreen renderer: owns (or shares) a wgpu device, keeps its pipelines, targets and
//! buffers between frames, and turns a [`Scene`] seen by a [`Camera`] into an RGBA image.
//!
//! Per frame: validate, fill CPU arrays (reused), upload, one render pass (meshes with depth
//! test; then lines; then points, both on top of everything or depth-tested as the scene asks),
//! copy to a readback buffer, map.

use std::path::Path;
use std::sync::mpsc;

use glam::{UVec2, Vec3};
use image::RgbaImage;

use crate::buffers::GrowBuffer;
use crate::camera::{Camera, Projection};
use crate::context::{block_on, open_device};
use crate::error::RenderError;
use crate::gpu_types::{Frame, LineVertex, MeshVertex, PointInstance};
use crate::normals::compute_vertex_normals;
use crate::png::save_png_atomic;
use crate::scene::{DEFAULT_SKIN, LineGeometry, Scene, Style};

/// The colour target's format: display (sRGB-encoded) values stored as they are. Lines, dots and
/// the background are given in display RGB and written unchanged, so `[1.0, 0.0, 0.0]` reads back
/// as `(255, 0, 0)`; meshes are lit in linear RGB and encoded to sRGB by their shader.
const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// How far (as a fraction of the camera distance) depth-tested overlays are moved towards the
/// camera: about 2.5 mm at the presets' distance from a head, enough for marks on the skin.
const OCCLUSION_NUDGE: f32 = 0.004;

const MESH_WGSL: &str = include_str!("shaders/mesh.wgsl");
const LINES_WGSL: &str = include_str!("shaders/lines.wgsl");
const POINTS_WGSL: &str = include_str!("shaders/points.wgsl");

/// Every shader of the crate by file name, for validation in tests and tools.
pub const SHADERS: [(&str, &str); 3] = [
    ("mesh.wgsl", MESH_WGSL),
    ("lines.wgsl", LINES_WGSL),
    ("points.wgsl", POINTS_WGSL),
];

/// Image size and quality of a [`Renderer`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RenderConfig {
    /// Image width, pixels.
    pub width: u32,
    /// Image height, pixels.
    pub height: u32,
    /// 4x multisampling, resolved before readback: smoother edges, same determinism.
    pub msaa: bool,
}

impl Default for RenderConfig {
    /// 512 x 512 with 4x MSAA.
    fn default() -> Self {
        Self {
            width: 512,
            height: 512,
            msaa: true,
        }
    }
}

impl RenderConfig {
    /// The image size as a vector, for [`Camera::project`] and [`Camera::ray`].
    pub fn size(&self) -> UVec2 {
        UVec2::new(self.width, self.height)
    }
}

/// The size-dependent textures and the readback buffer.
struct Targets {
    size: UVec2,
    /// The multisampled colour target, when MSAA is on.
    msaa_view: Option<wgpu::TextureView>,
    /// The single-sample image that is read back (the resolve target under MSAA).
    resolved: wgpu::Texture,
    resolved_view: wgpu::TextureView,
    depth_view: wgpu::TextureView,
    readback: wgpu::Buffer,
    padded_row_bytes: u32,
}

/// CPU arrays rebuilt each frame, kept to avoid allocation.
#[derive(Default)]
struct Scratch {
    normals: Vec<Vec3>,
    mesh_vertices: Vec<MeshVertex>,
    mesh_indices: Vec<u32>,
    line_vertices: Vec<LineVertex>,
    points: Vec<PointInstance>,
}

/// Draws scenes offscreen. Create once, render many frames: GPU buffers are reused and only grow.
///
/// ```no_run
/// use tension_render::{Bounds, Camera, MeshInput, RenderConfig, Renderer, Scene, Style};
/// use glam::Vec3;
/// let positions = [Vec3::new(-1.0, -1.0, 0.0), Vec3::new(1.0, -1.0, 0.0), Vec3::new(0.0, 1.0, 0.0)];
/// let triangles = [[0, 1, 2]];
/// let scene = Scene::new().with_mesh(MeshInput::new(&positions, &triangles));
/// let mut renderer = Renderer::new(RenderConfig::default())?;
/// let camera = Camera::front(scene.bounds().unwrap());
/// renderer.render_to_png(&scene, &camera, Style::Shaded, "triangle.png")?;
/// # Ok::<(), tension_render::RenderError>(())
/// ```
pub struct Renderer {
    device: wgpu::Device,
    queue: wgpu::Queue,
    adapter_info: Option<wgpu::AdapterInfo>,
    config: RenderConfig,
    sample_count: u32,
    mesh_pipeline: wgpu::RenderPipeline,
    /// Line and point pipelines drawn on top (x-ray), indexed by [`Overlays::hide_occluded`].
    line_pipelines: [wgpu::RenderPipeline; 2],
    point_pipelines: [wgpu::RenderPipeline; 2],
    frame_buffer: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    targets: Targets,
    mesh_vertices: GrowBuffer,
    mesh_indices: GrowBuffer,
    line_vertices: GrowBuffer,
    points: GrowBuffer,
    scratch: Scratch,
}

impl Renderer {
    /// Opens its own device: a hardware adapter on any backend if there is one, else a fallback
    /// (software) adapter such as lavapipe; [`RenderError::NoAdapter`] if neither exists.
    pub fn new(config: RenderConfig) -> Result<Self, RenderError> {
        let (device, queue, info) = open_device()?;
        let mut r = Self::with_device(device, queue, config)?;
        r.adapter_info = Some(info);
        Ok(r)
    }

    /// Draws with a device the caller already has (an editor's), sharing it.
    pub fn with_device(device: wgpu::Device, queue: wgpu::Queue, config: RenderConfig) -> Result<Self, RenderError> {
        let sample_count = if config.msaa { 4 } else { 1 };
        let targets = create_targets(&device, config, sample_count)?;
        let frame_buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("tension-render frame"),
            size: size_of::<Frame>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("tension-render frame"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            }],
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("tension-render frame"),
            layout: &layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: frame_buffer.as_entire_binding(),
            }],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("tension-render"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let pipes = PipelineFactory {
            device: &device,
            layout: &pipeline_layout,
            sample_count,
        };
        let mesh_pipeline = pipes.create(
            "mesh",
            MESH_WGSL,
            wgpu::VertexBufferLayout {
                array_stride: size_of::<MeshVertex>() as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x3],
            },
            wgpu::PrimitiveTopology::TriangleList,
            Depth::TestAndWrite,
        );
        let line_pipelines = [Depth::OnTop, Depth::TestOnly].map(|depth| {
            pipes.create(
                "lines",
                LINES_WGSL,
                wgpu::VertexBufferLayout {
                    array_stride: size_of::<LineVertex>() as u64,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3],
                },
                wgpu::PrimitiveTopology::LineList,
                depth,
            )
        });
        let point_pipelines = [Depth::OnTop, Depth::TestOnly].map(|depth| {
            pipes.create(
                "points",
                POINTS_WGSL,
                wgpu::VertexBufferLayout {
                    array_stride: size_of::<PointInstance>() as u64,
                    step_mode: wgpu::VertexStepMode::Instance,
                    attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32, 2 => Float32x3],
                },
                wgpu::PrimitiveTopology::TriangleList,
                depth,
            )
        });
        let vertex = wgpu::BufferUsages::VERTEX;
        Ok(Self {
            mesh_vertices: GrowBuffer::new(&device, "tension-render mesh vertices", vertex),
            mesh_indices: GrowBuffer::new(&device, "tension-render mesh indices", wgpu::BufferUsages::INDEX),
            line_vertices: GrowBuffer::new(&device, "tension-render line vertices", vertex),
            points: GrowBuffer::new(&device, "tension-render points", vertex),
            device,
            queue,
            adapter_info: None,
            config,
            sample_count,
            mesh_pipeline,
            line_pipelines,
            point_pipelines,
            frame_buffer,
            bind_group,
            targets,
            scratch: Scratch::default(),
        })
    }

    /// The adapter this renderer opened (name, backend, driver), or `None` when it was given a
    /// device with [`Renderer::with_device`].
    pub fn adapter_info(&self) -> Option<&wgpu::AdapterInfo> {
        self.adapter_info.as_ref()
    }

    /// The adapter in one line, e.g. `"llvmpipe (LLVM 19.1.7, 256 bits) (Vulkan)"`.
    pub fn adapter_summary(&self) -> String {
        match &self.adapter_info {
            Some(i) => tension_gpu::describe(i),
            None => "shared device".to_owned(),
        }
    }

    /// The device drawn with.
    pub fn device(&self) -> &wgpu::Device {
        &self.device
    }

    /// The queue drawn with.
    pub fn queue(&self) -> &wgpu::Queue {
        &self.queue
    }

    /// The current image size and quality.
    pub fn config(&self) -> RenderConfig {
        self.config
    }

    /// The current image size, pixels.
    pub fn size(&self) -> UVec2 {
        self.config.size()
    }

    /// Changes the image size; the pipelines are kept, the targets recreated.
    pub fn resize(&mut self, width: u32, height: u32) -> Result<(), RenderError> {
        let config = RenderConfig {
            width,
            height,
            ..self.config
        };
        if config != self.config {
            self.targets = create_targets(&self.device, config, self.sample_count)?;
            self.config = config;
        }
        Ok(())
    }

    /// Draws `scene` through `camera` in `style` and reads the image back (top row first).
    pub fn render(&mut self, scene: &Scene<'_>, camera: &Camera, style: Style) -> Result<RgbaImage, RenderError> {
        let mut image = RgbaImage::new(0, 0);
        self.render_into(scene, camera, style, &mut image)?;
        Ok(image)
    }

    /// [`Renderer::render`] into an existing image, reusing its allocation when the size is
    /// unchanged (for animations of many frames). On error `image` is left as it was, or empty.
    pub fn render_into(
        &mut self,
        scene: &Scene<'_>,
        camera: &Camera,
        style: Style,
        image: &mut RgbaImage,
    ) -> Result<(), RenderError> {
        scene.validate()?;
        camera.validate()?;
        let draws = self.fill_scratch(scene, camera, style)?;
        let scope = self.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let oom = self.device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let result = self.upload_and_draw(scene, camera, style, draws, Some(image));
        let oom = block_on(oom.pop());
        let invalid = block_on(scope.pop());
        if let Some(e) = invalid.or(oom) {
            return Err(RenderError::Gpu(e.to_string()));
        }
        result
    }

    /// Draws `scene` into the renderer's own texture and leaves it there, with no read-back to
    /// the CPU: for a host that shows [`Renderer::texture_view`] on the same device (an editor's
    /// viewport). The draw is submitted when this returns; wgpu orders it before any later use of
    /// the texture on the queue.
    pub fn render_to_texture(&mut self, scene: &Scene<'_>, camera: &Camera, style: Style) -> Result<(), RenderError> {
        scene.validate()?;
        camera.validate()?;
        let draws = self.fill_scratch(scene, camera, style)?;
        let scope = self.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let oom = self.device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let result = self.upload_and_draw(scene, camera, style, draws, None);
        let oom = block_on(oom.pop());
        let invalid = block_on(scope.pop());
        if let Some(e) = invalid.or(oom) {
            return Err(RenderError::Gpu(e.to_string()));
        }
        result
    }

    /// The image [`Renderer::render_to_texture`] draws: an `Rgba8Unorm` texture holding
    /// sRGB-encoded colour (the bytes a PNG of it would hold, as egui's own textures are sampled),
    /// [`Renderer::size`] big; a new view after [`Renderer::resize`] to a new size.
    pub fn texture_view(&self) -> &wgpu::TextureView {
        &self.targets.resolved_view
    }

    /// [`Renderer::render`], then saves the image as PNG at `path` atomically (temporary file
    /// and rename) and returns it.
    pub fn render_to_png(
        &mut self,
        scene: &Scene<'_>,
        camera: &Camera,
        style: Style,
        path: impl AsRef<Path>,
    ) -> Result<RgbaImage, RenderError> {
        let image = self.render(scene, camera, style)?;
        save_png_atomic(&image, path)?;
        Ok(image)
    }

    /// Builds this frame's vertex arrays from the visible parts of the scene.
    fn fill_scratch(&mut self, scene: &Scene<'_>, camera: &Camera, style: Style) -> Result<DrawCounts, RenderError> {
        // Depth-tested overlays move towards the camera along their view ray (so they land on the
        // same pixels) by a little, so marks lying on the skin are not hidden by it.
        let nudge = camera.distance() * OCCLUSION_NUDGE;
        let perspective = matches!(camera.projection, Projection::Perspective { .. });
        let (eye, back) = (camera.eye, -camera.forward());
        let hide = scene.overlays.hide_occluded;
        let place = move |p: Vec3| -> [f32; 3] {
            if !hide {
                return p.to_array();
            }
            let towards = if perspective {
                (eye - p).normalize_or(back)
            } else {
                back
            };
            (p + towards * nudge).to_array()
        };
        let s = &mut self.scratch;
        s.mesh_vertices.clear();
        s.mesh_indices.clear();
        s.line_vertices.clear();
        s.points.clear();
        if style.draws_meshes() {
            for mesh in &scene.meshes {
                let base = s.mesh_vertices.len();
                let normals: &[Vec3] = match mesh.normals {
                    Some(n) => n,
                    None => {
                        s.normals.clear();
                        s.normals.resize(mesh.positions.len(), Vec3::ZERO);
                        compute_vertex_normals(mesh.positions, mesh.triangles, &mut s.normals)?;
                        &s.normals
                    }
                };
                s.mesh_vertices
                    .extend(mesh.positions.iter().enumerate().map(|(i, p)| MeshVertex {
                        position: p.to_array(),
                        normal: normals[i].to_array(),
                        color: mesh.colors.map_or(DEFAULT_SKIN, |c| c[i]),
                    }));
                let base = u32::try_from(base).map_err(|_| RenderError::TooLarge {
                    what: "mesh index",
                    needed: base as u64,
                    max: u32::MAX as u64,
                })?;
                s.mesh_indices
                    .extend(mesh.triangles.iter().flatten().map(|&i| base + i));
            }
        }
        for lines in scene.lines.iter().filter(|l| scene.overlays.shows(l.layer, style)) {
            let color = |k: usize| lines.colors.map_or(lines.color, |c| c[k]);
            let mut push = |k: usize, a: Vec3, b: Vec3| {
                for p in [a, b] {
                    s.line_vertices.push(LineVertex {
                        position: place(p),
                        color: color(k),
                    });
                }
            };
            match lines.geometry {
                LineGeometry::Segments(segs) => {
                    for (k, &[a, b]) in segs.iter().enumerate() {
                        push(k, a, b);
                    }
                }
                LineGeometry::Indexed { positions, pairs } => {
                    for (k, &[a, b]) in pairs.iter().enumerate() {
                        push(k, positions[a as usize], positions[b as usize]);
                    }
                }
            }
        }
        for pts in scene.points.iter().filter(|p| scene.overlays.shows(p.layer, style)) {
            s.points
                .extend(pts.positions.iter().enumerate().map(|(k, p)| PointInstance {
                    position: place(*p),
                    radius_px: pts.radius_px,
                    color: pts.colors.map_or(pts.color, |c| c[k]),
                    _pad: 0.0,
                }));
        }
        let count = |n: usize, what| {
            u32::try_from(n).map_err(|_| RenderError::TooLarge {
                what,
                needed: n as u64,
                max: u32::MAX as u64,
            })
        };
        Ok(DrawCounts {
            mesh_indices: count(s.mesh_indices.len(), "mesh index")?,
            line_vertices: count(s.line_vertices.len(), "line vertex")?,
            points: count(s.points.len(), "point")?,
        })
    }

    fn upload_and_draw(
        &mut self,
        scene: &Scene<'_>,
        camera: &Camera,
        style: Style,
        draws: DrawCounts,
        image: Option<&mut RgbaImage>,
    ) -> Result<(), RenderError> {
        let (device, queue) = (&self.device, &self.queue);
        let s = &self.scratch;
        self.mesh_vertices
            .upload(device, queue, bytemuck::cast_slice(&s.mesh_vertices))?;
        self.mesh_indices
            .upload(device, queue, bytemuck::cast_slice(&s.mesh_indices))?;
        self.line_vertices
            .upload(device, queue, bytemuck::cast_slice(&s.line_vertices))?;
        self.points.upload(device, queue, bytemuck::cast_slice(&s.points))?;
        let t = &self.targets;
        queue.write_buffer(
            &self.frame_buffer,
            0,
            bytemuck::bytes_of(&frame_uniforms(camera, t.size)),
        );

        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("tension-render frame"),
        });
        {
            let bg = scene.background_for(style);
            let (view, resolve_target) = match &t.msaa_view {
                Some(msaa) => (msaa, Some(&t.resolved_view)),
                None => (&t.resolved_view, None),
            };
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("tension-render frame"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view,
                    depth_slice: None,
                    resolve_target,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color {
                            r: bg[0] as f64,
                            g: bg[1] as f64,
                            b: bg[2] as f64,
                            a: 1.0,
                        }),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &t.depth_view,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Discard,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_bind_group(0, &self.bind_group, &[]);
            if draws.mesh_indices > 0 {
                pass.set_pipeline(&self.mesh_pipeline);
                pass.set_vertex_buffer(0, self.mesh_vertices.buffer().slice(..));
                pass.set_index_buffer(self.mesh_indices.buffer().slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..draws.mesh_indices, 0, 0..1);
            }
            if draws.line_vertices > 0 {
                pass.set_pipeline(&self.line_pipelines[scene.overlays.hide_occluded as usize]);
                pass.set_vertex_buffer(0, self.line_vertices.buffer().slice(..));
                pass.draw(0..draws.line_vertices, 0..1);
            }
            if draws.points > 0 {
                pass.set_pipeline(&self.point_pipelines[scene.overlays.hide_occluded as usize]);
                pass.set_vertex_buffer(0, self.points.buffer().slice(..));
                pass.draw(0..6, 0..draws.points);
            }
        }
        let Some(image) = image else {
            queue.submit([encoder.finish()]);
            return Ok(());
        };
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: &t.resolved,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &t.readback,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(t.padded_row_bytes),
                    rows_per_image: Some(t.size.y),
                },
            },
            wgpu::Extent3d {
                width: t.size.x,
                height: t.size.y,
                depth_or_array_layers: 1,
            },
        );
        queue.submit([encoder.finish()]);
        read_back(device, t, image)
    }
}

/// How many elements each draw call of a frame has.
#[derive(Clone, Copy)]
struct DrawCounts {
    mesh_indices: u32,
    line_vertices: u32,
    points: u32,
}

/// How a pipeline uses the depth buffer.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Depth {
    /// Surfaces: nearest wins, and they hide what is behind.
    TestAndWrite,
    /// Overlays that skin in front of them hides.
    TestOnly,
    /// Overlays on top of everything (x-ray).
    OnTop,
}

/// Builds the three pipelines, which differ only in shader, vertex layout, topology and depth use.
struct PipelineFactory<'a> {
    device: &'a wgpu::Device,
    layout: &'a wgpu::PipelineLayout,
    sample_count: u32,
}

impl PipelineFactory<'_> {
    fn create(
        &self,
        label: &str,
        wgsl: &str,
        buffer: wgpu::VertexBufferLayout<'_>,
        topology: wgpu::PrimitiveTopology,
        depth: Depth,
    ) -> wgpu::RenderPipeline {
        let module = self.device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some(label),
            source: wgpu::ShaderSource::Wgsl(wgsl.into()),
        });
        self.device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some(label),
            layout: Some(self.layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_main"),
                compilation_options: Default::default(),
                buffers: &[Some(buffer)],
            },
            primitive: wgpu::PrimitiveState {
                topology,
                strip_index_format: None,
                front_face: wgpu::FrontFace::Ccw,
                cull_mode: None,
                unclipped_depth: false,
                polygon_mode: wgpu::PolygonMode::Fill,
                conservative: false,
            },
            depth_stencil: Some(wgpu::DepthStencilState {
                format: DEPTH_FORMAT,
                depth_write_enabled: Some(depth == Depth::TestAndWrite),
                depth_compare: Some(match depth {
                    Depth::TestAndWrite => wgpu::CompareFunction::Less,
                    Depth::TestOnly => wgpu::CompareFunction::LessEqual,
                    Depth::OnTop => wgpu::CompareFunction::Always,
                }),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: wgpu::MultisampleState {
                count: self.sample_count,
                mask: !0,
                alpha_to_coverage_enabled: false,
            },
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs_main"),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format: COLOR_FORMAT,
                    blend: None,
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        })
    }
}

/// The per-frame uniforms: camera and a two-light rig fixed to the camera (key from the
/// viewer's upper left and in front, fill from the right), so every view is lit alike.
fn frame_uniforms(camera: &Camera, size: UVec2) -> Frame {
    let s = size.as_vec2();
    let (right, up, back) = (camera.right(), camera.image_up(), -camera.forward());
    let key = (-0.55 * right + 0.6 * up + 0.8 * back).normalize();
    let fill = (0.75 * right - 0.1 * up + 0.65 * back).normalize();
    let perspective = matches!(camera.projection, Projection::Perspective { .. });
    Frame {
        view_proj: camera.view_proj(s.x / s.y).to_cols_array_2d(),
        eye: camera.eye.extend(if perspective { 1.0 } else { 0.0 }).to_array(),
        forward: camera.forward().extend(0.0).to_array(),
        key_dir: key.extend(0.0).to_array(),
        fill_dir: fill.extend(0.0).to_array(),
        viewport: [s.x, s.y, 1.0 / s.x, 1.0 / s.y],
    }
}

fn create_targets(device: &wgpu::Device, config: RenderConfig, sample_count: u32) -> Result<Targets, RenderError> {
    let max = device.limits().max_texture_dimension_2d;
    let (w, h) = (config.width, config.height);
    if w == 0 || h == 0 || w > max || h > max {
        return Err(RenderError::InvalidSize {
            width: w,
            height: h,
            max,
        });
    }
    let extent = wgpu::Extent3d {
        width: w,
        height: h,
        depth_or_array_layers: 1,
    };
    let texture = |label, samples, format, usage| {
        device.create_texture(&wgpu::TextureDescriptor {
            label: Some(label),
            size: extent,
            mip_level_count: 1,
            sample_count: samples,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage,
            view_formats: &[],
        })
    };
    let attach = wgpu::TextureUsages::RENDER_ATTACHMENT;
    let resolved = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("tension-render image"),
        size: extent,
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: COLOR_FORMAT,
        usage: attach | wgpu::TextureUsages::COPY_SRC | wgpu::TextureUsages::TEXTURE_BINDING,
        view_formats: &[],
    });
    let msaa_view = (sample_count > 1)
        .then(|| texture("tension-render msaa", sample_count, COLOR_FORMAT, attach).create_view(&Default::default()));
    let depth = texture("tension-render depth", sample_count, DEPTH_FORMAT, attach);
    let align = wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    let padded_row_bytes = (w * 4).div_ceil(align) * align;
    let readback = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("tension-render readback"),
        size: padded_row_bytes as u64 * h as u64,
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    Ok(Targets {
        size: UVec2::new(w, h),
        msaa_view,
        resolved_view: resolved.create_view(&Default::default()),
        resolved,
        depth_view: depth.create_view(&Default::default()),
        readback,
        padded_row_bytes,
    })
}

/// Maps the readback buffer, waits for the GPU, and unpads the rows into `image`.
fn read_back(device: &wgpu::Device, t: &Targets, image: &mut RgbaImage) -> Result<(), RenderError> {
    let (tx, rx) = mpsc::channel();
    t.readback.map_async(wgpu::MapMode::Read, .., move |r| drop(tx.send(r)));
    device
        .poll(wgpu::PollType::wait_indefinitely())
        .map_err(|e| RenderError::Readback(e.to_string()))?;
    rx.recv()
        .map_err(|_| RenderError::Readback("the map callback never ran".into()))?
        .map_err(|e| RenderError::Readback(e.to_string()))?;
    let row = t.size.x as usize * 4;
    // Reuse the caller's pixels when the size matches; otherwise start from a fresh buffer.
    let mut pixels = std::mem::replace(image, RgbaImage::new(0, 0)).into_raw();
    pixels.clear();
    pixels.reserve_exact(row * t.size.y as usize);
    {
        let view = t
            .readback
            .get_mapped_range(..)
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        for r in view.chunks_exact(t.padded_row_bytes as usize) {
            pixels.extend_from_slice(&r[..row]);
        }
    }
    t.readback.unmap();
    *image = RgbaImage::from_raw(t.size.x, t.size.y, pixels)
        .ok_or_else(|| RenderError::Readback("the image has the wrong size".into()))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Editors and binaries move the renderer into worker threads.
    #[test]
    fn renderer_is_send_and_sync() {
        fn check<T: Send + Sync>() {}
        check::<Renderer>();
        check::<RenderError>();
    }
}
