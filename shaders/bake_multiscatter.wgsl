// Physical tier, pass 2: Hillaire's multiple-scattering table Ψ(μs, altitude), x: μs from −1 to
// 1 by multiple_mu, y: altitude from the ground to the top, texel i at i/(n − 1).
#include "common/physical.wgsl"

@group(0) @binding(0) var<uniform> params: AtmosphereParams;
@group(0) @binding(1) var transmittance: texture_2d<f32>;
@group(0) @binding(2) var out_multiple: texture_storage_2d<rgba32float, write>;

@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3u) {
    let size = textureDimensions(out_multiple);
    if (id.x >= size.x || id.y >= size.y) {
        return;
    }
    let uv = vec2f(id.xy) / vec2f(size - 1u);
    let mu_s = multiple_mu(uv.x);
    let h = uv.y * params.atmosphere_height;
    let r = params.planet_radius + h;
    textureStore(out_multiple, id.xy, vec4f(multiple_at(params, transmittance, r, h, mu_s), 1.0));
}
