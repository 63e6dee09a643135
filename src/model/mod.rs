//! CPU f64 references of the scattering models. Each file mirrors a WGSL file in
//! `shaders/common/` with the same function names, so GPU and CPU can be compared term by term.

pub mod bands;
pub mod fitted;
pub mod full_reference;
pub mod geometry;
pub mod hoffman;
pub mod hosek_wilkie;
pub mod path_trace;
pub mod phase;
pub mod physical;
pub mod preetham;
pub mod quadrature;

/// An RGB triple in f64 (channels at 680, 550, 440 nm).
pub type Rgb = [f64; 3];

/// What a model gives for one view direction and sun direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SkySample {
    /// Transmittance along the view ray.
    pub extinction: Rgb,
    /// Light scattered into the view ray, phases and sun visibility in, W·m⁻²·sr⁻¹·nm⁻¹.
    pub inscatter: Rgb,
    /// `L = L0·fEx + Lin`, with `L0` the sun disk's radiance inside the disk and 0 elsewhere.
    pub radiance: Rgb,
    /// Transmittance towards the sun times its visibility: the colour of the sunlight that
    /// arrives.
    pub sun_transmittance: Rgb,
}

impl SkySample {
    /// Completes a sample with the sun disk, seen through `extinction` when the view ray lies
    /// inside it (`chord2 = |view − sun|²`) and reaches the sky.
    #[must_use]
    pub fn with_disk(
        inscatter: Rgb,
        extinction: Rgb,
        sun_transmittance: Rgb,
        chord2: f64,
        ground: bool,
        sun_irradiance: Rgb,
        angular_radius: f64,
    ) -> Self {
        // Inside the disk: |v − s|² ≤ (2 sin(α/2))², the chord of the disk's radius.
        let half = (0.5 * angular_radius).sin();
        let in_disk = chord2 <= 4.0 * half * half && !ground;
        let disk = sun_disk_radiance(sun_irradiance, angular_radius);
        let radiance = std::array::from_fn(|c| {
            let l0 = if in_disk { disk[c] } else { 0.0 };
            l0 * extinction[c] + inscatter[c]
        });
        Self {
            extinction,
            inscatter,
            radiance,
            sun_transmittance,
        }
    }
}

/// Radiance of a uniform sun disk of angular radius `alpha` whose irradiance is `esun`:
/// `Esun / Ω` with `Ω = 2π(1 − cos α) = 4π sin²(α/2)`.
#[must_use]
pub fn sun_disk_radiance(esun: Rgb, alpha: f64) -> Rgb {
    let half = (0.5 * alpha).sin();
    let omega = 4.0 * std::f64::consts::PI * half * half;
    esun.map(|e| e / omega)
}

/// The light between the viewer and a point `distance` metres away (aerial perspective): an
/// object's radiance `L0` arrives as `L0·transmittance + inscatter`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aerial {
    /// Light scattered into the segment towards the viewer, phases in, W·m⁻²·sr⁻¹·nm⁻¹.
    pub inscatter: Rgb,
    /// Transmittance along the segment.
    pub transmittance: Rgb,
}

/// A sky model the CPU renderer and the benchmark can evaluate per direction.
pub trait SkyModel: Send + Sync {
    /// The aerial perspective of a point `distance` m away along `view`, or None for a model
    /// with no medium to integrate (Preetham's fit of the sky).
    fn aerial(&self, _view: [f64; 3], _sun: [f64; 3], _distance: f64) -> Option<Aerial> {
        None
    }
    /// The sky for unit vectors `view` and `sun` in the (east, up, north) frame.
    fn sample(&self, view: [f64; 3], sun: [f64; 3]) -> SkySample;
    /// Whether a view ray with zenith cosine `mu` hits the ground.
    fn hits_ground(&self, mu: f64) -> bool;
    /// Esun, W·m⁻²·nm⁻¹.
    fn sun_irradiance(&self) -> Rgb;
    /// Sun disk angular radius, rad.
    fn sun_angular_radius(&self) -> f64;
    /// HR, m (the clouds' share of the air in front of them is measured in it).
    fn rayleigh_height(&self) -> f64;
    /// Takes a new phase function (`g` and constants) without rebuilding anything else.
    fn set_phase(&mut self, g: f64, phase: crate::atmosphere::PhaseMode);
    /// Whether a fitted model (Preetham's, Hosek–Wilkie's) took this view, sun or its
    /// atmosphere outside its fit's domain and clamped them into it. Never for the models that
    /// integrate a medium.
    fn clamped(&self, _view: [f64; 3], _sun: [f64; 3]) -> bool {
        false
    }
}
