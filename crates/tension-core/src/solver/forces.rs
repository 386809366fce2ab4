//! The external forces of a sweep, assembled once for both paths: which fibers pull and how hard
//! ([`fiber_records`]), summed on the CPU here ([`sum_external_forces`]) and on the GPU by
//! `gpu/shaders/forces.wgsl` from the same records, each point's fibers in muscle order, then the
//! force applied to it.

use glam::Vec3;

use super::gpu::records::{FiberRecord, ForcedRecord};
use crate::muscle::{MuscleKind, fiber_pull, fiber_stiffness};
use crate::net::TensionNet;

/// Every fiber with a non-zero pull at `activations`, in muscle order: the inputs of
/// [`fiber_pull`].
pub(crate) fn fiber_records(net: &TensionNet, activations: &[f32]) -> Vec<FiberRecord> {
    let mut fibers = Vec::new();
    for (m, muscle) in net.muscles.iter().enumerate() {
        let force = activations[m] * muscle.max_force;
        if force == 0.0 {
            continue;
        }
        let normal = match muscle.kind {
            MuscleKind::Linear => Vec3::ZERO,
            MuscleKind::Sphincter { normal } => normal,
        };
        for (f, fiber) in muscle.fibers.iter().enumerate() {
            if fiber.weight == 0.0 {
                continue;
            }
            fibers.push(FiberRecord {
                muscle_point: fiber.muscle_point,
                anchor: fiber.anchor,
                force: force * fiber.weight,
                taper_cm: net.fiber_taper[m][f],
                plane_normal: [normal.x, normal.y, normal.z, 0.0],
            });
        }
    }
    fibers
}

/// The pull of one fiber record at positions `x` (the CPU twin of `forces.wgsl`'s).
#[inline]
pub(crate) fn pull(fiber: &FiberRecord, x: &[[f32; 4]]) -> Vec3 {
    let mp = Vec3::from_slice(&x[fiber.muscle_point as usize]);
    let anchor = Vec3::from_slice(&x[fiber.anchor as usize]);
    let normal = Vec3::from_slice(&fiber.plane_normal);
    fiber_pull(mp, anchor, fiber.force, fiber.taper_cm, normal)
}

/// The spring constant of one fiber record at positions `x` (the CPU twin of `forces.wgsl`'s).
#[inline]
pub(crate) fn stiffness(fiber: &FiberRecord, x: &[[f32; 4]]) -> f32 {
    let mp = Vec3::from_slice(&x[fiber.muscle_point as usize]);
    let anchor = Vec3::from_slice(&x[fiber.anchor as usize]);
    let normal = Vec3::from_slice(&fiber.plane_normal);
    fiber_stiffness(mp, anchor, fiber.force, fiber.taper_cm, normal)
}

/// Adds the fibers' pulls at positions `x` (and their spring constants, in the fourth component),
/// then the `applied` forces, into `ext` (the preload before),
/// and lists the points forced, in the order they were summed.
pub(crate) fn sum_external_forces(
    fibers: &[FiberRecord],
    applied: &[(u32, Vec3)],
    x: &[[f32; 4]],
    ext: &mut [[f32; 4]],
    forced: &mut Vec<u32>,
) {
    for fiber in fibers {
        let p = pull(fiber, x);
        let k = stiffness(fiber, x);
        let e = &mut ext[fiber.muscle_point as usize];
        e[0] += p.x;
        e[1] += p.y;
        e[2] += p.z;
        e[3] += k;
        forced.push(fiber.muscle_point);
    }
    for &(point, f) in applied {
        let e = &mut ext[point as usize];
        e[0] += f.x;
        e[1] += f.y;
        e[2] += f.z;
        forced.push(point);
    }
}

/// The GPU's layout of the same forces: the fibers grouped by the point they pull (each point's in
/// muscle order), and one record per forced point with its applied force plus the net's shape
/// preload there (the GPU writes a forced point's whole external force; others keep the preload).
#[cfg_attr(not(feature = "gpu"), allow(dead_code))]
pub(crate) fn forced_records(
    net: &TensionNet,
    activations: &[f32],
    applied: &[(u32, Vec3)],
) -> (Vec<ForcedRecord>, Vec<FiberRecord>) {
    let mut fibers = fiber_records(net, activations);
    // A stable sort keeps each point's fibers in muscle order.
    fibers.sort_by_key(|f| f.muscle_point);
    let mut forced: Vec<ForcedRecord> = Vec::new();
    for (k, f) in fibers.iter().enumerate() {
        match forced.last_mut() {
            Some(r) if r.point == f.muscle_point => r.fiber_count += 1,
            _ => forced.push(ForcedRecord {
                point: f.muscle_point,
                first_fiber: k as u32,
                fiber_count: 1,
                _pad: 0,
                applied: [0.0; 4],
            }),
        }
    }
    for &(p, force) in applied {
        let applied = [force.x, force.y, force.z, 0.0];
        match forced.binary_search_by_key(&p, |r| r.point) {
            Ok(k) => forced[k].applied = applied,
            Err(k) => forced.insert(
                k,
                ForcedRecord {
                    point: p,
                    first_fiber: 0,
                    fiber_count: 0,
                    _pad: 0,
                    applied,
                },
            ),
        }
    }
    if !net.preload.is_empty() {
        for r in &mut forced {
            let p = net.preload[r.point as usize];
            for (a, b) in r.applied.iter_mut().zip(p) {
                *a += b;
            }
        }
    }
    (forced, fibers)
}
