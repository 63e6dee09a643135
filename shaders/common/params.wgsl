// The atmosphere and LUT-axis constants shared by every pass.
// Keep in sync with `AtmosphereParams` in src/passes/params.rs (its layout is asserted there).
// Colour vectors: rgb at 680, 550, 440 nm; `a` unused. Lengths in metres, coefficients in 1/m.
struct AtmosphereParams {
    rayleigh_scattering: vec4f,
    mie_scattering: vec4f,
    // Mie scattering + Mie absorption.
    mie_extinction: vec4f,
    sun_irradiance: vec4f,
    // Ozone absorption at the peak of its tent (physical tier).
    ozone_absorption: vec4f,
    planet_radius: f32,
    viewer_radius: f32,
    viewer_altitude: f32,
    rayleigh_height: f32,
    mie_height: f32,
    // Reference-layer thickness that spaces the LUT texels (src/lut/mapping.rs).
    mapping_height: f32,
    mu_horizon: f32,
    mu_sun_min: f32,
    mie_g: f32,
    sun_angular_radius: f32,
    // 0: normalised phase functions, 1: the paper's constants.
    phase_mode: u32,
    // Texels per half of the view axis, and along the sun axis above the horizon.
    view_half: u32,
    sun_size: u32,
    // Physical tier: top of the atmosphere above the ground, the sun zenith of the last texel
    // above the horizon, texels of the twilight tail and of the azimuth axis (1: none).
    atmosphere_height: f32,
    sun_theta_last: f32,
    twilight_size: u32,
    azimuth_size: u32,
    // Ray-march steps along view rays and the optical-depth table's rays, and along each
    // direction of the multiple-scattering table's sphere integral (its directions are
    // constants of physical/multiple.wgsl).
    steps: u32,
    multiple_steps: u32,
    // 1 for the physical tier's LUTs: azimuth slices, a multiple-scattering LUT, and the sun's
    // visibility already inside the in-scattering.
    physical: u32,
    // Preetham's turbidity, clamped into his fit's range.
    turbidity: f32,
    // The haze's second phase lobe (phase_mie): its asymmetry and its share of the scattering.
    mie_g2: f32,
    mie_g2_share: f32,
    // The haze phase's δ-M forward peak of the physical tier's band passes (bands::forward_peak),
    // else 0.
    mie_forward: f32,
    // The ground's Lambert albedo: the physical tier bounces its light into the multiple
    // scattering.
    ground_albedo: vec4f,
}
