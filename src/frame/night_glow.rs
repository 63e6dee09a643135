//! The natural light of a moonless night sky: airglow (the upper atmosphere's chemiluminescence,
//! a layer about 90 km up) and the integrated light of the stars too faint to draw, what a dark
//! site measures at the zenith as 21.5–22 V mag/arcsec². Mirror of `night_glow` in
//! `shaders/common/shading.wgsl`.
//!
//! - Brightness: `render.night_glow` gives the zenith's V surface brightness (default 21.9, La
//!   Palma's dark-time zenith); a town's light raises it (about 19 in a suburb). Its colour is
//!   the dark-sky spectrum of Benn & Ellison (1998, *La Palma Technical Note* 115): B = 22.7,
//!   V = 21.9, R = 21.0 mag/arcsec², taken through each band's zero point (Bessell, Castelli &
//!   Plez 1998: 6.32, 3.631 and 2.177·10⁻¹¹ W·m⁻²·nm⁻¹) to the model's 440, 550 and 680 nm
//!   (R's 640 nm standing for 680).
//! - Towards the horizon a line of sight crosses more of the emitting layer: van Rhijn's factor
//!   `1/√(1 − (R/(R + h))² sin² z)`, h = 90 km, up to 6 at the horizon; the air in front dims it
//!   by its extinction as it dims the stars.
//! - It is part of the air's light: it reaches the panorama, the meter (exposure, the ambient
//!   light of ground and clouds) and `SkyLighting`. Clouds pass it as they pass the air's light
//!   (a share `cloud_height/HR` in front of them), an approximation for a layer that lies far
//!   above them.

/// Height of the airglow layer, m.
pub const LAYER_HEIGHT: f64 = 90_000.0;
/// Square arcseconds in a steradian.
const ARCSEC2_PER_SR: f64 = 4.254_517e10;
/// The dark sky's R − V and B − V (Benn & Ellison 1998) and the bands' zero points over V's.
const COLOUR: [(f64, f64); 3] = [(21.0 - 21.9, 2.177 / 3.631), (0.0, 1.0), (22.7 - 21.9, 6.32 / 3.631)];

/// The zenith's radiance at 680, 550 and 440 nm, W·m⁻²·sr⁻¹·nm⁻¹, for a V surface brightness
/// of `magnitude` mag/arcsec².
#[must_use]
pub fn zenith_radiance(magnitude: f64) -> [f64; 3] {
    let v = crate::stars::V_ZERO_POINT * 10f64.powf(-0.4 * magnitude) * ARCSEC2_PER_SR;
    COLOUR.map(|(dm, zero)| v * zero * 10f64.powf(-0.4 * dm))
}

/// `(R/(R + h))²` of the layer over a planet of radius `planet_radius` (m): what van Rhijn's
/// factor needs (the GPU gets it as `night_glow.w`).
#[must_use]
pub fn layer_ratio(planet_radius: f64) -> f64 {
    (planet_radius / (planet_radius + LAYER_HEIGHT)).powi(2)
}

/// The glow's radiance in `view` (unit, y up) above the atmosphere's extinction, for the zenith
/// radiance `zenith` and [`layer_ratio`] `ratio`; 0 below the mathematical horizon.
#[must_use]
pub fn glow(zenith: [f64; 3], ratio: f64, view: [f64; 3]) -> [f64; 3] {
    if view[1] < 0.0 {
        return [0.0; 3];
    }
    let sin2 = 1.0 - view[1] * view[1];
    let van_rhijn = 1.0 / (1.0 - ratio * sin2).sqrt();
    zenith.map(|l| l * van_rhijn)
}

/// [`glow`] of `params`' sky in `view`, dimmed by the air's `extinction` along it.
#[must_use]
pub fn seen(params: &crate::scene::SkyParams, view: [f64; 3], extinction: [f64; 3]) -> [f64; 3] {
    let zenith = zenith_radiance(f64::from(params.render.night_glow));
    let l = glow(zenith, layer_ratio(params.atmosphere.planet_radius), view);
    std::array::from_fn(|c| l[c] * extinction[c])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_dark_zenith_and_its_horizon() {
        // 21.9 V mag/arcsec²: 3.631e-11 · 10^(−8.76) · 4.2545e10 = 2.68e-9 W/m²/sr/nm at 550 nm.
        let z = zenith_radiance(21.9);
        assert!((z[1] / 2.685e-9 - 1.0).abs() < 0.01, "{z:?}");
        // Redder than sunlight, as airglow's red and near-infrared lines make it.
        assert!(z[0] > z[1] && z[2] < z[1]);
        // van Rhijn at the horizon for Earth: 1/√(1 − (6360/6450)²) ≈ 6.0.
        let h = glow(z, layer_ratio(6_360_000.0), [1.0, 0.0, 0.0]);
        assert!((h[1] / z[1] - 6.0).abs() < 0.1, "{}", h[1] / z[1]);
        assert_eq!(glow(z, 0.5, [0.0, -0.1, 0.99]), [0.0; 3]);
    }
}
