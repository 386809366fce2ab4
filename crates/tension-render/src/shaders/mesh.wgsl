// Lit skin: wrapped Lambert from a key and a fill light, hemispheric ambient, a mild specular.
// Vertex colours are linear RGB (as glTF's COLOR_0): light is summed in linear RGB and the result
// encoded to sRGB here, since the target stores display values as they are. Both sides of a
// triangle are lit (the normal turns to the viewer).

struct Frame {
    view_proj: mat4x4<f32>,
    eye: vec4<f32>,
    forward: vec4<f32>,
    key_dir: vec4<f32>,
    fill_dir: vec4<f32>,
    viewport: vec4<f32>,
}

@group(0) @binding(0) var<uniform> frame: Frame;

struct MeshVertex {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec3<f32>,
}

struct Varyings {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec3<f32>,
}

@vertex
fn vs_main(v: MeshVertex) -> Varyings {
    var out: Varyings;
    out.clip = frame.view_proj * vec4<f32>(v.position, 1.0);
    out.world = v.position;
    out.normal = v.normal;
    out.color = v.color;
    return out;
}

// Lambert that lets light wrap a little past the terminator, as light scattered in skin does.
fn wrapped(n: vec3<f32>, l: vec3<f32>, w: f32) -> f32 {
    return max((dot(n, l) + w) / (1.0 + w), 0.0);
}

// The sRGB transfer function (IEC 61966-2-1), as `tension_render::linear_to_srgb` on the CPU.
fn linear_to_srgb(c: vec3<f32>) -> vec3<f32> {
    let low = c * 12.92;
    let high = 1.055 * pow(max(c, vec3<f32>(0.0031308)), vec3<f32>(1.0 / 2.4)) - 0.055;
    return select(high, low, c <= vec3<f32>(0.0031308));
}

@fragment
fn fs_main(in: Varyings) -> @location(0) vec4<f32> {
    var to_eye = -frame.forward.xyz;
    if frame.eye.w > 0.5 {
        to_eye = normalize(frame.eye.xyz - in.world);
    }
    var n = in.normal;
    let len = length(n);
    if len > 0.0 {
        n = n / len;
    } else {
        n = to_eye;
    }
    if dot(n, to_eye) < 0.0 {
        n = -n;
    }
    let key = wrapped(n, frame.key_dir.xyz, 0.25);
    let fill = wrapped(n, frame.fill_dir.xyz, 0.5);
    // In linear light the ambient is small and the key carries the relief (as 0.14-0.26 ambient
    // and a 0.78 key did on display values).
    let sky = mix(0.04, 0.10, 0.5 + 0.5 * n.y);
    // Warm the shadow side a little: the red that scattering carries round the terminator.
    let scatter = vec3<f32>(0.07, 0.025, 0.015) * (1.0 - key) * key * 4.0;
    let diffuse = in.color * (sky + 0.95 * key + 0.25 * fill) + scatter * in.color;
    let h = normalize(frame.key_dir.xyz + to_eye);
    // In linear light: 0.03 shows about as 0.09 did added to display values.
    let spec = 0.03 * pow(max(dot(n, h), 0.0), 28.0) * min(key * 4.0, 1.0);
    let rgb = clamp(diffuse + vec3<f32>(spec), vec3<f32>(0.0), vec3<f32>(1.0));
    return vec4<f32>(linear_to_srgb(rgb), 1.0);
}
