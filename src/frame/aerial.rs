//! Aerial perspective for the host's scene (`shaders/frame/aerial.wgsl`, read by the host through
//! `shaders/common/aerial.wgsl`): the light between the viewer and a point of the scene, baked
//! when the sky changes into a volume of directions × distances.
//!
//! The volume is indexed by direction around the viewer (the panorama's map) rather than along a camera's frustum: the air does not depend on where
//! a camera looks, so it is re-baked when the sun, the moon, the atmosphere or the exposure
//! change, not when a camera turns, and every view of a frame (a split screen, a cube map) reads
//! the same volume. The phases are applied at the bake, per direction, as the panorama does.
//! Distances: `slices` slices at `distance·((k + 1)/slices)²`, crowded near the viewer where an
//! object's colour changes fastest with distance; the lookup is linear in the distance between
//! the two slices around a point (from nothing at d = 0 before the first). Here: the settings, the layout, the f64 reference and the CPU mirror of the
//! lookup, and the pass.

use crate::gpu::bindings::{Bindings, Kind};
use crate::lut::Method;
use crate::model::hoffman::Hoffman;
use crate::model::{Aerial, Rgb, SkyModel};
use crate::scene::{AerialSettings, SkyParams};

use super::panorama::{panorama_direction, panorama_texel};
use super::uniforms::SceneLight;

/// The bind group a host's shader reads the volume through ([`crate::SkyRenderer::aerial_bind_group`]),
/// as the README's example declares it at group 1 for `apply_aerial_perspective` of
/// `shaders/common/aerial.wgsl` (tests/aerial.rs draws with such a shader).
pub(crate) const HOST_BINDINGS: Bindings = Bindings {
    shader: "common/aerial.wgsl",
    group: 1,
    entries: &[
        ("aerial", Kind::Uniform),
        ("aerial_inscatter", Kind::FilterableTexture),
        ("aerial_transmittance", Kind::FilterableTexture),
        ("aerial_sampler", Kind::Sampler),
    ],
};

/// The volume's format (half floats: the in-scattered light is stored times the exposure, so
/// night and day both sit in its range).
pub const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;

impl AerialSettings {
    /// The distance of slice `k`, m (`aerial_slice_distance` of the WGSL).
    #[must_use]
    pub fn slice_distance(&self, k: u32) -> f64 {
        let x = f64::from(k + 1) / f64::from(self.slices);
        f64::from(self.distance) * x * x
    }
}

/// Keep in sync with `AerialParams` in `shaders/common/aerial.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct AerialParams {
    /// Sun direction.
    pub sun: [f32; 4],
    /// Moon direction; w its irradiance over the sun's (0: no moon).
    pub moon: [f32; 4],
    /// The viewer's horizon, zenith cosine.
    pub mu_horizon: f32,
    /// Directions per side of a slice.
    pub size: u32,
    /// Slices.
    pub slices: u32,
    /// The farthest slice's distance, m.
    pub distance: f32,
}

impl AerialParams {
    /// The uniforms for a scene.
    #[must_use]
    pub fn new(params: &SkyParams, light: &SceneLight) -> Self {
        let v4 = |v: [f64; 3], w: f64| [v[0] as f32, v[1] as f32, v[2] as f32, w as f32];
        let s = params.render.aerial;
        Self {
            sun: v4(light.sun, 0.0),
            moon: v4(light.moon.0, light.moon.1),
            mu_horizon: crate::model::geometry::viewer_horizon(&params.atmosphere) as f32,
            size: s.size,
            slices: s.slices,
            distance: s.distance,
        }
    }
}

/// The model the volume integrates for a method: the physical tier's (its tables, or its
/// direct sunlight for the ray-march), else the Hoffman model of the same atmosphere (Preetham's
/// fit has no medium).
#[must_use]
pub fn aerial_model(params: &SkyParams) -> Box<dyn SkyModel> {
    match params.render.lut.method {
        Method::Physical | Method::Raymarch => {
            crate::lut::for_method(&params.atmosphere, &params.render.lut)
        }
        _ => Box::new(Hoffman::new(&params.atmosphere)),
    }
}

/// The f64 reference of the volume for a scene: its model (built once: the physical tier's
/// tables take a while) and its lights.
pub struct AerialReference {
    model: Box<dyn SkyModel>,
    light: SceneLight,
}

impl AerialReference {
    /// The reference for `params`.
    #[must_use]
    pub fn new(params: &SkyParams) -> Self {
        Self {
            model: aerial_model(&super::quality::as_drawn(params)),
            light: SceneLight::geometry(params),
        }
    }

    /// The light between the viewer and the point `distance` m away along `view`, by fine
    /// steps (no exposure): the sun's and, by its irradiance ratio, the moon's.
    #[must_use]
    pub fn at(&self, view: [f64; 3], distance: f64) -> Aerial {
        let of = |dir: [f64; 3]| {
            self.model
                .aerial(view, dir, distance)
                .expect("the aerial models have a medium")
        };
        let (sun, (moon_dir, ratio)) = (of(self.light.sun), self.light.moon);
        let moon = if ratio > 0.0 {
            of(moon_dir).inscatter
        } else {
            [0.0; 3]
        };
        Aerial {
            inscatter: std::array::from_fn(|c| sun.inscatter[c] + ratio * moon[c]),
            transmittance: sun.transmittance,
        }
    }
}

/// The direction of texel `(x, y)` of every slice (`panorama_direction` of the WGSL).
#[must_use]
pub fn texel_direction(params: &SkyParams, (x, y): (u32, u32)) -> [f64; 3] {
    panorama_direction(crate::model::geometry::viewer_horizon(&params.atmosphere), (x, y), params.render.aerial.size)
}

/// A read-back volume (both textures, f32 texels), and the CPU mirror of the host's lookup.
pub struct AerialVolume {
    /// The settings it was baked with.
    pub settings: AerialSettings,
    /// The viewer's horizon.
    pub mu_horizon: f64,
    /// The exposure the in-scattered light is stored times.
    pub exposure: f64,
    /// The colour matrix the in-scattered light carries (the meter's).
    pub colour: glam::DMat3,
    /// In-scattered light as colour × exposure, `size × (size · slices)`, row-major.
    pub inscatter: Vec<[f32; 4]>,
    /// Transmittance, likewise.
    pub transmittance: Vec<[f32; 4]>,
}

impl AerialVolume {
    /// One slice's values at fractional texel `(u, v)` (centres at integers): bilinear, the
    /// columns wrapping around, the row within the slice (as the sampler does).
    fn fetch(&self, [u, v]: [f64; 2], k: u32) -> Aerial {
        let n = self.settings.size;
        let (x0, fx) = (u.floor(), u - u.floor());
        let (y0, fy) = (v.floor(), v - v.floor());
        let column = |dx: f64| ((x0 + dx) as i64).rem_euclid(i64::from(n)) as u32;
        let row = |dy: f64| ((y0 + dy) as i64).clamp(0, i64::from(n) - 1) as u32;
        let at = |t: &[[f32; 4]], x: u32, y: u32| t[((k * n + y) * n + x) as usize];
        let lerp = |t: &[[f32; 4]]| -> Rgb {
            std::array::from_fn(|c| {
                let a = f64::from(at(t, column(0.0), row(0.0))[c]);
                let b = f64::from(at(t, column(1.0), row(0.0))[c]);
                let d = f64::from(at(t, column(0.0), row(1.0))[c]);
                let e = f64::from(at(t, column(1.0), row(1.0))[c]);
                (a * (1.0 - fx) + b * fx) * (1.0 - fy) + (d * (1.0 - fx) + e * fx) * fy
            })
        };
        Aerial {
            inscatter: lerp(&self.inscatter),
            transmittance: lerp(&self.transmittance),
        }
    }

    /// The volume's light between the viewer and the point `distance` m along `view`
    /// (`aerial_light` of the WGSL).
    #[must_use]
    pub fn light(&self, view: [f64; 3], distance: f64) -> Aerial {
        let s = &self.settings;
        let uv = panorama_texel(self.mu_horizon, view, s.size);
        let x = (distance / f64::from(s.distance)).clamp(0.0, 1.0).sqrt() * f64::from(s.slices);
        let mix =
            |a: Rgb, b: Rgb, t: f64| -> Rgb { std::array::from_fn(|c| a[c] + (b[c] - a[c]) * t) };
        if x <= 1.0 {
            let t = (distance / s.slice_distance(0)).clamp(0.0, 1.0);
            let first = self.fetch(uv, 0);
            return Aerial {
                inscatter: first.inscatter.map(|l| l * t),
                transmittance: mix([1.0; 3], first.transmittance, t),
            };
        }
        let k0 = (x as u32 - 1).min(s.slices - 2);
        let k1 = k0 + 1;
        let d0 = s.slice_distance(k0);
        let t = ((distance - d0) / (s.slice_distance(k1) - d0)).clamp(0.0, 1.0);
        let (a, b) = (self.fetch(uv, k0), self.fetch(uv, k1));
        Aerial {
            inscatter: mix(a.inscatter, b.inscatter, t),
            transmittance: mix(a.transmittance, b.transmittance, t),
        }
    }

    /// `apply_aerial_perspective` of the WGSL: `color · T + L`.
    #[must_use]
    pub fn apply(&self, color: Rgb, view: [f64; 3], distance: f64) -> Rgb {
        let a = self.light(view, distance);
        std::array::from_fn(|c| color[c] * a.transmittance[c] + a.inscatter[c])
    }
}
