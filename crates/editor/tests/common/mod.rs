//! What the editor's window tests share.

/// Of the pixels sampled (every 4th) in the part of `img` between the fractions `xs` of its
/// width and `ys` of its height, how many are lit skin (warm: red well above blue, and bright),
/// and how many were sampled. A blank, an error frame or the grey background has none.
pub(crate) fn skin_in(img: &image::RgbaImage, xs: (f32, f32), ys: (f32, f32)) -> (usize, usize) {
    let (w, h) = (img.width() as f32, img.height() as f32);
    let (mut skin, mut total) = (0usize, 0usize);
    for y in ((ys.0 * h) as u32..(ys.1 * h) as u32).step_by(4) {
        for x in ((xs.0 * w) as u32..(xs.1 * w) as u32).step_by(4) {
            let p = img.get_pixel(x, y).0;
            total += 1;
            if p[0] as i32 > p[2] as i32 + 25 && p[0] > 120 {
                skin += 1;
            }
        }
    }
    (skin, total)
}

/// [`skin_in`] the middle of a picture of the window, where the viewport sits between the panels.
pub(crate) fn skin_in_middle(img: &image::RgbaImage) -> (usize, usize) {
    skin_in(img, (0.4, 0.6), (1.0 / 3.0, 2.0 / 3.0))
}
