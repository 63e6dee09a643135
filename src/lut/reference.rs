//! The LUTs computed on the CPU from the f64 models: the reference the GPU bake is compared to
//! texel by texel, and the CPU side of the bake timings (all cores).

use crate::atmosphere::Atmosphere;
use crate::model::hoffman::Hoffman;
use crate::model::physical::Physical;
use crate::model::Rgb;

use super::mapping::{nu_from, LutAxes};
use super::{LutData, LutImage, LutKind, LutSettings, Method};

/// Bakes every LUT of `settings.method` at the texel centres of [`LutAxes`]; the physical tier
/// with the GPU's table sizes and step counts ([`LutSettings::physical_settings`](crate::lut::LutSettings::physical_settings)).
#[must_use]
pub fn bake_reference(atm: &Atmosphere, settings: &LutSettings) -> LutData {
    let axes = LutAxes::new(atm, settings);
    let view_rays: Vec<(f64, bool)> = (0..settings.view_size)
        .map(|x| {
            let c = f64::from(x);
            (axes.mu_from_view_coord(c), axes.view_coord_hits_ground(c))
        })
        .collect();
    let sun_mus: Vec<f64> = (0..settings.sun_rows())
        .map(|y| axes.mu_from_sun_coord(f64::from(y)))
        .collect();
    // One texel per (view, sun, azimuth), rows ordered azimuth-major as on the GPU.
    let grid = |f: &(dyn Fn(f64, bool, f64, f64) -> [Rgb; 3] + Sync)| -> Vec<[Rgb; 3]> {
        let (w, rows) = (settings.view_size, settings.sun_rows());
        crate::parallel::map(w * rows * settings.azimuths(), |i| {
            let (x, y) = (i % w, i / w);
            let (mu, ground) = view_rays[x as usize];
            let mu_sun = sun_mus[(y % rows) as usize];
            let nu = nu_from(mu, mu_sun, axes.azimuth_from_coord(f64::from(y / rows)));
            f(mu, ground, mu_sun, nu)
        })
    };
    let (extinction_view, extinction_sun, texels): (Vec<Rgb>, Vec<Rgb>, Vec<[Rgb; 3]>) =
        match settings.method {
            Method::Hoffman => {
                let m = Hoffman::new(atm);
                (
                    view_rays
                        .iter()
                        .map(|&(mu, g)| m.extinction_view(mu, g))
                        .collect(),
                    sun_mus.iter().map(|&mu| m.extinction_sun(mu)).collect(),
                    grid(&|mu, g, mu_sun, _| {
                        let (r, mie) = m.inscatter_parts(mu, g, mu_sun);
                        [r, mie, [0.0; 3]]
                    }),
                )
            }
            Method::Physical => {
                let m = Physical::new(atm, settings.physical_settings());
                (
                    crate::parallel::map(view_rays.len() as u32, |x| {
                        let (mu, g) = view_rays[x as usize];
                        m.extinction_view(mu, g)
                    }),
                    sun_mus.iter().map(|&mu| m.extinction_sun(mu)).collect(),
                    grid(&|mu, g, mu_sun, nu| {
                        let p = m.inscatter_parts(mu, g, mu_sun, nu);
                        [p.rayleigh, p.mie, p.multiple]
                    }),
                )
            }
            _ => (vec![[0.0; 3]], vec![[0.0; 3]], vec![[[0.0; 3]; 3]]),
        };
    let f32x3 = |v: &Rgb| v.map(|x| x as f32);
    let image = |kind: LutKind, texels: Vec<[f32; 3]>| {
        let (width, height) = kind.size(settings);
        LutImage {
            width,
            height,
            texels,
        }
    };
    let part = |k: usize| texels.iter().map(|t| f32x3(&t[k])).collect::<Vec<_>>();
    let multiple = if settings.method.is_physical() {
        part(2)
    } else {
        vec![[0.0; 3]]
    };
    LutData {
        images: [
            image(
                LutKind::ExtinctionView,
                extinction_view.iter().map(f32x3).collect(),
            ),
            image(
                LutKind::ExtinctionSun,
                extinction_sun.iter().map(f32x3).collect(),
            ),
            image(LutKind::InscatterRayleigh, part(0)),
            image(LutKind::InscatterMie, part(1)),
            image(LutKind::InscatterMultiple, multiple),
        ],
    }
}
