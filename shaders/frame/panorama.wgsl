// The panorama: the air around the viewer (pixel_air of shading.wgsl, from the frame's sky
// slice) at every texel of a latitude-longitude map (panorama_direction), baked when the scene
// changes, so that the dome's fragment shader fetches the air instead of evaluating it. A render
// pass over the two W × W targets (rasterised writes are far cheaper than storage writes on a
// software GPU): the radiance times the exposure (rgba16float keeps 11 bits of it at any light
// level) with the clouds' phase, and ln fEx. Mirror: src/frame/panorama.rs.
#include "common/shading.wgsl"
#include "common/fullscreen.wgsl"

@group(0) @binding(0) var<uniform> atmosphere: AtmosphereParams;
@group(0) @binding(1) var sky_slice: texture_2d<f32>;
// The scene's sun, moon, ground and panorama size (no view: the panorama is every direction).
@group(0) @binding(2) var<uniform> frame: FrameParams;
@group(0) @binding(3) var<uniform> light: SkyLight;

// ln fEx below this is black at any exposure; the floor keeps f16 finite.
const LN_EXTINCTION_FLOOR: f32 = -60.0;

struct Texel {
    @location(0) radiance: vec4f,
    @location(1) ln_extinction: vec4f,
}

@fragment
fn fs_main(@builtin(position) position: vec4f) -> Texel {
    let w = frame.panorama_size;
    let view = panorama_direction(atmosphere.mu_horizon, vec2u(position.xy), vec2u(w, w));
    var f = frame;
    f.ambient = light.ambient;
    let air = pixel_air(f, atmosphere, sky_slice, view);
    var out: Texel;
    out.radiance = vec4f(air.radiance * light.exposure, air.cloud_phase);
    out.ln_extinction = vec4f(max(air.ln_extinction, vec3f(LN_EXTINCTION_FLOOR)), 0.0);
    return out;
}
