// Physical tier, pass 1: optical depth to the top of the atmosphere over Bruneton's (x_mu, x_r)
// parametrization, x: x_mu, y: x_r, texel i at i/(n − 1). Stored as τ (rgba32float): a linear
// interpolation of τ is a log-space interpolation of the transmittance.
#include "common/physical.wgsl"

@group(0) @binding(0) var<uniform> params: AtmosphereParams;
@group(0) @binding(1) var out_tau: texture_storage_2d<rgba32float, write>;

@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3u) {
    let size = textureDimensions(out_tau);
    if (id.x >= size.x || id.y >= size.y) {
        return;
    }
    let uv = vec2f(id.xy) / vec2f(size - 1u);
    let ray = optical_depth_ray(params, uv);
    textureStore(out_tau, id.xy, vec4f(optical_depth_march(params, ray.x, ray.y, ray.z, false, params.steps), 1.0));
}
