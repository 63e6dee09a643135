//! The f64 model at the edges of its domain: every output finite and non-negative, and the
//! limits it should reach, reached.

use skydome::atmosphere::Atmosphere;
use skydome::model::geometry::direction;
use skydome::model::hoffman::Hoffman;

fn all_finite_non_negative(atm: &Atmosphere) {
    atm.validate().unwrap();
    let m = Hoffman::new(atm);
    let zeniths = [
        0.0, 30.0, 89.0, 89.99, 90.0, 90.01, 91.0, 120.0, 179.9, 180.0,
    ];
    for vz in zeniths {
        for sz in zeniths {
            for az in [0.0, 0.001, 90.0, 180.0] {
                let view = direction(f64::to_radians(vz), 0.0);
                let sun = direction(f64::to_radians(sz), f64::to_radians(az));
                let s = m.sample(view, sun);
                for v in [s.extinction, s.inscatter, s.radiance, s.sun_transmittance]
                    .iter()
                    .flatten()
                {
                    assert!(
                        v.is_finite() && *v >= 0.0,
                        "{atm:?} view {vz} sun {sz}/{az}: {s:?}"
                    );
                }
                assert!(s.extinction.iter().all(|e| *e <= 1.0));
            }
        }
    }
}

#[test]
fn coefficients_going_to_zero() {
    for scale in [1.0, 1e-3, 1e-9, 1e-20, 0.0] {
        let d = Atmosphere::default();
        let atm = Atmosphere {
            rayleigh_scattering: d.rayleigh_scattering.map(|b| b * scale),
            mie_scattering: d.mie_scattering.map(|b| b * scale),
            mie_absorption: d.mie_absorption.map(|b| b * scale),
            ..d
        };
        all_finite_non_negative(&atm);
    }
    // The limit: with β → 0 the sky is single scattering along the whole path, Lin → Esun·β·φ·s.
    let d = Atmosphere::default();
    let tiny = Atmosphere {
        rayleigh_scattering: [1e-15; 3],
        mie_scattering: [0.0; 3],
        mie_absorption: [0.0; 3],
        ..d.clone()
    };
    let m = Hoffman::new(&tiny);
    let (lr, lm) = m.inscatter_parts(1.0, false, 1.0);
    approx::assert_relative_eq!(
        lr[0],
        d.sun_irradiance[0] * 1e-15 * 8000.0,
        max_relative = 1e-9
    );
    assert_eq!(lm, [0.0; 3]);
}

#[test]
fn asymmetry_at_its_limits() {
    for g in [-0.9999, -0.5, 0.0, 0.9999] {
        all_finite_non_negative(&Atmosphere {
            mie_g: g,
            ..Atmosphere::default()
        });
    }
}

#[test]
fn altitudes_from_the_ground_to_the_top() {
    for h in [
        0.0, 1e-3, 1.0, 1_199.0, 1_200.0, 1_201.0, 8_000.0, 30_000.0, 60_000.0,
    ] {
        all_finite_non_negative(&Atmosphere {
            viewer_altitude: h,
            ..Atmosphere::default()
        });
    }
}

#[test]
fn the_sun_sets_smoothly_behind_the_planet() {
    let atm = Atmosphere::default();
    let m = Hoffman::new(&atm);
    let a = atm.sun_angular_radius;
    let view = direction(80f64.to_radians(), 0.0);
    let at = |elevation: f64| {
        m.sample(
            view,
            direction(std::f64::consts::FRAC_PI_2 - elevation, 0.0),
        )
    };
    // Fully up, half set, fully set.
    assert!(at(2.0 * a).inscatter[0] > 0.0);
    approx::assert_relative_eq!(m.sun_visibility(0.0), 0.5, epsilon = 1e-12);
    assert_eq!(at(-1.01 * a).inscatter, [0.0; 3]);
    // Monotone through the edge: no step larger than the smoothstep's slope allows.
    let mut last = f64::INFINITY;
    for i in 0..=200 {
        let e = a * (1.0 - f64::from(i) / 100.0);
        let v = at(e).inscatter[0];
        assert!(v <= last, "inscatter rises as the sun sets at {e}");
        last = v;
    }
}

#[test]
fn longer_paths_transmit_less_and_more_haze_transmits_less() {
    let m = Hoffman::new(&Atmosphere::default());
    let mut last = [1.0; 3];
    for i in 0..=900 {
        let mu = (f64::from(i) / 10.0).to_radians().cos();
        let e = m.extinction_view(mu, false);
        assert!(
            (0..3).all(|c| e[c] <= last[c] * (1.0 + 1e-12)),
            "at zenith {}",
            f64::from(i) / 10.0
        );
        last = e;
    }
    let mut last = [1.0; 3];
    for t in [1.0, 2.0, 4.0, 8.0, 16.0] {
        let hazy = Hoffman::new(&Atmosphere {
            turbidity: Some(t),
            ..Atmosphere::default()
        });
        let e = hazy.extinction_view(0.3, false);
        assert!((0..3).all(|c| e[c] <= last[c]), "turbidity {t}");
        last = e;
    }
}

#[test]
fn symmetric_about_the_suns_vertical_plane() {
    let m = Hoffman::new(&Atmosphere::default());
    let sun = direction(1.2, 0.7);
    for (z, da) in [(0.3, 0.2), (1.4, 1.0), (1.5, 2.5)] {
        let a = m.sample(direction(z, 0.7 + da), sun);
        let b = m.sample(direction(z, 0.7 - da), sun);
        for c in 0..3 {
            approx::assert_relative_eq!(a.radiance[c], b.radiance[c], max_relative = 1e-12);
        }
    }
}

/// Every method's f64 mirror over the whole sphere of view and sun directions, in clear, hazy
/// and heavy air on the ground and at 10 km: finite, non-negative radiance everywhere (the
/// stability map's "invalid" column, checked before any clamp of the renderer).
#[test]
fn every_method_is_finite_and_non_negative_everywhere() {
    use skydome::lut::{LutSettings, Method};
    let atmospheres = [None, Some(5.0), Some(10.0)]
        .into_iter()
        .flat_map(|turbidity| {
            [0.0, 10_000.0].map(|viewer_altitude| Atmosphere {
                turbidity,
                viewer_altitude,
                ozone_absorption: skydome::atmosphere::EARTH_OZONE,
                ..Atmosphere::default()
            })
        });
    for atm in atmospheres {
        atm.validate().unwrap();
        for method in Method::ALL {
            let lut = LutSettings {
                method,
                samples: 8,
                ..LutSettings::default()
            };
            let model = skydome::lut::for_method(&atm, &lut);
            for vz in (0..=12).map(|i| f64::from(i) * 15.0) {
                for sz in [0.0, 45.0, 89.9, 90.0, 90.3, 95.0, 108.0, 135.0, 180.0] {
                    for az in [0.0, 90.0, 180.0] {
                        let view = direction(vz.to_radians(), f64::to_radians(az));
                        let sun = direction(f64::to_radians(sz), 0.0);
                        let s = model.sample(view, sun);
                        for v in [s.extinction, s.inscatter, s.radiance, s.sun_transmittance]
                            .iter()
                            .flatten()
                        {
                            assert!(
                                v.is_finite() && *v >= 0.0,
                                "{} T={:?} h={} view {vz} sun {sz}/{az}: {s:?}",
                                method.name(),
                                atm.turbidity,
                                atm.viewer_altitude
                            );
                        }
                    }
                }
            }
        }
    }
}

/// The demo's note for a scene outside Preetham's fit names what was clamped.
#[test]
fn preetham_says_where_a_scene_leaves_its_fit() {
    use skydome::model::preetham::scene_note;
    let hazy = Atmosphere {
        turbidity: Some(5.0),
        ..Atmosphere::default()
    };
    assert_eq!(scene_note(&hazy, 30.0), None);
    let note = scene_note(&hazy, 95.0).unwrap();
    assert!(
        note.contains("the sun at zenith 95.0° taken at 89.5°"),
        "{note}"
    );
    let thick = Atmosphere {
        turbidity: Some(20.0),
        ..Atmosphere::default()
    };
    let note = scene_note(&thick, 30.0).unwrap();
    assert!(note.contains("turbidity 20.00 taken as 10"), "{note}");
}
