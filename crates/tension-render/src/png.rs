//! Saving frames as PNG atomically: written to a temporary file beside the target, then renamed,
//! so a crash mid-save never leaves a half-written image under the real name.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

use image::{ImageEncoder, RgbaImage};

use crate::error::RenderError;

/// Writes `image` to `path` as an RGBA PNG, atomically (temporary file, then rename).
pub fn save_png_atomic(image: &RgbaImage, path: impl AsRef<Path>) -> Result<(), RenderError> {
    let path = path.as_ref();
    let io = |source| RenderError::Io {
        path: path.to_path_buf(),
        source,
    };
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned());
    let name = name.ok_or_else(|| io(std::io::Error::other("the path names no file")))?;
    let tmp = path.with_file_name(format!(".{name}.tmp{}", std::process::id()));
    let result = (|| {
        let mut out = BufWriter::new(File::create(&tmp).map_err(io)?);
        image::codecs::png::PngEncoder::new(&mut out)
            .write_image(
                image.as_raw(),
                image.width(),
                image.height(),
                image::ExtendedColorType::Rgba8,
            )
            .map_err(|source| RenderError::Encode {
                path: path.to_path_buf(),
                source,
            })?;
        out.flush().map_err(io)?;
        out.get_ref().sync_all().map_err(io)?;
        drop(out);
        std::fs::rename(&tmp, path).map_err(io)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}
