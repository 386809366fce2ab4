// Round dots of a fixed pixel radius (landmarks, muscle points): one instanced quad per dot, the
// pixels whose centres lie within the radius of the projected point kept.

struct Frame {
    view_proj: mat4x4<f32>,
    eye: vec4<f32>,
    forward: vec4<f32>,
    key_dir: vec4<f32>,
    fill_dir: vec4<f32>,
    viewport: vec4<f32>,
}

@group(0) @binding(0) var<uniform> frame: Frame;

struct PointInstance {
    @location(0) position: vec3<f32>,
    @location(1) radius_px: f32,
    @location(2) color: vec3<f32>,
}

struct Varyings {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec3<f32>,
    // The dot's centre in pixels (origin top-left, +y down) and its radius.
    @location(1) @interpolate(flat) center_px: vec2<f32>,
    @location(2) @interpolate(flat) radius_px: f32,
}

@vertex
fn vs_main(@builtin(vertex_index) corner: u32, p: PointInstance) -> Varyings {
    // Two triangles: (0,1,2) and (2,1,3) over the corners (-1,-1), (1,-1), (-1,1), (1,1).
    var corners = array<vec2<f32>, 6>(
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, -1.0), vec2<f32>(-1.0, 1.0),
        vec2<f32>(-1.0, 1.0), vec2<f32>(1.0, -1.0), vec2<f32>(1.0, 1.0),
    );
    var out: Varyings;
    out.color = p.color;
    out.radius_px = p.radius_px;
    let clip = frame.view_proj * vec4<f32>(p.position, 1.0);
    if clip.w <= 0.0 {
        // Behind the camera: outside the depth range, so it is clipped away.
        out.clip = vec4<f32>(0.0, 0.0, -1.0, 1.0);
        out.center_px = vec2<f32>(0.0);
        return out;
    }
    let ndc = clip.xy / clip.w;
    out.center_px = vec2<f32>((ndc.x + 1.0) * 0.5 * frame.viewport.x, (1.0 - ndc.y) * 0.5 * frame.viewport.y);
    // Half a pixel more than the radius so every pixel centre within it is covered.
    let half_px = p.radius_px + 0.5;
    let offset_ndc = corners[corner] * half_px * 2.0 * frame.viewport.zw;
    out.clip = vec4<f32>(clip.xy + offset_ndc * clip.w, clip.z, clip.w);
    return out;
}

@fragment
fn fs_main(in: Varyings) -> @location(0) vec4<f32> {
    // The fragment's position is its pixel centre, in the same pixel frame as centre_px.
    if distance(in.clip.xy, in.center_px) > in.radius_px {
        discard;
    }
    return vec4<f32>(in.color, 1.0);
}
