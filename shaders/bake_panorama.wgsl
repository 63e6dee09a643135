// The panorama: the air around the viewer (pixel_air of shading.wgsl, from the frame's sky
// slice) at every texel of a latitude-longitude map (panorama_direction), baked when the scene
// changes, so that the dome's fragment shader fetches the air instead of evaluating it. The
// upper W rows hold the radiance times the exposure (rgba16float keeps 11 bits of it at any
// light level) and the clouds' phase, the lower W rows ln fEx. Mirror: src/render/panorama.rs.
#include "common/shading.wgsl"

@group(0) @binding(0) var<uniform> atmosphere: AtmosphereParams;
@group(0) @binding(1) var sky_slice: texture_2d<f32>;
// The scene's sun, moon and ground (no view: the panorama is every direction).
@group(0) @binding(2) var<uniform> frame: FrameParams;
@group(0) @binding(3) var<uniform> light: SkyLight;
@group(0) @binding(4) var out_panorama: texture_storage_2d<rgba16float, write>;

// ln fEx below this is black at any exposure; the floor keeps f16 finite.
const LN_EXTINCTION_FLOOR: f32 = -60.0;

@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3u) {
    let size = textureDimensions(out_panorama);
    let rows = size.y / 2u;
    if (id.x >= size.x || id.y >= rows) {
        return;
    }
    let view = panorama_direction(atmosphere, id.xy, vec2u(size.x, rows));
    var f = frame;
    f.ambient = light.ambient;
    let air = pixel_air(f, atmosphere, sky_slice, view);
    textureStore(out_panorama, id.xy, vec4f(air.radiance * light.exposure, air.cloud_phase));
    let ln_extinction = max(air.ln_extinction, vec3f(LN_EXTINCTION_FLOOR));
    textureStore(out_panorama, vec2u(id.x, id.y + rows), vec4f(ln_extinction, 0.0));
}
