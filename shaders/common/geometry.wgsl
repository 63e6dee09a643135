// Ray geometry on a spherical planet. Mirror of src/model/geometry.rs.
// A ray starts at radius r with zenith cosine mu. Squared radii differences are passed in
// factored form (c_top = top² − r², c_ground = r² − R²) computed from altitudes, because in f32
// `top − r` from two radii near 6.4e6 m would lose a metre.

// Distance to the sphere of radius top (c_top = top² − r² ≥ 0), without cancellation.
fn distance_to_top(r: f32, mu: f32, c_top: f32) -> f32 {
    let disc = sqrt(max(r * r * mu * mu + c_top, 0.0));
    return select(disc - r * mu, c_top / (disc + r * mu), mu > 0.0);
}

// Distance to the ground for a ray that hits it (c_ground = r² − R²).
fn distance_to_ground(r: f32, mu: f32, c_ground: f32) -> f32 {
    let root = sqrt(max(r * r * mu * mu - c_ground, 0.0));
    let denom = root - r * mu;
    return select(0.0, c_ground / denom, denom > 0.0);
}

// Length of the ray inside the sphere of radius top. A ray that hits the ground stops there; the
// caller decides which do (view rays below the horizon, the LUT's whole ground half). The sun's
// ray never does: it counts its whole chord, its occlusion is sun_visibility.
// Branch-free: c_top is the same for every pixel, and on lavapipe (Mesa 22.3) a fragment shader
// that branches on uniform values leaks host memory on every draw; SIMD lanes pay for both
// sides of a branch anyway.
fn path_in_shell(r: f32, mu: f32, c_top: f32, c_ground: f32, hits_ground: bool) -> f32 {
    let stop = select(3.0e38, distance_to_ground(r, mu, c_ground), hits_ground);
    let inside = min(distance_to_top(r, mu, c_top), stop);
    // Viewer above the layer: a chord from t1 to t2, or nothing.
    let disc = r * r * mu * mu + c_top;
    let root = sqrt(max(disc, 0.0));
    let t1 = -c_top / (root - r * mu);
    let t2 = root - r * mu;
    // t2 − t1 = 2·root: in f32 the difference of two distances of hundreds of km would keep
    // only a few digits of a chord that grazes the layer.
    let through = select(stop - t1, 2.0 * root, stop >= t2);
    let chord = select(max(through, 0.0), 0.0, disc <= 0.0 || mu >= 0.0);
    return select(chord, inside, c_top >= 0.0);
}

// The part of path_in_shell within the first d metres of the ray (aerial perspective).
fn path_in_shell_to(r: f32, mu: f32, c_top: f32, c_ground: f32, hits_ground: bool, d: f32) -> f32 {
    let full = path_in_shell(r, mu, c_top, c_ground, hits_ground);
    let disc = r * r * mu * mu + c_top;
    // Where the ray enters the layer: at once from inside it, else where its chord begins.
    let outside = -c_top / (sqrt(max(disc, 0.0)) - r * mu);
    let entry = select(outside, 0.0, c_top >= 0.0 || disc <= 0.0 || mu >= 0.0);
    return clamp(d - entry, 0.0, full);
}

// Fraction of the sun disk above the horizon: smoothstep of the centre's angle above the
// geometric horizon over ± the disk radius. The angle is asin(sin(θh − θs)), exact to f32
// precision near the horizon where a difference of two acos would keep only 1e-7 rad.
fn sun_visibility(mu_sun: f32, mu_horizon: f32, angular_radius: f32) -> f32 {
    let mu = clamp(mu_sun, -1.0, 1.0);
    let s = sqrt(max(1.0 - mu_horizon * mu_horizon, 0.0)) * mu - mu_horizon * sqrt(max(1.0 - mu * mu, 0.0));
    let above = asin(clamp(s, -1.0, 1.0));
    let x = clamp((above + angular_radius) / (2.0 * angular_radius), 0.0, 1.0);
    return x * x * (3.0 - 2.0 * x);
}
