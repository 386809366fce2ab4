//! Contact sheets: frames scaled into a grid of cells, each with its label drawn underneath in
//! the built-in bitmap font ([`crate::font`]).

use image::{Rgba, RgbaImage, imageops};

use crate::font::{draw_text, text_height, text_width};

/// Layout of a contact sheet.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SheetLayout {
    /// Cells per row.
    pub columns: u32,
    /// Width of one cell's image, pixels (the height follows the frames' aspect).
    pub cell_width: u32,
    /// Font scale of the labels (1 = 5x7 pixel glyphs).
    pub label_scale: u32,
}

impl SheetLayout {
    /// A layout for `count` frames: up to 4 (or 8 for many frames) columns of `cell_width` px.
    pub fn for_count(count: usize, cell_width: u32) -> Self {
        let columns = if count > 16 { 8 } else { count.clamp(1, 4) as u32 };
        SheetLayout {
            columns,
            cell_width,
            label_scale: if cell_width >= 200 { 2 } else { 1 },
        }
    }
}

const GAP: u32 = 6;
const BACKGROUND: Rgba<u8> = Rgba([24, 24, 28, 255]);
const INK: Rgba<u8> = Rgba([235, 235, 235, 255]);

/// Scales `image` to `width` pixels wide keeping its aspect (a cell of a sheet).
pub fn thumbnail(image: &RgbaImage, width: u32) -> RgbaImage {
    let width = width.max(1);
    if image.width() == width {
        return image.clone();
    }
    let height = ((image.height() as u64 * width as u64) / image.width().max(1) as u64).max(1) as u32;
    imageops::resize(image, width, height, imageops::FilterType::Triangle)
}

/// Builds a sheet of `frames` (each `(image, label)`), scaling every image to the cell width.
/// Labels longer than a cell are cut at the cell's edge.
pub fn contact_sheet(frames: &[(RgbaImage, String)], layout: SheetLayout) -> RgbaImage {
    let cw = layout.cell_width.max(1);
    let ch = frames
        .first()
        .map(|(img, _)| ((img.height() as u64 * cw as u64) / img.width().max(1) as u64).max(1) as u32)
        .unwrap_or(cw);
    let label_h = text_height(layout.label_scale) + 2 * GAP;
    let cols = layout.columns.max(1).min(frames.len().max(1) as u32);
    let rows = (frames.len() as u32).div_ceil(cols).max(1);
    let width = GAP + cols * (cw + GAP);
    let height = GAP + rows * (ch + label_h);
    let mut sheet = RgbaImage::from_pixel(width, height, BACKGROUND);
    for (k, (img, label)) in frames.iter().enumerate() {
        let (col, row) = (k as u32 % cols, k as u32 / cols);
        let x = GAP + col * (cw + GAP);
        let y = GAP + row * (ch + label_h);
        let cell = if img.width() == cw && img.height() == ch {
            img.clone()
        } else {
            imageops::resize(img, cw, ch, imageops::FilterType::Triangle)
        };
        imageops::replace(&mut sheet, &cell, x as i64, y as i64);
        let tw = text_width(label, layout.label_scale).min(cw);
        let tx = x + (cw - tw) / 2;
        let mut strip = RgbaImage::from_pixel(cw, label_h - GAP, BACKGROUND);
        draw_text(
            &mut strip,
            (tx - x) as i64,
            GAP as i64 / 2,
            label,
            layout.label_scale,
            INK,
        );
        imageops::replace(&mut sheet, &strip, x as i64, (y + ch + GAP / 2) as i64);
    }
    sheet
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sheet_has_a_cell_and_a_label_per_frame() {
        let frames: Vec<(RgbaImage, String)> = (0..5)
            .map(|i| {
                (
                    RgbaImage::from_pixel(64, 64, Rgba([200, 10 * i, 0, 255])),
                    format!("F{i}"),
                )
            })
            .collect();
        let sheet = contact_sheet(&frames, SheetLayout::for_count(5, 32));
        let layout = SheetLayout::for_count(5, 32);
        assert_eq!(layout.columns, 4);
        assert_eq!(sheet.width(), GAP + 4 * (32 + GAP));
        // Two rows of cells; the first cell's centre is the first frame's colour.
        assert_eq!(sheet.get_pixel(GAP + 16, GAP + 16).0[0], 200);
        // Some label ink below the first cell.
        let ink = (GAP..GAP + 32)
            .flat_map(|x| (GAP + 32..GAP + 32 + 20).map(move |y| (x, y)))
            .filter(|&(x, y)| sheet.get_pixel(x, y) == &INK)
            .count();
        assert!(ink > 5);
    }
}
