//! Placing the 68 landmarks on an imported head by clicking: the mesh drawn from the front (no rig
//! yet: the rig needs the landmarks), the next landmark's name and place in the iBUG-68 order shown,
//! each click taking the mesh vertex nearest the point hit, undo of the last one, and the finished
//! set written as the landmarks JSON (`{"landmarks68": [...]}`) that `animate --landmarks` reads.

use std::path::{Path, PathBuf};

use egui::Sense;
use face::Mesh;
use glam::{UVec2, Vec3};
use tension_render::{Bounds, Camera, Layer, MeshInput, PointInput, RenderConfig, RenderError, Renderer, Scene, Style};

/// What landmark `k` of the iBUG 68 is, and where to click it (the subject's right is the image's
/// left in the front view).
pub fn landmark_hint(k: usize) -> String {
    let (group, first, count, how) = match k {
        0..=16 => (
            "jaw line",
            0,
            17,
            "from the subject's right ear (image left) along the jaw to the left ear; 8 is the chin",
        ),
        17..=21 => ("right brow", 17, 5, "outer end to inner end"),
        22..=26 => ("left brow", 22, 5, "inner end to outer end"),
        27..=30 => ("nose bridge", 27, 4, "from between the eyes down to the tip"),
        31..=35 => (
            "nostrils",
            31,
            5,
            "from the right wing under the nose to the left wing; 33 under the tip",
        ),
        36..=41 => (
            "right eye",
            36,
            6,
            "outer corner, upper lid (two), inner corner, lower lid (two)",
        ),
        42..=47 => (
            "left eye",
            42,
            6,
            "inner corner, upper lid (two), outer corner, lower lid (two)",
        ),
        48..=59 => (
            "outer lips",
            48,
            12,
            "right mouth corner, the upper lip's edge to the left corner (54), back along the lower lip",
        ),
        60..=67 => (
            "inner lips",
            60,
            8,
            "right inner corner, along the upper lip's inner edge to the left (64), back along the lower",
        ),
        _ => return "all 68 placed".into(),
    };
    format!("landmark {k}: {group}, {} of {count} ({how})", k - first + 1)
}

/// How far from a click (pixels) a vertex may be drawn and still be the one it places.
pub const PICK_RADIUS_PX: f32 = 12.0;
/// How much of the mesh may lie in front of a vertex, along its ray, with the vertex still seen (cm).
const VISIBLE_SLACK_CM: f32 = 0.05;

/// The landmark-placing view and its state.
pub struct LandmarkPlacer {
    /// The head's mesh.
    pub mesh: Mesh,
    /// Where the mesh came from.
    pub mesh_path: PathBuf,
    /// The vertex ids placed so far, in order.
    pub placed: Vec<u32>,
    renderer: Renderer,
    blit: Option<crate::viewport::Blit>,
    drawn: Option<(UVec2, usize)>,
    bounds: Bounds,
}

impl LandmarkPlacer {
    /// A placer for `mesh` drawing on egui's `device`.
    pub fn new(
        mesh: Mesh,
        mesh_path: PathBuf,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
    ) -> Result<LandmarkPlacer, RenderError> {
        let config = RenderConfig {
            width: 640,
            height: 640,
            msaa: false,
        };
        let renderer = Renderer::with_device(device.clone(), queue.clone(), config)?;
        let bounds = Bounds::from_points(mesh.positions.iter().copied()).unwrap_or(Bounds::new(Vec3::ZERO, 10.0));
        Ok(LandmarkPlacer {
            mesh,
            mesh_path,
            placed: Vec::new(),
            renderer,
            blit: None,
            drawn: None,
            bounds,
        })
    }

    /// Whether all 68 are placed.
    pub fn is_complete(&self) -> bool {
        self.placed.len() >= 68
    }

    /// The size of the image drawn last, pixels.
    pub fn image_size(&self) -> UVec2 {
        self.renderer.size()
    }

    /// The camera: the whole mesh from the front.
    pub fn camera(&self) -> Camera {
        Camera::front(self.bounds)
    }

    /// Places the next landmark on the visible mesh vertex drawn nearest `pixel` (within
    /// [`PICK_RADIUS_PX`]; a vertex is visible when nothing of the mesh lies in front of it along
    /// its own camera ray), or else on the vertex nearest where the ray through `pixel` first meets
    /// the mesh. `None` when nothing is near or all 68 are placed.
    pub fn place(&mut self, pixel: glam::Vec2) -> Option<u32> {
        if self.is_complete() {
            return None;
        }
        let camera = self.camera();
        let size = self.renderer.size();
        let input = MeshInput::new(&self.mesh.positions, &self.mesh.triangles);
        let mut near: Vec<(f32, u32, glam::Vec2)> = self
            .mesh
            .positions
            .iter()
            .enumerate()
            .filter_map(|(v, &p)| {
                let q = camera.project(p, size)?;
                let d = q.distance(pixel);
                (d <= PICK_RADIUS_PX).then_some((d, v as u32, q))
            })
            .collect();
        near.sort_by(|a, b| a.0.total_cmp(&b.0));
        let visible = near.into_iter().find(|&(_, v, q)| {
            let ray = camera.ray(q, size);
            let own = (self.mesh.positions[v as usize] - ray.origin).dot(ray.dir);
            tension_render::pick_triangle(&input, &ray).is_none_or(|h| h.distance >= own - VISIBLE_SLACK_CM)
        });
        let v = match visible {
            Some((_, v, _)) => v,
            None => {
                let hit = tension_render::pick_triangle(&input, &camera.ray(pixel, size))?;
                let tri = self.mesh.triangles.get(hit.triangle)?;
                let b = hit.barycentric.to_array();
                tri[(0..3).max_by(|&i, &j| b[i].total_cmp(&b[j]))?]
            }
        };
        self.placed.push(v);
        self.drawn = None;
        Some(v)
    }

    /// Takes back the last landmark placed.
    pub fn undo(&mut self) {
        self.placed.pop();
        self.drawn = None;
    }

    /// Writes the 68 as `{"landmarks68": [...]}` at `path` (atomically, as `animate` writes its
    /// outputs).
    pub fn save(&self, path: &Path) -> Result<(), String> {
        if !self.is_complete() {
            return Err(format!("{} of 68 landmarks placed", self.placed.len()));
        }
        let text = format!("{{\"landmarks68\": {:?}}}\n", &self.placed[..68]);
        animate::pipeline::write_atomic(path, text.as_bytes()).map_err(|e| e.to_string())
    }

    /// Shows the mesh with the landmarks placed so far in the space left in `ui`; a click places
    /// the next one. Returns the response of the image.
    pub fn show(
        &mut self,
        ui: &mut egui::Ui,
        render_state: &egui_wgpu::RenderState,
    ) -> Result<egui::Response, RenderError> {
        let (_, ppp, size) = crate::viewport::image_size(ui);
        if self.drawn != Some((size, self.placed.len())) {
            if self.renderer.size() != size {
                self.renderer.resize(size.x, size.y)?;
            }
            let marks: Vec<Vec3> = self.placed.iter().map(|&v| self.mesh.positions[v as usize]).collect();
            let mut scene = Scene::new().with_mesh(MeshInput::new(&self.mesh.positions, &self.mesh.triangles));
            if !marks.is_empty() {
                scene = scene.with_points(PointInput {
                    radius_px: 3.0,
                    color: [0.2, 0.9, 0.3],
                    ..PointInput::new(&marks, Layer::Landmarks)
                });
                scene.overlays.landmarks = true;
            }
            self.renderer.render_to_texture(&scene, &self.camera(), Style::Shaded)?;
            self.drawn = Some((size, self.placed.len()));
        }
        let response = crate::viewport::show_image(
            ui,
            render_state,
            &mut self.blit,
            self.renderer.texture_view(),
            size,
            ppp,
            Sense::click(),
        );
        response.widget_info(|| egui::WidgetInfo::labeled(egui::accesskit::Role::Image, true, "Landmark view"));
        if response.clicked()
            && let Some(p) = response.interact_pointer_pos()
        {
            let pixel = (p - response.rect.min) * ppp;
            self.place(glam::Vec2::new(pixel.x, pixel.y));
        }
        Ok(response)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_landmark_has_a_hint_in_the_ibug_order() {
        assert!(landmark_hint(0).contains("jaw line, 1 of 17"));
        assert!(landmark_hint(8).contains("9 of 17"));
        assert!(landmark_hint(30).contains("nose bridge, 4 of 4"));
        assert!(landmark_hint(36).contains("right eye, 1 of 6"));
        assert!(landmark_hint(54).contains("outer lips, 7 of 12"));
        assert!(landmark_hint(67).contains("inner lips, 8 of 8"));
        assert_eq!(landmark_hint(68), "all 68 placed");
    }
}
