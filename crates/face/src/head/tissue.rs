//! Soft-tissue depth (skin to bone) over the generated head, interpolated from the
//! landmark-anchored sites of anatomy.md section 3.

use glam::Vec3;

use super::region::Region;

/// One measurement site: where it is and the depth there (cm).
struct Site {
    at: Vec3,
    depth_cm: f32,
}

/// The sites, placed from the 68 landmark positions `l`. Values are the RL column of
/// anatomy.md section 3 where it has one, otherwise the pooled means; the nose tip and alae
/// (cartilage, no bone under them) and the lids are [M] estimates.
fn sites(l: &[Vec3; 68]) -> Vec<Site> {
    let mid = |a: usize, b: usize| (l[a] + l[b]) * 0.5;
    let up = Vec3::Y;
    let mut s = vec![
        Site {
            at: mid(19, 24) + up * 3.0,
            depth_cm: 0.40,
        },
        Site {
            at: mid(21, 22) + up * 1.5,
            depth_cm: 0.45,
        },
        Site {
            at: mid(21, 22),
            depth_cm: 0.45,
        },
        Site {
            at: l[27],
            depth_cm: 0.70,
        },
        Site {
            at: mid(28, 29),
            depth_cm: 0.25,
        },
        Site {
            at: l[30],
            depth_cm: 0.30,
        },
        Site {
            at: l[33],
            depth_cm: 1.56,
        },
        Site {
            at: mid(33, 51),
            depth_cm: 1.00,
        },
        Site {
            at: l[51],
            depth_cm: 1.10,
        },
        Site {
            at: l[57],
            depth_cm: 1.225,
        },
        Site {
            at: mid(57, 8),
            depth_cm: 1.00,
        },
        Site {
            at: l[8] + up * 1.0,
            depth_cm: 1.30,
        },
        Site {
            at: l[8],
            depth_cm: 0.80,
        },
    ];
    // Paired sites: [right landmarks, left landmarks] and the lateral offset sign.
    for (side, sign) in [(0usize, -1.0f32), (1, 1.0)] {
        let pick = |right: usize| {
            if side == 0 {
                right
            } else {
                crate::Landmarks68::mirror(right)
            }
        };
        let out = Vec3::X * sign;
        s.push(Site {
            at: l[pick(19)] + up * 0.5,
            depth_cm: 0.85,
        });
        s.push(Site {
            at: mid(pick(40), pick(41)) - up * 0.9,
            depth_cm: 0.625,
        });
        s.push(Site {
            at: l[pick(36)] + out * 1.0,
            depth_cm: 1.15,
        });
        s.push(Site {
            at: l[pick(41)] - up * 2.5,
            depth_cm: 1.20,
        });
        s.push(Site {
            at: mid(pick(0), pick(1)),
            depth_cm: 0.70,
        });
        s.push(Site {
            at: mid(pick(2), pick(3)),
            depth_cm: 1.75,
        });
        s.push(Site {
            at: mid(pick(3), pick(4)),
            depth_cm: 1.05,
        });
        s.push(Site {
            at: l[pick(31)],
            depth_cm: 0.35,
        });
        s.push(Site {
            at: mid(pick(37), pick(38)),
            depth_cm: 0.30,
        });
    }
    s
}

/// Per-vertex depth (cm): a Gaussian-weighted blend of the sites (sigma 1.4 cm), falling back
/// to 0.55 on the scalp and 1.2 on the neck far from any site; lids are fixed thin (0.3).
pub(crate) fn tissue_depths(positions: &[Vec3], regions: &[Region], landmarks: &[Vec3; 68]) -> Vec<f32> {
    let sites = sites(landmarks);
    positions
        .iter()
        .zip(regions)
        .map(|(&p, &region)| match region {
            Region::UpperLid => 0.30,
            Region::LowerLid => 0.35,
            Region::Ear => 0.3,
            _ => {
                let background = if region == Region::Neck { 1.2 } else { 0.55 };
                let (mut sum, mut weight) = (background * 0.02, 0.02);
                for site in &sites {
                    let w = (-(p - site.at).length_squared() / (1.4 * 1.4)).exp();
                    sum += w * site.depth_cm;
                    weight += w;
                }
                sum / weight
            }
        })
        .collect()
}
