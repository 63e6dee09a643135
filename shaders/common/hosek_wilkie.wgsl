// Hošek and Wilkie (2012), the analytic spectral sky model. Mirror of
// src/model/hosek_wilkie/mod.rs, where the data, its licence and the fit's domain are explained.
// The CPU evaluates the four bands' coefficients for the frame's sun (`packed`); the shader
// evaluates their distribution per pixel, the four bands at once.

// `k`: rows 0-8 the coefficients A, B, C, D, E, F, G, I, H of the four bands (one per lane),
// rows 9-11 each channel's weights of the bands times their radiance scale.
fn hosek_wilkie_sky(k: array<vec4f, 12>, view: vec3f, sun: vec3f) -> vec3f {
    let cos_theta = max(view.y, 0.0);
    // γ and 1 − cos γ from the chord |view − sun| (exact near the sun, where acos(dot) and
    // 1 + H² − 2H cos γ lose their digits in f32).
    let chord2 = dot(view - sun, view - sun);
    let gamma = 2.0 * asin(min(0.5 * sqrt(chord2), 1.0));
    let cos_gamma = 1.0 - 0.5 * chord2;
    let h = k[8];
    // 1 + H² − 2H cos γ = (1 − H)² + H·chord²: zero only for H = 1 towards the sun (the
    // mirror's floor). Its 3/2 power as b·√b (pow is exp2(1.5·log2 b), coarse on some GPUs).
    let b = max((1.0 - h) * (1.0 - h) + h * chord2, vec4f(1e-6));
    let chi = (1.0 + cos_gamma * cos_gamma) / (b * sqrt(b));
    let f = (1.0 + k[0] * exp(k[1] / (cos_theta + 0.01)))
        * (k[2] + k[3] * exp(k[4] * gamma) + k[5] * (cos_gamma * cos_gamma) + k[6] * chi + k[7] * sqrt(cos_theta));
    return max(vec3f(dot(f, k[9]), dot(f, k[10]), dot(f, k[11])), vec3f(0.0));
}
