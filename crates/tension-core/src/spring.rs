//! The spring law of an arc: stiffness that grows with stretch, without bound near a limit stretch.
//!
//! This is what makes masking fall out of the physics: stretched skin has a large spring constant k,
//! so the move df / k caused by any further force approaches zero, and an arc passes its limit only
//! under a force beyond its tension there, by that excess over `k0 10^8`.

use crate::error::NetError;
use bytemuck::{Pod, Zeroable};

/// A hardening spring law, shared by every arc that names it.
///
/// With rest length `L0`, current length `l`, strain `e = (l - L0) / L0` and limit strain
/// `e_max = limit_stretch - 1`:
///
/// * in tension (`e >= 0`) the tension is `T = k0 (l - L0) / (1 - e / e_max)`, so the tangent
///   stiffness `dT/dl = k0 / (1 - e / e_max)^2` equals `k0` at rest and grows without bound as the
///   arc approaches `limit_stretch`;
/// * in compression (`e < 0`) skin buckles rather than resists: `T = c k0 (l - L0)` with the
///   `compression` factor `c` in (0, 1], stiffness `c k0`.
///
/// Strains at or beyond the limit are evaluated at `e_max (1 - 1e-4)`: the tension is then huge but
/// finite, and beyond that strain it grows along its tangent there (slope `k0 10^8`, the spring
/// constant reported), so an arc that something other than the relaxation pushed past its limit (a
/// turning jaw, a bone floor) is pulled back within a sweep or two: the move `T / K` is its
/// overstretch. (Continuing with slope `k0 10^4` against a spring constant of `k0 10^8` froze such an
/// arc's ends.) The solver's stretch guard keeps a sweep from carrying an arc more than 2 % of its
/// rest length past its limit in the first place.
///
/// A law may also carry a **shape stiffness** `s` ([`SpringLaw::with_shape`]): each arc of it then
/// also pulls its ends' *displacements from rest* together, with force `s ((x_j - x_i) - (X_j - X_i))`
/// on end `i` (`X` the rest positions). Summed over a sheet's arcs this is the membrane energy of the
/// displacement field (`s/2 sum |u_j - u_i|^2`, the Dirichlet energy of `u` on the mesh): a sheet under
/// resting tension, which resists displacement that changes across the surface, in its plane and out
/// of it. Plain arcs resist a neighbour's move out of the sheet only to second order, so a sheet of
/// them crumples at the scale of its edges; a shape stiffness makes it fold smoothly. Because the
/// rest offsets are summed once per point ([`crate::TensionNet::preload`]), the term costs one
/// multiply-add per arc and adds `s` to the arc's spring constant, a constant one, so it never slows
/// the relaxation down.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct SpringLaw {
    /// Stiffness at rest, `k0`, in force units per cm.
    pub stiffness: f32,
    /// Length ratio `l / L0` at which the stiffness becomes unbounded; greater than 1.
    pub limit_stretch: f32,
    /// Factor in (0, 1] applied to the stiffness in compression.
    pub compression: f32,
    /// Shape stiffness `s` >= 0, force units per cm: the linear coupling of the ends' displacements
    /// from rest (0 for a plain arc). Keeps the record 16 bytes in both Rust and WGSL.
    pub shape: f32,
}

/// Tension and tangent stiffness of an arc at one length.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArcForce {
    /// Tension along the arc (positive pulls the ends together), force units.
    pub tension: f32,
    /// Tangent stiffness dT/dl, force units per cm: the arc's spring constant now.
    pub stiffness: f32,
}

/// How close to the limit strain the law is evaluated at most.
pub const LIMIT_GUARD: f32 = 1.0e-4;

impl SpringLaw {
    /// A law with the given rest stiffness, limit stretch and compression factor.
    pub fn new(stiffness: f32, limit_stretch: f32, compression: f32) -> Self {
        Self {
            stiffness,
            limit_stretch,
            compression,
            shape: 0.0,
        }
    }

    /// The same law with shape stiffness `shape` (force units per cm): see the type's documentation.
    pub fn with_shape(self, shape: f32) -> Self {
        Self { shape, ..self }
    }

    /// Checks the parameters: finite, stiffness >= 0, limit stretch > 1, compression in (0, 1],
    /// shape stiffness >= 0.
    pub fn validate(&self, index: usize) -> Result<(), NetError> {
        let bad = |why| Err(NetError::InvalidSpringLaw { index, why });
        if !(self.stiffness.is_finite()
            && self.limit_stretch.is_finite()
            && self.compression.is_finite()
            && self.shape.is_finite())
        {
            return bad("parameters must be finite");
        }
        if self.shape < 0.0 {
            return bad("shape stiffness must not be negative");
        }
        if self.stiffness < 0.0 {
            return bad("stiffness must not be negative");
        }
        if self.limit_stretch <= 1.0 {
            return bad("limit stretch must be greater than 1");
        }
        if !(self.compression > 0.0 && self.compression <= 1.0) {
            return bad("compression factor must be in (0, 1]");
        }
        Ok(())
    }

    /// Length at which the stiffness becomes unbounded, for an arc of rest length `rest_len`.
    pub fn limit_length(&self, rest_len: f32) -> f32 {
        rest_len * self.limit_stretch
    }

    /// Tension and tangent stiffness at length `len` for rest length `rest_len`.
    #[inline]
    pub fn eval(&self, len: f32, rest_len: f32) -> ArcForce {
        let ext = len - rest_len;
        if ext >= 0.0 {
            let e_max = self.limit_stretch - 1.0;
            let span = rest_len * e_max;
            let ratio = (ext / span).min(1.0 - LIMIT_GUARD);
            let soft = 1.0 / (1.0 - ratio);
            // Past the limit the tension goes on along its tangent there (slope k0 soft^2, the spring
            // constant reported), so the relaxation takes the overstretch back instead of freezing.
            let ext_c = ratio * span;
            let ext_t = if ext > ext_c { ext_c + soft * (ext - ext_c) } else { ext };
            ArcForce {
                tension: self.stiffness * ext_t * soft,
                stiffness: self.stiffness * soft * soft,
            }
        } else {
            let k = self.stiffness * self.compression;
            ArcForce {
                tension: k * ext,
                stiffness: k,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stiffness_grows_with_stretch_and_is_unbounded_at_the_limit() {
        let law = SpringLaw::new(2.0, 1.5, 0.2);
        let rest = law.eval(1.0, 1.0);
        assert_eq!(rest.tension, 0.0);
        assert_eq!(rest.stiffness, 2.0);
        let mut last = rest.stiffness;
        for l in [1.1, 1.2, 1.3, 1.4, 1.45, 1.49, 1.499] {
            let f = law.eval(l, 1.0);
            assert!(f.stiffness > last, "stiffness must grow: {} at {l}", f.stiffness);
            last = f.stiffness;
        }
        assert!(law.eval(1.4999, 1.0).stiffness > 1.0e6);
    }

    #[test]
    fn tangent_stiffness_is_the_derivative_of_tension() {
        let law = SpringLaw::new(3.0, 1.6, 0.5);
        for l in [0.7f32, 0.95, 1.05, 1.2, 1.4] {
            let h = 1.0e-3;
            let num = (law.eval(l + h, 1.0).tension - law.eval(l - h, 1.0).tension) / (2.0 * h);
            let k = law.eval(l, 1.0).stiffness;
            assert!((num - k).abs() / k < 2.0e-2, "at {l}: numeric {num}, law {k}");
        }
    }

    #[test]
    fn compression_is_softer_than_tension() {
        let law = SpringLaw::new(1.0, 1.5, 0.1);
        assert!((law.eval(0.9, 1.0).tension + 0.01).abs() < 1e-6);
        assert!(law.eval(0.9, 1.0).stiffness < law.eval(1.1, 1.0).stiffness);
    }

    #[test]
    fn invalid_laws_are_rejected() {
        assert!(SpringLaw::new(1.0, 1.0, 0.5).validate(0).is_err());
        assert!(SpringLaw::new(f32::NAN, 1.5, 0.5).validate(0).is_err());
        assert!(SpringLaw::new(-1.0, 1.5, 0.5).validate(0).is_err());
        assert!(SpringLaw::new(1.0, 1.5, 0.0).validate(0).is_err());
        assert!(SpringLaw::new(1.0, 1.5, 0.5).with_shape(-0.1).validate(0).is_err());
        assert!(
            SpringLaw::new(1.0, 1.5, 0.5)
                .with_shape(f32::INFINITY)
                .validate(0)
                .is_err()
        );
        assert!(SpringLaw::new(1.0, 1.5, 0.5).validate(0).is_ok());
        assert!(SpringLaw::new(1.0, 1.5, 0.5).with_shape(0.2).validate(0).is_ok());
    }
}
