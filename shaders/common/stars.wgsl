// The stars of the catalogue, found through the grid of src/stars/field.rs (its CPU mirror,
// where the choices are explained), and the planets: each a box PSF_WIDTH pixels wide on the
// screen, integrated over the pixel, so that it keeps its energy wherever it falls on the grid.

// Keep in sync with src/stars/mod.rs.
const PSF_WIDTH: f32 = 1.5;
const STAR_TABLE_WIDTH: u32 = 1024u;
const RATIO_STOPS: f32 = 4.0;
// cos 3.6°: how near a point must be to light a pixel (a box of PSF_WIDTH pixels of up to 1°).
const NEAR: f32 = 0.998;

// A colour ratio from 16 bits of its logarithm (stars::unpack_ratio).
fn unpack_ratio(bits: u32) -> f32 {
    return exp2((f32(bits & 0xffffu) / 65535.0 - 0.5) * (2.0 * RATIO_STOPS));
}

// Octahedral map [−1, 1]² → unit vector (oct_decode).
fn oct_decode(e: vec2f) -> vec3f {
    var v = vec3f(e, 1.0 - abs(e.x) - abs(e.y));
    let t = max(-v.z, 0.0);
    v.x += select(t, -t, v.x >= 0.0);
    v.y += select(t, -t, v.y >= 0.0);
    return normalize(v);
}

fn oct_encode(v: vec3f) -> vec2f {
    let p = v.xy / (abs(v.x) + abs(v.y) + abs(v.z));
    if (v.z >= 0.0) {
        return p;
    }
    return (1.0 - abs(p.yx)) * select(vec2f(-1.0), vec2f(1.0), p >= vec2f(0.0));
}

// Refraction (rad) at true altitude h (rad): astro::refraction, Sæmundsson's formula.
fn refraction(altitude: f32) -> f32 {
    let h = max(degrees(altitude), -1.0);
    return radians(1.02 / 60.0) / tan(radians(h + 10.3 / (h + 5.11)));
}

// v raised by `sign` times the refraction at its altitude (stars::raise).
fn raise(v: vec3f, sign: f32) -> vec3f {
    let altitude = asin(clamp(v.y, -1.0, 1.0));
    let h = altitude + sign * refraction(altitude);
    let across = v.xz / max(length(v.xz), 1e-9) * cos(h);
    return vec3f(across.x, sin(h), across.y);
}

// The share of a box centred u pixels from the pixel's centre that falls on the pixel.
fn box_share(u: f32) -> f32 {
    let w = 0.5 * PSF_WIDTH;
    return max(min(0.5, u + w) - max(-0.5, u - w), 0.0) / PSF_WIDTH;
}

// What the pixel looking along `view` receives of a point of light in direction `dir` with
// irradiance e at 550 nm and `colour` (the three over the 550 nm one): `inverse` takes its
// offset, projected on the pixel's steps dx and dy, to pixels. All in the catalogue's frame
// (ICRS), refraction undone.
fn point_share(dir: vec3f, e: f32, colour: vec3f, view: vec3f, dx: vec3f, dy: vec3f, inverse: mat2x2f) -> vec3f {
    let d = dir - view;
    let ab = inverse * vec2f(dot(dx, d), dot(dy, d));
    // Only a point within NEAR of the pixel: the offset's projection on the pixel's plane is
    // small near the antipode too.
    let ahead = select(0.0, 1.0, dot(dir, view) > NEAR);
    return colour * (e * ahead * box_share(ab.x) * box_share(ab.y));
}

// point_share of planet `p` (direction, irradiance) of `colour`, computed only near it: every
// pixel but a few skips it (a branch that is coherent over the screen).
fn planet_share(p: vec4f, colour: vec3f, view: vec3f, dx: vec3f, dy: vec3f, inverse: mat2x2f) -> vec3f {
    if (dot(p.xyz, view) <= NEAR) {
        return vec3f(0.0);
    }
    return point_share(p.xyz, p.w, colour, view, dx, dy, inverse);
}

// point_share of star `id` of the table.
fn star_share(table: texture_2d<u32>, id: u32, view: vec3f, dx: vec3f, dy: vec3f, inverse: mat2x2f) -> vec3f {
    let t = textureLoad(table, vec2i(i32(id % STAR_TABLE_WIDTH), i32(id / STAR_TABLE_WIDTH)), 0);
    let colour = vec3f(unpack_ratio(t.w), 1.0, unpack_ratio(t.w >> 16u));
    return point_share(oct_decode(bitcast<vec2f>(t.xy)), bitcast<f32>(t.z), colour, view, dx, dy, inverse);
}

// The stars' and the planets' radiance above the atmosphere in a pixel of solid angle
// `solid_angle` (as seen) whose centre looks along `view` in the catalogue's frame (ICRS,
// refraction undone: raise(·, −1) turned by icrs_from_enu) and whose neighbours look dx and dy
// further there. `cells` is the grid (four star indices per cell, brightest first, 0 for an
// empty slot: star 0 is dark), `table` the stars; `planets` and `colours` as FrameParams has
// them.
fn star_light(cells: texture_2d<u32>, table: texture_2d<u32>, view: vec3f, dx: vec3f, dy: vec3f, solid_angle: f32, planets: array<vec4f, 4>, colours: array<vec4f, 2>) -> vec3f {
    // The pixel's steps' Gram matrix, inverted: a point's offset in pixels.
    let g = vec3f(dot(dx, dx), dot(dx, dy), dot(dy, dy));
    let det = g.x * g.z - g.y * g.y;
    if (!(det > 0.0 && solid_angle > 0.0)) {
        return vec3f(0.0);
    }
    let inverse = mat2x2f(g.z, -g.y, -g.y, g.x) * (1.0 / det);
    var total = planet_share(planets[0], vec3f(colours[0].x, 1.0, colours[0].y), view, dx, dy, inverse)
        + planet_share(planets[1], vec3f(colours[0].z, 1.0, colours[0].w), view, dx, dy, inverse)
        + planet_share(planets[2], vec3f(colours[1].x, 1.0, colours[1].y), view, dx, dy, inverse)
        + planet_share(planets[3], vec3f(colours[1].z, 1.0, colours[1].w), view, dx, dy, inverse);
    let n = textureDimensions(cells).x;
    let e = oct_encode(view);
    let cell = vec2i(min(vec2u((e * 0.5 + 0.5) * f32(n)), vec2u(n - 1u)));
    let slots = textureLoad(cells, cell, 0);
    if (slots.x != 0u) {
        // The four slots unrolled and all read (an empty one holds star 0, which is dark): a
        // loop indexing the vector made NaN of whole cells on lavapipe (Mesa 22.3), and skipping
        // the empty ones by branches saved nothing there.
        total += star_share(table, slots.x, view, dx, dy, inverse)
            + star_share(table, slots.y, view, dx, dy, inverse)
            + star_share(table, slots.z, view, dx, dy, inverse)
            + star_share(table, slots.w, view, dx, dy, inverse);
    }
    return total / solid_angle;
}
