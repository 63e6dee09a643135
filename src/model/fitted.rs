//! The analytic fits of the sky (Preetham's, Hosek–Wilkie's) as sky models. A fit gives the
//! sky's radiance above the horizon and nothing else: below it the air in front of the ground is
//! the Hoffman model's, and the transmittances of the view, of the sun and its disk are the
//! Hoffman tier's (the same on the GPU: `pixel_sky` in `shaders/common/shading.wgsl`).

use super::hoffman::Hoffman;
use super::{Rgb, SkyModel, SkySample};
use crate::atmosphere::{Atmosphere, PhaseMode};

/// An analytic fit of the sky's radiance.
pub trait SkyFit: Send + Sync {
    /// Sky radiance for unit `view` and `sun` (east-up-north), and whether the view, the sun
    /// or the atmosphere had to be clamped into the fit's domain.
    fn sky(&self, view: [f64; 3], sun: [f64; 3]) -> (Rgb, bool);
}

/// The demo's line for a scene outside a fit's domain (`None` inside it): the fit and its
/// domain (`"Preetham's"`, `"2 <= T <= 10, sun up"`), the turbidity as given and as taken
/// where it was clamped, and what was done with the sun where it was.
#[must_use]
pub fn outside_note(
    fit: &str,
    domain: &str,
    turbidity: Option<(f64, f64)>,
    sun: Option<String>,
) -> Option<String> {
    let turbidity =
        turbidity.map(|(given, taken)| format!("turbidity {given:.2} taken as {taken:.0}"));
    let parts: Vec<String> = turbidity.into_iter().chain(sun).collect();
    (!parts.is_empty()).then(|| {
        format!(
            "outside {fit} fit ({domain}), clamped: {}",
            parts.join("; ")
        )
    })
}

/// A fit drawn as a sky: its radiance above the horizon, the Hoffman tier's air and
/// transmittances for the rest.
#[derive(Clone, Debug, PartialEq)]
pub struct Fitted<F> {
    /// The fit.
    pub fit: F,
    /// Transmittances, the sun disk and the air below the horizon.
    pub hoffman: Hoffman,
}

impl<F> Fitted<F> {
    /// `fit` over the Hoffman tier of `atm`.
    #[must_use]
    pub fn new(fit: F, atm: &Atmosphere) -> Self {
        Self {
            fit,
            hoffman: Hoffman::new(atm),
        }
    }
}

impl<F: SkyFit> SkyModel for Fitted<F> {
    fn sample(&self, view: [f64; 3], sun: [f64; 3]) -> SkySample {
        let h = &self.hoffman;
        let ground = h.hits_ground(view[1]);
        // Below the horizon the fit has no meaning: the Hoffman model's air instead.
        let inscatter = if ground {
            h.sample(view, sun).inscatter
        } else {
            self.fit.sky(view, sun).0
        };
        let chord2: f64 = (0..3).map(|i| (view[i] - sun[i]).powi(2)).sum();
        let vis = h.sun_visibility(sun[1]);
        SkySample::with_disk(
            inscatter,
            h.extinction_view(view[1], ground),
            h.extinction_sun(sun[1]).map(|t| t * vis),
            chord2,
            ground,
            h.sun_irradiance,
            h.sun_angular_radius,
        )
    }

    fn hits_ground(&self, mu: f64) -> bool {
        self.hoffman.hits_ground(mu)
    }

    fn sun_irradiance(&self) -> Rgb {
        self.hoffman.sun_irradiance
    }

    fn sun_angular_radius(&self) -> f64 {
        self.hoffman.sun_angular_radius
    }

    fn rayleigh_height(&self) -> f64 {
        self.hoffman.rayleigh_height
    }

    fn set_phase(&mut self, g: f64, phase: PhaseMode) {
        self.hoffman.set_phase(g, phase);
    }

    fn clamped(&self, view: [f64; 3], sun: [f64; 3]) -> bool {
        self.fit.sky(view, sun).1
    }
}
