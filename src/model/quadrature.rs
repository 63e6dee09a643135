//! The sphere rule of Hillaire's multiple-scattering integral `Ψ` (the physical tier's
//! `multiple_at`, in `physical.rs` and in `shaders/physical/multiple.wgsl`), one source for both:
//! the GPU's nodes are written into its shader from here ([`MultipleRule::define`]).
//!
//! The integrand over view directions (μ, φ) from a point has two features a uniform grid misses:
//! a step at the point's horizon μh (sky above, the ground below) and, just above it, the long
//! grazing rays through the lit limb, which carry most of the light at twilight. So μ is split
//! at μh and each side is integrated by Gauss–Legendre, the sky side in `u` with
//! `μ = μh + (1 − μh)·u²` (nodes crowd at the horizon), the ground side linearly. In φ the
//! integrand is even about the sun's azimuth, so `n` midpoints over [0, π] count twice.
//!
//! Over altitudes 0–40 km and sun zenith cosines 1 … −0.2, against a converged sum (this rule
//! at `n = 48`, 64 steps per direction): the GPU's `n = 8` at 12 steps (96 directions, 1152
//! steps per texel) is 2.8 % off on average, at most 25 % (deep twilight at 40 km, where only
//! the limb far below is lit); the reference's `n = 24` at 32 steps, 0.13 % / 1 %. The 24² = 576 equal-area directions at 20 steps (11 520 steps per texel)
//! that this rule replaced were 12.6 % off on average, at most 82 %, against 96² of them.

use std::f64::consts::PI;

/// Gauss–Legendre nodes and weights on [0, 1] (`n` ≥ 1): exact for polynomials of degree
/// `2n − 1`. Newton's iteration on the Legendre polynomial from Chebyshev's first guesses.
#[must_use]
pub fn gauss_legendre(n: u32) -> Vec<(f64, f64)> {
    let nf = f64::from(n);
    (0..n)
        .map(|i| {
            let mut x = (PI * (f64::from(i) + 0.75) / (nf + 0.5)).cos();
            let mut derivative = 1.0;
            for _ in 0..100 {
                // P_n(x) and P_{n−1}(x) by the three-term recurrence.
                let (mut p0, mut p1) = (1.0, x);
                for k in 2..=n {
                    let k = f64::from(k);
                    let p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
                    p0 = p1;
                    p1 = p2;
                }
                derivative = nf * (x * p1 - p0) / (x * x - 1.0);
                let dx = p1 / derivative;
                x -= dx;
                if dx.abs() < 1e-15 {
                    break;
                }
            }
            let weight = 2.0 / ((1.0 - x * x) * derivative * derivative);
            // From [−1, 1] to [0, 1], in ascending order.
            (0.5 * (1.0 - x), 0.5 * weight)
        })
        .collect()
}

/// Directions and weights of the `Ψ` integral at a point whose horizon is at `μh`.
#[derive(Clone, Debug, PartialEq)]
pub struct MultipleRule {
    /// Gauss–Legendre `(u, w)` on [0, 1] for the sky side (`n` nodes).
    pub above: Vec<(f64, f64)>,
    /// The same for the ground side (`n/2` nodes, at least 1: it is smooth and dimmer).
    pub below: Vec<(f64, f64)>,
    /// Midpoints over [0, π] of the azimuth from the sun.
    pub azimuths: u32,
}

impl MultipleRule {
    /// The rule of `n` (≥ 1): `1.5·n²` directions.
    #[must_use]
    pub fn new(n: u32) -> Self {
        Self {
            above: gauss_legendre(n),
            below: gauss_legendre((n / 2).max(1)),
            azimuths: n,
        }
    }

    /// `(μ, dμ)` of every μ node at a point whose horizon cosine is `mu_horizon`, sky side first;
    /// the `dμ` sum to 2.
    #[must_use]
    pub fn zenith_nodes(&self, mu_horizon: f64) -> Vec<(f64, f64)> {
        let sky = 1.0 - mu_horizon;
        let ground = 1.0 + mu_horizon;
        let above = self
            .above
            .iter()
            .map(|&(u, w)| (mu_horizon + sky * u * u, sky * 2.0 * u * w));
        let below = self
            .below
            .iter()
            .map(|&(u, w)| (-1.0 + ground * u, ground * w));
        above.chain(below).collect()
    }

    /// The `{{MULTIPLE_RULE}}` of `physical/multiple.wgsl`: the rule as WGSL constants.
    #[must_use]
    pub fn define(&self) -> (&'static str, String) {
        let array = |name: &str, nodes: &[(f64, f64)]| {
            let items: Vec<String> = nodes
                .iter()
                .map(|(u, w)| format!("vec2f({u:e}, {w:e})"))
                .collect();
            let n = nodes.len();
            format!(
                "const {name}_COUNT: u32 = {n}u;\nconst {name} = array<vec2f, {n}>({});\n",
                items.join(", ")
            )
        };
        let text = format!(
            "{}{}const MULTIPLE_AZIMUTHS: u32 = {}u;",
            array("MULTIPLE_ABOVE", &self.above),
            array("MULTIPLE_BELOW", &self.below),
            self.azimuths
        );
        ("MULTIPLE_RULE", text)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauss_legendre_integrates_polynomials_of_degree_2n_minus_1() {
        for n in [1u32, 2, 4, 8, 32] {
            let nodes = gauss_legendre(n);
            for degree in 0..2 * n {
                let sum: f64 = nodes.iter().map(|(u, w)| w * u.powi(degree as i32)).sum();
                let exact = 1.0 / f64::from(degree + 1);
                assert!((sum - exact).abs() < 1e-13, "n {n} degree {degree}: {sum}");
            }
        }
    }

    #[test]
    fn the_zenith_nodes_split_at_the_horizon_and_cover_the_sphere() {
        let rule = MultipleRule::new(8);
        for mh in [0.0, -0.11, -0.3] {
            let nodes = rule.zenith_nodes(mh);
            let total: f64 = nodes.iter().map(|n| n.1).sum();
            assert!((total - 2.0).abs() < 1e-13, "{mh}: {total}");
            let (sky, ground) = nodes.split_at(rule.above.len());
            assert!(sky.iter().all(|n| n.0 > mh && n.0 < 1.0));
            assert!(ground.iter().all(|n| n.0 < mh && n.0 > -1.0));
            // ∫ μ² dμ over [−1, 1] = 2/3 (the sky side is exact in u up to degree 15).
            let m2: f64 = nodes.iter().map(|(m, w)| m * m * w).sum();
            assert!((m2 - 2.0 / 3.0).abs() < 1e-12, "{mh}: {m2}");
        }
    }
}
