// Copies the viewport's image into egui's render pass pixel for pixel: one triangle that covers
// the viewport egui sets for the paint callback, each fragment loading the texel under it. No
// filtering (the image is drawn at the window's own pixel size) and no blending (it is opaque).

struct Place {
    // The image's top-left corner in the window, pixels (it may lie outside the window).
    origin: vec2<f32>,
    _pad: vec2<f32>,
}

@group(0) @binding(0) var image: texture_2d<f32>;
@group(0) @binding(1) var<uniform> place: Place;

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    // (-1, 1), (3, 1), (-1, -3): a triangle over the whole viewport.
    let corner = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4<f32>(corner.x * 2.0 - 1.0, 1.0 - corner.y * 2.0, 0.0, 1.0);
}

fn texel_under(pixel: vec2<f32>) -> vec4<f32> {
    let size = vec2<i32>(textureDimensions(image));
    let at = clamp(vec2<i32>(floor(pixel - place.origin)), vec2<i32>(0), size - vec2<i32>(1));
    return textureLoad(image, at, 0);
}

// A target that stores display values as they are (what egui prefers): the image's are.
@fragment
fn fs_display(@builtin(position) pixel: vec4<f32>) -> @location(0) vec4<f32> {
    return texel_under(pixel.xy);
}

// An sRGB target encodes on store: decode the image's display values to linear first.
@fragment
fn fs_linear(@builtin(position) pixel: vec4<f32>) -> @location(0) vec4<f32> {
    let c = texel_under(pixel.xy);
    let low = c.rgb / 12.92;
    let high = pow((c.rgb + vec3<f32>(0.055)) / 1.055, vec3<f32>(2.4));
    return vec4<f32>(select(high, low, c.rgb <= vec3<f32>(0.04045)), c.a);
}
