// The direction maps shared by the panorama (frame/panorama.wgsl) and the aerial-perspective
// volume (frame/aerial.wgsl, common/aerial.wgsl). Mirror: src/frame/panorama.rs.

// The panorama (frame/panorama.wgsl): the air around the viewer on a W × W map (and its ln fEx
// on another). Both axes use pseudo-angles that cost a division, not a trigonometric call:
// - columns: the diamond angle a = x/(|x| + |z|) unfolded to [0, 4) from north through east
//   (texels 4/W to 8/W rad apart, finest towards the cardinal points);
// - rows: the upper half from the horizon up to the zenith, the lower half from the horizon down
//   to the nadir, each quadratic in the pseudo-elevation q = y/(|y| + √(1 − y²)) from the
//   horizon's: rows crowd at the horizon, where the sky changes fastest, and no texel mixes sky
//   and ground. The last row of each half lies on its pole: every texel there is the zenith (or
//   the nadir) itself, so the pole reads its own value whichever column a view falls in, where
//   a row short of it would give each azimuth its neighbour's (±2.4 % at the zenith).
fn pseudo_elevation(y: f32) -> f32 {
    return y / (abs(y) + sqrt(max(1.0 - y * y, 0.0)));
}

// The direction of texel `texel` of the radiance rows of a panorama of `size` texels (W, W).
fn panorama_direction(mu_horizon: f32, texel: vec2u, size: vec2u) -> vec3f {
    let n = f32(size.y / 2u);
    let qh = pseudo_elevation(mu_horizon);
    let k = f32(texel.y);
    let sky = k < n;
    let t = (select(k - n, k, sky) + 0.5) / (n - 0.5);
    let q = select(qh - (qh + 1.0) * t * t, qh + (1.0 - qh) * t * t, sky);
    // q = y/(|y| + h) with h = √(1 − y²): y/h = q/(1 − |q|).
    let r = q / max(1.0 - abs(q), 1e-6);
    let y = r / sqrt(1.0 + r * r);
    let a = (f32(texel.x) + 0.5) / f32(size.x) * 4.0;
    // The diamond |x| + |z| = 1 at a, quadrant by quadrant (north-east, south-east, …).
    let x = select(a - 4.0, 2.0 - a, a < 3.0);
    let x1 = select(x, a, a < 1.0);
    let z = select(a - 3.0, 1.0 - a, a < 2.0);
    let horizontal = normalize(vec2f(x1, z)) * sqrt(max(1.0 - y * y, 0.0));
    return vec3f(horizontal.x, y, horizontal.y);
}

// The row map's constants for a viewer whose horizon is at `mu_horizon`, in a panorama of W
// texels around: the horizon's pseudo-elevation q_h, and per half (sky, ground) the square of
// the v its texel centres span, ½ − 1/(2W), over the half's span of q, so that a view's v costs
// panorama_uv one square root. The frame's come from the CPU (FrameParams.panorama_rows).
// Mirror: panorama::row_constants.
fn panorama_rows(mu_horizon: f32, w: u32) -> vec3f {
    let span = 0.5 - 0.5 / f32(w);
    let qh = pseudo_elevation(mu_horizon);
    return vec3f(qh, span * span / (1.0 - qh), span * span / (qh + 1.0));
}

// Where `view` lies in a panorama of W texels around (`rows`: panorama_rows), for a sampler
// that repeats along the columns. The row is clamped to the centres of its half, so filtering
// never mixes the sky with the ground.
fn panorama_uv(mu_horizon: f32, rows: vec3f, view: vec3f, w: u32) -> vec2f {
    let q = pseudo_elevation(view.y);
    let sky = view.y >= mu_horizon;
    let excess = max(select(rows.x - q, q - rows.x, sky), 0.0) * select(rows.z, rows.y, sky);
    let edge = 0.5 / f32(w);
    let v = clamp(sqrt(excess), edge, 0.5 - edge) + select(0.5, 0.0, sky);
    let d = view.xz * (1.0 / max(abs(view.x) + abs(view.z), 1e-30));
    let east = select(2.0 - d.x, d.x, d.y >= 0.0);
    let west = select(2.0 - d.x, 4.0 + d.x, d.y >= 0.0);
    let a = select(west, east, d.x >= 0.0);
    return vec2f(0.25 * a, v);
}
