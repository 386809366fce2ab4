//! The sculpted features of the generated head as smooth displacement fields over the
//! front view (x, y): brow ridge, eye sockets with lids over the eyeballs, nose, cheekbones,
//! philtrum, lips, chin. Each field also reports masks that drive colour and region tags.

use glam::Vec3;

use super::layout::Layout;
use super::params::HeadParams;

/// `exp(-u^2)`: the bump every feature is made of.
fn bump(u: f32) -> f32 {
    (-u * u).exp()
}

/// Hermite smoothstep from `e0` to `e1` (either order).
pub(crate) fn smoothstep(e0: f32, e1: f32, x: f32) -> f32 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// What the sculpt says about one point of the front view.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Sample {
    /// Forward displacement from the base surface (cm), before the front mask.
    pub dz_features: f32,
    /// Weight of the lid surface (1 over the eyelids, 0 outside the orbit).
    pub lid_weight: f32,
    /// The lid surface depth, where `lid_weight > 0`.
    pub lid_z: f32,
    /// Which eye the point is nearest: 0 right (x < 0), 1 left.
    pub eye: usize,
    /// Red upper lip (vermilion), 0..1.
    pub upper_vermilion: f32,
    /// Red lower lip, 0..1.
    pub lower_vermilion: f32,
    /// Brow hair, 0..1.
    pub brow: f32,
    /// Nose, 0..1 (its share of the displacement).
    pub nose: f32,
    /// Nostril opening hint, 0..1.
    pub nostril: f32,
}

/// The feature fields of one head.
#[derive(Debug, Clone)]
pub(crate) struct Sculpt {
    p: HeadParams,
    l: Layout,
    /// Eyeball centres, [right, left].
    pub eye_centres: [Vec3; 2],
    /// Radii of the ellipsoid the lids lie on, around each eyeball centre.
    lid_radii: Vec3,
    /// Depth of the ear centre.
    ear_z: f32,
}

impl Sculpt {
    /// The fields for one head; the eyeballs are placed later by [`Sculpt::set_eye_depth`].
    pub(crate) fn new(p: &HeadParams, l: &Layout) -> Self {
        Sculpt {
            p: *p,
            l: *l,
            eye_centres: [Vec3::ZERO; 2],
            lid_radii: Vec3::new(0.62 * (l.eye_outer_x - l.eye_inner_x), 1.6, p.eye_radius + 0.12),
            ear_z: l.glabella_z - 0.5 * p.head_length + 0.8,
        }
    }

    /// Places the eyeballs behind the face surface at depth `surface_z` (cm) in front of them.
    pub(crate) fn set_eye_depth(&mut self, surface_z: f32) {
        let z = surface_z - self.p.eye_radius - 0.15;
        self.eye_centres = [
            Vec3::new(-self.l.eye_centre_x, self.l.eye_centre_y, z),
            Vec3::new(self.l.eye_centre_x, self.l.eye_centre_y, z),
        ];
    }

    /// Upper vermilion border height above the stomion at `x` (0 beyond the corners).
    pub(crate) fn upper_border(&self, x: f32) -> f32 {
        let c = self.lip_span(x);
        let bow = 1.0 + 0.12 * bump((x.abs() - 0.45) / 0.35) - 0.14 * bump(x / 0.22);
        self.p.upper_vermilion * c.powf(0.6) * bow
    }

    /// Lower vermilion border depth below the stomion at `x`.
    pub(crate) fn lower_border(&self, x: f32) -> f32 {
        self.p.lower_vermilion * self.lip_span(x).powf(0.55)
    }

    /// 1 in the middle of the mouth, falling to 0 at the corners: sqrt(1 - (x / half width)^2).
    pub(crate) fn lip_span(&self, x: f32) -> f32 {
        (1.0 - (x / self.l.mouth_half).powi(2)).max(0.0).sqrt()
    }

    /// The brow hair centre line height at `|x|`, and its half thickness; `None` off the brow.
    pub(crate) fn brow_line(&self, x: f32) -> Option<(f32, f32)> {
        let start = self.l.eye_inner_x - 0.45;
        let end = self.l.eye_outer_x + 0.55;
        let s = (x.abs() - start) / (end - start);
        if !(-0.05..=1.05).contains(&s) {
            return None;
        }
        let s = s.clamp(0.0, 1.0);
        let arch = (4.0 * s * (1.0 - s)).max(0.0).powf(0.7);
        let y = self.l.brow_y - 0.45 + 0.5 * arch + 0.1 * (1.0 - s) - 0.25 * s;
        Some((y, 0.3 - 0.15 * s))
    }

    /// The feature displacement and masks at front-view point (x, y).
    pub(crate) fn sample(&self, x: f32, y: f32) -> Sample {
        let p = &self.p;
        let l = &self.l;
        let ax = x.abs();
        let mut s = Sample::default();
        let mut dz = 0.0;

        // Brow ridge and glabella.
        dz += p.brow_ridge * bump((ax - l.eye_centre_x + 0.2) / 2.3) * bump((y - (l.brow_y - 0.45)) / 0.85);
        dz += 0.35 * p.brow_ridge * bump(x / 1.1) * bump((y - (l.brow_y - 0.8)) / 0.8);
        // Temples: a shallow hollow behind the orbit.
        dz -= 0.35 * bump((ax - (l.eye_outer_x + 1.4)) / 0.9) * bump((y - 0.8) / 1.6);

        // Nose: a ridge from the nasion to the tip, a rounded underside to the subnasale,
        // a lobule, and the alae either side of the base.
        let nose_h = {
            let span = l.nasion_y - l.tip_y;
            if y >= l.tip_y {
                let t = (l.nasion_y - y) / span;
                let h0 = 0.22;
                if t >= 0.0 {
                    h0 + (0.85 * p.nose_projection - h0) * t.min(1.0).powf(1.3)
                } else {
                    h0 * bump(t * span / 0.6)
                }
            } else if y > l.subnasale_y {
                let u = (l.tip_y - y) / (l.tip_y - l.subnasale_y);
                0.85 * p.nose_projection * (1.0 - u * u).max(0.0).sqrt()
            } else {
                0.0
            }
        };
        let t = ((l.nasion_y - y) / (l.nasion_y - l.tip_y)).clamp(0.0, 1.0);
        // The ridge widens down the bridge to the tip, then narrows to the columella.
        let below_tip = ((l.tip_y - y) / (l.tip_y - l.subnasale_y)).clamp(0.0, 1.0);
        let half_width = (0.48 + 0.3 * t.powf(1.5)) * (1.0 - 0.5 * below_tip);
        let u = x / half_width;
        let ridge = nose_h * (-(u * u) - 0.25 * u.powi(4)).exp();
        let lobule = 0.28
            * p.nose_projection
            * bump((x / 0.8).hypot((y - (l.tip_y + 0.05)) / 0.65))
            * smoothstep(l.subnasale_y - 0.1, l.subnasale_y + 0.45, y);
        let ala_x = p.nose_width * 0.5 - 0.55;
        let ala_y = l.subnasale_y + 0.5;
        let ala_r = ((ax - ala_x) / 0.55).hypot((y - ala_y) / 0.45);
        let ala = 0.38 * p.nose_projection * bump(ala_r) * smoothstep(l.subnasale_y - 0.7, l.subnasale_y + 0.15, y);
        let alar_groove = -0.15 * bump((ala_r - 1.25) / 0.25) * smoothstep(ala_y - 0.6, ala_y + 0.1, y);
        let nose = ridge + lobule + ala + alar_groove;
        dz += nose;
        s.nose = smoothstep(0.12, 0.3, ridge + lobule + ala);
        s.nostril = bump((ax - 0.48) / 0.3)
            * bump((y - (l.subnasale_y + 0.25)) / 0.18)
            * smoothstep(l.subnasale_y - 0.1, l.subnasale_y + 0.1, y);

        // Cheekbones and cheeks.
        dz += p.cheek_fullness * bump((ax - 4.2) / 1.7) * bump((y + 2.0) / 1.5);
        dz += 0.4 * p.cheek_fullness * bump((ax - 3.6) / 1.4) * bump((y - (l.stomion_y + 1.5)) / 1.6);
        // Nasolabial fold: a shallow groove from the ala towards the mouth corner.
        {
            let a = glam::Vec2::new(ala_x + 0.5, ala_y);
            let b = glam::Vec2::new(l.mouth_half + 0.6, l.stomion_y - 0.5);
            let q = glam::Vec2::new(ax, y);
            let ab = b - a;
            let h = ((q - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0);
            let d = (q - (a + ab * h)).length();
            dz -= 0.12 * bump(d / 0.3) * (1.0 - 0.5 * h);
        }

        // The mouth: the dental arch under it, philtrum, lips, corners, mentolabial sulcus.
        let st = l.stomion_y;
        dz += 0.35 * bump(x / 3.0) * bump((y - (st + 0.3)) / 2.2);
        let span = self.lip_span(x);
        let hu = self.upper_border(x).max(0.05);
        let hl = self.lower_border(x).max(0.05);
        // The bulges use a floor on the border heights so they stay smooth near the corners.
        if y >= st {
            let t = (y - st) / hu;
            let ts = (y - st) / hu.max(0.3);
            dz += p.lip_fullness * span.powf(0.7) * bump((ts - 0.6) / 0.55);
            dz += 0.05 * span * bump((t - 1.0) / 0.15);
            s.upper_vermilion = if span > 0.0 { smoothstep(1.12, 0.92, t) } else { 0.0 };
        } else {
            let t = (st - y) / hl;
            let ts = (st - y) / hl.max(0.35);
            dz += 1.05 * p.lip_fullness * span.powf(0.7) * bump((ts - 0.5) / 0.6);
            s.lower_vermilion = if span > 0.0 { smoothstep(1.12, 0.92, t) } else { 0.0 };
        }
        dz -= 0.35 * p.lip_fullness * span.sqrt() * bump((y - st) / 0.2);
        dz -= 0.2 * bump(((ax - l.mouth_half) / 0.45).hypot((y - st) / 0.4));
        {
            let top = st + hu + 0.15;
            let w = smoothstep(top, top + 0.3, y) * smoothstep(l.subnasale_y, l.subnasale_y - 0.35, y);
            dz += w * (0.035 * bump((ax - 0.45) / 0.22) - 0.03 * bump(x / 0.25));
        }
        dz -= 0.22 * bump(x / 2.0) * bump((y - (st - p.lower_vermilion - 0.6)) / 0.35);

        // Chin pad.
        dz += 0.4 * p.chin_projection * bump(x / 1.6) * bump((y - (l.menton_y + 1.3)) / 1.0);

        // Brow hair mask.
        if let Some((line, half)) = self.brow_line(x) {
            let start = l.eye_inner_x - 0.45;
            let end = l.eye_outer_x + 0.55;
            let ends = smoothstep(start - 0.1, start + 0.25, ax) * smoothstep(end + 0.1, end - 0.35, ax);
            s.brow = smoothstep(half + 0.08, half - 0.08, (y - line).abs()) * ends;
        }

        // Eye sockets: near each eye the skin lies on an ellipsoid around the eyeball.
        let eye = usize::from(x >= 0.0);
        let c = self.eye_centres[eye];
        let q = ((x - c.x) / self.lid_radii.x).hypot((y - c.y) / self.lid_radii.y);
        s.eye = eye;
        s.lid_weight = 1.0 - smoothstep(0.6, 1.3, q);
        s.lid_z = c.z + self.lid_radii.z * (1.0 - (q / 1.15).powi(2)).max(0.0).sqrt();
        // The upper lid crease, where the lid folds under the brow.
        if y > c.y {
            s.lid_z -= 0.12 * bump((q - 0.8) / 0.08) * smoothstep(c.y, c.y + 0.5, y);
        }
        s.dz_features = dz;
        s
    }

    /// Depth of the front edge of the ear (about the tragus).
    pub(crate) fn ear_front_z(&self) -> f32 {
        let half_height = 0.5 * (self.l.brow_y - self.l.subnasale_y) + 0.1;
        self.ear_z + 0.52 * half_height
    }

    /// The ear at side-view point (z, y) (either side): outward displacement (cm) and a
    /// 0..1 mask. A flap standing out more at its back edge, a helix rim, a concha bowl.
    pub(crate) fn ear(&self, z: f32, y: f32) -> (f32, f32) {
        let l = &self.l;
        let centre_y = 0.5 * (l.brow_y + l.subnasale_y);
        let half_height = 0.5 * (l.brow_y - l.subnasale_y) + 0.1;
        let u = (z - self.ear_z) / (0.52 * half_height);
        let v = (y - centre_y) / half_height;
        let r = u.hypot(v);
        if r > 1.1 {
            return (0.0, 0.0);
        }
        let mask = smoothstep(1.0, 0.72, r);
        let back = ((1.0 - u) * 0.5).clamp(0.0, 1.0);
        let lobe = 1.0 - 0.45 * smoothstep(-0.55, -0.95, v);
        let flap = 1.7 * (0.3 + 0.7 * back) * lobe;
        let rim = 0.22 * bump((r - 0.87) / 0.07);
        let concha = 0.95 * bump(((u - 0.2) / 0.42).hypot((v + 0.08) / 0.3));
        let fossa = 0.35 * bump(((u + 0.05) / 0.35).hypot((v - 0.5) / 0.22));
        ((flap + rim - concha - fossa).max(0.05) * mask, mask)
    }

    /// How far (0 at the lid margin .. 1 at the orbit rim) point (x, y) is into the lid area;
    /// `None` outside it.
    pub(crate) fn lid_fraction(&self, x: f32, y: f32) -> Option<f32> {
        let c = self.eye_centres[usize::from(x >= 0.0)];
        let q = ((x - c.x) / self.lid_radii.x).hypot((y - c.y) / self.lid_radii.y);
        (q < 0.95).then_some(q / 0.95)
    }
}
