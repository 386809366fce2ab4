//! Synthetic tension nets for tests, benchmarks and examples: a skin sheet over a bone layer.
//!
//! The sheet is an `nx x ny` grid of skin points (structural, shear and bending arcs) lying
//! `tissue_depth_cm` above a bone layer of the same grid, each skin point tied by tissue arcs to the
//! bone point under it and the four around that, and kept above the bone by a bone floor. An optional linear muscle pulls a
//! patch of skin at the centre towards a bone point to the side. Point order: skin, bone, muscle.

use crate::error::NetError;
use crate::muscle::{Fiber, Muscle, MuscleKind};
use crate::net::{NetBuilder, PointKind, TensionNet};
use crate::spring::SpringLaw;
use glam::Vec3;

/// Parameters of a synthetic sheet.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SheetSpec {
    /// Skin points along x.
    pub nx: usize,
    /// Skin points along y.
    pub ny: usize,
    /// Grid spacing, cm.
    pub spacing_cm: f32,
    /// Distance from skin to bone, cm.
    pub tissue_depth_cm: f32,
    /// Law of the skin's structural and shear arcs.
    pub skin: SpringLaw,
    /// Law of the skin's bending arcs (two cells long).
    pub bending: Option<SpringLaw>,
    /// Law of the skin-to-bone tissue arcs.
    pub tissue: SpringLaw,
    /// Rest lengths of the skin arcs are their lengths divided by this (1 = unstretched).
    pub pre_stretch: f32,
    /// Whether to add a linear muscle at the centre.
    pub muscle: bool,
    /// The share of its head arcs' stiffness the muscle keeps when relaxed
    /// ([`crate::NetBuilder::tone_law`]); `None`: its heads are skin arcs, as stiff at any activation.
    pub muscle_relaxed_share: Option<f32>,
}

impl SheetSpec {
    /// A skin-like sheet of `nx x ny` points, 0.2 cm apart, 0.5 cm above bone, with a muscle.
    pub fn new(nx: usize, ny: usize) -> Self {
        Self {
            nx,
            ny,
            spacing_cm: 0.2,
            tissue_depth_cm: 0.5,
            skin: SpringLaw::new(1.0, 1.6, 0.2),
            bending: Some(SpringLaw::new(0.2, 1.8, 0.2)),
            tissue: SpringLaw::new(0.05, 3.0, 0.5),
            pre_stretch: 1.0,
            muscle: true,
            muscle_relaxed_share: None,
        }
    }
    /// A spec with about `points` points in all (skin and bone), square.
    pub fn with_points(points: usize) -> Self {
        let side = ((points as f64 / 2.0).sqrt().round() as usize).max(3);
        Self::new(side, side)
    }
}

/// A built sheet and the indices a test needs.
#[derive(Debug, Clone)]
pub struct Sheet {
    /// The net.
    pub net: TensionNet,
    /// Skin point of grid cell `(ix, iy)` is `skin(ix, iy) = iy * nx + ix`.
    pub nx: usize,
    /// Grid size along y.
    pub ny: usize,
    /// First bone point (bone point under skin `k` is `bone_start + k`).
    pub bone_start: u32,
    /// The muscle's index, if any.
    pub muscle: Option<u32>,
}

impl Sheet {
    /// Index of the skin point at grid cell `(ix, iy)`.
    pub fn skin(&self, ix: usize, iy: usize) -> u32 {
        (iy * self.nx + ix) as u32
    }
    /// The skin point nearest the centre.
    pub fn centre(&self) -> u32 {
        self.skin(self.nx / 2, self.ny / 2)
    }
}

/// Builds a sheet.
pub fn sheet(spec: &SheetSpec) -> Result<Sheet, NetError> {
    let (nx, ny, h) = (spec.nx, spec.ny, spec.spacing_cm);
    let mut b = NetBuilder::new();
    let skin_law = b.add_law(spec.skin)?;
    let bend_law = spec.bending.map(|l| b.add_law(l)).transpose()?;
    let tissue_law = b.add_law(spec.tissue)?;
    let at = |ix: usize, iy: usize| {
        Vec3::new(
            (ix as f32 - (nx - 1) as f32 * 0.5) * h,
            (iy as f32 - (ny - 1) as f32 * 0.5) * h,
            0.0,
        )
    };
    for iy in 0..ny {
        for ix in 0..nx {
            b.add_point(at(ix, iy), PointKind::Skin)?;
        }
    }
    let bone_start = b.point_count() as u32;
    for iy in 0..ny {
        for ix in 0..nx {
            b.add_point(at(ix, iy) - Vec3::Z * spec.tissue_depth_cm, PointKind::Bone)?;
        }
    }
    let idx = |ix: usize, iy: usize| (iy * nx + ix) as u32;
    let skin_arc = |b: &mut NetBuilder, p: u32, q: u32, law| -> Result<(), NetError> {
        let d = (b.position(p).unwrap_or_default() - b.position(q).unwrap_or_default()).length();
        b.add_arc_with_rest(p, q, law, d / spec.pre_stretch)
    };
    for iy in 0..ny {
        for ix in 0..nx {
            let p = idx(ix, iy);
            if ix + 1 < nx {
                skin_arc(&mut b, p, idx(ix + 1, iy), skin_law)?;
            }
            if iy + 1 < ny {
                skin_arc(&mut b, p, idx(ix, iy + 1), skin_law)?;
            }
            if ix + 1 < nx && iy + 1 < ny {
                skin_arc(&mut b, p, idx(ix + 1, iy + 1), skin_law)?;
                skin_arc(&mut b, idx(ix + 1, iy), idx(ix, iy + 1), skin_law)?;
            }
            if let Some(bl) = bend_law {
                if ix + 2 < nx {
                    skin_arc(&mut b, p, idx(ix + 2, iy), bl)?;
                }
                if iy + 2 < ny {
                    skin_arc(&mut b, p, idx(ix, iy + 2), bl)?;
                }
            }
            // Tissue: straight down, and slanted to the bone under the four neighbours, so the skin
            // resists sliding over the bone as subcutaneous tissue does.
            b.add_arc(p, bone_start + p, tissue_law)?;
            for (qx, qy) in [
                (ix + 1, iy),
                (ix.wrapping_sub(1), iy),
                (ix, iy + 1),
                (ix, iy.wrapping_sub(1)),
            ] {
                if qx < nx && qy < ny {
                    b.add_arc(p, bone_start + idx(qx, qy), tissue_law)?;
                }
            }
            b.set_floor(p, bone_start + p, Vec3::Z)?;
        }
    }
    let mut muscle = None;
    if spec.muscle && nx >= 8 && ny >= 3 {
        let (cx, cy) = (nx / 2, ny / 2);
        let mp = b.add_point(at(cx, cy) - Vec3::Z * (0.5 * spec.tissue_depth_cm), PointKind::Muscle)?;
        let heads = [(cx, cy), (cx - 1, cy), (cx + 1, cy), (cx, cy - 1), (cx, cy + 1)]
            .iter()
            .map(|&(x, y)| idx(x, y))
            .collect();
        let anchor = bone_start + idx((cx + nx / 4).min(nx - 1), cy);
        let head_law = match spec.muscle_relaxed_share {
            Some(_) => b.add_law(SpringLaw {
                shape: 0.0,
                ..spec.skin
            })?,
            None => skin_law,
        };
        let m = b.add_muscle(
            Muscle {
                name: "synthetic".into(),
                kind: MuscleKind::Linear,
                max_force: 0.05,
                fibers: vec![Fiber {
                    muscle_point: mp,
                    anchor,
                    heads,
                    weight: 1.0,
                }],
            },
            head_law,
        )?;
        if let Some(share) = spec.muscle_relaxed_share {
            b.tone_law(head_law, m, share)?;
        }
        b.set_floor(mp, bone_start + idx(cx, cy), Vec3::Z)?;
        muscle = Some(m);
    }
    Ok(Sheet {
        net: b.build()?,
        nx,
        ny,
        bone_start,
        muscle,
    })
}
