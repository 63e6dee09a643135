//! An independent judge of the physical tier's multiple scattering: every scattering order, by
//! f64 Monte Carlo path tracing through the same medium (its profile, its Lambert ground, the sun
//! as a directional light with the tier's visibility), for one direction at a time.
//!
//! The physical tier's multiple scattering is Hillaire's `Ψ` (isotropic phases, the orders
//! above the second as a geometric series); the reference model is the same code at finer
//! steps, so it cannot see that approximation's error. This estimator makes no such
//! assumption: paths from the viewer scatter with the real phases (Rayleigh, or the
//! Henyey–Greenstein lobe, chosen at each vertex by their share of the scattering there) and
//! see the sun at every vertex (next-event estimation through the optical-depth table). The
//! first vertex's sunlight is single scattering, which the ray-march computes without noise
//! ([`super::physical::Physical::inscatter_parts`]); the estimate is of the rest, orders 2 and up.
//!
//! Variance: every flight is forced to scatter inside the atmosphere (its free path drawn from
//! the exponential truncated at the ray's end, the path's weight times the chance it had to
//! scatter at all), so thin red air and grazing twilight rays do not waste paths; Russian
//! roulette ends paths whose weight has fallen under 5 % of the first; in twilight a share of
//! the free paths is drawn uniformly (`forced_flight`), and in haze a share of the
//! scattering directions about the sun (`scatter_direction`). Each channel is traced
//! by itself. A flight after the first that meets the ground ends there or in the air, each in
//! proportion to what it carries (the ground's share `T·a`, the air's `1 − T`), so a black
//! ground traces exactly as the air alone; the ground sends the path on in a cosine-weighted
//! direction and sees the sun too. Flights are marched in 192 quadratically growing steps, the free path inverted
//! inside its step at that step's midpoint density (the tier's own integration rule). Traced
//! alone, the first order reproduces the ray-marched single scattering (the test below).

use std::f64::consts::PI;

use glam::DVec3;

use super::geometry::ray_hits_ground;
use super::phase::{phase_mie, phase_rayleigh, SecondLobe};
use super::physical::{radius_at, ray_length, ray_step, Physical};
use super::Rgb;
use crate::atmosphere::PhaseMode;

/// Steps of every flight's optical-depth march.
const FLIGHT_STEPS: u32 = 192;
/// Russian roulette starts once a path's weight is under this share of its first.
const ROULETTE: f64 = 0.05;
/// The share of flights whose distance is drawn uniformly ([`forced_flight`]) where the sun
/// is low or down at the flight's start ...
const UNIFORM_SHARE: f64 = 0.5;
/// ... and where it is higher than [`DAYLIGHT`]: there the air along the flight is lit, and
/// uniform distances only make weights of 0 or 2·(1 − T), whose product over the orders made
/// the estimate heavy-tailed (in haze at noon orders ≥ 4 had a relative deviation of 6–11 per
/// path, the top 1 % of paths 90 % of the variance).
const UNIFORM_SHARE_DAY: f64 = 0.05;
/// The sun's zenith cosine at a flight's start above which it is day there.
const DAYLIGHT: f64 = 0.1;
/// The share of the haze's scattering whose next direction is drawn about the sun
/// ([`scatter_direction`]).
const SUNWARD: f64 = 0.3;
/// Independent streams of paths (the estimate does not depend on the number of cores).
const CHUNKS: u32 = 64;

/// A Monte Carlo estimate per channel: the mean and its standard error.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Estimate {
    /// W·m⁻²·sr⁻¹·nm⁻¹.
    pub mean: Rgb,
    /// One standard deviation of the mean.
    pub std_error: Rgb,
    /// Paths per channel.
    pub paths: u32,
}

/// A small, fast, seedable generator (SplitMix64); paths are reproducible from their seed.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        // 53 random bits in (0, 1).
        ((z >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
}

/// `dir` turned by the angle whose cosine is `cos` about a random axis normal to it.
fn deflect(dir: DVec3, cos: f64, rng: &mut Rng) -> DVec3 {
    let sin = (1.0 - cos * cos).max(0.0).sqrt();
    let phi = 2.0 * PI * rng.next();
    let (t, u) = dir.any_orthonormal_pair();
    dir * cos + (t * phi.cos() + u * phi.sin()) * sin
}

/// A cosine drawn from the Rayleigh phase (`∝ 1 + μ²`), by inverting its CDF.
fn sample_rayleigh(xi: f64) -> f64 {
    let q = 4.0 * xi - 2.0;
    let u = (q + (q * q + 1.0).sqrt()).cbrt();
    (u - 1.0 / u).clamp(-1.0, 1.0)
}

/// A cosine drawn from the Henyey–Greenstein phase of asymmetry `g`.
fn sample_henyey_greenstein(xi: f64, g: f64) -> f64 {
    if g.abs() < 1e-4 {
        return 2.0 * xi - 1.0;
    }
    let k = (1.0 - g * g) / (1.0 - g + 2.0 * g * xi);
    ((1.0 + g * g - k * k) / (2.0 * g)).clamp(-1.0, 1.0)
}

/// A scattering cosine of the haze's two-lobe phase from `xi`: the second lobe by its share
/// (drawn only where there is one, so a one-lobe haze's paths stay as they were).
fn sample_haze(xi: f64, g: f64, lobe: SecondLobe, rng: &mut Rng) -> f64 {
    let g = if lobe.share > 0.0 && rng.next() < lobe.share {
        lobe.g
    } else {
        g
    };
    sample_henyey_greenstein(xi, g)
}

/// A flight: where it scatters, forced inside the atmosphere, and its weight `T(t)·σt/p(t)`
/// (0: the flight leaves at once), whose mean is `1 − T`, `T` the transmittance to the ray's
/// end; and that end where it is the ground.
struct Flight {
    at: DVec3,
    weight: f64,
    transmittance: f64,
    ground: Option<DVec3>,
}

/// The flight from `x` along `dir` in channel `c`. The distance is
/// drawn from a mixture ([`UNIFORM_SHARE`], [`UNIFORM_SHARE_DAY`]): the exponential truncated
/// at the ray's end, or uniform in distance, which finds the thin sunlit air above a twilight
/// shadow that the first seldom reaches; weighted by the mixture's density, the estimate stays
/// unbiased.
fn forced_flight(
    model: &Physical,
    x: DVec3,
    dir: DVec3,
    sun: DVec3,
    c: usize,
    rng: &mut Rng,
) -> Flight {
    let p = &model.profile;
    let r = x.length();
    let mu = (x.dot(dir) / r).clamp(-1.0, 1.0);
    let hits_ground = ray_hits_ground(r, mu, p.planet_radius);
    let tmax = ray_length(p, r, mu, hits_ground);
    // Optical depth at the end of every step.
    let mut depth = [0.0; FLIGHT_STEPS as usize];
    let mut tau = 0.0;
    for i in 0..FLIGHT_STEPS {
        let (t, dt) = ray_step(i, FLIGHT_STEPS, tmax);
        tau += p.coefficients(radius_at(r, mu, t)).2[c] * dt;
        depth[i as usize] = tau;
    }
    let scatters = -(-tau).exp_m1();
    let uniform = if x.dot(sun) > DAYLIGHT * r {
        UNIFORM_SHARE_DAY
    } else {
        UNIFORM_SHARE
    };
    let mut flight = Flight {
        at: x,
        weight: 0.0,
        transmittance: 1.0 - scatters,
        ground: hits_ground.then(|| x + dir * tmax),
    };
    if scatters <= 0.0 || tmax <= 0.0 {
        return flight;
    }
    // The step holding a distance, and (its start, its length, its σt).
    let step = |i: usize| {
        let (t, dt) = ray_step(i as u32, FLIGHT_STEPS, tmax);
        let before = if i == 0 { 0.0 } else { depth[i - 1] };
        (t - 0.5 * dt, dt, before, (depth[i] - before) / dt)
    };
    let last = FLIGHT_STEPS as usize - 1;
    let (t, before, sigma, start) = if rng.next() < uniform {
        let t = rng.next() * tmax;
        // Steps are quadratic in i: t = tmax·(i/n)².
        let i = ((t / tmax).sqrt() * f64::from(FLIGHT_STEPS)).floor() as usize;
        let (start, _, before, sigma) = step(i.min(last));
        (t, before, sigma, start)
    } else {
        // τ* from the exponential truncated at τ: 1 − e^(−τ*) = ξ (1 − e^(−τ)).
        let target = -(-rng.next() * scatters).ln_1p();
        let i = depth.partition_point(|&d| d < target).min(last);
        let (start, dt, before, sigma) = step(i);
        let into = if sigma > 0.0 {
            ((target - before) / sigma).clamp(0.0, dt)
        } else {
            0.5 * dt
        };
        (start + into, before, sigma, start)
    };
    let tau_t = before + sigma * (t - start);
    let density = sigma * (-tau_t).exp();
    let pdf = (1.0 - uniform) * density / scatters + uniform / tmax;
    flight.at = x + dir * t;
    flight.weight = density / pdf;
    flight
}

/// Russian roulette: a path whose weight is under [`ROULETTE`] survives with chance
/// `weight/ROULETTE`, at that weight.
fn roulette(weight: &mut f64, rng: &mut Rng) -> bool {
    if *weight < ROULETTE {
        if rng.next() >= *weight / ROULETTE {
            return false;
        }
        *weight = ROULETTE;
    }
    true
}

/// One path's light of the scattering `orders` in channel `c`, per unit Esun.
fn trace(
    model: &Physical,
    ray: (DVec3, DVec3),
    sun: DVec3,
    orders: Orders,
    c: usize,
    rng: &mut Rng,
) -> f64 {
    let (viewer, view) = ray;
    let p = &model.profile;
    let (mut x, mut dir, mut weight) = (viewer, view, 1.0);
    let mut total = 0.0;
    for order in 1..=*orders.end() {
        let flight = forced_flight(model, x, dir, sun, c, rng);
        // The ground's share; none for the view ray itself (the dome draws the ground it sees).
        let reflected = match flight.ground {
            Some(_) if order > 1 => flight.transmittance * p.ground_albedo[c],
            _ => 0.0,
        };
        let carried = reflected + (1.0 - flight.transmittance);
        if let Some(ground) = flight.ground.filter(|_| reflected > 0.0) {
            if rng.next() * carried < reflected {
                // Reflected (chosen with chance reflected/carried): the sun on the ground over
                // π, and on in a cosine-weighted direction about the ground's normal.
                weight *= carried;
                let normal = ground.normalize();
                x = normal * p.planet_radius;
                if orders.contains(&order) {
                    let mu_g = normal.dot(sun).clamp(-1.0, 1.0);
                    let light = model.sun_light(p.planet_radius, mu_g)[c];
                    total += weight * light * mu_g.max(0.0) / PI;
                }
                if !roulette(&mut weight, rng) {
                    break;
                }
                dir = deflect(normal, rng.next().sqrt(), rng);
                continue;
            }
            weight *= carried / (1.0 - flight.transmittance);
        }
        if flight.weight <= 0.0 {
            break;
        }
        weight *= flight.weight;
        x = flight.at;
        let r = x.length();
        let (sr, sm, st) = p.coefficients(r);
        let scattering = sr[c] + sm[c];
        if scattering <= 0.0 || st[c] <= 0.0 {
            break;
        }
        weight *= scattering / st[c];
        let rayleigh_share = sr[c] / scattering;
        if orders.contains(&order) {
            // The sun seen from this vertex, through the air above it.
            let omc = 1.0 - dir.dot(sun);
            let phase = rayleigh_share * phase_rayleigh(omc)
                + (1.0 - rayleigh_share)
                    * phase_mie(omc, model.g, model.second_lobe, PhaseMode::Normalized);
            let light = model.sun_light(r, (x.dot(sun) / r).clamp(-1.0, 1.0))[c];
            total += weight * phase * light;
        }
        if !roulette(&mut weight, rng) {
            break;
        }
        let (next, share) = scatter_direction(model, dir, sun, rayleigh_share, rng);
        weight *= share;
        dir = next;
    }
    total
}

/// The direction a path goes on in after scattering at a vertex whose scattering is
/// `rayleigh_share` Rayleigh's, arriving along `dir`, and its weight. The next vertex sees the
/// sun through the haze's phase, whose peak a direction drawn from this vertex's phase alone
/// seldom points into (in haze at noon, drawing about the sun too halves the relative
/// deviation of the second order's paths, 2.9–3.9 → 1.4–1.7). So the
/// direction is drawn from a mixture, this vertex's phase or, with chance [`SUNWARD`] times
/// the haze's share, the haze's phase about the sun, and weighted by the phase over the
/// mixture's density (one-sample multiple importance sampling, balance heuristic: unbiased).
fn scatter_direction(
    model: &Physical,
    dir: DVec3,
    sun: DVec3,
    rayleigh_share: f64,
    rng: &mut Rng,
) -> (DVec3, f64) {
    let haze = |omc: f64| phase_mie(omc, model.g, model.second_lobe, PhaseMode::Normalized);
    let sunward = SUNWARD * (1.0 - rayleigh_share);
    let xi = rng.next();
    let next = if rng.next() < sunward {
        deflect(sun, sample_haze(xi, model.g, model.second_lobe, rng), rng)
    } else if rng.next() < rayleigh_share {
        deflect(dir, sample_rayleigh(xi), rng)
    } else {
        deflect(dir, sample_haze(xi, model.g, model.second_lobe, rng), rng)
    };
    let omc = 1.0 - dir.dot(next);
    let phase = rayleigh_share * phase_rayleigh(omc) + (1.0 - rayleigh_share) * haze(omc);
    let density = (1.0 - sunward) * phase + sunward * haze(1.0 - sun.dot(next));
    (next, phase / density)
}

/// The multiple scattering (orders ≥ 2) reaching the viewer of `model` along view zenith
/// cosine `mu`, with the sun at zenith cosine `mu_s` and `nu` = cos(view, sun); `paths` per
/// channel, reproducible from `seed`. `model`'s phase must be the normalised one.
#[must_use]
pub fn multiple_scattering(
    model: &Physical,
    mu: f64,
    mu_s: f64,
    nu: f64,
    paths: u32,
    seed: u64,
) -> Estimate {
    scattering(model, (mu, mu_s, nu), 2..=u32::MAX, paths, seed)
}

/// Scattering orders (1 is single scattering).
type Orders = std::ops::RangeInclusive<u32>;

/// The light of the scattering `orders` along `(mu, mu_s, nu)`.
fn scattering(
    model: &Physical,
    angles: (f64, f64, f64),
    orders: Orders,
    paths: u32,
    seed: u64,
) -> Estimate {
    let (mu, mu_s, nu) = angles;
    let sin = (1.0 - mu * mu).max(0.0).sqrt();
    let view = DVec3::new(sin, mu, 0.0);
    // The sun: cos(view, sun) = nu, its zenith cosine mu_s, on the +z side.
    let sun_sin = (1.0 - mu_s * mu_s).max(0.0).sqrt();
    let sx = if sin > 1e-9 {
        ((nu - mu * mu_s) / sin).clamp(-sun_sin, sun_sin)
    } else {
        0.0
    };
    let sun = DVec3::new(sx, mu_s, (sun_sin * sun_sin - sx * sx).max(0.0).sqrt());
    let viewer = DVec3::new(0.0, model.viewer_radius, 0.0);
    let mut out = Estimate {
        paths,
        ..Estimate::default()
    };
    for c in 0..3 {
        // Chunks of paths on all cores, each from its own stream.
        let (sum, sum2) = crate::parallel::map(CHUNKS, |chunk| {
            let stream = (c as u64 * u64::from(CHUNKS) + u64::from(chunk) + 1)
                .wrapping_mul(0xA24B_AED4_963E_E407);
            let mut rng = Rng(seed ^ stream);
            let share = paths / CHUNKS + u32::from(chunk < paths % CHUNKS);
            (0..share).fold((0.0, 0.0), |(s, s2), _| {
                let v = trace(model, (viewer, view), sun, orders.clone(), c, &mut rng);
                (s + v, s2 + v * v)
            })
        })
        .into_iter()
        .fold((0.0, 0.0), |a, b| (a.0 + b.0, a.1 + b.1));
        let n = f64::from(paths.max(1));
        let mean = sum / n;
        let var = (sum2 / n - mean * mean).max(0.0) / (n - 1.0).max(1.0);
        out.mean[c] = mean * model.sun_irradiance[c];
        out.std_error[c] = var.sqrt() * model.sun_irradiance[c];
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_phase_samplers_draw_their_phases() {
        // Mean cosines: Rayleigh's is 0, Henyey–Greenstein's is g; second moment of Rayleigh's
        // is 2/5.
        let mut rng = Rng(7);
        let n = 200_000;
        let (mut m1, mut m2, mut hg) = (0.0, 0.0, 0.0);
        // The haze's two lobes, a sharp forward one and a backward one: the moments of a
        // mixture are the lobes' weighted (HG's E[P_l(cos)] is g^l: E[cos] = g,
        // E[cos²] = (1 + 2g²)/3).
        let lobe = SecondLobe {
            g: -0.3,
            share: 0.2,
        };
        let (mut h1, mut h2) = (0.0, 0.0);
        for _ in 0..n {
            let c = sample_rayleigh(rng.next());
            m1 += c;
            m2 += c * c;
            hg += sample_henyey_greenstein(rng.next(), 0.76);
            let xi = rng.next();
            let c = sample_haze(xi, 0.9, lobe, &mut rng);
            h1 += c;
            h2 += c * c;
        }
        let n = f64::from(n);
        // Standard errors: 0.0017 (Rayleigh mean), 0.0007 (its second moment), 0.0007 (HG),
        // 0.0013 and 0.0010 (the two lobes' moments).
        assert!((m1 / n).abs() < 0.006, "{}", m1 / n);
        assert!((m2 / n - 0.4).abs() < 0.003, "{}", m2 / n);
        assert!((hg / n - 0.76).abs() < 0.003, "{}", hg / n);
        let second = |g: f64| (1.0 + 2.0 * g * g) / 3.0;
        assert!(
            (h1 / n - (0.8 * 0.9 - 0.2 * 0.3)).abs() < 0.005,
            "{}",
            h1 / n
        );
        let want = 0.8 * second(0.9) + 0.2 * second(-0.3);
        assert!((h2 / n - want).abs() < 0.004, "{} {want}", h2 / n);
    }

    use crate::model::phase::phase_henyey_greenstein;

    #[test]
    fn the_first_order_is_the_ray_marched_single_scattering() {
        // Order 1 alone is what the ray-march integrates without noise: the flights, their
        // forced-collision weights and the sun seen from each vertex, checked together.
        let atm = crate::Atmosphere::default();
        let model = Physical::new(
            &atm,
            super::super::physical::PhysicalSettings {
                multiple_size: (2, 2),
                multiple_directions: 1,
                // Its single scattering as it is (no δ-M forward peak in its extinction).
                band_passes: 0,
                ..super::super::physical::PhysicalSettings::gpu(512)
            },
        );
        for (mu, mu_s, nu) in [(0.5, 0.8, 0.6), (0.05, 0.1, 0.9), (0.9, 0.2, 0.0)] {
            let got = scattering(&model, (mu, mu_s, nu), 1..=1, 20_000, 11);
            let parts = model.inscatter_parts(mu, false, mu_s, nu);
            for c in 0..3 {
                let want = parts.rayleigh[c] * phase_rayleigh(1.0 - nu)
                    + parts.mie[c] * phase_henyey_greenstein(1.0 - nu, model.g);
                let (e, se) = (got.mean[c] - want, got.std_error[c]);
                // Four standard errors (a 6e-5 chance per check to fail by noise; the seed is
                // fixed) plus 0.5 % for the two marches' different steps.
                assert!(
                    e.abs() < 4.0 * se + 5e-3 * want,
                    "{mu} {mu_s} {nu} c{c}: {} vs {want} ± {se}",
                    got.mean[c]
                );
                assert!(se < 0.02 * want, "c{c}: standard error {se} of {want}");
            }
        }
    }

    #[test]
    fn the_grounds_light_is_the_tiers() {
        // What a bright ground adds to the multiple scattering, traced with every order and
        // the real phases, against what the physical tier adds (its f64 mirror at the GPU's
        // settings): the same increment from two different methods.
        let settings = super::super::physical::PhysicalSettings::gpu(128);
        let tier = |albedo: f64| {
            let atm = crate::Atmosphere {
                ground_albedo: [albedo; 3],
                ..crate::Atmosphere::default()
            };
            Physical::new(&atm, settings)
        };
        let (dark, bright) = (tier(0.0), tier(0.3));
        for (mu, mu_s, nu) in [
            (1.0, 0.87, 0.87),
            (0.1, 0.5, 0.8),
            (0.1, 0.5, -0.3),
            (0.5, 0.2, 0.3),
        ] {
            let traced: [Estimate; 2] =
                [&dark, &bright].map(|m| multiple_scattering(m, mu, mu_s, nu, 20_000, 5));
            let [lo, hi] =
                [&dark, &bright].map(|m| m.inscatter_parts(mu, false, mu_s, nu).multiple);
            let added = hi.iter().zip(lo).map(|(h, l)| h - l);
            for (c, got) in added.enumerate() {
                let want = traced[1].mean[c] - traced[0].mean[c];
                let se = traced[1].std_error[c].hypot(traced[0].std_error[c]);
                println!(
                    "{mu} {mu_s} {nu} c{c}: the ground adds {got:.4e} (tier) {want:.4e} ± {se:.1e} (traced), of {:.4e}",
                    traced[1].mean[c]
                );
                assert!(want > 4.0 * se, "{mu} {mu_s} {nu} c{c}: {want} ± {se}");
                // 6 %: what the tier leaves out (the series' isotropy, the phases cut at band
                // 2, the skylight on the ground a pass old: 1–5 % measured at 20 000 paths),
                // and three standard errors of the traced difference.
                assert!(
                    (got - want).abs() < 0.06 * want + 3.0 * se,
                    "{mu} {mu_s} {nu} c{c}: tier {got}, traced {want} ± {se}"
                );
            }
        }
    }

    #[test]
    fn deflection_keeps_the_angle_and_unit_length() {
        let mut rng = Rng(3);
        for dir in [DVec3::Z, -DVec3::Z, DVec3::new(0.6, 0.0, 0.8), -DVec3::Y] {
            for cos in [-0.9, 0.0, 0.3, 0.99] {
                let d = deflect(dir, cos, &mut rng);
                assert!((d.length() - 1.0).abs() < 1e-12);
                assert!((d.dot(dir) - cos).abs() < 1e-12, "{dir:?} {cos}");
            }
        }
    }
}
