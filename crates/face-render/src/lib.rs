//! A [`face::Face`] to pixels, shared by the `animate` binary, the vision crate (analysis by
//! synthesis) and the editor: camera presets framed on the face, the shaded, arc-lines and muscles
//! styles, landmark pixels, and labelled contact sheets. No CLI here: no argument parsing, no
//! progress bars.
//!
//! ```no_run
//! use face_render::{FaceAssets, FaceRenderer, FaceStyle, View};
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let head = face::generate_head(&face::HeadParams::default(), 2_000)?;
//! let layout = face::MuscleLayout::default_layout()?;
//! let config = face::RigConfig::default();
//! let face = face::Face::new(face::RigInput::generated(&head), &layout, &config, face::Face::default_solver_config())?;
//! let size = tension_render::RenderConfig { width: 256, height: 256, msaa: true };
//! let mut renderer = FaceRenderer::new(&face, FaceAssets::from_generated(&head), size)?;
//! let frame = renderer.render(&face, View::Front, FaceStyle::Shaded)?;
//! assert_eq!(frame.landmarks_px.len(), 68);
//! # Ok(())
//! # }
//! ```

mod face_renderer;
mod font;
mod sheet;

pub use face_renderer::{
    FaceAssets, FacePose, FaceRenderer, FaceStyle, RenderedFrame, UnknownName, View, face_framing, muscle_color,
};
pub use font::{GLYPH_HEIGHT, GLYPH_WIDTH, draw_text, text_height, text_width};
pub use sheet::{SheetLayout, contact_sheet, thumbnail};
