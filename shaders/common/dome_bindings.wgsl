// The dome's bind group (src/render/sky.rs builds its layout): the sky dome's fragment shader
// and the light probe, which composes the same sky, read the same resources.
#include "common/shading.wgsl"

@group(0) @binding(0) var<uniform> atmosphere: AtmosphereParams;
@group(0) @binding(1) var sky_slice: texture_2d<f32>;
@group(0) @binding(2) var cloud_layers: texture_2d<f32>;
@group(0) @binding(3) var<uniform> cloud: CloudParams;
@group(0) @binding(4) var<uniform> frame: FrameParams;
@group(0) @binding(5) var cloud_sampler: sampler;
// The meter pass's output (frame/meter.wgsl): this frame's lights and exposure.
@group(0) @binding(6) var<uniform> light: SkyLight;
// The air around the viewer, baked when the scene changes (frame/panorama.wgsl; PANORAMA).
@group(0) @binding(7) var panorama_radiance: texture_2d<f32>;
@group(0) @binding(9) var panorama_extinction: texture_2d<f32>;
// This frame's mix of the cloud layers (clouds/shade.wgsl; PREMIXED_CLOUDS).
@group(0) @binding(8) var cloud_mix: texture_2d<f32>;
// The star table (src/stars/field.rs, common/stars.wgsl): per star its direction, irradiance and
// colour, packed.
@group(0) @binding(10) var star_table: texture_2d<u32>;
