//! The identity parameters of the generated head (Parke-style proportions, all in cm)
//! and a few named presets that share one topology.

use crate::error::HeadError;

/// Proportions of the generated head, in cm unless noted, in the project's frame
/// (+x the subject's left, +y up, +z forward). The eye line (the canthi) is at y = 0.
///
/// `Default` is an average adult after anatomy.md section 0 (intercanthal 3.2, biocular 9.6,
/// mouth width 5.4, n-sn 5.0, sn-stomion 2.45, sn-menton 7.3, bizygomatic 13.2,
/// bigonial 10.2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeadParams {
    /// Greatest head width, euryon to euryon (typ. 15).
    pub head_width: f32,
    /// Head length, glabella to the back of the skull (typ. 19.5).
    pub head_length: f32,
    /// Height of the top of the head (vertex) above the eye line (typ. 11.5).
    pub crown_height: f32,
    /// Face width at the cheekbones, bizygomatic (typ. 13.2).
    pub face_width: f32,
    /// Jaw width at the angles, bigonial (typ. 10.2).
    pub jaw_width: f32,
    /// Width of the chin pad (typ. 4.0).
    pub chin_width: f32,
    /// How far the chin pad stands forward of the jaw (typ. 0.5).
    pub chin_projection: f32,
    /// Neck radius at the cut (typ. 5.4).
    pub neck_radius: f32,
    /// Height of the brow peak above the eye line (typ. 2.1).
    pub brow_height: f32,
    /// Forward projection of the brow ridge (typ. 0.45).
    pub brow_ridge: f32,
    /// Distance between the inner eye corners, L39-L42 (typ. 3.2).
    pub intercanthal_width: f32,
    /// Distance between the outer eye corners, L36-L45 (typ. 9.6).
    pub biocular_width: f32,
    /// Eyeball radius (typ. 1.2).
    pub eye_radius: f32,
    /// Height of the open palpebral fissure, upper to lower lid margin (typ. 0.95).
    pub fissure_height: f32,
    /// Nasion to subnasale, n-sn (typ. 5.0).
    pub nose_length: f32,
    /// How far the nose tip stands forward of the face surface beneath it (typ. 2.0).
    pub nose_projection: f32,
    /// Width across the alae (typ. 3.4).
    pub nose_width: f32,
    /// Mouth width, corner to corner, L48-L54 (typ. 5.4).
    pub mouth_width: f32,
    /// Subnasale to stomion, sn-sto (typ. 2.45).
    pub upper_lip_height: f32,
    /// Height of the red upper lip (vermilion) in the midline (typ. 0.8).
    pub upper_vermilion: f32,
    /// Height of the red lower lip in the midline (typ. 0.95).
    pub lower_vermilion: f32,
    /// How far the lips stand forward (typ. 0.55).
    pub lip_fullness: f32,
    /// Gap between the lips at rest, in the midline (typ. 0.15; the mouth opening).
    pub mouth_gap: f32,
    /// Subnasale to menton, sn-me (typ. 7.3).
    pub lower_face_height: f32,
    /// Forward fullness of the cheeks over the cheekbones (typ. 0.5).
    pub cheek_fullness: f32,
    /// Base skin colour as displayed, sRGB in 0..1 (the head's vertex colours are its linear values).
    pub skin_color: [f32; 3],
}

impl Default for HeadParams {
    fn default() -> Self {
        HeadParams {
            head_width: 15.0,
            head_length: 19.5,
            crown_height: 11.5,
            face_width: 13.2,
            jaw_width: 10.2,
            chin_width: 4.0,
            chin_projection: 0.5,
            neck_radius: 5.4,
            brow_height: 2.1,
            brow_ridge: 0.45,
            intercanthal_width: 3.2,
            biocular_width: 9.6,
            eye_radius: 1.2,
            fissure_height: 0.95,
            nose_length: 5.0,
            nose_projection: 2.0,
            nose_width: 3.4,
            mouth_width: 5.4,
            upper_lip_height: 2.45,
            upper_vermilion: 0.8,
            lower_vermilion: 0.95,
            lip_fullness: 0.55,
            mouth_gap: 0.15,
            lower_face_height: 7.3,
            cheek_fullness: 0.5,
            skin_color: [0.80, 0.62, 0.52],
        }
    }
}

impl HeadParams {
    /// A few named identities: different faces with the same topology at a given resolution.
    /// The first is `("average", HeadParams::default())`.
    pub fn presets() -> Vec<(&'static str, HeadParams)> {
        let average = HeadParams::default();
        vec![
            ("average", average),
            (
                "long",
                HeadParams {
                    head_width: 14.2,
                    head_length: 20.0,
                    crown_height: 12.0,
                    face_width: 12.4,
                    jaw_width: 9.6,
                    chin_width: 3.6,
                    chin_projection: 0.7,
                    intercanthal_width: 3.1,
                    biocular_width: 9.3,
                    nose_length: 5.5,
                    nose_projection: 2.3,
                    nose_width: 3.2,
                    mouth_width: 5.1,
                    upper_lip_height: 2.6,
                    upper_vermilion: 0.65,
                    lower_vermilion: 0.8,
                    lip_fullness: 0.45,
                    lower_face_height: 7.9,
                    cheek_fullness: 0.35,
                    skin_color: [0.86, 0.70, 0.60],
                    ..average
                },
            ),
            (
                "broad",
                HeadParams {
                    head_width: 15.8,
                    head_length: 19.0,
                    crown_height: 11.0,
                    face_width: 14.0,
                    jaw_width: 11.2,
                    chin_width: 4.6,
                    chin_projection: 0.4,
                    neck_radius: 6.0,
                    brow_ridge: 0.6,
                    intercanthal_width: 3.4,
                    biocular_width: 9.9,
                    fissure_height: 0.85,
                    nose_length: 4.8,
                    nose_projection: 1.8,
                    nose_width: 4.0,
                    mouth_width: 5.7,
                    upper_vermilion: 0.95,
                    lower_vermilion: 1.1,
                    lip_fullness: 0.7,
                    lower_face_height: 7.1,
                    cheek_fullness: 0.65,
                    skin_color: [0.55, 0.38, 0.28],
                    ..average
                },
            ),
            (
                "delicate",
                HeadParams {
                    head_width: 14.4,
                    head_length: 18.6,
                    crown_height: 11.2,
                    face_width: 12.6,
                    jaw_width: 9.4,
                    chin_width: 3.5,
                    chin_projection: 0.45,
                    neck_radius: 5.0,
                    brow_height: 2.3,
                    brow_ridge: 0.3,
                    intercanthal_width: 3.1,
                    biocular_width: 9.4,
                    fissure_height: 1.05,
                    nose_length: 4.7,
                    nose_projection: 1.8,
                    nose_width: 3.1,
                    mouth_width: 5.0,
                    upper_lip_height: 2.3,
                    lower_face_height: 6.9,
                    cheek_fullness: 0.55,
                    skin_color: [0.88, 0.72, 0.64],
                    ..average
                },
            ),
        ]
    }

    /// The preset called `name`, if there is one.
    pub fn preset(name: &str) -> Option<HeadParams> {
        Self::presets().into_iter().find(|(n, _)| *n == name).map(|(_, p)| p)
    }

    /// Checks that every value is finite and in range, and that the features fit together.
    pub fn validate(&self) -> Result<(), HeadError> {
        let ranges: [(&'static str, f32, f32, f32); 25] = [
            ("head_width", self.head_width, 10.0, 22.0),
            ("head_length", self.head_length, 14.0, 26.0),
            ("crown_height", self.crown_height, 8.0, 16.0),
            ("face_width", self.face_width, 9.0, 18.0),
            ("jaw_width", self.jaw_width, 6.0, 15.0),
            ("chin_width", self.chin_width, 2.0, 7.0),
            ("chin_projection", self.chin_projection, 0.0, 1.5),
            ("neck_radius", self.neck_radius, 3.5, 8.0),
            ("brow_height", self.brow_height, 1.2, 3.5),
            ("brow_ridge", self.brow_ridge, 0.0, 1.2),
            ("intercanthal_width", self.intercanthal_width, 2.0, 5.0),
            ("biocular_width", self.biocular_width, 7.0, 12.0),
            ("eye_radius", self.eye_radius, 0.9, 1.5),
            ("fissure_height", self.fissure_height, 0.3, 1.5),
            ("nose_length", self.nose_length, 3.5, 7.0),
            ("nose_projection", self.nose_projection, 1.0, 3.5),
            ("nose_width", self.nose_width, 2.2, 5.5),
            ("mouth_width", self.mouth_width, 3.5, 8.0),
            ("upper_lip_height", self.upper_lip_height, 1.5, 3.5),
            ("upper_vermilion", self.upper_vermilion, 0.3, 1.4),
            ("lower_vermilion", self.lower_vermilion, 0.3, 1.6),
            ("lip_fullness", self.lip_fullness, 0.1, 1.2),
            ("mouth_gap", self.mouth_gap, 0.02, 0.8),
            ("lower_face_height", self.lower_face_height, 5.0, 10.0),
            ("cheek_fullness", self.cheek_fullness, 0.0, 1.2),
        ];
        for (name, value, min, max) in ranges {
            if !value.is_finite() || value < min || value > max {
                return Err(HeadError::InvalidParam {
                    name,
                    value,
                    allowed: range_text(name),
                });
            }
        }
        for &c in &self.skin_color {
            if !c.is_finite() || !(0.0..=1.0).contains(&c) {
                return Err(HeadError::InvalidParam {
                    name: "skin_color",
                    value: c,
                    allowed: "each channel finite, in 0..=1",
                });
            }
        }
        let eye_width = (self.biocular_width - self.intercanthal_width) * 0.5;
        if eye_width < 2.0 * self.eye_radius * 0.9 || eye_width > 2.0 * self.eye_radius * 1.7 {
            return Err(HeadError::Inconsistent(format!(
                "eye width {eye_width:.2} (from biocular and intercanthal widths) does not fit \
                 an eyeball of radius {:.2}",
                self.eye_radius
            )));
        }
        if self.biocular_width > self.face_width - 2.0 {
            return Err(HeadError::Inconsistent(
                "biocular width must be at least 2 cm less than the face width".into(),
            ));
        }
        if self.face_width > self.head_width + 1.0 || self.jaw_width > self.face_width {
            return Err(HeadError::Inconsistent(
                "need face width <= head width + 1 and jaw width <= face width".into(),
            ));
        }
        if self.mouth_width > self.jaw_width - 2.0 || self.nose_width > self.mouth_width {
            return Err(HeadError::Inconsistent(
                "need nose width <= mouth width <= jaw width - 2".into(),
            ));
        }
        if self.upper_vermilion > self.upper_lip_height * 0.5
            || self.lower_vermilion + 1.5 > self.lower_face_height - self.upper_lip_height
        {
            return Err(HeadError::Inconsistent(
                "the lips do not fit between the nose and the chin".into(),
            ));
        }
        if self.intercanthal_width < self.nose_width * 0.5 {
            return Err(HeadError::Inconsistent(
                "intercanthal width must be at least half the nose width".into(),
            ));
        }
        Ok(())
    }
}

/// The allowed range of a parameter, in words (kept beside the numbers in `validate`).
fn range_text(name: &str) -> &'static str {
    match name {
        "head_width" => "finite, 10..=22 cm",
        "head_length" => "finite, 14..=26 cm",
        "crown_height" => "finite, 8..=16 cm",
        "face_width" => "finite, 9..=18 cm",
        "jaw_width" => "finite, 6..=15 cm",
        "chin_width" => "finite, 2..=7 cm",
        "chin_projection" => "finite, 0..=1.5 cm",
        "neck_radius" => "finite, 3.5..=8 cm",
        "brow_height" => "finite, 1.2..=3.5 cm",
        "brow_ridge" => "finite, 0..=1.2 cm",
        "intercanthal_width" => "finite, 2..=5 cm",
        "biocular_width" => "finite, 7..=12 cm",
        "eye_radius" => "finite, 0.9..=1.5 cm",
        "fissure_height" => "finite, 0.3..=1.5 cm",
        "nose_length" => "finite, 3.5..=7 cm",
        "nose_projection" => "finite, 1..=3.5 cm",
        "nose_width" => "finite, 2.2..=5.5 cm",
        "mouth_width" => "finite, 3.5..=8 cm",
        "upper_lip_height" => "finite, 1.5..=3.5 cm",
        "upper_vermilion" => "finite, 0.3..=1.4 cm",
        "lower_vermilion" => "finite, 0.3..=1.6 cm",
        "lip_fullness" => "finite, 0.1..=1.2 cm",
        "mouth_gap" => "finite, 0.02..=0.8 cm",
        "lower_face_height" => "finite, 5..=10 cm",
        "cheek_fullness" => "finite, 0..=1.2 cm",
        _ => "finite and in range",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_and_presets_are_valid_and_distinct() {
        let presets = HeadParams::presets();
        assert!(presets.len() >= 3);
        for (name, p) in &presets {
            p.validate().unwrap_or_else(|e| panic!("{name}: {e}"));
        }
        for i in 0..presets.len() {
            for j in i + 1..presets.len() {
                assert_ne!(presets[i].1, presets[j].1);
            }
        }
    }

    #[test]
    fn nan_and_negative_sizes_are_rejected_by_name() {
        let p = HeadParams {
            mouth_width: f32::NAN,
            ..HeadParams::default()
        };
        assert!(matches!(
            p.validate(),
            Err(HeadError::InvalidParam {
                name: "mouth_width",
                ..
            })
        ));
        let p = HeadParams {
            eye_radius: -1.0,
            ..HeadParams::default()
        };
        assert!(matches!(
            p.validate(),
            Err(HeadError::InvalidParam { name: "eye_radius", .. })
        ));
    }
}
