//! The full multiple-scattering reference for one sun: the f64 reference model
//! ([`Physical::reference`]) with its multiple scattering replaced by the path tracer's
//! ([`super::path_trace`], every order with the real phases), traced on a grid of view
//! directions and interpolated between them.
//!
//! Single scattering stays the model's noise-free ray-march (the tracer's first order
//! reproduces it). What the tracer adds is a correction, `traced − model` multiple scattering,
//! on a grid of view zenith angles × azimuths from the sun; it is smooth where the multiple
//! scattering itself is not (the step at the horizon is in both), so a coarse grid carries it.
//! The benchmark's reference images, the stability map and through them `Quality::Auto` are
//! judged against this.

use super::geometry::ray_hits_ground;
use super::path_trace::multiple_scattering;
use super::physical::Physical;
use super::{Aerial, Rgb, SkyModel, SkySample};
use crate::atmosphere::PhaseMode;

/// A grid of view directions: zenith angles and azimuths from the sun, degrees, ascending.
#[derive(Clone, Debug, PartialEq)]
pub struct DirectionGrid {
    /// View zenith angles, 0 to 180°.
    pub zenith: Vec<f64>,
    /// Azimuths from the sun's, 0 to 180° (the sky is symmetric about the sun's plane).
    pub azimuth: Vec<f64>,
}

/// The reference model with a traced correction of its multiple scattering for one sun.
#[derive(Clone, Debug)]
pub struct FullReference {
    /// The model (its single scattering, its transmittance, the disk).
    pub model: Physical,
    sun: [f64; 3],
    grid: DirectionGrid,
    /// `traced − model` multiple scattering at every grid node, zenith-major.
    correction: Vec<Rgb>,
    /// The tracer's standard error at every node.
    pub std_error: Vec<Rgb>,
}

/// The view's zenith angle and azimuth from the sun, degrees.
fn angles(view: [f64; 3], sun: [f64; 3]) -> (f64, f64) {
    let zenith = view[1].clamp(-1.0, 1.0).acos().to_degrees();
    let (vx, vz, sx, sz) = (view[0], view[2], sun[0], sun[2]);
    let dot = vx * sx + vz * sz;
    let cross = vx * sz - vz * sx;
    let azimuth = if dot == 0.0 && cross == 0.0 {
        0.0
    } else {
        cross.atan2(dot).abs().to_degrees()
    };
    (zenith, azimuth)
}

/// Linear weight of `x` between the nodes of `axis` (clamped at its ends): `(i, t)`.
fn locate(axis: &[f64], x: f64) -> (usize, f64) {
    if axis.len() < 2 {
        return (0, 0.0);
    }
    let i = axis.partition_point(|&a| a <= x).clamp(1, axis.len() - 1) - 1;
    let t = ((x - axis[i]) / (axis[i + 1] - axis[i])).clamp(0.0, 1.0);
    (i, t)
}

impl FullReference {
    /// Traces the grid for `sun` with `paths` paths per channel per node (0: no correction,
    /// the model alone). `model`'s phase must be the normalised one.
    #[must_use]
    pub fn trace(model: Physical, sun: [f64; 3], grid: DirectionGrid, paths: u32) -> Self {
        let nodes: Vec<(f64, f64)> = grid
            .zenith
            .iter()
            .flat_map(|&z| grid.azimuth.iter().map(move |&a| (z, a)))
            .collect();
        let (mut correction, mut std_error) = (Vec::new(), Vec::new());
        // The sun in the grid's frame: azimuth 0.
        let s = super::geometry::direction(sun[1].clamp(-1.0, 1.0).acos(), 0.0);
        for (k, &(zenith, azimuth)) in nodes.iter().enumerate() {
            if paths == 0 {
                correction.push([0.0; 3]);
                std_error.push([0.0; 3]);
                continue;
            }
            let view = super::geometry::direction(zenith.to_radians(), azimuth.to_radians());
            let nu: f64 = (0..3).map(|c| view[c] * s[c]).sum();
            let ground = ray_hits_ground(model.viewer_radius, view[1], model.profile.planet_radius);
            let own = model.inscatter_parts(view[1], ground, s[1], nu).multiple;
            let traced = multiple_scattering(&model, view[1], s[1], nu, paths, k as u64 + 1);
            correction.push(std::array::from_fn(|c| traced.mean[c] - own[c]));
            std_error.push(traced.std_error);
        }
        Self {
            model,
            sun,
            grid,
            correction,
            std_error,
        }
    }

    /// The correction at `view` (bilinear over the grid), for the sun it was traced for.
    #[must_use]
    pub fn correction(&self, view: [f64; 3]) -> Rgb {
        let (zenith, azimuth) = angles(view, self.sun);
        let (i, a) = locate(&self.grid.zenith, zenith);
        let (j, b) = locate(&self.grid.azimuth, azimuth);
        let n = self.grid.azimuth.len();
        let at = |i: usize, j: usize| {
            let (i, j) = (i.min(self.grid.zenith.len() - 1), j.min(n - 1));
            self.correction[i * n + j]
        };
        let (c00, c01, c10, c11) = (at(i, j), at(i, j + 1), at(i + 1, j), at(i + 1, j + 1));
        std::array::from_fn(|c| {
            let lo = c00[c] + (c01[c] - c00[c]) * b;
            let hi = c10[c] + (c11[c] - c10[c]) * b;
            lo + (hi - lo) * a
        })
    }
}

impl SkyModel for FullReference {
    fn sample(&self, view: [f64; 3], sun: [f64; 3]) -> SkySample {
        let mut s = self.model.sample(view, sun);
        // Traced for one sun: another gets the model alone.
        let same_sun = (0..3).all(|c| (sun[c] - self.sun[c]).abs() < 1e-9);
        if same_sun {
            // Never below zero: the correction replaces the multiple scattering, and the
            // tracer's noise must not make the sky negative.
            for (c, add) in self.correction(view).into_iter().enumerate() {
                s.inscatter[c] = (s.inscatter[c] + add).max(0.0);
                s.radiance[c] = (s.radiance[c] + add).max(0.0);
            }
        }
        s
    }

    fn aerial(&self, view: [f64; 3], sun: [f64; 3], distance: f64) -> Option<Aerial> {
        self.model.aerial(view, sun, distance)
    }

    fn hits_ground(&self, mu: f64) -> bool {
        self.model.hits_ground(mu)
    }

    fn sun_irradiance(&self) -> Rgb {
        self.model.sun_irradiance()
    }

    fn sun_angular_radius(&self) -> f64 {
        self.model.sun_angular_radius()
    }

    fn rayleigh_height(&self) -> f64 {
        self.model.rayleigh_height()
    }

    fn set_phase(&mut self, g: f64, phase: PhaseMode) {
        self.model.set_phase(g, phase);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn angles_and_grid_lookup() {
        let sun = super::super::geometry::direction(1.0, 0.7);
        let view = super::super::geometry::direction(0.5, 0.7 + 1.2);
        let (z, a) = angles(view, sun);
        assert!((z - 0.5f64.to_degrees()).abs() < 1e-9);
        assert!((a - 1.2f64.to_degrees()).abs() < 1e-9, "{a}");
        assert_eq!(locate(&[0.0, 10.0, 30.0], 20.0), (1, 0.5));
        assert_eq!(locate(&[0.0, 10.0, 30.0], 45.0), (1, 1.0));
        assert_eq!(locate(&[0.0, 10.0, 30.0], -5.0), (0, 0.0));
    }
}
