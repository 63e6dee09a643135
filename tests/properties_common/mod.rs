//! What the property tests of the f64 mirrors (tests/model_properties.rs) and of the GPU bakes
//! (tests/properties.rs) share: the atmospheres they draw, and the comparisons they make.

use proptest::prelude::*;
use skydome::atmosphere::Atmosphere;

/// An atmosphere anywhere in the range a scene file may give that the bench and the stability
/// map cover: clear or turbidity 1–10, viewer from the ground to 20 km, any `g`, Rayleigh ×½–×2,
/// ozone on or off.
pub fn atmosphere() -> impl Strategy<Value = Atmosphere> {
    (
        prop::option::of(1.0..10.0f64),
        0.0..20_000.0f64,
        -0.99..0.99f64,
        0.5..2.0f64,
        any::<bool>(),
    )
        .prop_map(|(turbidity, viewer_altitude, mie_g, rayleigh, ozone)| {
            let d = Atmosphere::default();
            Atmosphere {
                turbidity,
                viewer_altitude,
                mie_g,
                rayleigh_scattering: d.rayleigh_scattering.map(|b| b * rayleigh),
                ozone_absorption: if ozone {
                    skydome::atmosphere::EARTH_OZONE
                } else {
                    [0.0; 3]
                },
                ..d
            }
        })
}

/// Componentwise `a <= b`, up to `rel` of `b` (and 1e-300 absolute, for values that underflow).
pub fn at_most(a: [f64; 3], b: [f64; 3], rel: f64) -> bool {
    (0..3).all(|c| a[c] <= b[c] * (1.0 + rel) + 1e-300)
}

/// `atm` with more aerosol: `extra` more turbidity where it sets one, else its explicit βM and
/// βMa times `1 + extra` (setting a turbidity there would replace βM, which may lower it).
pub fn hazier(atm: &Atmosphere, extra: f64) -> Atmosphere {
    match atm.turbidity {
        Some(t) => Atmosphere {
            turbidity: Some(t + extra),
            ..atm.clone()
        },
        None => Atmosphere {
            mie_scattering: atm.mie_scattering.map(|b| b * (1.0 + extra)),
            mie_absorption: atm.mie_absorption.map(|b| b * (1.0 + extra)),
            ..atm.clone()
        },
    }
}
