//! The CPU mirror of `shaders/common/panorama.wgsl`: the direction map the panorama and the
//! aerial volume share, latitude-longitude with its rows crowded at the horizon, each half's
//! last row on its pole.

/// The pseudo-elevation `y/(|y| + √(1 − y²))` of a direction with up component `y`: monotonic,
/// −1 at the nadir, 1 at the zenith, the elevation's tangent-like measure without a call.
#[must_use]
pub fn pseudo_elevation(y: f64) -> f64 {
    y / (y.abs() + (1.0 - y * y).max(0.0).sqrt())
}

/// The unit direction (east, up, north) of texel `(x, y)` of the radiance rows of a panorama
/// `width` texels around (and as many rows), for a viewer whose horizon is at `mu_horizon`.
#[must_use]
pub fn panorama_direction(mu_horizon: f64, (x, y): (u32, u32), width: u32) -> [f64; 3] {
    let n = f64::from(width / 2);
    let qh = pseudo_elevation(mu_horizon);
    let k = f64::from(y);
    let sky = k < n;
    // The last row of each half on its pole (shaders/common/panorama.wgsl).
    let t = (if sky { k } else { k - n } + 0.5) / (n - 0.5);
    let q = if sky {
        qh + (1.0 - qh) * t * t
    } else {
        qh - (qh + 1.0) * t * t
    };
    let r = q / (1.0 - q.abs()).max(1e-12);
    let up = r / (1.0 + r * r).sqrt();
    let a = (f64::from(x) + 0.5) / f64::from(width) * 4.0;
    let (east, north) = match a {
        a if a < 1.0 => (a, 1.0 - a),
        a if a < 2.0 => (2.0 - a, 1.0 - a),
        a if a < 3.0 => (2.0 - a, a - 3.0),
        a => (a - 4.0, a - 3.0),
    };
    let h = (1.0 - up * up).max(0.0).sqrt() / east.hypot(north);
    [east * h, up, north * h]
}

/// `panorama_rows`: the row map's constants for a viewer whose horizon is at `mu_horizon`, in
/// a panorama `width` texels around. The horizon's pseudo-elevation `q_h`, and per half (sky,
/// ground) the square of the `v` its texel centres span, `½ − 1/(2W)`, over the half's span of
/// `q`: a view's `v` is then one square root of its `q`'s distance from `q_h` times its half's.
#[must_use]
pub fn row_constants(mu_horizon: f64, width: u32) -> [f64; 3] {
    let span = 0.5 - 0.5 / f64::from(width);
    let qh = pseudo_elevation(mu_horizon);
    [qh, span * span / (1.0 - qh), span * span / (qh + 1.0)]
}

/// `panorama_uv` in texels: where `view` is looked up, the fractional texel coordinates (texel
/// centres at integers) of the radiance rows, the row clamped to the centres of its half (sky or
/// ground).
#[must_use]
pub fn panorama_texel(mu_horizon: f64, view: [f64; 3], width: u32) -> [f64; 2] {
    let [qh, sky_scale, ground_scale] = row_constants(mu_horizon, width);
    let q = pseudo_elevation(view[1].clamp(-1.0, 1.0));
    let sky = view[1] >= mu_horizon;
    let excess = if sky {
        (q - qh).max(0.0) * sky_scale
    } else {
        (qh - q).max(0.0) * ground_scale
    };
    let edge = 0.5 / f64::from(width);
    let v = excess.sqrt().clamp(edge, 0.5 - edge) + if sky { 0.0 } else { 0.5 };
    let s = (view[0].abs() + view[2].abs()).max(1e-300);
    let (east, north) = (view[0] / s, view[2] / s);
    let a = match (east >= 0.0, north >= 0.0) {
        (true, true) => east,
        (_, false) => 2.0 - east,
        (false, true) => 4.0 + east,
    };
    let w = f64::from(width);
    [a / 4.0 * w - 0.5, v * w - 0.5]
}
