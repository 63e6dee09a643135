//! Where each LUT texel sits in angle space (mirror of `shaders/common/mapping.wgsl`).
//!
//! Coordinates are continuous texel indices: texel `i` has its centre at coordinate `i`, so the
//! first and last texel centres sit exactly on the ends of each axis and bilinear interpolation
//! between neighbours never reaches past an end (no half-texel bookkeeping at the call sites).
//!
//! **View axis** (`view_size` texels, even): two halves that never blend into each other, since
//! the sky and the ground meet at the horizon in a discontinuity of every quantity.
//! - texels `0 ..= n−1` (n = view_size/2): rays that reach the sky, zenith at 0, horizon at n−1,
//!   uniform in the square root of the path length's excess `s − H` over the zenith's through a
//!   reference layer of thickness `H` above the viewer. Extinction is `exp(−β s)`, so steps in
//!   `s` are steps in optical depth, and the texels crowd at the horizon, where `s` changes
//!   fastest with angle (about 100 km per degree). Uniform in `s` itself (the paper's mapping),
//!   the whole sky above 30° of elevation lay within 3 of 128 texels: fine for the phase-free
//!   single scattering, which changes slowly there, but not for the physical tier's multiple
//!   scattering through the band passes, which carries the haze's phase and so changes with
//!   the angle to the sun. In haze the drawn sky was 6–16 % off its own f64 mirror high in the
//!   sun's vertical (6 % at 512 texels, 20 % at 128). The root is near the zenith uniform in
//!   angle (`s − H ∝ θ²`): those errors are now 0.05–0.2 %, and the horizon keeps half the
//!   density it had (the drawn clear sky there moved by under 0.04 %).
//! - texels `n ..= 2n−1`: rays that hit the ground, horizon at n, nadir at 2n−1, uniform in
//!   `sqrt(angle below the horizon)`: the path to the ground of a viewer above the ground grows
//!   like the square root of that angle near the horizon, which this mapping straightens.
//!
//! **Sun axis** (`sun_size` texels): from the zenith (0) to the last sun zenith at which any of
//! the disk is above the horizon (`sun_size − 1`), uniform in the square root of the same
//! reference path length's excess over the zenith's. Uniform in the path itself, as the view
//! axis is, it put sun zeniths 0–45° within the first of 128 texels: a hazy sky changes with a
//! high sun too far from linearly for that (15 % off between them at 20–28° of sun zenith,
//! 0.3 % in clear air). The root spreads them over 11 texels and leaves the sunset 48 of the
//! 78 it had from 88° on, where the path grows fastest (the drawn sky there is the same to
//! 0.03 %, haze or clear).
//! The physical tier goes on below the horizon for `twilight_size` more texels, uniform in angle
//! down to [`TWILIGHT_DEPTH`] further (astronomical twilight: the upper air is still sunlit).
//!
//! **Azimuth axis** (physical tier, `azimuth_size` texels): the azimuth between the view and
//! the sun, 0 to 180° uniform (the sky is symmetric about the sun's vertical plane).

use crate::atmosphere::Atmosphere;
use crate::model::geometry::distance_to_top;

use super::LutSettings;

/// How far below the last sun-above-horizon texel the physical tier's sun axis reaches, rad
/// (18°: the end of astronomical twilight).
pub const TWILIGHT_DEPTH: f64 = 0.314_159_265_358_979_3;

/// The constants of both axis mappings, derived from the atmosphere and the LUT sizes.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LutAxes {
    /// Viewer radius r, m.
    pub viewer_radius: f64,
    /// Thickness H of the reference layer that spaces the texels, m: `max(HR, HM)`.
    pub mapping_height: f64,
    /// Cosine of the geometric horizon's zenith angle seen from r.
    pub mu_horizon: f64,
    /// Cosine of the largest sun zenith angle in the LUT (the sun's top limb on the horizon).
    pub mu_sun_min: f64,
    /// Texels along the view axis (both halves).
    pub view_size: u32,
    /// Texels along the sun axis above the horizon.
    pub sun_size: u32,
    /// Texels along the sun axis below the horizon (0: none, the Hoffman tier).
    pub twilight_size: u32,
    /// Texels along the azimuth axis (1: none).
    pub azimuth_size: u32,
}

impl LutAxes {
    /// The mapping for an atmosphere and LUT sizes.
    #[must_use]
    pub fn new(atm: &Atmosphere, settings: &LutSettings) -> Self {
        let r = atm.viewer_radius();
        let mu_horizon = crate::model::geometry::viewer_horizon(atm);
        let last_sun = (mu_horizon.acos() + atm.sun_angular_radius).min(std::f64::consts::PI);
        Self {
            viewer_radius: r,
            // No thicker than the atmosphere (only reachable past validation, as the tests'
            // constant-density air does).
            mapping_height: atm
                .rayleigh_scale_height
                .max(atm.mie_scale_height)
                .min(atm.atmosphere_radius - atm.planet_radius),
            mu_horizon,
            mu_sun_min: last_sun.cos(),
            view_size: settings.view_size,
            sun_size: settings.sun_size,
            twilight_size: settings.sun_rows() - settings.sun_size,
            azimuth_size: settings.azimuths(),
        }
    }

    fn half(&self) -> f64 {
        f64::from(self.view_size / 2)
    }

    /// Path length through the reference layer, m.
    fn reference_path(&self, mu: f64) -> f64 {
        let r = self.viewer_radius;
        let h = self.mapping_height;
        distance_to_top(r, mu, h * (2.0 * r + h))
    }

    /// Inverse of [`Self::reference_path`]: the zenith cosine whose path is `s`, from
    /// `(r+H)² = r² + s² + 2 r s mu`.
    fn mu_from_reference_path(&self, s: f64) -> f64 {
        let (r, h) = (self.viewer_radius, self.mapping_height);
        ((h * (2.0 * r + h) - s * s) / (2.0 * r * s)).clamp(-1.0, 1.0)
    }

    /// The path's excess over the zenith's, `s − H = 2rH(1 − μ)/(s + 2rμ + H)` (the GPU's f32
    /// would lose `s − H` to cancellation near the zenith, where the sun axis takes its root).
    fn reference_path_excess(&self, mu: f64) -> f64 {
        let (r, h) = (self.viewer_radius, self.mapping_height);
        2.0 * r * h * (1.0 - mu) / (self.reference_path(mu) + 2.0 * r * mu + h)
    }

    /// Fraction `x ∈ [0, 1]` of the reference-path range from the zenith (0) to `mu_end` (1).
    fn path_fraction(&self, mu: f64, mu_end: f64) -> f64 {
        (self.reference_path_excess(mu) / self.reference_path_excess(mu_end)).clamp(0.0, 1.0)
    }

    fn mu_from_path_fraction(&self, x: f64, mu_end: f64) -> f64 {
        let h = self.mapping_height;
        self.mu_from_reference_path(h + x * (self.reference_path(mu_end) - h))
    }

    /// View-axis coordinate of a view zenith cosine.
    #[must_use]
    pub fn view_coord_from_mu(&self, mu: f64) -> f64 {
        let n = self.half();
        if mu >= self.mu_horizon {
            self.path_fraction(mu, self.mu_horizon).sqrt() * (n - 1.0)
        } else {
            let x = ((self.mu_horizon - mu) / (1.0 + self.mu_horizon))
                .clamp(0.0, 1.0)
                .sqrt();
            n + x * (n - 1.0)
        }
    }

    /// Whether a view-axis coordinate lies in the ground half: its rays stop at the ground,
    /// the horizon texel of that half included.
    #[must_use]
    pub fn view_coord_hits_ground(&self, coord: f64) -> bool {
        coord >= self.half()
    }

    /// View zenith cosine at a view-axis coordinate (the inverse of [`Self::view_coord_from_mu`]).
    #[must_use]
    pub fn mu_from_view_coord(&self, coord: f64) -> f64 {
        let n = self.half();
        if coord < n {
            let x = (coord / (n - 1.0)).clamp(0.0, 1.0);
            self.mu_from_path_fraction(x * x, self.mu_horizon)
        } else {
            let x = ((coord - n) / (n - 1.0)).clamp(0.0, 1.0);
            self.mu_horizon - x * x * (1.0 + self.mu_horizon)
        }
    }

    /// Sun-axis coordinate of a sun zenith cosine: clamped at the zenith; below the twilight
    /// rows it goes on past the last one, where the sky's lookup carries on their fall.
    #[must_use]
    pub fn sun_coord_from_mu(&self, mu_sun: f64) -> f64 {
        let last = f64::from(self.sun_size - 1);
        if mu_sun >= self.mu_sun_min || self.twilight_size == 0 {
            return self.path_fraction(mu_sun, self.mu_sun_min).sqrt() * last;
        }
        let below = mu_sun.clamp(-1.0, 1.0).acos() - self.mu_sun_min.acos();
        last + (below / TWILIGHT_DEPTH).max(0.0) * f64::from(self.twilight_size)
    }

    /// Sun zenith cosine at a sun-axis coordinate.
    #[must_use]
    pub fn mu_from_sun_coord(&self, coord: f64) -> f64 {
        let last = f64::from(self.sun_size - 1);
        if coord <= last || self.twilight_size == 0 {
            let x = (coord / last).clamp(0.0, 1.0);
            return self.mu_from_path_fraction(x * x, self.mu_sun_min);
        }
        let x = ((coord - last) / f64::from(self.twilight_size)).min(1.0);
        (self.mu_sun_min.acos() + x * TWILIGHT_DEPTH).cos()
    }

    /// Azimuth between view and sun (0 to π) at an azimuth-axis coordinate.
    #[must_use]
    pub fn azimuth_from_coord(&self, coord: f64) -> f64 {
        if self.azimuth_size < 2 {
            return 0.0;
        }
        std::f64::consts::PI * (coord / f64::from(self.azimuth_size - 1)).clamp(0.0, 1.0)
    }
}

impl LutAxes {
    /// Azimuth-axis coordinate of a view and a light direction (east, up, north): the angle
    /// between their horizontal parts, 0 when either is vertical (where every azimuth gives the
    /// same light).
    #[must_use]
    pub fn azimuth_coord(&self, view: [f64; 3], light: [f64; 3]) -> f64 {
        if self.azimuth_size < 2 {
            return 0.0;
        }
        let len = ((view[0] * view[0] + view[2] * view[2])
            * (light[0] * light[0] + light[2] * light[2]))
            .sqrt();
        let c = if len > 1e-12 {
            ((view[0] * light[0] + view[2] * light[2]) / len).clamp(-1.0, 1.0)
        } else {
            1.0
        };
        c.acos() / std::f64::consts::PI * f64::from(self.azimuth_size - 1)
    }
}

/// Cosine of the view–sun angle for view and sun zenith cosines and the azimuth between them.
#[must_use]
pub fn nu_from(mu: f64, mu_sun: f64, azimuth: f64) -> f64 {
    let s = ((1.0 - mu * mu) * (1.0 - mu_sun * mu_sun)).max(0.0).sqrt();
    (mu * mu_sun + s * azimuth.cos()).clamp(-1.0, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn axes(altitude: f64) -> LutAxes {
        let atm = Atmosphere {
            viewer_altitude: altitude,
            ..Atmosphere::default()
        };
        LutAxes::new(&atm, &LutSettings::default())
    }

    #[test]
    fn mappings_invert_each_other() {
        for altitude in [0.0, 1500.0, 30e3, 60e3] {
            let a = axes(altitude);
            for i in 0..=2000 {
                let mu = -1.0 + 2.0 * f64::from(i) / 2000.0;
                let back = a.mu_from_view_coord(a.view_coord_from_mu(mu));
                // f64 round trip through sqrt and a quadratic: 1e-9 in mu is 2e-8 degrees.
                assert!(
                    (back - mu).abs() < 1e-9,
                    "view h={altitude} mu={mu} back={back}"
                );
                if mu >= a.mu_sun_min {
                    let back = a.mu_from_sun_coord(a.sun_coord_from_mu(mu));
                    assert!(
                        (back - mu).abs() < 1e-9,
                        "sun h={altitude} mu={mu} back={back}"
                    );
                }
            }
        }
    }

    #[test]
    fn texel_centres_land_on_the_ends_and_the_horizon() {
        let a = axes(0.0);
        let n = f64::from(a.view_size / 2);
        approx::assert_relative_eq!(a.mu_from_view_coord(0.0), 1.0, epsilon = 1e-12);
        approx::assert_relative_eq!(a.mu_from_view_coord(n - 1.0), a.mu_horizon, epsilon = 1e-12);
        approx::assert_relative_eq!(a.mu_from_view_coord(n), a.mu_horizon, epsilon = 1e-12);
        approx::assert_relative_eq!(a.mu_from_view_coord(2.0 * n - 1.0), -1.0, epsilon = 1e-12);
        approx::assert_relative_eq!(a.mu_from_sun_coord(0.0), 1.0, epsilon = 1e-12);
        let last = f64::from(a.sun_size - 1);
        approx::assert_relative_eq!(a.mu_from_sun_coord(last), a.mu_sun_min, epsilon = 1e-12);
        // The horizon just above and just below lands in different halves.
        assert!(a.view_coord_from_mu(a.mu_horizon + 1e-12) <= n - 1.0);
        assert!(a.view_coord_from_mu(a.mu_horizon - 1e-12) >= n);
    }

    #[test]
    fn texels_crowd_at_the_horizon_and_are_uniform_in_angle_at_the_zenith() {
        let a = axes(0.0);
        let n = f64::from(a.view_size / 2);
        let step = |c: f64| {
            (a.mu_from_view_coord(c).acos() - a.mu_from_view_coord(c + 1.0).acos())
                .abs()
                .to_degrees()
        };
        // Near the zenith s − H ≈ Hθ²/2, so texels of its root are equal steps in angle
        // (√(2(s_h − H)/H)/(n − 1) rad: 4.0° for H = 8 km, s_h − H = 311 km, n = 128; 45° for
        // the first texel of s itself).
        assert!(
            step(0.0) < 4.5 && (step(1.0) / step(0.0) - 1.0).abs() < 0.02,
            "{}",
            step(0.0)
        );
        // At the horizon the path changes by about r·Δμ = 111 km per degree; the root's steps
        // there are twice the 2.45 km of s itself (311 km / 127): 0.044°.
        assert!(step(n - 2.0) < 0.05, "{}", step(n - 2.0));
        assert!(step(0.0) > 30.0 * step(n - 2.0));
    }
}
