//! The physical tier in f64: exponential density profiles, ray-marched single scattering and
//! Hillaire's (2020) multiple-scattering term. Mirror of `shaders/common/physical.wgsl`, with the
//! same function names; the same code at high step counts and fine tables is the reference
//! every method is judged against ([`PhysicalSettings::reference`]).
//!
//! The medium, per unit length at altitude `h`:
//! - Rayleigh scattering `βR·e^(−h/HR)`, Mie scattering `βM·e^(−h/HM)`, Mie absorption
//!   `βMa·e^(−h/HM)` (HR, HM are the same numbers as the Hoffman tier's layer thicknesses: a
//!   homogeneous layer of thickness H has the vertical optical depth of an exponential with
//!   scale height H, so both tiers describe the same column of air);
//! - ozone absorption `βO·max(0, 1 − |h − 25 km|/15 km)` (zero unless the atmosphere sets it);
//! - nothing above `atmosphere_radius`; a Lambert ground of albedo `a` (per channel).
//!
//! Radiance along a view ray from radius `r` (the viewer), per unit sun irradiance `Esun`:
//! `L = φR(γ)·SR + φHG(γ)·SM + MS`, with, along the ray `t ∈ [0, tmax]`,
//! - `SX = Esun ∫ T(0,t) σX(t) Tsun(t) dt` (X = R, M: the phase-free single scattering, phases
//!   applied per pixel as in the Hoffman tier — the view–sun angle γ is the same at every point
//!   of a straight ray, so the phase factors out of the integral exactly);
//! - `Tsun(t) = exp(−τtop(r_t, max(μs_t, μhorizon(r_t)))) · vis(r_t, μs_t)`: the sunlight at the
//!   point, through the air above it, times the part of the disk above that point's horizon.
//!   The planet's shadow is per point, so the upper air stays lit after sunset: twilight;
//! - `MS = Esun ∫ T(0,t) (σR + σM)(t) Ψ(r_t, μs_t) dt` with Hillaire's `Ψ = L2/(1 − fms)`: `L2` the
//!   second-order light arriving at a point from every direction with isotropic phases and
//!   `fms` the fraction of light scattered again (the geometric series of all higher orders
//!   under the same isotropy). Its error against full multiple scattering is the isotropy
//!   assumption's, measured by path tracing every order ([`super::path_trace`]).
//! - δ-M in the light field's band passes: the haze's phase cut at band 2 spreads its forward
//!   peak over the sphere. Its band-3 coefficient `f` ([`bands::forward_peak`]) is taken out
//!   of the bands the field scatters with and left in the direction of travel: the light
//!   arriving at a texel is carried with the extinction `σt − f·σM` (Wiscombe 1977). The view
//!   ray keeps the full phase and extinction: there δ-M's unspread peak carries the sharp
//!   horizon and aureole too far (in clear air the horizon came out 6–10 % too bright).
//!   Instead its haze scatters the aureole of the field a second time whole: `M(s)`, the
//!   haze's phase-free single scattering from the sun's direction, times what bands 0–2 leave
//!   of the phase's self-convolution ([`bands::aureole_remainder`]).
//! - The ground: a direction of the sphere integrals that meets it brings the light it
//!   reflects, `a/π` times its irradiance, through the air between ([`Physical::ground_light`]).
//!   In `L2` that is the sun's alone (Hillaire's); in the light field's band passes the sky's
//!   too, from the pass before ([`bands::irradiance_up`]). The geometric series of `fms` takes
//!   the ground in as it takes the air: the same isotropic source everywhere lights the ground
//!   through the air above it ([`Physical::ground_return`]), which reflects `a/π` of it.
//!
//! Integrals are sums over `steps` steps growing quadratically from the viewer ([`ray_step`]),
//! each step's light weighted by `(1 − e^(−σt·dt))/σt` ([`step_weight`]); the transmittance
//! towards the top and
//! `Ψ` come from tables (Bruneton's transmittance parametrization, Hillaire's 32×32 `Ψ` layout),
//! interpolated bilinearly — the GPU bakes the same tables.

use std::f64::consts::PI;

use super::bands;
use super::geometry::sun_visibility;
use super::geometry::{
    c_ground, c_top, distance_to_ground, distance_to_top, horizon_mu, ray_hits_ground,
};
use super::phase::{phase_mie, phase_mode_factors, phase_rayleigh, SecondLobe};
use super::quadrature::MultipleRule;
use super::Rgb;
use super::{Aerial, SkyModel, SkySample};
use crate::atmosphere::{Atmosphere, PhaseMode};

/// Altitude of the ozone layer's peak, m.
pub const OZONE_CENTER: f64 = 25_000.0;
/// Half width of the ozone tent, m.
pub const OZONE_HALF_WIDTH: f64 = 15_000.0;

/// Step counts and table sizes of the physical tier.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct PhysicalSettings {
    /// Midpoint steps along every view ray (and along the optical-depth table's rays).
    pub steps: u32,
    /// Optical-depth (τ) table `(μ texels, r texels)`.
    pub optical_depth_size: (u32, u32),
    /// Multiple-scattering table `(μs texels, altitude texels)`.
    pub multiple_size: (u32, u32),
    /// The rule of the sphere integral of `Ψ` ([`MultipleRule::new`]: `1.5·n²` directions,
    /// crowded at each point's horizon).
    pub multiple_directions: u32,
    /// Midpoint steps along each of those directions.
    pub multiple_steps: u32,
    /// Passes of the light field's bands ([`super::bands`]; 0: Hillaire's isotropic `Ψ`
    /// alone). Each projects the light arriving at every texel of the `Ψ` table — single
    /// scattering with the real phases plus the multiple scattering of the pass before — onto
    /// spherical harmonics, through which the next scattering takes the real phases.
    pub band_passes: u32,
    /// The highest band of the light field, 1 to [`bands::MAX_BAND`]: 2 holds clear air's
    /// broad aureole; haze's sharp one needs more (docs/measurements.md).
    pub field_band: u32,
}

impl PhysicalSettings {
    /// What the GPU bake uses for a given ray-march step count: Hillaire's table sizes (256×64
    /// transmittance, `Ψ` by 12 steps per direction, which `lut.multiple_steps` sets), but `Ψ` with 64 texels of μs instead of 32
    /// (at twilight that halves its error, 9 % → 2 % of the multiple scattering), its sphere
    /// integral by the 96 directions of [`MultipleRule::new`]`(8)` (Hillaire's 64 equal-area
    /// ones leave the multiple scattering 10 % short by day and 3.4× short at 8° of solar
    /// depression, where only the limb's upper air is lit; the rule's accuracy is in
    /// `model::quadrature`).
    #[must_use]
    pub fn gpu(steps: u32) -> Self {
        Self {
            steps,
            optical_depth_size: (256, 64),
            multiple_size: (64, 32),
            multiple_directions: 12,
            multiple_steps: 12,
            band_passes: 2,
            field_band: 2,
        }
    }

    /// The reference: steps, tables and directions beyond what the result needs. Measured at
    /// noon, at 4° and at 8° of solar depression: doubling the steps, the τ table or the `Ψ`
    /// steps changes nothing in the fifth digit; doubling the `Ψ` table moves the multiple
    /// scattering by under 1 %; `Ψ` by the sphere rule of 24 (864 directions) at 32 steps is
    /// within 0.13 % on average (max 1 %) of the rule of 48 at 64 steps (`model::quadrature`).
    #[must_use]
    pub fn reference() -> Self {
        Self {
            steps: 512,
            optical_depth_size: (512, 128),
            multiple_size: (128, 32),
            multiple_directions: 24,
            multiple_steps: 32,
            band_passes: 2,
            field_band: 2,
        }
    }
}

/// The medium's coefficients and the shells that bound it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Profile {
    /// βR at the ground, 1/m.
    pub rayleigh: Rgb,
    /// βM at the ground, 1/m.
    pub mie: Rgb,
    /// βM + βMa at the ground, 1/m.
    pub mie_extinction: Rgb,
    /// βO at the ozone peak, 1/m.
    pub ozone: Rgb,
    /// HR, m.
    pub rayleigh_height: f64,
    /// HM, m.
    pub mie_height: f64,
    /// R, m.
    pub planet_radius: f64,
    /// Top of the atmosphere, m.
    pub top_radius: f64,
    /// The ground's Lambert albedo.
    pub ground_albedo: Rgb,
}

impl Profile {
    /// The profile of an atmosphere.
    #[must_use]
    pub fn new(atm: &Atmosphere) -> Self {
        let mie = atm.mie_scattering_effective();
        let absorption = atm.mie_absorption_effective();
        Self {
            rayleigh: atm.rayleigh_scattering_effective(),
            mie,
            mie_extinction: std::array::from_fn(|c| mie[c] + absorption[c]),
            ozone: atm.ozone_absorption_effective(),
            rayleigh_height: atm.rayleigh_scale_height,
            mie_height: atm.mie_scale_height,
            planet_radius: atm.planet_radius,
            top_radius: atm.atmosphere_radius,
            ground_albedo: atm.ground_albedo,
        }
    }

    /// `(σR, σM, σt)` at radius `r` (altitude clamped at 0).
    #[must_use]
    pub fn coefficients(&self, r: f64) -> (Rgb, Rgb, Rgb) {
        let h = (r - self.planet_radius).max(0.0);
        let dr = (-h / self.rayleigh_height).exp();
        let dm = (-h / self.mie_height).exp();
        let dozone = (1.0 - (h - OZONE_CENTER).abs() / OZONE_HALF_WIDTH).max(0.0);
        let sr = self.rayleigh.map(|b| b * dr);
        let sm = self.mie.map(|b| b * dm);
        let st =
            std::array::from_fn(|c| sr[c] + self.mie_extinction[c] * dm + self.ozone[c] * dozone);
        (sr, sm, st)
    }

    /// Optical depth from `r` along `mu` to the top, by `steps` midpoint steps.
    #[must_use]
    pub fn optical_depth_to_top(&self, r: f64, mu: f64, steps: u32) -> Rgb {
        let d = distance_to_top(r, mu, c_top(r, self.top_radius));
        let mut tau = [0.0; 3];
        for i in 0..steps {
            let (t, dt) = ray_step(i, steps, d);
            let (_, _, st) = self.coefficients(radius_at(r, mu, t));
            for c in 0..3 {
                tau[c] += st[c] * dt;
            }
        }
        tau
    }
}

/// Step `i` of `steps` along a ray of length `tmax`: its midpoint and length. Steps grow
/// quadratically (`t = tmax·(i/n)²`): short near the viewer, where the air is densest and the
/// light is least attenuated, long far away, as Hillaire's LUT passes space them.
#[must_use]
pub fn ray_step(i: u32, steps: u32, tmax: f64) -> (f64, f64) {
    let n = f64::from(steps);
    let (a, b) = (f64::from(i) / n, f64::from(i + 1) / n);
    let (t0, t1) = (tmax * a * a, tmax * b * b);
    (0.5 * (t0 + t1), t1 - t0)
}

/// `∫ e^(−σt) dt` over a step of length `dt`, `(1 − e^(−σ dt))/σ`: the step's light weighted
/// by its own extinction (Hillaire's energy-conserving integration), which stays right for
/// steps of any optical thickness (a hazy horizon reaches τ = 10 in the first kilometres).
#[must_use]
pub fn step_weight(sigma: f64, dt: f64) -> f64 {
    let x = sigma * dt;
    if x < 1e-4 {
        dt * (1.0 - 0.5 * x)
    } else {
        -(-x).exp_m1() / sigma
    }
}

/// Length of a ray from `r` along `mu` to the ground (if it `hits_ground`) or to the top.
#[must_use]
pub fn ray_length(profile: &Profile, r: f64, mu: f64, hits_ground: bool) -> f64 {
    if hits_ground {
        distance_to_ground(r, mu, c_ground(r, profile.planet_radius))
    } else {
        distance_to_top(r, mu, c_top(r, profile.top_radius))
    }
}

/// Radius at distance `t` along a ray from `r` with zenith cosine `mu`.
#[must_use]
pub fn radius_at(r: f64, mu: f64, t: f64) -> f64 {
    (r * r + t * t + 2.0 * r * t * mu).max(0.0).sqrt()
}

/// An RGB table on a `width × height` grid of texel centres (texel `i` at coordinate `i`).
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    /// Texels across.
    pub width: u32,
    /// Texels down.
    pub height: u32,
    /// Row-major values.
    pub texels: Vec<Rgb>,
}

impl Table {
    fn bake(width: u32, height: u32, f: impl Fn(u32, u32) -> Rgb + Sync) -> Self {
        let texels = crate::parallel::map(width * height, |i| f(i % width, i / width));
        Self {
            width,
            height,
            texels,
        }
    }

    /// Bilinear value at unit coordinates, in log space: `exp` of the interpolated `ln`
    /// (values below 1e-37 count as 1e-37), exact for exponential fall-offs.
    #[must_use]
    pub fn sample_log(&self, u: f64, v: f64) -> Rgb {
        self.tile(&self.footprint(1, u, v), 0, |t| {
            t.map(|t| t.max(1e-37).ln())
        })
        .map(f64::exp)
    }

    /// Bilinear value at unit coordinates `(u, v) ∈ [0, 1]²` (0 and 1 the end texel centres).
    #[must_use]
    pub fn sample(&self, u: f64, v: f64) -> Rgb {
        self.tile(&self.footprint(1, u, v), 0, |t| t)
    }

    /// Where `(u, v)` falls in each of `tiles` equal tiles side by side: the same four texels
    /// and weights in every tile, so a lookup of all the light field's tiles finds them once.
    fn footprint(&self, tiles: u32, u: f64, v: f64) -> Footprint {
        let width = self.width / tiles;
        let axis = |x: f64, n: u32| {
            let c = x.clamp(0.0, 1.0) * f64::from(n - 1);
            let i = (c.floor() as u32).min(n.saturating_sub(2));
            (i, (c - f64::from(i)).clamp(0.0, 1.0))
        };
        let (i, a) = axis(u, width);
        let (j, b) = axis(v, self.height);
        let at = |x: u32, y: u32| (y.min(self.height - 1) * self.width + x.min(width - 1)) as usize;
        Footprint {
            texels: [at(i, j), at(i + 1, j), at(i, j + 1), at(i + 1, j + 1)],
            weights: (a, b),
            tile_width: width as usize,
        }
    }

    /// The bilinear value of tile `k` at `footprint`, of the texels mapped by `f`.
    fn tile(&self, footprint: &Footprint, k: u32, f: impl Fn(Rgb) -> Rgb) -> Rgb {
        let offset = k as usize * footprint.tile_width;
        let [t00, t10, t01, t11] = footprint.texels.map(|i| f(self.texels[offset + i]));
        let (a, b) = footprint.weights;
        std::array::from_fn(|c| {
            let lo = t00[c] + (t10[c] - t00[c]) * a;
            let hi = t01[c] + (t11[c] - t01[c]) * a;
            lo + (hi - lo) * b
        })
    }
}

/// A bilinear lookup's texels (indices in tile 0) and weights, shared by every tile of a table.
struct Footprint {
    texels: [usize; 4],
    weights: (f64, f64),
    tile_width: usize,
}

/// Bruneton's transmittance parametrization: unit coordinates `(x_mu, x_r)` of a ray from `r`
/// along `mu` (above its horizon) to the top. `x_r` is uniform in the distance to the horizon,
/// `x_mu` in the distance to the top between its least and greatest values from `r`.
#[must_use]
pub fn optical_depth_coords(profile: &Profile, r: f64, mu: f64) -> (f64, f64) {
    let (pr, top) = (profile.planet_radius, profile.top_radius);
    let big_h = ((top - pr) * (top + pr)).sqrt();
    let rho = ((r - pr) * (r + pr)).max(0.0).sqrt();
    let d = distance_to_top(r, mu, c_top(r, top));
    let (d_min, d_max) = (top - r, rho + big_h);
    let x_mu = if d_max > d_min {
        (d - d_min) / (d_max - d_min)
    } else {
        0.0
    };
    (x_mu.clamp(0.0, 1.0), (rho / big_h).clamp(0.0, 1.0))
}

/// The ray `(r, mu)` at unit coordinates (inverse of [`optical_depth_coords`]).
#[must_use]
pub fn optical_depth_ray(profile: &Profile, x_mu: f64, x_r: f64) -> (f64, f64) {
    let (pr, top) = (profile.planet_radius, profile.top_radius);
    let big_h = ((top - pr) * (top + pr)).sqrt();
    let rho = big_h * x_r;
    let r = (rho * rho + pr * pr).sqrt();
    let (d_min, d_max) = (top - r, rho + big_h);
    let d = d_min + x_mu * (d_max - d_min);
    let mu = if d <= 0.0 {
        1.0
    } else {
        ((big_h * big_h - rho * rho - d * d) / (2.0 * r * d)).clamp(-1.0, 1.0)
    };
    (r, mu)
}

/// Where the sunlight at a point of a view ray comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Lookup {
    /// The transmittance and `Ψ` tables: the physical tier.
    Tables,
    /// A nested march of `steps` steps towards the sun, and no multiple scattering: the
    /// per-pixel brute force every LUT is meant to beat.
    Direct,
}

/// The physical model: its profile, its two tables, and the viewer.
#[derive(Clone, Debug, PartialEq)]
pub struct Physical {
    /// How sunlight and multiple scattering are found along a ray.
    pub lookup: Lookup,
    /// The medium.
    pub profile: Profile,
    /// Step counts and table sizes.
    pub settings: PhysicalSettings,
    /// Optical depth to the top, over [`optical_depth_coords`].
    pub transmittance: Table,
    /// `Ψ` (per unit Esun, 1/sr), x: μs from −1 to 1 ([`multiple_u`]), y: altitude
    /// by [`multiple_v`].
    pub multiple: Table,
    /// The light field's bands on the same grid (after [`PhysicalSettings::band_passes`] > 0),
    /// [`bands::tiles`] tiles side by side: tile 0 the logarithm of the band-0 coefficient
    /// (per unit Esun: interpolated in log space like `Ψ`, stored as its logarithm so the
    /// GPU's march takes no logarithms), then the others over it, then the aureole's `M(s)`
    /// over it.
    pub bands: Option<Table>,
    /// Viewer radius, m.
    pub viewer_radius: f64,
    /// Esun, W·m⁻²·nm⁻¹.
    pub sun_irradiance: Rgb,
    /// Sun disk angular radius, rad.
    pub sun_angular_radius: f64,
    /// Henyey–Greenstein g.
    pub g: f64,
    /// The haze's second phase lobe.
    pub second_lobe: SecondLobe,
    /// Phase constants.
    pub phase: PhaseMode,
}

/// The three phase-free parts of the light scattered into a view ray, W·m⁻²·nm⁻¹ (per unit
/// phase for the first two).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PhysicalParts {
    /// Single Rayleigh scattering, to be multiplied by φR.
    pub rayleigh: Rgb,
    /// Single Mie scattering, to be multiplied by φHG.
    pub mie: Rgb,
    /// Multiple scattering (isotropic), radiance as it is.
    pub multiple: Rgb,
    /// Transmittance along the ray.
    pub transmittance: Rgb,
}

impl Physical {
    /// Builds the tables for `atm` at `settings` (all cores). `atm` should be validated.
    #[must_use]
    pub fn new(atm: &Atmosphere, settings: PhysicalSettings) -> Self {
        let profile = Profile::new(atm);
        let (tw, th) = settings.optical_depth_size;
        let transmittance = Table::bake(tw, th, |x, y| {
            let (r, mu) = optical_depth_ray(
                &profile,
                f64::from(x) / f64::from(tw - 1),
                f64::from(y) / f64::from(th - 1),
            );
            profile.optical_depth_to_top(r, mu, settings.steps)
        });
        let placeholder = Table {
            width: 2,
            height: 2,
            texels: vec![[0.0; 3]; 4],
        };
        let mut model = Self::from_tables(atm, settings, transmittance, placeholder, None);
        let (mw, mh) = settings.multiple_size;
        let multiple = Table::bake(mw, mh, |x, y| {
            let (r, mu_s) = multiple_texel(&model.profile, mw, mh, x, y);
            model.multiple_at(r, mu_s)
        });
        model.multiple = multiple;
        let pass = |model: &Self, rows: u32, sky: Option<&Table>| {
            let texels = crate::parallel::map(mw * rows, |i| {
                let (r, mu_s) = multiple_texel(&model.profile, mw, mh, i % mw, i / mw);
                model.bands_at(r, mu_s, sky)
            });
            bands_table(&texels, mw, rows, model.field_band())
        };
        // The sky the first pass's ground reflects: the ground row of a pass from Ψ alone
        // (without it the ground's skylight would lag a pass behind: 10–25 % of the ground's
        // light in blue at two passes, against the path tracer).
        let mut sky = (settings.band_passes > 0).then(|| pass(&model, 1, None));
        for _ in 0..settings.band_passes {
            let bands = pass(&model, mh, sky.as_ref().or(model.bands.as_ref()));
            model.bands = Some(bands);
            sky = None;
        }
        model
    }

    /// The model of `atm` with its tables computed before by [`Self::new`] with the same
    /// `settings` (read back from a cache, say).
    #[must_use]
    pub fn from_tables(
        atm: &Atmosphere,
        settings: PhysicalSettings,
        transmittance: Table,
        multiple: Table,
        bands: Option<Table>,
    ) -> Self {
        Self {
            lookup: Lookup::Tables,
            profile: Profile::new(atm),
            settings,
            transmittance,
            multiple,
            bands,
            viewer_radius: atm.viewer_radius(),
            sun_irradiance: atm.sun_irradiance,
            sun_angular_radius: atm.sun_angular_radius,
            g: atm.mie_g,
            second_lobe: SecondLobe::of(atm),
            phase: atm.phase,
        }
    }

    /// The per-pixel ray-march with `steps` steps along the view ray and towards the sun.
    #[must_use]
    pub fn direct(atm: &Atmosphere, steps: u32) -> Self {
        let settings = PhysicalSettings {
            steps,
            optical_depth_size: (2, 2),
            multiple_size: (2, 2),
            multiple_directions: 0,
            multiple_steps: 0,
            band_passes: 0,
            field_band: 2,
        };
        Self {
            lookup: Lookup::Direct,
            ..Self::new(atm, settings)
        }
    }

    /// The reference model of `atm`.
    #[must_use]
    pub fn reference(atm: &Atmosphere) -> Self {
        Self::new(atm, PhysicalSettings::reference())
    }

    /// Optical depth from `r` along `mu` to the top, from the table (rays below the point's
    /// horizon take the horizon's value: their light is cut by the visibility factor anyway).
    #[must_use]
    pub fn optical_depth_to_top(&self, r: f64, mu: f64) -> Rgb {
        let mu = mu.max(horizon_mu(r, self.profile.planet_radius));
        if self.lookup == Lookup::Direct {
            return self
                .profile
                .optical_depth_to_top(r, mu, self.settings.steps);
        }
        let (u, v) = optical_depth_coords(&self.profile, r, mu);
        self.transmittance.sample(u, v)
    }

    /// Sunlight reaching radius `r` with the sun at zenith cosine `mu_s`, per unit Esun.
    #[must_use]
    pub fn sun_light(&self, r: f64, mu_s: f64) -> Rgb {
        let vis = sun_visibility(r, mu_s, self.profile.planet_radius, self.sun_angular_radius);
        if vis <= 0.0 {
            return [0.0; 3];
        }
        self.optical_depth_to_top(r, mu_s).map(|t| (-t).exp() * vis)
    }

    /// `Ψ` at `(r, mu_s)` from the table.
    #[must_use]
    pub fn multiple_lookup(&self, r: f64, mu_s: f64) -> Rgb {
        if self.lookup == Lookup::Direct {
            return [0.0; 3];
        }
        let v = multiple_v(&self.profile, r);
        // In log space: Ψ falls off exponentially once the sun is below a point's horizon,
        // where a linear interpolation overshoots (by 60 % at twilight over 32 texels).
        self.multiple.sample_log(multiple_u(mu_s), v)
    }

    /// The multiple scattering sent along a direction of local zenith cosine `mu` from a point
    /// at radius `r` (sun at local zenith cosine `mu_s`, `nu` = cos(direction, sun)), per unit
    /// Esun and per unit Rayleigh and Mie scattering coefficient: from the light field's bands
    /// with the real phases once they are baked, `(Ψ, Ψ)` before.
    #[must_use]
    pub fn multiple_source(&self, r: f64, mu: f64, mu_s: f64, nu: f64) -> (Rgb, Rgb) {
        self.source(r, mu, mu_s, nu, false)
    }

    /// [`Self::multiple_source`] along a view ray, or (`field`) for the light field's band
    /// passes. A view ray's haze scatters the aureole a second time whole
    /// ([`bands::aureole_remainder`]); the field's scatters it by δ-M, with the haze's phase
    /// less its forward peak, which the march that takes it carries on with the diffuse
    /// extinction ([`Self::forward_peak`]).
    fn source(&self, r: f64, mu: f64, mu_s: f64, nu: f64, field: bool) -> (Rgb, Rgb) {
        let f = if field { self.forward_peak() } else { 0.0 };
        let Some((c, aureole)) = self
            .bands
            .as_ref()
            .map(|t| self.band_coefficients(t, r, mu_s))
        else {
            let psi = self.multiple_lookup(r, mu_s);
            return (psi, psi.map(|v| (1.0 - f) * v));
        };
        let (rayleigh, mie) = bands::phase_bands(self.g, self.second_lobe, self.phase);
        let phases = (rayleigh, mie.map(|p| p - f));
        let band = self.field_band();
        let x = bands::toward_sun(mu, mu_s, nu);
        let (jr, jm) = bands::scattered(&c, mu, x, &phases, band);
        if field {
            return (jr, jm);
        }
        let rest = bands::aureole_remainder(1.0 - nu, self.g, self.second_lobe, self.phase, band);
        (
            jr,
            std::array::from_fn(|ch| (jm[ch] + aureole[ch] * rest).max(0.0)),
        )
    }

    /// The haze's δ-M forward peak ([`bands::forward_peak`]) where the multiple scattering
    /// takes the real phases (band passes), else 0: Hillaire's isotropic `Ψ` is its own
    /// approximation.
    #[must_use]
    pub fn forward_peak(&self) -> f64 {
        if self.settings.band_passes == 0 {
            return 0.0;
        }
        bands::forward_peak(self.g, self.second_lobe, self.phase, self.field_band())
    }

    /// The highest band of the light field ([`PhysicalSettings::field_band`]).
    #[must_use]
    pub fn field_band(&self) -> usize {
        self.settings.field_band as usize
    }

    /// The light field's coefficients at `(r, mu_s)` and its aureole's `M(s)`, interpolated
    /// in `table` (laid out as [`Self::bands`]).
    fn band_coefficients(&self, table: &Table, r: f64, mu_s: f64) -> (bands::Coefficients, Rgb) {
        let count = bands::coefficients(self.field_band());
        let tiles = count as u32 + 1;
        let (u, v) = (multiple_u(mu_s), multiple_v(&self.profile, r));
        let footprint = table.footprint(tiles, u, v);
        let c0 = table.tile(&footprint, 0, |t| t).map(f64::exp);
        let over_c0 = |k: usize| -> Rgb {
            let ratio = table.tile(&footprint, k as u32, |t| t);
            std::array::from_fn(|ch| ratio[ch] * c0[ch])
        };
        let c = std::array::from_fn(|k| match k {
            0 => c0,
            _ if k < count => over_c0(k),
            _ => [0.0; 3],
        });
        (c, over_c0(count))
    }

    /// The light the ground reflects into a ray from radius `r` that meets it `tmax` along
    /// (the sun at zenith cosine `mu_s` from the ray's start, `nu` = cos(ray, sun)), per unit
    /// Esun, before the air between: `a/π` times the sun's irradiance there and, with the
    /// bands of the light field there (`sky`), the sky's ([`bands::irradiance_up`]).
    #[must_use]
    pub fn ground_light(&self, r: f64, mu_s: f64, nu: f64, tmax: f64, sky: Option<&Table>) -> Rgb {
        let p = &self.profile;
        let ground = p.planet_radius;
        let mu_g = ((r * mu_s + tmax * nu) / ground).clamp(-1.0, 1.0);
        let sun = self.sun_light(ground, mu_g).map(|s| s * mu_g.max(0.0));
        let skylight = sky.map_or([0.0; 3], |t| {
            bands::irradiance_up(&self.band_coefficients(t, ground, mu_g).0)
        });
        std::array::from_fn(|c| p.ground_albedo[c] / PI * (sun[c] + skylight[c]))
    }

    /// The light field's coefficients at `(r, mu_s)` (one texel of [`Self::bands`]): the light
    /// arriving from every direction of [`MultipleRule`] — single scattering with the real
    /// phases, multiple scattering by [`Self::multiple_source`], the ground's light with the
    /// skylight of the bands `sky` — projected onto [`bands::basis`]; and the aureole's `M(s)`.
    #[must_use]
    pub fn bands_at(&self, r: f64, mu_s: f64, sky: Option<&Table>) -> (bands::Coefficients, Rgb) {
        let s = self.settings;
        let rule = MultipleRule::new(s.multiple_directions);
        let sun_sin = (1.0 - mu_s * mu_s).max(0.0).sqrt();
        let d_phi = 2.0 * PI / f64::from(rule.azimuths);
        // The Mie single scattering's peak towards the sun is narrower than the rule's spacing:
        // its phase-free light from the sun's own direction, `M(s)`, is projected exactly
        // (Funk–Hecke: `∫ pM(ω'·s) Y(ω') dω' = p̂_l Y(s)`) and only `pM·(M(ω') − M(s))`,
        // which vanishes at the peak, by the rule.
        let (_, peak) = self.light_arriving(r, mu_s, mu_s, 1.0, sky);
        let (_, mie_bands) = bands::phase_bands(self.g, self.second_lobe, self.phase);
        let band = self.field_band();
        let count = bands::coefficients(band);
        let y_sun = bands::basis(mu_s, sun_sin, band);
        let mut out: bands::Coefficients =
            std::array::from_fn(|k| peak.map(|m| m * mie_bands[bands::BAND[k]] * y_sun[k]));
        for (mu, d_mu) in rule.zenith_nodes(horizon_mu(r, self.profile.planet_radius)) {
            let sin = (1.0 - mu * mu).max(0.0).sqrt();
            for j in 0..rule.azimuths {
                let phi = PI * (f64::from(j) + 0.5) / f64::from(rule.azimuths);
                let x = sin * phi.cos();
                let nu = x * sun_sin + mu * mu_s;
                let (rest, mie) = self.light_arriving(r, mu, mu_s, nu, sky);
                let pm = phase_mie(1.0 - nu, self.g, self.second_lobe, self.phase);
                let y = bands::basis(mu, x, band);
                for (k, c) in out.iter_mut().take(count).enumerate() {
                    for ch in 0..3 {
                        let light = rest[ch] + pm * (mie[ch] - peak[ch]);
                        c[ch] += light * y[k] * d_mu * d_phi;
                    }
                }
            }
        }
        (out, peak)
    }

    /// The light arriving at radius `r` from the direction `(mu, nu)`, per unit Esun, along the
    /// ray to the top or the ground: every order but the sun's own and Mie's single scattering,
    /// and that phase-free (`(rest, mie)`).
    fn light_arriving(
        &self,
        r: f64,
        mu: f64,
        mu_s: f64,
        nu: f64,
        sky: Option<&Table>,
    ) -> (Rgb, Rgb) {
        let p = &self.profile;
        let steps = self.settings.multiple_steps;
        let ground = ray_hits_ground(r, mu, p.planet_radius);
        let tmax = ray_length(p, r, mu, ground);
        let (kr, _) = phase_mode_factors(self.phase, self.g);
        let pr = kr * phase_rayleigh(1.0 - nu);
        let f = self.forward_peak();
        let (mut tau, mut light, mut mie) = ([0.0f64; 3], [0.0; 3], [0.0; 3]);
        for i in 0..steps {
            let (t, dt) = ray_step(i, steps, tmax);
            let rt = radius_at(r, mu, t);
            let (sr, sm, st) = p.coefficients(rt);
            let mu_st = ((r * mu_s + t * nu) / rt).clamp(-1.0, 1.0);
            let mu_t = ((r * mu + t) / rt).clamp(-1.0, 1.0);
            let sun = self.sun_light(rt, mu_st);
            let (jr, jm) = self.source(rt, mu_t, mu_st, nu, true);
            for c in 0..3 {
                let diffuse = st[c] - f * sm[c];
                let w = (-tau[c]).exp() * step_weight(diffuse, dt);
                light[c] += w * (sr[c] * pr * sun[c] + sr[c] * jr[c] + sm[c] * jm[c]);
                mie[c] += w * sm[c] * sun[c];
                tau[c] += diffuse * dt;
            }
        }
        if ground {
            let reflected = self.ground_light(r, mu_s, nu, tmax, sky);
            for c in 0..3 {
                light[c] += (-tau[c]).exp() * reflected[c];
            }
        }
        (light, mie)
    }

    /// `Ψ = L2/(1 − fms)` at `(r, mu_s)` by the sphere integral (one table texel), over the
    /// directions of [`MultipleRule`].
    #[must_use]
    pub fn multiple_at(&self, r: f64, mu_s: f64) -> Rgb {
        let s = self.settings;
        if s.multiple_directions == 0 {
            return [0.0; 3];
        }
        let rule = MultipleRule::new(s.multiple_directions);
        let sun = [(1.0 - mu_s * mu_s).max(0.0).sqrt(), mu_s];
        let (mut l2, mut f) = ([0.0; 3], [0.0; 3]);
        let ground_return = self.ground_return(&rule);
        // Each azimuth counts for itself and its mirror image about the sun's plane.
        let d_phi = 2.0 * PI / f64::from(rule.azimuths);
        for (mu, d_mu) in rule.zenith_nodes(horizon_mu(r, self.profile.planet_radius)) {
            let sin = (1.0 - mu * mu).max(0.0).sqrt();
            for j in 0..rule.azimuths {
                let phi = PI * (f64::from(j) + 0.5) / f64::from(rule.azimuths);
                let nu = sin * phi.cos() * sun[0] + mu * sun[1];
                let (a, b) = self.march_isotropic(r, mu, mu_s, nu, ground_return);
                for c in 0..3 {
                    l2[c] += a[c] * d_mu * d_phi;
                    f[c] += b[c] * d_mu * d_phi;
                }
            }
        }
        // The second isotropic phase, 1/(4π), of the light arriving from every direction.
        let k = 1.0 / (4.0 * PI);
        std::array::from_fn(|c| l2[c] * k / (1.0 - f[c] * k).max(1e-3))
    }

    /// `∫ μ ∫ T σs dt dω` over the sky seen from the ground, by the sky side of `rule` (the
    /// ground's horizon at μ = 0; the same at every azimuth): the irradiance on the ground of
    /// an isotropic source of unit `Ψ` everywhere in the air.
    #[must_use]
    pub fn ground_return(&self, rule: &MultipleRule) -> Rgb {
        let p = &self.profile;
        let steps = self.settings.multiple_steps;
        let mut out = [0.0; 3];
        for (mu, d_mu) in rule.zenith_nodes(0.0).into_iter().take(rule.above.len()) {
            let tmax = ray_length(p, p.planet_radius, mu, false);
            let mut tau = [0.0f64; 3];
            for i in 0..steps {
                let (t, dt) = ray_step(i, steps, tmax);
                let (sr, sm, st) = p.coefficients(radius_at(p.planet_radius, mu, t));
                for c in 0..3 {
                    let source = (sr[c] + sm[c]) * (-tau[c]).exp() * step_weight(st[c], dt);
                    out[c] += 2.0 * PI * mu * source * d_mu;
                    tau[c] += st[c] * dt;
                }
            }
        }
        out
    }

    /// One direction of [`Self::multiple_at`]: `(∫ T σs Tsun/(4π) dt, ∫ T σs dt)`; where the
    /// direction meets the ground, the sunlight it reflects and its share of the series
    /// (`a/π` of [`Self::ground_return`]), through the air between.
    fn march_isotropic(
        &self,
        r: f64,
        mu: f64,
        mu_s: f64,
        nu: f64,
        ground_return: Rgb,
    ) -> (Rgb, Rgb) {
        let p = &self.profile;
        let steps = self.settings.multiple_steps;
        let ground = ray_hits_ground(r, mu, p.planet_radius);
        let tmax = ray_length(p, r, mu, ground);
        let (mut tau, mut l2, mut f) = ([0.0f64; 3], [0.0; 3], [0.0; 3]);
        for i in 0..steps {
            let (t, dt) = ray_step(i, steps, tmax);
            let rt = radius_at(r, mu, t);
            let (sr, sm, st) = p.coefficients(rt);
            let sun = self.sun_light(rt, ((r * mu_s + t * nu) / rt).clamp(-1.0, 1.0));
            for c in 0..3 {
                let ss = (sr[c] + sm[c]) * (-tau[c]).exp() * step_weight(st[c], dt);
                l2[c] += ss * sun[c] / (4.0 * PI);
                f[c] += ss;
                tau[c] += st[c] * dt;
            }
        }
        if ground {
            let reflected = self.ground_light(r, mu_s, nu, tmax, None);
            for c in 0..3 {
                let through = (-tau[c]).exp();
                l2[c] += through * reflected[c];
                f[c] += through * p.ground_albedo[c] / PI * ground_return[c];
            }
        }
        (l2, f)
    }

    /// The phase-free parts of the light along a view ray from the viewer, `nu = cos γ`.
    #[must_use]
    pub fn inscatter_parts(&self, mu: f64, hits_ground: bool, mu_s: f64, nu: f64) -> PhysicalParts {
        let tmax = ray_length(&self.profile, self.viewer_radius, mu, hits_ground);
        self.inscatter_parts_to(mu, mu_s, nu, tmax, self.settings.steps)
    }

    /// [`Self::inscatter_parts`] over the first `tmax` metres of the ray, in `steps` steps.
    #[must_use]
    pub fn inscatter_parts_to(
        &self,
        mu: f64,
        mu_s: f64,
        nu: f64,
        tmax: f64,
        steps: u32,
    ) -> PhysicalParts {
        let p = &self.profile;
        let r = self.viewer_radius;
        let mut out = PhysicalParts::default();
        let mut tau = [0.0f64; 3];
        for i in 0..steps {
            let (t, dt) = ray_step(i, steps, tmax);
            // Below the ground (an aerial-perspective path past it) the air is the ground's.
            let at = radius_at(r, mu, t);
            let rt = at.max(p.planet_radius);
            let (sr, sm, st) = p.coefficients(rt);
            let mu_st = ((r * mu_s + t * nu) / at).clamp(-1.0, 1.0);
            let mu_t = ((r * mu + t) / at).clamp(-1.0, 1.0);
            let sun = self.sun_light(rt, mu_st);
            let (jr, jm) = if self.lookup == Lookup::Direct {
                ([0.0; 3], [0.0; 3])
            } else {
                self.multiple_source(rt, mu_t, mu_st, nu)
            };
            for c in 0..3 {
                let tr = (-tau[c]).exp() * step_weight(st[c], dt);
                out.rayleigh[c] += tr * sr[c] * sun[c];
                out.mie[c] += tr * sm[c] * sun[c];
                out.multiple[c] += tr * (sr[c] * jr[c] + sm[c] * jm[c]);
                tau[c] += st[c] * dt;
            }
        }
        let e = self.sun_irradiance;
        for c in 0..3 {
            out.rayleigh[c] *= e[c];
            out.mie[c] *= e[c];
            out.multiple[c] *= e[c];
            out.transmittance[c] = (-tau[c]).exp();
        }
        out
    }

    /// The light of `parts` with the phases at the view's angle to the sun (`chord2` =
    /// |view − sun|²) and the multiple scattering (isotropic) added.
    fn with_phases(&self, parts: &PhysicalParts, chord2: f64) -> Rgb {
        let (kr, _) = phase_mode_factors(self.phase, self.g);
        let pr = kr * phase_rayleigh(0.5 * chord2);
        let pm = phase_mie(0.5 * chord2, self.g, self.second_lobe, self.phase);
        std::array::from_fn(|c| parts.rayleigh[c] * pr + parts.mie[c] * pm + parts.multiple[c])
    }

    /// Transmittance along a view ray, by the same midpoint steps as [`Self::inscatter_parts`].
    #[must_use]
    pub fn extinction_view(&self, mu: f64, hits_ground: bool) -> Rgb {
        let (p, r) = (&self.profile, self.viewer_radius);
        let steps = self.settings.steps;
        let tmax = ray_length(p, r, mu, hits_ground);
        let mut tau = [0.0; 3];
        for i in 0..steps {
            let (t, dt) = ray_step(i, steps, tmax);
            let (_, _, st) = p.coefficients(radius_at(r, mu, t));
            for c in 0..3 {
                tau[c] += st[c] * dt;
            }
        }
        tau.map(|t| (-t).exp())
    }

    /// Transmittance towards the sun from the viewer (the planet ignored, as in the Hoffman
    /// tier: the visibility factor is separate).
    #[must_use]
    pub fn extinction_sun(&self, mu_s: f64) -> Rgb {
        self.optical_depth_to_top(self.viewer_radius, mu_s)
            .map(|t| (-t).exp())
    }
}

/// A table of the light field's bands from its coefficients at `width × height` texels
/// (row-major), laid out as [`Physical::bands`].
/// The field is cut at `band`.
fn bands_table(
    texels: &[(bands::Coefficients, Rgb)],
    width: u32,
    height: u32,
    band: usize,
) -> Table {
    let count = bands::coefficients(band);
    let tiles = count as u32 + 1;
    Table::bake(tiles * width, height, |x, y| {
        let (c, aureole) = &texels[(y * width + x % width) as usize];
        let k = (x / width) as usize;
        if k == 0 {
            return c[0].map(|v| v.max(1e-37).ln());
        }
        let v = if k == count { aureole } else { &c[k] };
        std::array::from_fn(|ch| {
            if c[0][ch] > 1e-30 {
                v[ch] / c[0][ch]
            } else {
                0.0
            }
        })
    })
}

/// The multiple-scattering table's x coordinate of a sun zenith cosine: `½ + ½·sign(μs)·√|μs|`,
/// which crowds texels at the horizon, where Ψ turns from daylight to twilight (every point's
/// horizon lies within μs ∈ [−0.14, 0] below 60 km: 6 of 32 texels instead of 2).
#[must_use]
pub fn multiple_u(mu_s: f64) -> f64 {
    0.5 + 0.5 * mu_s.signum() * mu_s.abs().min(1.0).sqrt()
}

/// Inverse of [`multiple_u`].
#[must_use]
pub fn multiple_mu(u: f64) -> f64 {
    let x = 2.0 * u - 1.0;
    x.signum() * x * x
}

/// `(r, μs)` of a multiple-scattering texel.
#[must_use]
pub fn multiple_texel(profile: &Profile, width: u32, height: u32, x: u32, y: u32) -> (f64, f64) {
    let mu_s = multiple_mu(f64::from(x) / f64::from(width - 1));
    let v = f64::from(y) / f64::from(height - 1);
    let r = profile.planet_radius + v * v * (profile.top_radius - profile.planet_radius);
    (r, mu_s)
}

/// The multiple-scattering table's y coordinate of a radius: the square root of the altitude's
/// share of the atmosphere, so that the haze's lowest kilometres, where the light field changes
/// fastest with height, get a third of the rows (a texel is 0.06 km thick at the ground and 3.8
/// km at the top of 60 km, 32 rows). Uniform in altitude, against the path-traced full reference
/// in the f64 mirror at the GPU's settings: clear air 0.46 → 0.38 % mean by day at noon and 0.74
/// → 0.50 % at 80° of sun zenith, haze of optical depth 0.5 at 80° 10.7 → 8.5 % (its light
/// field was a few % too dark below 3 km, where the haze is).
#[must_use]
pub fn multiple_v(profile: &Profile, r: f64) -> f64 {
    ((r - profile.planet_radius) / (profile.top_radius - profile.planet_radius))
        .clamp(0.0, 1.0)
        .sqrt()
}

impl SkyModel for Physical {
    fn aerial(&self, view: [f64; 3], sun: [f64; 3], distance: f64) -> Option<Aerial> {
        // The reference integral: fine midpoint steps over the segment. The host's objects may
        // lie below the planet's ground (terrain under a viewer at altitude 0): the path does
        // not stop there, its air below is the ground's.
        let (p, r) = (&self.profile, self.viewer_radius);
        let tmax = ray_length(p, r, view[1], false).min(distance);
        let chord2: f64 = (0..3).map(|i| (view[i] - sun[i]).powi(2)).sum();
        let parts = self.inscatter_parts_to(view[1], sun[1], 1.0 - 0.5 * chord2, tmax, 256);
        Some(Aerial {
            inscatter: self.with_phases(&parts, chord2),
            transmittance: parts.transmittance,
        })
    }

    fn sample(&self, view: [f64; 3], sun: [f64; 3]) -> SkySample {
        let (mu, mu_s) = (view[1], sun[1]);
        let chord2: f64 = (0..3).map(|i| (view[i] - sun[i]).powi(2)).sum();
        let nu = 1.0 - 0.5 * chord2;
        let ground = self.hits_ground(mu);
        let parts = self.inscatter_parts(mu, ground, mu_s, nu);
        let inscatter = self.with_phases(&parts, chord2);
        let vis = sun_visibility(
            self.viewer_radius,
            mu_s,
            self.profile.planet_radius,
            self.sun_angular_radius,
        );
        SkySample::with_disk(
            inscatter,
            parts.transmittance,
            self.extinction_sun(mu_s).map(|t| t * vis),
            chord2,
            ground,
            self.sun_irradiance,
            self.sun_angular_radius,
        )
    }

    fn hits_ground(&self, mu: f64) -> bool {
        ray_hits_ground(self.viewer_radius, mu, self.profile.planet_radius)
    }

    fn sun_irradiance(&self) -> Rgb {
        self.sun_irradiance
    }

    fn sun_angular_radius(&self) -> f64 {
        self.sun_angular_radius
    }

    fn rayleigh_height(&self) -> f64 {
        self.profile.rayleigh_height
    }

    fn set_phase(&mut self, g: f64, phase: PhaseMode) {
        self.g = g;
        self.phase = phase;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn small() -> PhysicalSettings {
        PhysicalSettings {
            steps: 256,
            optical_depth_size: (256, 64),
            multiple_size: (16, 8),
            multiple_directions: 8,
            multiple_steps: 32,
            band_passes: 1,
            field_band: 2,
        }
    }

    #[test]
    fn optical_depth_coords_invert() {
        let p = Profile::new(&Atmosphere::default());
        for (xm, xr) in [(0.0, 0.0), (0.3, 0.1), (0.9, 0.5), (1.0, 1.0), (0.5, 0.02)] {
            let (r, mu) = optical_depth_ray(&p, xm, xr);
            let (a, b) = optical_depth_coords(&p, r, mu);
            assert!(
                (a - xm).abs() < 1e-7 && (b - xr).abs() < 1e-9,
                "{xm} {xr}: {a} {b}"
            );
        }
    }

    #[test]
    fn zenith_depth_is_the_column() {
        // The vertical column of an exponential layer to 60 km: βH(1 − e^(−60/H)).
        let atm = Atmosphere::default();
        let p = Profile::new(&atm);
        let tau = p.optical_depth_to_top(atm.planet_radius, 1.0, 4096);
        let column = 33.1e-6 * 8000.0 * (1.0 - (-60.0f64 / 8.0).exp())
            + (3.996e-6 + 4.4e-7) * 1200.0 * (1.0 - (-50.0f64).exp());
        approx::assert_relative_eq!(tau[2], column, max_relative = 1e-6);
    }

    #[test]
    fn multiple_scattering_is_a_fraction_of_single() {
        let m = Physical::new(&Atmosphere::default(), small());
        let sun = super::super::geometry::direction(0.5, 0.0);
        let s = m.inscatter_parts(0.5, false, sun[1], 0.5);
        for c in 0..3 {
            let single = s.rayleigh[c] / (4.0 * PI) + s.mie[c] / (4.0 * PI);
            assert!(s.multiple[c] > 0.0 && s.multiple[c] < single, "{c}: {s:?}");
        }
    }
}
