//! The vision layer's typed errors.

/// What went wrong in the vision layer.
#[derive(Debug, thiserror::Error)]
pub enum VisionError {
    /// A model could not be loaded or run.
    #[error("the {model} model: {reason}")]
    Model {
        /// Which model.
        model: &'static str,
        /// What tract said.
        reason: String,
    },
    /// An input tensor of the wrong size.
    #[error("{what}: {got} values, expected {expected} ({side} x {side} RGB)")]
    InputSize {
        /// Which input.
        what: &'static str,
        /// Values given.
        got: usize,
        /// Values expected.
        expected: usize,
        /// The image side the model reads.
        side: usize,
    },
    /// An image whose bytes do not match its size.
    #[error("an image of {width} x {height} RGB pixels needs {} bytes, got {got}", 3 * (*width as usize) * (*height as usize))]
    ImageSize {
        /// Bytes given.
        got: usize,
        /// Width, pixels.
        width: u32,
        /// Height, pixels.
        height: u32,
    },
    /// A crop that is not a finite square of positive side.
    #[error("a crop must have a finite centre and angle and a positive side: {crop:?}")]
    BadCrop {
        /// The crop.
        crop: crate::FaceCrop,
    },
    /// An input value that is NaN or infinite.
    #[error("{what}: value {index} is {value}, not a finite number")]
    NotFinite {
        /// Which input.
        what: &'static str,
        /// Index of the first bad value.
        index: usize,
        /// The value.
        value: f32,
    },
}
