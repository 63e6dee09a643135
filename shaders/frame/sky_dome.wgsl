// The dome: the paper's hemisphere (and its mirror image below the horizon for the ground),
// drawn at infinity around the camera. The vertex positions are points on the unit sphere; the
// fragment shader normalises the interpolated position, which is exactly the pixel's view ray,
// and shades it: a 15° mesh carries no shading, so it cannot alias the sun or the Mie peak. The
// air comes from the panorama, baked when the scene changes: per pixel there remain two filtered
// fetches, the clouds and the display. The sun's and the moon's disks, the planets and the stars
// are sprites drawn over the dome (frame/sprites.wgsl), but under VERTEX_AIR, where the dome draws
// the disks itself (a sprite's own air would not match the interpolated one around it).
// Under VERTEX_AIR (the paper's own choice, kept for comparison) the air is evaluated at the
// vertices instead and interpolated across the triangles.
#include "common/dome_bindings.wgsl"

struct VertexOut {
    @builtin(position) clip: vec4f,
    @location(0) direction: vec3f,
    // VERTEX_AIR: the vertex's air (Air.radiance, .ln_extinction, .cloud_phase).
    @location(1) radiance: vec3f,
    @location(2) ln_extinction: vec3f,
    @location(3) cloud_phase: f32,
}

@vertex
fn vs_main(@location(0) position: vec3f) -> VertexOut {
    var out: VertexOut;
    // A direction (w = 0): no translation of the host's view reaches it.
    let clip = frame.view_proj * vec4f(position, 0.0);
    // At the far plane (z = w, depth test LessEqual; under reverse Z z = 0, GreaterEqual):
    // behind everything a host renderer draws.
    out.clip = vec4f(clip.xy, clip.w * frame.far_depth, clip.w);
    out.direction = position;
    if (VERTEX_AIR) {
        let air = pixel_air(metered(frame, light), atmosphere, sky_slice, position);
        out.radiance = air.radiance;
        out.ln_extinction = air.ln_extinction;
        out.cloud_phase = air.cloud_phase;
    }
    return out;
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4f {
    let view = normalize(in.direction);
    let f = metered(frame, light);
    let air = vertex_or_dome_air(f, in, view);
    let radiance = dome_compose(f, atmosphere, cloud, cloud_layers, cloud_mix, cloud_sampler, view, air).radiance;
    return vec4f(target_value(f, radiance, vec2u(in.clip.xy)), 1.0);
}

// The pixel's air: interpolated from the vertices (VERTEX_AIR) or the dome's own.
fn vertex_or_dome_air(f: FrameParams, in: VertexOut, view: vec3f) -> Air {
    if (VERTEX_AIR) {
        return Air(in.radiance, in.ln_extinction, in.cloud_phase, light.sun.rgb, light.moon.rgb);
    }
    return dome_air(f, atmosphere, sky_slice, panorama_radiance, panorama_extinction, cloud_sampler, light, view);
}
