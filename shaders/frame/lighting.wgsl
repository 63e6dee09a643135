// The sky's light for the host's scene, once a frame, from the same sky the dome draws: the
// dome's bindings and composition (the air from the panorama or per pixel, the clouds of this
// frame), with the sun and moon disks compiled out (they reach the host as the directional
// lights). The radiance of LIGHTING_ROWS × LIGHTING_COLUMNS directions (Gauss–Legendre rows in the up
// component, equal azimuth steps) is projected onto second-order spherical harmonics and convolved with the clamped cosine, so that
// sky_irradiance(lighting, n) is the irradiance on a surface of normal n. `main`: a workgroup per
// row, whose invocations sum its columns and reduce them in a tree; `finish`: the rows summed
// and the output written (two dispatches, so the rows spread over every core). While only the
// clouds' drift changes the sky, a frame measures a quarter of the rows (from `first_row`) and
// sums them with the others' last values (src/render/sky.rs). Mirror:
// src/frame/lighting.rs (directions, basis, projection; its f64 reference).
// The dome's bind group, its frame (binding 4) at the probe's slot of the view ring.
#include "common/dome_bindings.wgsl"
#include "common/lighting.wgsl"

// The probe's own group: its output, each row's sums between the two entry points (kept from
// frame to frame), and the first row this frame's workgroups measure.
@group(1) @binding(0) var<storage, read_write> lighting: SkyLighting;
@group(1) @binding(1) var<storage, read_write> rows: array<array<vec4f, 9>>;
// Keep in sync with `LightingRows` in src/passes/frame/lighting.rs.
struct LightingRows {
    first_row: u32,
    // To a uniform's 16 bytes.
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
}
@group(1) @binding(2) var<uniform> lighting_rows: LightingRows;

// From src/frame/lighting.rs (lighting_rule_define, one source): LIGHTING_ROWS, LIGHTING_COLUMNS and
// LIGHTING_NODES, the rows' (up, dμ weight).
{{LIGHTING_RULE}}

const THREADS: u32 = 64u;
var<workgroup> partial: array<array<vec3f, 9>, THREADS>;

// The k-th direction: its row's node (up), its column's azimuth from north through east at the
// middle of its step.
fn lighting_direction(k: u32) -> vec3f {
    let row = k / LIGHTING_COLUMNS;
    let column = k % LIGHTING_COLUMNS;
    let up = LIGHTING_NODES[row].x;
    let azimuth = 2.0 * PI * (f32(column) + 0.5) / f32(LIGHTING_COLUMNS);
    let side = sqrt(max(1.0 - up * up, 0.0));
    return vec3f(side * sin(azimuth), up, side * cos(azimuth));
}

@compute @workgroup_size(64)
fn main(@builtin(workgroup_id) group: vec3u, @builtin(local_invocation_index) i: u32) {
    let row = lighting_rows.first_row + group.x;
    let f = metered(frame, light);
    var sum: array<vec3f, 9>;
    for (var column = i; column < LIGHTING_COLUMNS; column += THREADS) {
        let view = lighting_direction(row * LIGHTING_COLUMNS + column);
        let air = dome_air(f, atmosphere, sky_slice, panorama_radiance, panorama_extinction, cloud_sampler, light, view);
        let radiance = dome_compose(f, atmosphere, cloud, cloud_layers, cloud_mix, cloud_sampler, view, air).radiance;
        var y = sh9(view);
        for (var j = 0u; j < 9u; j++) {
            sum[j] += radiance * y[j];
        }
    }
    partial[i] = sum;
    workgroupBarrier();
    for (var half = THREADS / 2u; half > 0u; half /= 2u) {
        if (i < half) {
            for (var j = 0u; j < 9u; j++) {
                partial[i][j] += partial[i + half][j];
            }
        }
        workgroupBarrier();
    }
    if (i == 0u) {
        let weight = LIGHTING_NODES[row].y;
        for (var j = 0u; j < 9u; j++) {
            rows[row][j] = vec4f(partial[0][j] * weight, 0.0);
        }
    }
}

@compute @workgroup_size(1)
fn finish() {
    // A direction stands for its row's dμ weight times the azimuth step; the clamped cosine's
    // bands are π, 2π/3, π/4.
    let weight = 2.0 * PI / f32(LIGHTING_COLUMNS);
    var out: SkyLighting;
    for (var j = 0u; j < 9u; j++) {
        var sum = vec3f(0.0);
        for (var row = 0u; row < LIGHTING_ROWS; row++) {
            sum += rows[row][j].rgb;
        }
        var cosine = PI / 4.0;
        if (j == 0u) {
            cosine = PI;
        } else if (j < 4u) {
            cosine = 2.0 * PI / 3.0;
        }
        out.sh[j] = vec4f(sum * weight * cosine, 0.0);
    }
    // Everything in the exposed unit of common/lighting.wgsl, as the dome's HDR pixels.
    for (var j = 0u; j < 9u; j++) {
        // Coefficients, not colours: the matrix alone (a harmonic may be negative).
        out.sh[j] = vec4f(light.colour * out.sh[j].rgb * light.exposure, 0.0);
    }
    out.sun = vec4f(exposed(light, light.sun.rgb), 0.0);
    out.moon = vec4f(exposed(light, light.moon.rgb), 0.0);
    out.sun_direction = vec4f(frame.sun.xyz, f32(frame.sun.y >= atmosphere.mu_horizon));
    let moon_up = frame.moon.w > 0.0 && frame.moon.y >= atmosphere.mu_horizon;
    out.moon_direction = vec4f(frame.moon.xyz, f32(moon_up));
    out.horizontal = vec4f(sky_irradiance(out, vec3f(0.0, 1.0, 0.0)), 0.0);
    out.colour = light.colour;
    out.exposure = light.exposure;
    lighting = out;
}
