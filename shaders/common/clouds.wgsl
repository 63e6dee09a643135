// Cloud layers where they are drawn: scroll, mix, shape. Mirror of src/clouds.rs.

// Keep in sync with `CloudParams` in src/clouds.rs.
struct CloudParams {
    // Per-layer scroll offsets in texture widths, fract(velocity · wind · time) (CPU, f64).
    offsets01: vec4f,
    offsets23: vec4f,
    // Per-layer mix weights, unit length (src/clouds.rs mix_weights), 0 for absent layers.
    weights: vec4f,
    size: u32,
    layers: u32,
    cover: f32,
    sharpness: f32,
    thickness: f32,
    _pad0: f32,
    _pad1: f32,
    _pad2: f32,
}

// i in [−1, n] wrapped into [0, n): selects, no integer division.
fn wrap_texel(i: i32, n: i32) -> i32 {
    return select(select(i, i - n, i >= n), i + n, i < 0);
}

// All layers at uv (texture widths, any real value): bilinear between texel centres, wrapping.
fn cloud_layers_at(t: texture_2d<f32>, size: u32, uv: vec2f) -> vec4f {
    let n = i32(size);
    let p = fract(uv) * f32(size) - 0.5;
    let f = floor(p);
    let w = p - f;
    // p ∈ [−0.5, n − 0.5): the texels are f ∈ [−1, n − 1] and f + 1.
    let i0 = wrap_texel(i32(f.x), n);
    let j0 = wrap_texel(i32(f.y), n);
    let i1 = wrap_texel(i32(f.x) + 1, n);
    let j1 = wrap_texel(i32(f.y) + 1, n);
    let bottom = mix(textureLoad(t, vec2i(i0, j0), 0), textureLoad(t, vec2i(i1, j0), 0), w.x);
    let top = mix(textureLoad(t, vec2i(i0, j1), 0), textureLoad(t, vec2i(i1, j1), 0), w.x);
    return mix(bottom, top, w.y);
}

// The mix of the scrolled layers at uv, 0.5 + Σ wₖ(lₖ − 0.5), clamped to [0, 1].
fn cloud_noise_at(t: texture_2d<f32>, p: CloudParams, uv: vec2f) -> f32 {
    let l0 = cloud_layers_at(t, p.size, uv + p.offsets01.xy).x;
    var l1 = 0.5;
    var l2 = 0.5;
    var l3 = 0.5;
    if (p.layers > 1u) {
        l1 = cloud_layers_at(t, p.size, uv + p.offsets01.zw).y;
    }
    if (p.layers > 2u) {
        l2 = cloud_layers_at(t, p.size, uv + p.offsets23.xy).z;
    }
    if (p.layers > 3u) {
        l3 = cloud_layers_at(t, p.size, uv + p.offsets23.zw).w;
    }
    return clamp(0.5 + dot(p.weights, vec4f(l0, l1, l2, l3) - 0.5), 0.0, 1.0);
}

// cloud_noise_at with the texture unit's bilinear filter (repeat addressing, the same texel-centre
// convention): 4 filtered fetches instead of 16 loads, for the renderer. Its weights may be
// quantised (8 bits on many GPUs), so the compute preview keeps the exact cloud_noise_at.
fn cloud_noise_filtered(t: texture_2d<f32>, s: sampler, p: CloudParams, uv: vec2f) -> f32 {
    let l0 = textureSampleLevel(t, s, uv + p.offsets01.xy, 0.0).x;
    let l1 = textureSampleLevel(t, s, uv + p.offsets01.zw, 0.0).y;
    let l2 = textureSampleLevel(t, s, uv + p.offsets23.xy, 0.0).z;
    let l3 = textureSampleLevel(t, s, uv + p.offsets23.zw, 0.0).w;
    // Absent layers have weight 0.
    return clamp(0.5 + dot(p.weights, vec4f(l0, l1, l2, l3) - 0.5), 0.0, 1.0);
}

// The exponential cover curve: mixed noise above 0.75 − 0.5·cover becomes cloud.
fn cloud_coverage(n: f32, cover: f32, sharpness: f32) -> f32 {
    return coverage_beyond_edge(cloud_edge(n, cover), sharpness);
}

// How far mixed noise lies above the cover curve's threshold (negative: clear sky). The cloud
// mix stores this, not n: f16 is finest near zero, where the clouds' edges are.
fn cloud_edge(n: f32, cover: f32) -> f32 {
    return n - (0.75 - 0.5 * cover);
}

fn coverage_beyond_edge(edge: f32, sharpness: f32) -> f32 {
    return 1.0 - exp(-sharpness * max(edge, 0.0));
}

fn cloud_opacity(coverage: f32, thickness: f32) -> f32 {
    return 1.0 - exp(-thickness * coverage);
}
