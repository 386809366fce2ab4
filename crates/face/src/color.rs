//! Colour spaces: every colour this crate hands out (the generated head's vertex colours, the
//! eyeballs', glTF's `COLOR_0`) is linear RGB; colours are designed as display (sRGB) values and
//! converted here.

/// The linear RGB of an sRGB-encoded colour in 0..=1 (IEC 61966-2-1's transfer function).
pub fn srgb_to_linear(srgb: [f32; 3]) -> [f32; 3] {
    srgb.map(|c| {
        let c = c.clamp(0.0, 1.0);
        if c <= 0.040_45 {
            c / 12.92
        } else {
            ((c + 0.055) / 1.055).powf(2.4)
        }
    })
}

/// The sRGB encoding of a linear RGB colour in 0..=1 (the inverse of [`srgb_to_linear`]).
pub fn linear_to_srgb(linear: [f32; 3]) -> [f32; 3] {
    linear.map(|c| {
        let c = c.clamp(0.0, 1.0);
        if c <= 0.003_130_8 {
            12.92 * c
        } else {
            1.055 * c.powf(1.0 / 2.4) - 0.055
        }
    })
}
