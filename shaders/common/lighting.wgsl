// The sky's light for the host's scene, as frame/lighting.wgsl writes it once a frame: include this
// file in your own shader, bind `SkyRenderer::lighting_buffer()` as a uniform, and light with
// `sky_irradiance(lighting, normal)` (the sky, clouds included), `lighting.sun.rgb` along
// `lighting.sun_direction.xyz` and `lighting.moon.rgb` along `lighting.moon_direction.xyz`.
// Directions are the sky's (east, up, north) axes. Mirror: src/frame/lighting.rs, where the
// choices are explained.
//
// One unit for everything skydome hands a host: the exposed colour, linear sRGB (Rec. 709
// primaries) white-balanced to the scene (`render.white_balance`), with the luminance Y of the
// spectrum in W·m⁻²·nm⁻¹ (irradiance) or W·m⁻²·sr⁻¹·nm⁻¹ (radiance), times `exposure` — the
// unit of the dome's pixels on an HDR target and of the aerial volume's in-scattering. A white
// Lambert surface facing the sun shows `sun.rgb / π` next to the sky; `colour` and `exposure`
// give the physical samples back.

// Keep in sync with `SkyLighting` in src/frame/lighting.rs.
struct SkyLighting {
    // The sky's exposed irradiance on normal n is Σ sh[j].rgb · sh9(n)[j].
    sh: array<vec4f, 9>,
    // The sun's and the moon's exposed irradiance at the viewer, on a surface facing them (zero
    // once set, and the moon's without a moon).
    sun: vec4f,
    moon: vec4f,
    // Unit directions towards them; w is 1 while the disk is above the viewer's horizon.
    sun_direction: vec4f,
    moon_direction: vec4f,
    // The sky's exposed irradiance on a horizontal surface.
    horizontal: vec4f,
    // The matrix every colour carries: the model's samples (680, 550, 440 nm) to
    // white-balanced linear sRGB (its inverse gives the samples back).
    colour: mat3x3f,
    // The multiplier every value carries (the meter's: auto exposure, or the fixed one).
    exposure: f32,
}

// The nine real spherical harmonics of bands 0-2 at unit d (orthonormal over the sphere).
fn sh9(d: vec3f) -> array<f32, 9> {
    let c0 = 0.28209479;
    let c1 = 0.48860251;
    let c2 = 1.09254843;
    let c20 = 0.31539157;
    return array<f32, 9>(
        c0,
        c1 * d.y, c1 * d.z, c1 * d.x,
        c2 * d.x * d.y, c2 * d.y * d.z, c20 * (3.0 * d.z * d.z - 1.0), c2 * d.x * d.z,
        0.5 * c2 * (d.x * d.x - d.y * d.y),
    );
}

// The sky's irradiance on a surface of unit normal n.
fn sky_irradiance(lighting: SkyLighting, n: vec3f) -> vec3f {
    let y = sh9(n);
    let sh = lighting.sh;
    return sh[0].rgb * y[0] + sh[1].rgb * y[1] + sh[2].rgb * y[2] + sh[3].rgb * y[3]
        + sh[4].rgb * y[4] + sh[5].rgb * y[5] + sh[6].rgb * y[6] + sh[7].rgb * y[7]
        + sh[8].rgb * y[8];
}
