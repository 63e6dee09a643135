//! Ray geometry on a spherical planet (mirror of `shaders/common/geometry.wgsl`).
//!
//! A ray starts at radius `r` from the planet's centre with `mu` the cosine of its zenith angle.
//! At distance `t` along it the radius is `sqrt(r² + t² + 2 r t mu)`. Every formula is written
//! in the form that avoids cancellation (`q / (a + b)` instead of `a − b` when `a ≈ b`), since the
//! GPU evaluates the same expressions in f32 with r ≈ 6.4e6 m.

/// Cosine of the zenith angle of the geometric horizon seen from radius `r` above a planet of
/// radius `planet_radius`: `−sqrt(1 − (R/r)²)`, zero on the ground.
#[must_use]
pub fn horizon_mu(r: f64, planet_radius: f64) -> f64 {
    let h = (r - planet_radius).max(0.0);
    -(h * (r + planet_radius)).sqrt() / r
}

/// The viewer's geometric horizon in `atm`, zenith cosine: where the direction maps (the LUTs'
/// view axis, the panorama, the aerial volume) split the sky from the ground.
#[must_use]
pub fn viewer_horizon(atm: &crate::Atmosphere) -> f64 {
    horizon_mu(atm.viewer_radius(), atm.planet_radius)
}

/// Whether a ray hits the planet (its zenith is below the geometric horizon).
#[must_use]
pub fn ray_hits_ground(r: f64, mu: f64, planet_radius: f64) -> bool {
    mu < horizon_mu(r, planet_radius)
}

/// `top² − r²` without cancellation: the `c_top` of [`distance_to_top`] for a sphere of
/// radius `top` (`c_top_at` in WGSL, from an altitude).
#[must_use]
pub fn c_top(r: f64, top: f64) -> f64 {
    (top - r) * (top + r)
}

/// `r² − R²` without cancellation: the `c_ground` of [`distance_to_ground`].
#[must_use]
pub fn c_ground(r: f64, planet_radius: f64) -> f64 {
    (r - planet_radius) * (r + planet_radius)
}

/// Distance from radius `r` along `mu` to where the ray leaves the sphere whose `c_top =
/// top² − r² ≥ 0` ([`c_top`]), the path length `s = −r mu + sqrt(r²mu² + c_top)`.
#[must_use]
pub fn distance_to_top(r: f64, mu: f64, c_top: f64) -> f64 {
    let c = c_top;
    let disc = (r * r * mu * mu + c).max(0.0).sqrt();
    if mu > 0.0 {
        c / (disc + r * mu)
    } else {
        disc - r * mu
    }
}

/// Length of a ray inside the sphere of radius `top`, the homogeneous layer `R ≤ radius ≤ top`.
///
/// A ray that hits the ground (`hits_ground`) stops there. The caller decides which rays do: a
/// view ray below the horizon, or every texel of the LUT's ground half, including the one on the
/// horizon itself (the limit from below, which no comparison of `mu` could give reliably). The
/// sun's ray never does: it counts its whole chord, its occlusion is the separate, smooth
/// [`sun_visibility`], and so its path stays continuous across the horizon. Works for viewers inside
/// the layer and above it (from above, a ray crosses a chord of the layer or misses it).
#[must_use]
pub fn path_in_shell(r: f64, mu: f64, planet_radius: f64, top: f64, hits_ground: bool) -> f64 {
    let stop = if hits_ground {
        distance_to_ground(r, mu, c_ground(r, planet_radius))
    } else {
        f64::INFINITY
    };
    let c_top = c_top(r, top);
    if c_top >= 0.0 {
        return distance_to_top(r, mu, c_top).min(stop);
    }
    // Viewer above the layer: a chord from t1 to t2, or nothing.
    let disc = r * r * mu * mu + c_top;
    if disc <= 0.0 || mu >= 0.0 {
        return 0.0;
    }
    let root = disc.sqrt();
    let t1 = -c_top / (root - r * mu); // −r mu − root, without cancellation
    let t2 = root - r * mu;
    // t2 − t1 = 2·root exactly: the GPU mirror keeps a grazing chord's digits this way in f32.
    let through = if stop >= t2 { 2.0 * root } else { stop - t1 };
    through.max(0.0)
}

/// The part of [`path_in_shell`] within the first `d` metres of the ray: the path through the
/// layer to a point at distance `d` (aerial perspective).
#[must_use]
pub fn path_in_shell_to(
    r: f64,
    mu: f64,
    planet_radius: f64,
    top: f64,
    hits_ground: bool,
    d: f64,
) -> f64 {
    let full = path_in_shell(r, mu, planet_radius, top, hits_ground);
    let c_top = (top - r) * (top + r);
    let disc = r * r * mu * mu + c_top;
    // Where the ray enters the layer: at once from inside it, else where its chord begins.
    let entry = if c_top >= 0.0 || disc <= 0.0 || mu >= 0.0 {
        0.0
    } else {
        -c_top / (disc.sqrt() - r * mu)
    };
    (d - entry).clamp(0.0, full)
}

/// Distance from radius `r` along `mu` to the ground, for a ray that hits it:
/// `−r mu − sqrt(r²mu² − c_ground)`, `c_ground = r² − R²` ([`c_ground`]).
#[must_use]
pub fn distance_to_ground(r: f64, mu: f64, c_ground: f64) -> f64 {
    let c = c_ground;
    let root = (r * r * mu * mu - c).max(0.0).sqrt();
    // −r mu − root = c / (−r mu + root), exact when root ≈ −r mu (steep rays from low altitude).
    let denom = root - r * mu;
    if denom > 0.0 {
        c / denom
    } else {
        0.0
    }
}

/// Fraction of the sun disk above the planet's horizon, seen from radius `r`: a smoothstep of the
/// sun centre's angle above the geometric horizon over `±angular_radius`, which follows the
/// exact visible-area fraction of a disk to within 0.03 of the disk (and reaches 0 and 1 exactly).
#[must_use]
pub fn sun_visibility(r: f64, mu_sun: f64, planet_radius: f64, angular_radius: f64) -> f64 {
    // asin(sin(θh − θs)): exact near the horizon, where the GPU's f32 could not afford a
    // difference of two acos. Valid while the sun is within 90° of the horizon, which covers
    // the ±angular_radius band that matters.
    let mu_h = horizon_mu(r, planet_radius);
    let mu = mu_sun.clamp(-1.0, 1.0);
    let s = (1.0 - mu_h * mu_h).max(0.0).sqrt() * mu - mu_h * (1.0 - mu * mu).max(0.0).sqrt();
    let above = s.clamp(-1.0, 1.0).asin();
    let x = ((above + angular_radius) / (2.0 * angular_radius)).clamp(0.0, 1.0);
    x * x * (3.0 - 2.0 * x)
}

/// Unit direction from zenith and azimuth angles (rad) in the (east, up, north) frame: zenith from
/// straight up, azimuth from north through east, as solar-position tables give them.
#[must_use]
pub fn direction(zenith: f64, azimuth: f64) -> [f64; 3] {
    let (sz, cz) = zenith.sin_cos();
    let (sa, ca) = azimuth.sin_cos();
    [sz * sa, cz, sz * ca]
}

#[cfg(test)]
mod tests {
    use super::*;
    const R: f64 = 6_360_000.0;

    #[test]
    fn paths_on_the_ground() {
        // Zenith: the layer thickness. Horizon: sqrt(2RH + H²).
        approx::assert_relative_eq!(
            path_in_shell(R, 1.0, R, R + 8e3, false),
            8e3,
            max_relative = 1e-12
        );
        let horizontal = (2.0 * R * 8e3 + 64e6).sqrt();
        approx::assert_relative_eq!(
            path_in_shell(R, 0.0, R, R + 8e3, false),
            horizontal,
            max_relative = 1e-12
        );
        // Downwards from the ground: nothing.
        assert_eq!(path_in_shell(R, -0.5, R, R + 8e3, true), 0.0);
    }

    #[test]
    fn paths_from_above_the_shell() {
        let r = R + 10e3;
        // Straight down through a 1.2 km shell to the ground: 1.2 km.
        approx::assert_relative_eq!(
            path_in_shell(r, -1.0, R, R + 1.2e3, true),
            1.2e3,
            max_relative = 1e-9
        );
        // Upwards: outside the shell.
        assert_eq!(path_in_shell(r, 0.3, R, R + 1.2e3, true), 0.0);
        // The sun's ray ignores the planet: straight down it crosses the shell twice and the
        // planet once: 2 × 1.2 km + 2R.
        let through = path_in_shell(r, -1.0, R, R + 1.2e3, false) - 2.0 * R;
        approx::assert_relative_eq!(through, 2.0 * 1.2e3, max_relative = 1e-6);
    }

    #[test]
    fn visibility_edges() {
        let a: f64 = 0.004653;
        assert_eq!(sun_visibility(R, (a * 1.01).sin(), R, a), 1.0);
        assert_eq!(sun_visibility(R, -(a * 1.01).sin(), R, a), 0.0);
        approx::assert_relative_eq!(sun_visibility(R, 0.0, R, a), 0.5, epsilon = 1e-12);
    }
}
