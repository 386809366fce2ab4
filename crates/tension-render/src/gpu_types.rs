//! The plain-data records the shaders read, defined once here (`#[repr(C)]`, bytemuck) and
//! mirrored by name in `shaders/*.wgsl`: per-frame uniforms, mesh and line vertices, point instances.

use bytemuck::{Pod, Zeroable};

/// Per-frame constants, `Frame` in every shader.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub(crate) struct Frame {
    /// World to clip space.
    pub view_proj: [[f32; 4]; 4],
    /// Camera position (xyz); w = 1 for perspective, 0 for orthographic.
    pub eye: [f32; 4],
    /// Unit view direction (xyz), from the eye into the scene.
    pub forward: [f32; 4],
    /// Unit direction towards the key light (xyz), world space.
    pub key_dir: [f32; 4],
    /// Unit direction towards the fill light (xyz), world space.
    pub fill_dir: [f32; 4],
    /// Image width, height in pixels, and their reciprocals.
    pub viewport: [f32; 4],
}

/// One mesh vertex, `MeshVertex` in `mesh.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub(crate) struct MeshVertex {
    pub position: [f32; 3],
    pub normal: [f32; 3],
    pub color: [f32; 3],
}

/// One end of a line segment, `LineVertex` in `lines.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub(crate) struct LineVertex {
    pub position: [f32; 3],
    pub color: [f32; 3],
}

/// One dot, `PointInstance` in `points.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub(crate) struct PointInstance {
    pub position: [f32; 3],
    pub radius_px: f32,
    pub color: [f32; 3],
    pub _pad: f32,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The WGSL side (`Frame`, vertex layouts) assumes exactly these sizes.
    #[test]
    fn records_have_the_sizes_the_shaders_assume() {
        assert_eq!(size_of::<Frame>(), 64 + 5 * 16);
        assert_eq!(size_of::<MeshVertex>(), 36);
        assert_eq!(size_of::<LineVertex>(), 24);
        assert_eq!(size_of::<PointInstance>(), 32);
    }
}
