// The sun, the moon, the planets and the stars, drawn over the dome in the host's pass, after it,
// through the dome's bind group: a quad each (four vertices, two triangles by the index buffer of
// src/passes/frame/sprites.rs: the sun's and the moon's disks, the four planets, then the table's
// stars, of the cells the view sees), around where it is seen, that covers every pixel it lights.
// Indexed and without instances: lavapipe runs its vertex pipeline once per instance (for nine
// thousand instances that cost more than a star lookup in every pixel of the dome), and shades an
// index it has just shaded once.
// Each pixel computes the dome's own value for it with the body in: the disks (the dome's
// shader leaves them out: a chord test and limb darkening that every pixel paid for a few dozen)
// or the star and its COMPANIONS nearest neighbours, with its air, its clouds, its display
// transform and its dither. So every sprite over a pixel writes the value one pass with all
// their light would, and the target keeps the largest (blend max; a target that cannot blend,
// the last): a tone-mapped, dithered 8-bit target gets the same pixel as a float one, with no
// small change added in 8 bits (lavapipe blends an sRGB target in linear 8-bit steps). A
// software rasteriser pays for a few thousand such fragments instead of the bodies' terms in
// every pixel of the dome.
#include "common/dome_bindings.wgsl"

struct StarOut {
    @builtin(position) clip: vec4f,
    // The corner's direction on the plane tangent at the star: interpolated as the dome's and
    // normalised, the pixel's view ray.
    @location(0) direction: vec3f,
    // NDC from where the star is seen, linear on the screen.
    @location(1) @interpolate(linear) offset: vec2f,
    // Irradiance above the air (× star_brightness; 0 for a disk, which the dome's terms draw).
    @location(2) @interpolate(flat) irradiance: vec3f,
    // NDC where the star is seen, its table index, and what its companions' irradiance is
    // multiplied by (star_brightness; 0 for a planet or a disk, which have none).
    @location(3) @interpolate(flat) centre: vec2f,
    @location(4) @interpolate(flat) id: u32,
    @location(5) @interpolate(flat) company: f32,
    // Its ICRS direction.
    @location(6) @interpolate(flat) icrs: vec3f,
}

// Where point p is seen, in NDC (w ≤ 0: behind the camera).
fn seen_clip(p: Point) -> vec4f {
    // ICRS → (east, up, north): the transpose of the rotation; then refracted.
    return frame.view_proj * vec4f(apparent(p.direction * frame.icrs_from_enu), 0.0);
}

// The share of point p's box on the pixel at NDC `pixel`.
fn point_share(p: Point, pixel: vec2f) -> vec3f {
    let c = seen_clip(p);
    let pixels = (pixel - c.xy / c.w) / frame.pixel_size;
    return p.irradiance * (box_share(pixels.x) * box_share(pixels.y) * select(0.0, 1.0, c.w > 0.0));
}

// How far (pixels, along each screen axis) the quad reaches from the star: half the box and half
// a pixel, and 5 % for the projection's curvature over the quad, 1.05 (PSF_WIDTH/2 + 1/2)
// (src/passes/frame/sprites.rs).
const STAR_REACH: f32 = 1.3125;

// The sprites before the table's stars: the sun's and the moon's disks, then the planets.
const DISKS: u32 = 2u;
const PLANETS: u32 = 4u;

// The plane tangent at direction d: two unit vectors across it.
fn tangents(d: vec3f) -> array<vec3f, 2> {
    let t1 = normalize(select(cross(d, vec3f(0.0, 1.0, 0.0)), vec3f(1.0, 0.0, 0.0), abs(d.y) > 0.999));
    return array<vec3f, 2>(t1, cross(d, t1));
}

// The corner's signs along the quad's two axes (corners 0 … 3: −−, +−, −+, ++).
fn corner_signs(corner: u32) -> vec2f {
    return vec2f(select(-1.0, 1.0, (corner & 1u) != 0u), select(-1.0, 1.0, (corner & 2u) != 0u));
}

// Corner `corner` of disk k's sprite (0 the sun, 1 the moon): the square on the plane tangent at
// its centre with sides 2.1·tan(radius), which holds the projection of every direction within the
// radius (at θ from the centre: tan θ from it), 5 % wider for rounding; its pixels are those
// whose rays meet the square, whatever the projection (a plane maps onto the screen by lines).
fn disk_vertex(k: u32, corner: u32) -> StarOut {
    var out = hidden_sprite();
    var centre = frame.sun.xyz;
    var radius = atmosphere.sun_angular_radius;
    var shown = HAS_SUN;
    if (k == 1u) {
        centre = frame.moon.xyz;
        radius = frame.moon_angular_radius;
        shown = HAS_MOON && frame.moon.w > 0.0;
    }
    // Absent, or behind the camera: at 90° or more from the view's axis, outside any view.
    if (!shown || (frame.view_proj * vec4f(centre, 0.0)).w <= 0.0) {
        return out;
    }
    let t = tangents(centre);
    let s = corner_signs(corner) * (1.05 * tan(radius));
    let direction = centre + s.x * t[0] + s.y * t[1];
    let clip = frame.view_proj * vec4f(direction, 0.0);
    out.clip = vec4f(clip.xy, clip.w * frame.far_depth, clip.w);
    out.direction = direction;
    return out;
}

// A sprite that draws nothing: outside the clip volume, no light of its own.
fn hidden_sprite() -> StarOut {
    var out: StarOut;
    out.clip = vec4f(2.0, 2.0, 2.0, 1.0);
    out.direction = vec3f(0.0, 1.0, 0.0);
    out.offset = vec2f(0.0);
    out.irradiance = vec3f(0.0);
    out.centre = vec2f(0.0);
    out.id = 0u;
    out.company = 0.0;
    out.icrs = vec3f(0.0, 0.0, 1.0);
    return out;
}

@vertex
fn vs_main(@builtin(vertex_index) index: u32) -> StarOut {
    let instance = index / 4u;
    let corner = index % 4u;
    if (instance < DISKS) {
        return disk_vertex(instance, corner);
    }
    var out = hidden_sprite();
    var point: Point;
    if (instance < DISKS + PLANETS) {
        point = planet(frame.planets, frame.planet_colours, instance - DISKS);
    } else {
        point = table_star(star_table, instance - DISKS - PLANETS);
        out.id = instance - DISKS - PLANETS;
        out.company = frame.star_brightness;
    }
    // ICRS → (east, up, north): the transpose of the rotation; then refracted.
    let seen = apparent(point.direction * frame.icrs_from_enu);
    let centre = frame.view_proj * vec4f(seen, 0.0);
    // Dark, behind the camera, or wholly below the sky's horizon (a pixel's direction there
    // would be ground).
    if (!(point.irradiance.g > 0.0) || centre.w <= 0.0 || seen.y < atmosphere.mu_horizon - 0.05) {
        return out;
    }
    let ndc = centre.xy / centre.w;
    // The plane tangent at the star and how it maps onto the screen there (the projection's
    // derivative): the corners are the points of that plane at STAR_REACH pixels.
    let t = tangents(seen);
    let t1 = t[0];
    let t2 = t[1];
    let c1 = frame.view_proj * vec4f(t1, 0.0);
    let c2 = frame.view_proj * vec4f(t2, 0.0);
    let j = mat2x2f((c1.xy - ndc * c1.w) / centre.w, (c2.xy - ndc * c2.w) / centre.w);
    let det = determinant(j);
    if (!(abs(det) > 0.0)) {
        return out;
    }
    let target_offset = corner_signs(corner) * STAR_REACH * frame.pixel_size;
    let u = mat2x2f(j[1].y, -j[0].y, -j[1].x, j[0].x) * target_offset * (1.0 / det);
    let direction = seen + u.x * t1 + u.y * t2;
    let clip = frame.view_proj * vec4f(direction, 0.0);
    out.clip = vec4f(clip.xy, clip.w * frame.far_depth, clip.w);
    out.direction = direction;
    out.offset = clip.xy / clip.w - ndc;
    out.irradiance = point.irradiance * frame.star_brightness;
    out.centre = ndc;
    out.icrs = point.direction;
    return out;
}

// point_share of companion `id` at `at`, if it lies within `near` (the cosine) of the sprite's
// star `icrs`: nothing for the dark star that fills a short list, nor for a companion too far
// for both boxes to reach one pixel (a branch every pixel of a sprite takes alike).
fn companion_share(id: u32, at: vec2f, icrs: vec3f, near: f32) -> vec3f {
    let p = table_star(star_table, id);
    if (!(p.irradiance.g > 0.0) || dot(p.direction, icrs) < near) {
        return vec3f(0.0);
    }
    return point_share(p, at);
}

@fragment
fn fs_main(in: StarOut) -> @location(0) vec4f {
    let view = normalize(in.direction);
    // The pixel's solid angle as the dome's, and its share of the boxes.
    let solid_angle = length(cross(dpdx(view), dpdy(view)));
    let pixels = in.offset / frame.pixel_size;
    // The three companions (field::COMPANIONS) unrolled: a loop indexing a vector made NaN of
    // whole pixels on lavapipe (Mesa 22.3).
    let c = table_companions(star_table, in.id);
    let at = in.centre + in.offset;
    // Two sprites' reach along a pixel's diagonal, twice over for the projection's stretch
    // across a wide view: a companion further away lights no pixel of this sprite.
    let reach = 4.0 * STAR_REACH * sqrt(2.0 * solid_angle);
    let cos_reach = 1.0 - 0.5 * reach * reach;
    let near = companion_share(c.x, at, in.icrs, cos_reach) + companion_share(c.y, at, in.icrs, cos_reach)
        + companion_share(c.z, at, in.icrs, cos_reach);
    let received = in.irradiance * (box_share(pixels.x) * box_share(pixels.y)) + near * in.company;
    let star = received / max(solid_angle, 1e-30);
    let f = metered(frame, light);
    let air = dome_air(f, atmosphere, sky_slice, panorama_radiance, panorama_extinction, cloud_sampler, light, view);
    let sky = dome_compose(f, atmosphere, cloud, cloud_layers, cloud_mix, cloud_sampler, view, air);
    return vec4f(target_value(f, sky.radiance + sky.star_gain * star, vec2u(in.clip.xy)), 1.0);
}
