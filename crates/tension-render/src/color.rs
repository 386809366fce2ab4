//! Colour spaces: mesh colours are linear RGB (glTF's `COLOR_0`), lit in linear light and
//! encoded to sRGB by the mesh shader for the image; these are the CPU twins of that encoding.

/// sRGB encoding of one linear channel in 0..=1 (IEC 61966-2-1), as the mesh shader applies it.
pub fn linear_to_srgb(c: f32) -> f32 {
    let c = c.clamp(0.0, 1.0);
    if c <= 0.003_130_8 {
        12.92 * c
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

/// The linear value of one sRGB-encoded channel in 0..=1 (the inverse of [`linear_to_srgb`]).
pub fn srgb_to_linear(c: f32) -> f32 {
    let c = c.clamp(0.0, 1.0);
    if c <= 0.040_45 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn encoding_matches_the_standards_reference_values_and_inverts() {
        // Mid grey: linear 0.5 is sRGB 0.7354; linear 0.2140 is sRGB 0.5 (IEC 61966-2-1).
        assert!((linear_to_srgb(0.5) - 0.735_4).abs() < 1e-4);
        assert!((srgb_to_linear(0.5) - 0.214_0).abs() < 1e-4);
        for k in 0..=100 {
            let c = k as f32 / 100.0;
            assert!((srgb_to_linear(linear_to_srgb(c)) - c).abs() < 1e-5, "{c}");
        }
    }
}
