//! What the editor's window tests share.

/// Of the pixels sampled (every 4th) in the middle of a picture of the window, where the viewport
/// sits between the side panels, how many are lit skin (warm: red well above blue, and bright),
/// and how many were sampled. A blank, an error frame or the grey background has none.
pub(crate) fn skin_in_middle(img: &image::RgbaImage) -> (usize, usize) {
    let (w, h) = (img.width(), img.height());
    let (mut skin, mut total) = (0usize, 0usize);
    for y in (h / 3..2 * h / 3).step_by(4) {
        for x in (2 * w / 5..3 * w / 5).step_by(4) {
            let p = img.get_pixel(x, y).0;
            total += 1;
            if p[0] as i32 > p[2] as i32 + 25 && p[0] > 120 {
                skin += 1;
            }
        }
    }
    (skin, total)
}
