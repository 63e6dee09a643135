// The sky's light for the host's scene, as frame/lighting.wgsl writes it once a frame: include this
// file in your own shader, bind `SkyRenderer::lighting_buffer()` as a uniform, and light with
// `sky_irradiance(lighting, normal)` (the sky, clouds included), `lighting.sun_rgb` and
// `lighting.moon_rgb` along their directions. Directions are the sky's (east, up, north) axes.
// Mirror: src/render/lighting.rs, where the choices are explained.

// Keep in sync with `SkyLighting` in src/render/lighting.rs. W·m⁻²·nm⁻¹ at 680, 550, 440 nm,
// unless _rgb (the three as linear R, G, B times the exposure, as the dome displays them).
struct SkyLighting {
    // The sky's irradiance on normal n is Σ sh[j].rgb · sh9(n)[j].
    sh: array<vec4f, 9>,
    // The sun's and the moon's irradiance at the viewer, on a surface facing them.
    sun: vec4f,
    moon: vec4f,
    sun_rgb: vec4f,
    moon_rgb: vec4f,
    // The sky's irradiance on a horizontal surface.
    horizontal: vec4f,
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
