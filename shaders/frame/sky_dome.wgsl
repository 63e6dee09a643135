// The dome: the paper's hemisphere (and its mirror image below the horizon for the ground),
// drawn at infinity around the camera. The vertex positions are points on the unit sphere; the
// fragment shader normalises the interpolated position, which is exactly the pixel's view ray,
// and shades it: a 15° mesh carries no shading, so it cannot alias the sun or the Mie peak. The
// air comes from the panorama, baked when the scene changes: per pixel there remain two filtered
// fetches, the sun disk, the moon and stars where the scene has them, the clouds and the display.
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
    // The pixel's footprint in the stars' frame (ICRS, refraction undone), in uniform control
    // flow: the stars' boxes are integrated over it.
    let sky = frame.icrs_from_enu * raise(view, -1.0);
    let sky_dx = dpdx(sky);
    let sky_dy = dpdy(sky);
    let solid_angle = length(cross(dpdx(view), dpdy(view)));
    let f = metered(frame, light);
    var air: Air;
    if (VERTEX_AIR) {
        air = Air(in.radiance, in.ln_extinction, in.cloud_phase, light.sun.rgb, light.moon.rgb);
    } else {
        air = dome_air(f, atmosphere, sky_slice, panorama_radiance, panorama_extinction, cloud_sampler, light, view);
    }
    var stars = vec3f(0.0);
    // The stars behind the sky's air only (below its horizon the ground hides them).
    if (HAS_STARS && HAS_DISKS && view.y >= atmosphere.mu_horizon) {
        stars = star_light(star_cells, star_table, sky, sky_dx, sky_dy, solid_angle, f.planets, f.planet_colours) * f.star_brightness;
    }
    let radiance = dome_compose(f, atmosphere, cloud, cloud_layers, cloud_mix, cloud_sampler, view, air, stars);
    if (frame.output == OUTPUT_LINEAR) {
        // An HDR target gets the exposed colour (linear sRGB × exposure), the unit of everything
        // skydome hands a host (SkyLighting, the aerial volume): mid-grey near 0.18 by day and
        // by night alike, so a night sky keeps its 11 bits in a half float.
        // Clamped to what the target holds: the sun's disk would overflow a half float.
        return vec4f(min(to_colour(f.colour, radiance * f.exposure), vec3f(f.linear_max)), 1.0);
    }
    let srgb = display_srgb(f, radiance, vec2u(in.clip.xy));
    if (frame.output == OUTPUT_UNORM) {
        return vec4f(srgb, 1.0);
    }
    // A *Srgb target encodes again: hand it linear values.
    return vec4f(srgb_to_linear(srgb), 1.0);
}
