//! CPU mirror of `shaders/common/shading.wgsl`: the moon, the stars, the ground, the clouds and
//! the display transform, around the f64 sky of [`crate::model::hoffman::Hoffman::sample`]. `--cpu` renders with it;
//! the tests compare it with the GPU image.
//!
//! Choices (the WGSL side has the same constants):
//! - the sun disk is limb-darkened, `I(μ)/I(1) = 1 − 0.6(1 − μ)`, normalised by `1 − 0.6/3` so
//!   it keeps the irradiance Esun;
//! - the moon is a Lambert sphere of albedo 0.12 lit by the sun's direction, and its light on the
//!   air goes through the same LUTs at its irradiance ([`super::exposure::moon_irradiance_ratio`]);
//! - stars: the catalogue's, each spread over the pixels it covers ([`crate::stars`]), dimmed by
//!   the air's extinction along its line of sight;
//! - the ground: a Lambert surface lit by the sun after extinction and by the zenith sky;
//! - clouds: a plane `cloud_height` above the viewer (no pinching at the zenith), faded towards
//!   the horizon; lit by the sun after extinction — single scattering through the edge with a
//!   g = 0.6 forward lobe (the silver lining) plus multiply scattered light — and by the sky; in
//!   front of them lies the share `front = cloud_height/HR` of the air's light, and of its
//!   extinction straight up along the plane's slant, `fEx(zenith)^(front/y)` (the flat plane
//!   the clouds are mapped on: no fetch of the view's fEx, and within 4 % of the view's own
//!   optical depth where the clouds are not faded, 11.5° up and higher);
//! - display: [`super::display`].

use std::f64::consts::PI;

use crate::clouds::{
    bake_reference, cloud_edge, cloud_noise_at, cloud_opacity, coverage_beyond_edge, layer_offsets,
    mix_weights, shade_reference, CloudImage,
};
use crate::format::HalfRounding;
use crate::model::phase::phase_henyey_greenstein;
use crate::model::{Rgb, SkyModel, SkySample};
use crate::scene::SkyParams;
use crate::stars::field::star_light;

use super::exposure::MOON_ALBEDO;
use super::uniforms::{FrameParams, Output, SceneLight, ShaderFeatures};
use super::SkyView;

/// The sun disk's limb darkening coefficient u, `I(μ)/I(1) = 1 − u(1 − μ)`.
pub const LIMB_DARKENING: f64 = 0.6;
/// Asymmetry of the clouds' single-scattering lobe (`CLOUD_G`).
pub const CLOUD_G: f64 = 0.6;

fn v3(v: [f32; 4]) -> [f64; 3] {
    [f64::from(v[0]), f64::from(v[1]), f64::from(v[2])]
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn scale(a: [f64; 3], k: f64) -> [f64; 3] {
    a.map(|x| x * k)
}

/// Whether `view` meets the moon's disk.
#[must_use]
pub fn moon_covers(f: &FrameParams, view: [f64; 3]) -> bool {
    let c = dot(view, v3(f.moon));
    let sin_a = f64::from(f.moon_angular_radius).sin();
    f.moon[3] > 0.0 && c > 0.0 && 1.0 - c * c < sin_a * sin_a
}

/// The moon's surface radiance where `view` meets its disk, 0 elsewhere.
#[must_use]
pub fn moon_disk(f: &FrameParams, esun: Rgb, view: [f64; 3]) -> Rgb {
    if !moon_covers(f, view) {
        return [0.0; 3];
    }
    let m = v3(f.moon);
    let q = scale(sub(view, scale(m, dot(view, m))), 1.0 / f64::from(f.moon_angular_radius).sin());
    let normal = sub(q, scale(m, (1.0 - dot(q, q)).max(0.0).sqrt()));
    let lit = dot(normal, v3(f.sun)).max(0.0);
    esun.map(|e| e * MOON_ALBEDO / PI * lit)
}

/// Limb darkening of the sun disk at `view`, normalised to keep the disk's irradiance.
#[must_use]
pub fn limb_darkening(view: [f64; 3], sun: [f64; 3], angular_radius: f64) -> f64 {
    let chord = sub(view, sun);
    let half = 2.0 * (0.5 * angular_radius).sin();
    let r2 = (dot(chord, chord) / (half * half)).clamp(0.0, 1.0);
    (1.0 - LIMB_DARKENING * (1.0 - (1.0 - r2).sqrt())) / (1.0 - LIMB_DARKENING / 3.0)
}

/// The cloud inputs of a frame: the layers and their mix at the frame's time.
pub struct CloudFrame<'a> {
    /// The baked layers.
    pub image: &'a CloudImage,
    /// The frame's mix of them at the texel centres (in channel 0, as its
    /// [`crate::clouds::cloud_edge`]) if the renderer premixes (`render.premix_clouds`);
    /// sampled bilinearly as the dome does.
    pub mixed: Option<&'a CloudImage>,
    /// Unit-length mix weights.
    pub weights: Vec<f32>,
    /// Scroll offsets at the frame's time.
    pub offsets: Vec<[f32; 2]>,
    /// Cover, sharpness, thickness.
    pub cover: f32,
    /// See [`crate::clouds::Clouds::sharpness`].
    pub sharpness: f32,
    /// See [`crate::clouds::Clouds::thickness`].
    pub thickness: f32,
}

/// The air's part of a pixel (`Air` in `shaders/common/shading.wgsl`): what lies in front of the
/// sun disk, the moon, the stars and the clouds, and the light that reaches them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Air {
    /// Light scattered into the view ray, plus the lit ground where the ray meets it.
    pub radiance: Rgb,
    /// fEx along the view ray.
    pub extinction: Rgb,
    /// The sun's transmittance to the viewer (times its visibility), per unit irradiance.
    pub sun_transmittance: Rgb,
    /// The moon's likewise, times its irradiance over the sun's.
    pub moon_transmittance: Rgb,
}

/// The air in direction `view` (`pixel_air` / `air_from_sky` of the WGSL, and what the panorama
/// stores): the model's in-scattering from the sun (and the moon), and where the ray meets the
/// ground a Lambert surface lit by both after extinction and by the zenith sky.
#[must_use]
pub fn air(model: &dyn SkyModel, f: &FrameParams, features: ShaderFeatures, view: [f64; 3]) -> Air {
    air_of_sample(model, f, features, view, &model.sample(view, v3(f.sun)))
}

/// [`air`] with the model's sample towards the sun already taken.
fn air_of_sample(
    model: &dyn SkyModel,
    f: &FrameParams,
    features: ShaderFeatures,
    view: [f64; 3],
    s: &SkySample,
) -> Air {
    let sun = v3(f.sun);
    let esun = model.sun_irradiance();
    let g = f.night_glow;
    let zenith = [g[0], g[1], g[2]].map(f64::from);
    let glow = super::night_glow::glow(zenith, f64::from(g[3]), view);
    let mut radiance: Rgb = std::array::from_fn(|c| s.inscatter[c] + glow[c] * s.extinction[c]);
    let mut moon_transmittance = [0.0; 3];
    if features.moon {
        let m = model.sample(view, v3(f.moon));
        let k = f64::from(f.moon[3]);
        radiance = std::array::from_fn(|c| radiance[c] + m.inscatter[c] * k);
        moon_transmittance = m.sun_transmittance.map(|t| t * k);
    }
    if model.hits_ground(view[1]) {
        let albedo = v3(f.ground_albedo);
        let ambient = v3(f.ambient);
        for c in 0..3 {
            let light = s.sun_transmittance[c] * sun[1].max(0.0)
                + moon_transmittance[c] * f64::from(f.moon[1]).max(0.0);
            radiance[c] += albedo[c] / PI * (esun[c] * light + PI * ambient[c]) * s.extinction[c];
        }
    }
    Air {
        radiance,
        extinction: s.extinction,
        sun_transmittance: s.sun_transmittance,
        moon_transmittance,
    }
}

/// A pixel's ray: its centre's unit direction (east, up, north) and how much further its
/// neighbours to the right and below look (the GPU's `dpdx`, `dpdy`), which the stars are spread
/// over.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    /// The centre's direction.
    pub view: [f64; 3],
    /// The step to the next pixel across and down.
    pub dx: [f64; 3],
    /// See [`Self::dx`].
    pub dy: [f64; 3],
}

impl Ray {
    /// A direction with no pixel around it (a probe's): no stars reach it.
    #[must_use]
    pub fn lone(view: [f64; 3]) -> Self {
        Self {
            view,
            dx: [0.0; 3],
            dy: [0.0; 3],
        }
    }
}

/// Radiance of the sky along `ray`: the air, the sun disk, moon and stars behind it, the clouds
/// in front (`compose` of the WGSL).
#[must_use]
pub fn shade_sky(
    model: &dyn SkyModel,
    f: &FrameParams,
    clouds: &CloudFrame<'_>,
    features: ShaderFeatures,
    ray: &Ray,
) -> Rgb {
    let view = ray.view;
    let sun = v3(f.sun);
    let esun = model.sun_irradiance();
    let s = model.sample(view, sun);
    let a = air_of_sample(model, f, features, view, &s);
    let mut total = a.radiance;
    if features.disks && !model.hits_ground(view[1]) {
        // The disk: the model's radiance beyond its in-scattering, limb-darkened (HAS_SUN).
        let limb = if features.sun {
            limb_darkening(view, sun, model.sun_angular_radius())
        } else {
            0.0
        };
        let moon = if features.moon {
            moon_disk(f, esun, view)
        } else {
            [0.0; 3]
        };
        // The moon hides the stars behind it.
        let star = if features.stars && !(features.moon && moon_covers(f, view)) {
            let icrs_from_enu = glam::DMat3::from_cols_array_2d(
                &f.icrs_from_enu.map(|c| [c[0], c[1], c[2]].map(f64::from)),
            );
            let d = |v: [f64; 3]| glam::DVec3::from(v);
            let planets: [(glam::DVec3, Rgb); 4] = std::array::from_fn(|k| {
                let p = f.planets[k].map(f64::from);
                let c = f.planet_colours[k / 2].map(f64::from);
                let (r, b) = (c[2 * (k % 2)], c[2 * (k % 2) + 1]);
                (glam::DVec3::new(p[0], p[1], p[2]), [r * p[3], p[3], b * p[3]])
            });
            star_light(icrs_from_enu, d(view), d(ray.dx), d(ray.dy), &planets)
                .map(|e| e * f64::from(f.star_brightness))
        } else {
            [0.0; 3]
        };
        for c in 0..3 {
            total[c] +=
                (s.radiance[c] - s.inscatter[c]) * limb + (moon[c] + star[c]) * a.extinction[c];
        }
    }
    if features.clouds && view[1] > 0.0 {
        let k = f64::from(f.cloud_height / f.cloud_tile);
        let uv = [
            (view[0] / view[1] * k) as f32,
            (view[2] / view[1] * k) as f32,
        ];
        let edge = match clouds.mixed {
            Some(m) => m.layers_at(uv)[0],
            None => cloud_edge(
                cloud_noise_at(clouds.image, &clouds.weights, &clouds.offsets, uv),
                clouds.cover,
            ),
        };
        let coverage = f64::from(coverage_beyond_edge(edge, clouds.sharpness));
        let fade = {
            let x = ((view[1] - 0.02) / (0.2 - 0.02)).clamp(0.0, 1.0);
            x * x * (3.0 - 2.0 * x)
        };
        let alpha = f64::from(cloud_opacity(coverage as f32, clouds.thickness)) * fade;
        let tau = f64::from(clouds.thickness) * coverage;
        let chord = sub(view, sun);
        let diffuse = (1.0 - (-tau).exp()) / (8.0 * PI);
        let direct = phase_henyey_greenstein(0.5 * dot(chord, chord), CLOUD_G) * (-0.5 * tau).exp()
            + diffuse;
        // The air in front: the cloud's share of the zenith's, along the slant to the plane.
        let front = (f64::from(f.cloud_height) / model.rayleigh_height()).min(1.0);
        let slant = front / view[1].max(1e-6);
        let ambient = v3(f.ambient);
        let up = v3(f.ln_extinction_up);
        for c in 0..3 {
            let cloud = esun[c]
                * (a.sun_transmittance[c] * direct + a.moon_transmittance[c] * diffuse)
                + 0.8 * ambient[c];
            // Above the horizon the air's radiance is its in-scattered light.
            let lit = cloud * (slant * up[c]).exp() + a.radiance[c] * front;
            total[c] += (lit - total[c]) * alpha;
        }
    }
    total
}

/// The cloud texture the CPU mirror reads where no baked one is given: the scene's noise,
/// rounded to f16 as a device stores it (to nearest, IEEE's default); a placeholder of 8² where
/// the sky has no clouds, which never reads it.
#[must_use]
pub(crate) fn reference_clouds(params: &SkyParams, features: ShaderFeatures) -> CloudImage {
    let mut noise = params.clouds.noise;
    if !features.clouds {
        noise.size = 8;
    }
    bake_reference(&noise, HalfRounding::default())
}

/// The radiance of the sky in each of `directions` with `model`'s air and the terms `features`
/// asks for (the dome's `compose`: the light probe leaves the sun and moon disks out), on all
/// cores; lone directions, with no pixel for a star to be spread over ([`Ray::lone`]).
#[must_use]
pub fn shade_directions(
    params: &SkyParams,
    time: f64,
    clouds: Option<&CloudImage>,
    model: &dyn SkyModel,
    features: ShaderFeatures,
    directions: &[[f64; 3]],
) -> Vec<Rgb> {
    let rays: Vec<Ray> = directions.iter().map(|&d| Ray::lone(d)).collect();
    shade_rays(params, &SkyView::EVERYWHERE, time, clouds, model, features, &rays)
}

/// [`shade_directions`] for pixels whose footprints are known.
#[must_use]
pub fn shade_rays(
    params: &SkyParams,
    view: &SkyView,
    time: f64,
    clouds: Option<&CloudImage>,
    model: &dyn SkyModel,
    features: ShaderFeatures,
    rays: &[Ray],
) -> Vec<Rgb> {
    let light = SceneLight::new(params, model);
    let baked;
    let image = match clouds {
        Some(c) => c,
        None => {
            baked = reference_clouds(params, features);
            &baked
        }
    };
    let f = FrameParams::new(params, &light, view, Output::Linear, 0);
    let layers = params.clouds.noise.layers();
    // The renderer's per-frame mix (clouds/mix.wgsl), stored in f16 as the distance above
    // the cover threshold, when it makes one.
    let mixed = (features.clouds && params.render.premix_clouds).then(|| {
        let mut m = shade_reference(image, &params.clouds, time);
        for t in &mut m.texels {
            t[0] = HalfRounding::default().round(cloud_edge(t[0], params.clouds.cover));
        }
        m
    });
    let cf = CloudFrame {
        image,
        mixed: mixed.as_ref(),
        weights: mix_weights(&layers),
        offsets: layer_offsets(&layers, params.clouds.wind_speed, time),
        cover: params.clouds.cover,
        sharpness: params.clouds.sharpness,
        thickness: params.clouds.thickness,
    };
    crate::parallel::map(rays.len() as u32, |i| {
        shade_sky(model, &f, &cf, features, &rays[i as usize])
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::geometry::direction;
    use crate::model::hoffman::Hoffman;
    use crate::model::physical::Physical;

    /// The clouds' air in front scales the zenith's extinction by the plane's slant `1/y`. Where
    /// the clouds are drawn unfaded (11.5° up and above) that is the view's own optical depth
    /// to a few per cent; towards the horizon, where they fade out, the flat slant grows past
    /// the round Earth's path.
    #[test]
    fn the_slant_of_the_zenith_air_is_the_view_air_where_clouds_are_drawn() {
        for name in ["clear", "hazy", "sunset"] {
            let p = SkyParams::from_preset(&crate::preset::Preset::builtin(name).unwrap()).unwrap();
            let models: [(&str, Box<dyn SkyModel>); 2] = [
                ("hoffman", Box::new(Hoffman::new(&p.atmosphere))),
                ("physical", Box::new(Physical::direct(&p.atmosphere, 16))),
            ];
            for (method, model) in &models {
                let sun = direction(0.5f64, 0.0);
                let up = model.sample([0.0, 1.0, 0.0], sun).extinction.map(f64::ln);
                // Measured worst: 3.8 %, 1.1 %, 0.15 % (the physical tier's sunset: its ozone lies
                // high, where the Earth's curve shortens the path most) and exact at the zenith.
                for (elevation, bound) in [(11.5f64, 0.04), (20.0, 0.012), (45.0, 0.002), (90.0, 1e-9)] {
                    let view = direction((90.0 - elevation).to_radians(), 0.0);
                    let own = model.sample(view, sun).extinction.map(f64::ln);
                    for c in 0..3 {
                        let slant = up[c] / view[1];
                        let e = (slant - own[c]).abs() / own[c].abs();
                        assert!(e < bound, "{name} {method} {elevation}° [{c}]: {e:.4}");
                    }
                }
            }
        }
    }
}
