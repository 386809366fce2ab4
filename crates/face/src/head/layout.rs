//! Where the features of the generated head sit (heights of brow, nasion, subnasale, stomion,
//! menton; eye and mouth corners), derived from [`HeadParams`]. The eye line is y = 0.

use super::params::HeadParams;

/// Feature heights and widths in cm, all derived from the parameters.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Layout {
    /// Depth of the glabella: the face's forward reference plane.
    pub glabella_z: f32,
    /// Brow peak height.
    pub brow_y: f32,
    /// Nasion height (top of the nose bridge).
    pub nasion_y: f32,
    /// Nose tip height (pronasale).
    pub tip_y: f32,
    /// Subnasale height.
    pub subnasale_y: f32,
    /// Stomion height: the mouth line.
    pub stomion_y: f32,
    /// Menton height: the bottom of the chin.
    pub menton_y: f32,
    /// Inner eye corner |x|.
    pub eye_inner_x: f32,
    /// Outer eye corner |x|.
    pub eye_outer_x: f32,
    /// Eyeball centre |x| and y.
    pub eye_centre_x: f32,
    /// Eyeball centre height (slightly above the canthi: the upper lid opens more).
    pub eye_centre_y: f32,
    /// Half the mouth width.
    pub mouth_half: f32,
    /// Bottom of the band of horizontal grid rows (below the lower lip).
    pub band_low: f32,
    /// Top of the band of horizontal grid rows (above the brows).
    pub band_high: f32,
    /// Height of the neck cut.
    pub neck_cut_y: f32,
}

impl Layout {
    pub(crate) fn new(p: &HeadParams) -> Self {
        let nasion_y = 0.6;
        let subnasale_y = nasion_y - p.nose_length;
        let stomion_y = subnasale_y - p.upper_lip_height;
        let menton_y = subnasale_y - p.lower_face_height;
        Layout {
            glabella_z: 9.4,
            brow_y: p.brow_height,
            nasion_y,
            tip_y: subnasale_y + 0.45 * p.nose_projection,
            subnasale_y,
            stomion_y,
            menton_y,
            eye_inner_x: p.intercanthal_width * 0.5,
            eye_outer_x: p.biocular_width * 0.5,
            eye_centre_x: 0.25 * (p.intercanthal_width + p.biocular_width),
            eye_centre_y: 0.1 * p.fissure_height,
            mouth_half: p.mouth_width * 0.5,
            band_low: stomion_y - p.lower_vermilion - 1.2,
            band_high: p.brow_height + 1.2,
            neck_cut_y: menton_y - 6.0,
        }
    }
}
