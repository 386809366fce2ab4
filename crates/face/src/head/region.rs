//! Per-vertex region tags of the generated head, for rig placement, colouring and selection.

/// The part of the head a skin vertex belongs to. Right and left are not distinguished
/// (the vertex's x says which side).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Region {
    /// Hair-bearing scalp, back and sides of the head.
    Scalp,
    /// Forehead, between the brows and the hairline.
    Forehead,
    /// Temples, beside the eyes.
    Temple,
    /// Eyebrows.
    Brow,
    /// Upper eyelid, from the margin to the orbit rim.
    UpperLid,
    /// Lower eyelid.
    LowerLid,
    /// Nose, bridge to alae.
    Nose,
    /// Cheeks.
    Cheek,
    /// Skin of the upper lip between the nose and the red lip.
    Philtrum,
    /// Red upper lip (vermilion).
    UpperLip,
    /// Red lower lip.
    LowerLip,
    /// Chin.
    Chin,
    /// Lower face over the mandible, beside the chin.
    Jaw,
    /// The outer ear.
    Ear,
    /// Neck and the skin under the chin.
    Neck,
}
