// Bakes the cloud layers: layer k's fractal noise, 0.5 + 0.5·fbm in [0, 1], into channel k.
// Texel (x, y) samples the texture coordinate of its centre, ((x, y) + 0.5)/size.
#include "common/noise.wgsl"

// Keep in sync with `CloudBakeParams` in src/passes/clouds/bake.rs.
struct CloudBakeParams {
    base_cells: vec4u,
    octaves: vec4u,
    seeds: vec4u,
    size: u32,
    layers: u32,
    interpolation: u32,
    persistence: f32,
}

@group(0) @binding(0) var<uniform> params: CloudBakeParams;
@group(0) @binding(1) var out_layers: texture_storage_2d<{{CLOUD_FORMAT}}, write>;

fn layer(u: f32, v: f32, k: u32) -> f32 {
    let n = fbm(u, v, params.base_cells[k], params.octaves[k], params.persistence, params.seeds[k], params.interpolation);
    return 0.5 + 0.5 * n;
}

@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3u) {
    if (id.x >= params.size || id.y >= params.size) {
        return;
    }
    let u = (f32(id.x) + 0.5) / f32(params.size);
    let v = (f32(id.y) + 0.5) / f32(params.size);
    // Layers unrolled: a dynamically indexed vector would live in memory on some compilers.
    var texel = vec4f(0.0);
    texel.x = layer(u, v, 0u);
    if (params.layers > 1u) {
        texel.y = layer(u, v, 1u);
    }
    if (params.layers > 2u) {
        texel.z = layer(u, v, 2u);
    }
    if (params.layers > 3u) {
        texel.w = layer(u, v, 3u);
    }
    textureStore(out_layers, id.xy, texel);
}
