// The clouds as the renderer will draw them, flat over the texture: r = mixed noise, g = coverage,
// b = opacity, for `skydome clouds` and the tests.
#include "common/clouds.wgsl"

@group(0) @binding(0) var<uniform> params: CloudParams;
@group(0) @binding(1) var layers: texture_2d<f32>;
@group(0) @binding(2) var out_clouds: texture_storage_2d<{{CLOUD_FORMAT}}, write>;

@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3u) {
    if (id.x >= params.size || id.y >= params.size) {
        return;
    }
    let uv = (vec2f(id.xy) + 0.5) / f32(params.size);
    let n = cloud_noise_at(layers, params, uv);
    let c = cloud_coverage(n, params.cover, params.sharpness);
    textureStore(out_clouds, id.xy, vec4f(n, c, cloud_opacity(c, params.thickness), 1.0));
}
