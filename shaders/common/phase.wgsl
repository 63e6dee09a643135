// Phase functions. Mirror of src/model/phase.rs.
// They take 1 − cos γ: near the sun it comes from the chord |v − s|²/2, which keeps the
// Henyey–Greenstein peak exact in f32 where 1 − cos γ would cancel.

const PI: f32 = 3.14159265358979;

fn phase_rayleigh(one_minus_cos: f32) -> f32 {
    let c = 1.0 - one_minus_cos;
    return 3.0 / (16.0 * PI) * (1.0 + c * c);
}

// (1 − g²) / (4π (1 + g² − 2g cos γ)^{3/2}), with 1 + g² − 2g cos γ = (1 − g)² + 2g(1 − cos γ).
fn phase_henyey_greenstein(one_minus_cos: f32, g: f32) -> f32 {
    let denom = max((1.0 - g) * (1.0 - g) + 2.0 * g * one_minus_cos, 1e-12);
    return (1.0 - g * g) / (4.0 * PI * denom * sqrt(denom));
}

// The haze's phase: (1 − share)·φHG(g) + share·φHG(g2), each lobe with the phase mode's factor
// (a share of 0 is the lobe of g alone).
fn phase_mie(one_minus_cos: f32, g: f32, g2: f32, share: f32, mode: u32) -> f32 {
    let first = phase_mode_factors(mode, g).y * phase_henyey_greenstein(one_minus_cos, g);
    let second = phase_mode_factors(mode, g2).y * phase_henyey_greenstein(one_minus_cos, g2);
    return (1.0 - share) * first + share * second;
}

// (Rayleigh, Mie) factors of the paper's printed constants relative to the normalised ones.
fn phase_mode_factors(mode: u32, g: f32) -> vec2f {
    if (mode == 1u) {
        return vec2f(16.0, (1.0 - g) / (1.0 + g));
    }
    return vec2f(1.0, 1.0);
}
