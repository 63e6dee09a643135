//! The stars of a real catalogue: where they stand, how bright and what colour they are, and how
//! the dome draws them.
//!
//! - The catalogue: the 8 963 stars of Hipparcos 2 to V = 6.5 (`src/stars/hipparcos.csv`;
//!   `src/stars/make_catalogue.py` made it and gives the source, its licence and the magnitude
//!   conversion), at their J2000.0 places.
//! - Place: [`crate::astro::enu_from_icrs`] (precession and sidereal time), then refraction
//!   ([`apparent`]).
//! - Brightness: V's zero point, 3.631·10⁻¹¹ W·m⁻²·nm⁻¹ at 550 nm for V = 0 (Bessell, Castelli
//!   & Plez 1998, A&A 333, 231, Table A2), spread over the model's three wavelengths by a
//!   blackbody at the temperature B−V gives (Ballesteros 2012, EPL 97, 34008).
//! - Drawing (`shaders/frame/sprites.wgsl`, mirrored by
//!   `field::star_light`): each star and planet is a sprite over the dome, a box of 1.5 pixels
//!   on the screen integrated over every pixel it overlaps, so a pixel receives exactly the
//!   share of the star's irradiance that falls on it: a star moving across the pixel grid keeps
//!   its energy and never pops. A pixel adds what the star changes in the dome's value for it
//!   (through the air's transmittance and under the clouds and the moon), in the target's
//!   blending space.
//! - The mirror's grid (`field`): an octahedral map of the ICRS sphere, 512² cells, each listing
//!   the stars whose box can reach a pixel inside it, for pixels up to 0.25° across (a 70° view
//!   at least 280 pixels high).

use std::sync::OnceLock;

use glam::{DVec2, DVec3};

use crate::atmosphere::WAVELENGTHS;

/// One star of the catalogue.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Star {
    /// Hipparcos number.
    pub hip: u32,
    /// Right ascension and declination, degrees, ICRS at J2000.0.
    pub ra: f64,
    /// See [`Self::ra`].
    pub dec: f64,
    /// Johnson V magnitude.
    pub v: f64,
    /// B−V colour index.
    pub bv: f64,
}

/// V = 0's spectral irradiance at 550 nm, W·m⁻²·nm⁻¹ (Bessell, Castelli & Plez 1998).
pub const V_ZERO_POINT: f64 = 3.631e-11;

impl Star {
    /// The unit vector in ICRS (x to the equinox, z to the north celestial pole).
    #[must_use]
    pub fn direction(&self) -> DVec3 {
        let (ra, dec) = (self.ra.to_radians(), self.dec.to_radians());
        DVec3::new(dec.cos() * ra.cos(), dec.cos() * ra.sin(), dec.sin())
    }

    /// Spectral irradiance above the atmosphere at the model's wavelengths (680, 550, 440 nm),
    /// W·m⁻²·nm⁻¹.
    #[must_use]
    pub fn irradiance(&self) -> [f64; 3] {
        irradiance(self.v, self.bv)
    }
}

/// Spectral irradiance at the model's wavelengths of a point of light of magnitude `v` and
/// colour index `bv` (a star's, a planet's), W·m⁻²·nm⁻¹.
#[must_use]
pub fn irradiance(v: f64, bv: f64) -> [f64; 3] {
    let t = temperature(bv);
    let e = V_ZERO_POINT * 10f64.powf(-0.4 * v);
    WAVELENGTHS.map(|m| e * planck(m * 1e9, t) / planck(550.0, t))
}

/// A star's effective temperature (K) from its B−V, treating it as a blackbody: Ballesteros
/// (2012), T = 4600 K (1/(0.92(B−V) + 1.7) + 1/(0.92(B−V) + 0.62)); B−V is held to −0.4…2.0,
/// the range it was fitted on.
#[must_use]
pub fn temperature(bv: f64) -> f64 {
    let x = 0.92 * bv.clamp(-0.4, 2.0);
    4600.0 * (1.0 / (x + 1.7) + 1.0 / (x + 0.62))
}

/// Planck's law up to a constant factor, at `nm` and temperature `t` (K).
fn planck(nm: f64, t: f64) -> f64 {
    // hc/k in nm·K.
    const C2: f64 = 1.438_776_877e7;
    1.0 / (nm.powi(5) * ((C2 / (nm * t)).exp() - 1.0))
}

/// The catalogue, parsed once.
#[must_use]
pub fn catalogue() -> &'static [Star] {
    static STARS: OnceLock<Vec<Star>> = OnceLock::new();
    STARS.get_or_init(|| {
        include_str!("hipparcos.csv")
            .lines()
            .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
            .map(|l| {
                let f: Vec<&str> = l.split(',').collect();
                let num = |i: usize| -> f64 {
                    f[i].parse().expect("the shipped star catalogue is numeric")
                };
                Star {
                    hip: f[0].parse().expect("the shipped star catalogue is numeric"),
                    ra: num(1),
                    dec: num(2),
                    v: num(3),
                    bv: num(4),
                }
            })
            .collect()
    })
}

/// The direction a body at true direction `v` (east, up, north) is seen in, raised by
/// [`crate::astro::refraction`].
#[must_use]
pub fn apparent(v: DVec3) -> DVec3 {
    raise(v, 1.0)
}

/// `v` raised by `sign` times the refraction at its altitude, its azimuth kept: turned in its
/// vertical plane (the shader's `apparent`, which does not rebuild the altitude from its sine
/// and cosine).
pub(crate) fn raise(v: DVec3, sign: f64) -> DVec3 {
    let r = sign * crate::astro::refraction(v.y.clamp(-1.0, 1.0).asin());
    let horizontal = DVec2::new(v.x, v.z).length();
    if horizontal <= 1e-9 {
        return v;
    }
    let up = (DVec3::Y - v.y * v) / horizontal;
    v * r.cos() + up * r.sin()
}

internal!(
    /// The stars packed for the GPU's sprites, and their f64 mirror.
    mod field;
);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sun_through_the_zero_point_and_a_vega_like_star() {
        // The sun, V = −26.76 (Willmer 2018, ApJS 236, 47), B−V = 0.65: its 550 nm irradiance
        // above the air is 1.85 W/m²/nm (the clear preset's 1.8504, from Wehrli's spectrum),
        // within the 2 % of V's zero point and the sun's magnitude; Ballesteros' temperature for
        // it is within 2 % of 5772 K.
        let sun = Star {
            hip: 0,
            ra: 0.0,
            dec: 0.0,
            v: -26.76,
            bv: 0.65,
        };
        let e = sun.irradiance();
        assert!((e[1] / 1.8504 - 1.0).abs() < 0.02, "{e:?}");
        assert!((temperature(0.65) / 5772.0 - 1.0).abs() < 0.02);
        // A white star (B−V = 0, about 9 600 K) is bluer than the sun, a red one redder.
        let blue = temperature(0.0);
        assert!(blue > 9000.0 && blue < 10_500.0, "{blue}");
    }
}
