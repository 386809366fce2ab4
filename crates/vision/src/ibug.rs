//! The 68 landmarks of the iBUG 300-W scheme (as OpenFace and dlib number them) from the face
//! mesh's 468.
//!
//! Each of the 68 is a fixed blend of two face-mesh landmarks. The blends were fitted by least
//! squares to this project's own rigs: 64 renders of the default head and of the ICT-FaceKit head
//! (neutral and at 12E, 27E, 1+2E, 4E, 20E, 45E, 9E and 26E, from the front and three-quarter
//! views), where the rig knows where its 68 landmarks are. On those renders the mapped points
//! lie a mean 4.7 % of the outer-eye-corner distance from the rig's own (eyes, nose, mouth 2-4 %,
//! brows 4-8 %, the jaw line 3-9 % below the ears and 10-21 % at its top ends, where the face
//! mesh's outline runs inside the rig's); `tests/ibug.rs` checks it on fresh renders.

use crate::MESH_POINTS;

/// For each iBUG landmark 0-67: two face-mesh landmarks `a`, `b` and the weight of `a` (the
/// point is `w a + (1 - w) b`).
pub const IBUG68_FROM_MESH: [(u16, u16, f32); 68] = [
    (127, 143, 0.51),
    (93, 116, 0.55),
    (123, 132, 0.44),
    (213, 215, 0.22),
    (135, 138, 0.58),
    (135, 150, 0.21),
    (140, 149, 0.27),
    (140, 148, 0.04),
    (152, 152, 1.00),
    (369, 377, 0.18),
    (378, 378, 1.00),
    (365, 379, 0.35),
    (397, 422, 0.83),
    (288, 401, 0.81),
    (323, 435, 0.55),
    (401, 454, 0.36),
    (356, 454, 0.49),
    (53, 70, 0.30),
    (104, 224, 0.46),
    (66, 105, 0.58),
    (66, 107, 0.52),
    (9, 107, 0.21),
    (285, 337, 0.59),
    (296, 337, 0.77),
    (296, 298, 0.65),
    (301, 334, 0.35),
    (251, 276, 0.41),
    (6, 8, 0.45),
    (196, 351, 0.41),
    (3, 456, 0.52),
    (4, 275, 0.71),
    (99, 235, 0.52),
    (99, 242, 0.64),
    (2, 2, 1.00),
    (326, 326, 1.00),
    (290, 327, 0.48),
    (7, 33, 0.52),
    (27, 144, 0.53),
    (28, 154, 0.61),
    (133, 190, 0.89),
    (145, 154, 0.41),
    (144, 145, 0.93),
    (414, 463, 0.28),
    (286, 386, 0.41),
    (260, 387, 0.16),
    (255, 467, 0.56),
    (254, 466, 0.60),
    (253, 384, 0.58),
    (61, 146, 0.74),
    (39, 40, 0.73),
    (0, 37, 0.16),
    (0, 267, 0.96),
    (267, 304, 0.93),
    (269, 270, 0.40),
    (287, 375, 0.45),
    (335, 405, 0.40),
    (314, 405, 0.82),
    (17, 17, 1.00),
    (84, 181, 0.86),
    (106, 181, 0.26),
    (76, 146, 0.56),
    (41, 82, 0.81),
    (13, 13, 1.00),
    (268, 272, 0.51),
    (291, 375, 0.75),
    (316, 319, 0.56),
    (87, 316, 0.50),
    (87, 179, 0.22),
];

/// The 68 iBUG landmarks (x, y in the frame's pixels) from the face mesh's [`MESH_POINTS`], or
/// `None` if there are not that many.
pub fn ibug68(mesh: &[[f32; 3]]) -> Option<[[f32; 2]; 68]> {
    if mesh.len() != MESH_POINTS {
        return None;
    }
    let mut out = [[0.0; 2]; 68];
    for (o, &(a, b, w)) in out.iter_mut().zip(&IBUG68_FROM_MESH) {
        let (pa, pb) = (mesh[a as usize], mesh[b as usize]);
        *o = [w * pa[0] + (1.0 - w) * pb[0], w * pa[1] + (1.0 - w) * pb[1]];
    }
    Some(out)
}
