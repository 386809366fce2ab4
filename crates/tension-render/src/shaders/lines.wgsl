// Line segments, one pixel wide (line-list primitives), flat colour: arcs and muscle fibres.

struct Frame {
    view_proj: mat4x4<f32>,
    eye: vec4<f32>,
    forward: vec4<f32>,
    key_dir: vec4<f32>,
    fill_dir: vec4<f32>,
    viewport: vec4<f32>,
}

@group(0) @binding(0) var<uniform> frame: Frame;

struct LineVertex {
    @location(0) position: vec3<f32>,
    @location(1) color: vec3<f32>,
}

struct Varyings {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec3<f32>,
}

@vertex
fn vs_main(v: LineVertex) -> Varyings {
    var out: Varyings;
    out.clip = frame.view_proj * vec4<f32>(v.position, 1.0);
    out.color = v.color;
    return out;
}

@fragment
fn fs_main(in: Varyings) -> @location(0) vec4<f32> {
    return vec4<f32>(in.color, 1.0);
}
