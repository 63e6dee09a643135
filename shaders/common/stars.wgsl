// The stars of the catalogue and the planets as the dome's sprites draw them (frame/sky_dome.wgsl;
// CPU mirror: src/stars/field.rs, where the choices are explained): each a box PSF_WIDTH pixels
// wide on the screen, integrated over the pixel, so that it keeps its energy wherever it falls
// on the pixel grid.

// Keep in sync with src/stars/field.rs.
const PSF_WIDTH: f32 = 1.5;
const STAR_TABLE_WIDTH: u32 = 1024u;
const RATIO_STOPS: f32 = 4.0;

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

// Refraction (rad) at true altitude h (rad): astro::refraction, Sæmundsson's formula.
fn refraction(altitude: f32) -> f32 {
    let h = max(degrees(altitude), -1.0);
    return radians(1.02 / 60.0) / tan(radians(h + 10.3 / (h + 5.11)));
}

// v (true, east-up-north) raised by the refraction at its altitude: where it is seen
// (stars::apparent). Turned by the refraction towards the zenith in its vertical plane, not
// rebuilt from its altitude's sine and cosine: GPUs approximate asin (lavapipe by about 10⁻⁴
// rad, a third of a pixel's share here), which then only enters the refraction itself.
fn apparent(v: vec3f) -> vec3f {
    let r = refraction(asin(clamp(v.y, -1.0, 1.0)));
    let horizontal = length(v.xz);
    if (!(horizontal > 1e-9)) {
        return v;
    }
    // The unit vector square to v in its vertical plane, towards the zenith.
    let up = (vec3f(0.0, 1.0, 0.0) - v.y * v) / horizontal;
    return v * cos(r) + up * sin(r);
}

// The share of a box centred u pixels from the pixel's centre that falls on the pixel.
fn box_share(u: f32) -> f32 {
    let w = 0.5 * PSF_WIDTH;
    return max(min(0.5, u + w) - max(-0.5, u - w), 0.0) / PSF_WIDTH;
}

// A point of light: its ICRS direction and its irradiance above the air at the three
// wavelengths (W/m²/nm).
struct Point {
    direction: vec3f,
    irradiance: vec3f,
}

fn star_texel(table: texture_2d<u32>, k: u32) -> vec4u {
    return textureLoad(table, vec2i(i32(k % STAR_TABLE_WIDTH), i32(k / STAR_TABLE_WIDTH)), 0);
}

// Star `id` of the table (its first texel): its direction, its 550 nm irradiance and its
// colour, packed.
fn table_star(table: texture_2d<u32>, id: u32) -> Point {
    let t = star_texel(table, 2u * id);
    let e = bitcast<f32>(t.z);
    let colour = vec3f(unpack_ratio(t.w), 1.0, unpack_ratio(t.w >> 16u));
    return Point(oct_decode(bitcast<vec2f>(t.xy)), e * colour);
}

// The three nearest stars of star `id` (its second texel; field::COMPANIONS): a dark star where
// it has fewer.
fn table_companions(table: texture_2d<u32>, id: u32) -> vec3u {
    return star_texel(table, 2u * id + 1u).xyz;
}

// Planet k of the frame's (FrameParams.planets, .planet_colours).
fn planet(planets: array<vec4f, 4>, colours: array<vec4f, 2>, k: u32) -> Point {
    let p = planets[k];
    let c = colours[k / 2u];
    let ratios = select(c.xy, c.zw, k % 2u == 1u);
    return Point(p.xyz, p.w * vec3f(ratios.x, 1.0, ratios.y));
}
