//! Cloud layers: the settings of the noise bake, the layers drawn from its seed, and the shaping
//! that turns noise into cloud (CPU mirror of `shaders/common/clouds.wgsl`).
//!
//! The paper (section 3.2) scrolls several cloud textures "at a random speed in both u and v
//! directions", each layer at its own, and mixes them. Here the layers are the channels of one
//! texture (up to four, each its own scale and seed), so one texel fetch gives all of them, and
//! the mixing and the scrolling happen where the clouds are drawn: scrolling costs nothing and a
//! change of cover or wind re-bakes nothing.

use serde::{Deserialize, Serialize};

use std::mem::{offset_of, size_of};

use bytemuck::{Pod, Zeroable};

use crate::error::ParamError;
use crate::format::{HalfRounding, StorageFormat};
pub use crate::noise::Interpolation;
use crate::noise::{lattice_value, pcg_hash};

/// Most layers: one per RGBA channel.
pub const MAX_LAYERS: u32 = 4;
/// Most octaves asked for (the cap by resolution usually bites first).
pub const MAX_OCTAVES: u32 = 16;

/// What the cloud texture depends on (the bake's settings and the `[clouds.noise]` table).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CloudNoise {
    /// Texture side, texels (square, any size from 8 to the device limit). Default 512, the
    /// paper's.
    pub size: u32,
    /// Storage format. Default `rgba16float`: texels lie in [0, 1], where f16 keeps 2.4e-4.
    pub format: StorageFormat,
    /// Layers, 1 to 4. Default 4.
    pub layers: u32,
    /// Lattice cells across the texture at the first octave of the first layer; layer `k` has
    /// `base_cells·(k + 1)`. Default 4.
    pub base_cells: u32,
    /// Octaves asked for, 1 to 16. Octaves whose cells would be under 2 texels are not computed
    /// (they only alias); [`CloudLayer::octaves`] says how many each layer uses. Default 8.
    pub octaves: u32,
    /// Amplitude factor from one octave to the next, in (0, 1]. Default 0.5.
    pub persistence: f32,
    /// Interpolation between lattice points. Default `gradient`.
    pub interpolation: Interpolation,
    /// Seed of the lattices and of the layers' scroll velocities.
    pub seed: u32,
}

impl Default for CloudNoise {
    fn default() -> Self {
        Self {
            size: 512,
            format: StorageFormat::Rgba16Float,
            layers: 4,
            base_cells: 4,
            octaves: 8,
            persistence: 0.5,
            interpolation: Interpolation::Gradient,
            seed: 1,
        }
    }
}

/// One layer as drawn from the seed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CloudLayer {
    /// Lattice cells across the texture at its first octave.
    pub base_cells: u32,
    /// Octaves baked: the request, capped so the finest cell spans at least 2 texels.
    pub octaves: u32,
    /// Hash seed of its lattices.
    pub seed: u32,
    /// Scroll velocity in texture widths per second, at `wind_speed = 1`: a random direction and
    /// a random speed between 0.5 and 1.5, as the paper draws them.
    pub velocity: [f32; 2],
    /// Weight in the mix, `1/(k + 1)`, so the broad layers shape the clouds and the fine ones
    /// add detail (normalised by [`mix_weights`]).
    pub weight: f32,
}

/// Octaves that fit: the finest has `base_cells·2^(n−1)` cells, each at least 2 texels wide.
#[must_use]
pub fn octave_cap(size: u32, base_cells: u32) -> u32 {
    let mut n = 0;
    while n < 32 && (u64::from(base_cells) << n) * 2 <= u64::from(size) {
        n += 1;
    }
    n
}

impl CloudNoise {
    /// Checks every field; `max_dimension` is the device's largest 2D texture.
    pub fn validate(&self, max_dimension: u32) -> Result<(), ParamError> {
        let range = |field: &str, value: String, allowed: String| ParamError::Range {
            field: format!("clouds.noise.{field}"),
            value,
            allowed,
        };
        if !(8..=max_dimension).contains(&self.size) {
            return Err(range(
                "size",
                self.size.to_string(),
                format!("8 <= n <= {max_dimension}"),
            ));
        }
        if !(1..=MAX_LAYERS).contains(&self.layers) {
            return Err(range(
                "layers",
                self.layers.to_string(),
                "1 <= n <= 4".into(),
            ));
        }
        if !(1..=MAX_OCTAVES).contains(&self.octaves) {
            return Err(range(
                "octaves",
                self.octaves.to_string(),
                "1 <= n <= 16".into(),
            ));
        }
        if !(self.persistence > 0.0 && self.persistence <= 1.0) {
            return Err(range(
                "persistence",
                format!("{:?}", self.persistence),
                "0 < p <= 1".into(),
            ));
        }
        let finest_layer = self.base_cells.saturating_mul(self.layers);
        if self.base_cells == 0 || finest_layer.saturating_mul(2) > self.size {
            return Err(range(
                "base_cells",
                self.base_cells.to_string(),
                format!(
                    "1 <= n and n·layers <= size/2 (= {}), so every layer has at least one octave",
                    self.size / 2
                ),
            ));
        }
        Ok(())
    }

    /// The layers, drawn from the seed.
    #[must_use]
    pub fn layers(&self) -> Vec<CloudLayer> {
        (0..self.layers.min(MAX_LAYERS))
            .map(|k| {
                let seed = pcg_hash(self.seed ^ pcg_hash(k.wrapping_add(0x9e37_79b9)));
                let random = |salt: u32| 0.5 + 0.5 * lattice_value(pcg_hash(seed ^ salt));
                let angle = std::f32::consts::TAU * random(0x51ed);
                let speed = 0.5 + random(0x5eed);
                let base_cells = self.base_cells * (k + 1);
                CloudLayer {
                    base_cells,
                    octaves: self.octaves.min(octave_cap(self.size, base_cells)),
                    seed,
                    velocity: [speed * angle.cos(), speed * angle.sin()],
                    weight: 1.0 / (k + 1) as f32,
                }
            })
            .collect()
    }
}

/// The `[clouds]` table of a preset: how noise becomes cloud, how fast it drifts, and the noise
/// bake itself (`[clouds.noise]`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Clouds {
    /// How much of the sky is cloud, 0 (clear) through 0.5 (about half) to 1 (overcast): the
    /// mixed noise above `0.75 − 0.5·cover` becomes cloud (see [`cloud_coverage`]).
    pub cover: f32,
    /// Steepness of the exponential cover curve, 0 to 100: low gives wispy haze, high gives
    /// hard-edged clouds with dense cores.
    pub sharpness: f32,
    /// Optical thickness of a fully dense cloud, 0 to 50: light clouds ~1, overcast ~10.
    pub thickness: f32,
    /// Wind: multiplies every layer's velocity, texture widths per second, 0 to 1.
    pub wind_speed: f32,
    /// The noise bake.
    pub noise: CloudNoise,
}

impl Default for Clouds {
    fn default() -> Self {
        Self {
            cover: 0.45,
            sharpness: 8.0,
            thickness: 4.0,
            wind_speed: 0.004,
            noise: CloudNoise::default(),
        }
    }
}

impl Clouds {
    /// Checks every field; `max_dimension` is the device's largest 2D texture.
    pub fn validate(&self, max_dimension: u32) -> Result<(), ParamError> {
        for (field, v, hi) in [
            ("cover", self.cover, 1.0),
            ("sharpness", self.sharpness, 100.0),
            ("thickness", self.thickness, 50.0),
            ("wind_speed", self.wind_speed, 1.0),
        ] {
            if !(0.0..=hi).contains(&v) {
                return Err(ParamError::Range {
                    field: format!("clouds.{field}"),
                    value: format!("{v:?}"),
                    allowed: format!("0 <= x <= {hi}"),
                });
            }
        }
        self.noise.validate(max_dimension)
    }
}

/// The exponential cover curve (after Elias): mixed noise `n` above the threshold
/// `t = 0.75 − 0.5·cover` becomes cloud, `1 − exp(−sharpness·(n − t))`, 0 below it. The mix is
/// 0.5 ± ~0.3 (σ ≈ 0.1), so the threshold runs from the top of its range (cover 0: clear) past
/// its median (cover 0.5: about half the sky) to near its bottom (cover 1: overcast).
#[must_use]
pub fn cloud_coverage(n: f32, cover: f32, sharpness: f32) -> f32 {
    coverage_beyond_edge(cloud_edge(n, cover), sharpness)
}

/// How far mixed noise `n` lies above the cover curve's threshold `0.75 − 0.5·cover` (negative:
/// clear sky). The renderer's cloud mix stores this, not `n`: f16 is finest near zero, which
/// is where the clouds' edges are.
#[must_use]
pub fn cloud_edge(n: f32, cover: f32) -> f32 {
    n - (0.75 - 0.5 * cover)
}

/// [`cloud_coverage`] of noise `edge` above the threshold ([`cloud_edge`]).
#[must_use]
pub fn coverage_beyond_edge(edge: f32, sharpness: f32) -> f32 {
    1.0 - (-sharpness * edge.max(0.0)).exp()
}

/// Opacity of a cloud of coverage `c`: `1 − exp(−thickness·c)`.
#[must_use]
pub fn cloud_opacity(coverage: f32, thickness: f32) -> f32 {
    1.0 - (-thickness * coverage).exp()
}

/// The cloud layers in host memory: `size × size` texels, layer `k` in channel `k`.
#[derive(Clone, Debug, PartialEq)]
pub struct CloudImage {
    /// Side, texels.
    pub size: u32,
    /// Row-major RGBA texels.
    pub texels: Vec<[f32; 4]>,
}

impl CloudImage {
    /// The values as a texture of `format` holds them (rgba16float rounds each to f16 the way
    /// `rounding` says the device does): what a GPU pass that stores this image writes, so
    /// mirrors compare like with like.
    #[must_use]
    pub fn stored(mut self, format: StorageFormat, rounding: HalfRounding) -> Self {
        if format == StorageFormat::Rgba16Float {
            for t in &mut self.texels {
                *t = t.map(|v| rounding.round(v));
            }
        }
        self
    }

    /// The texel at `(x, y)`, wrapping.
    #[must_use]
    pub fn texel(&self, x: i64, y: i64) -> [f32; 4] {
        let n = i64::from(self.size);
        self.texels[(y.rem_euclid(n) * n + x.rem_euclid(n)) as usize]
    }

    /// All layers at `uv` (texture widths): bilinear between texel centres, wrapping.
    #[must_use]
    pub fn layers_at(&self, uv: [f32; 2]) -> [f32; 4] {
        let n = self.size as f32;
        let p = uv.map(|c| (c - c.floor()) * n - 0.5);
        let f = p.map(f32::floor);
        let w = [p[0] - f[0], p[1] - f[1]];
        let (i, j) = (f[0] as i64, f[1] as i64);
        let lerp4 =
            |a: [f32; 4], b: [f32; 4], t: f32| std::array::from_fn(|c| a[c] + (b[c] - a[c]) * t);
        let bottom = lerp4(self.texel(i, j), self.texel(i + 1, j), w[0]);
        let top = lerp4(self.texel(i, j + 1), self.texel(i + 1, j + 1), w[0]);
        lerp4(bottom, top, w[1])
    }
}

/// The layers baked on the CPU, texel for texel what `shaders/clouds/bake.wgsl` computes and
/// stores (in `noise.format`, rounded as `rounding` says the device rounds f16).
#[must_use]
pub fn bake_reference(noise: &CloudNoise, rounding: HalfRounding) -> CloudImage {
    let layers = noise.layers();
    let n = noise.size;
    let mut texels = Vec::with_capacity((n * n) as usize);
    for y in 0..n {
        let v = (y as f32 + 0.5) / n as f32;
        for x in 0..n {
            let u = (x as f32 + 0.5) / n as f32;
            let mut texel = [0.0; 4];
            for (k, l) in layers.iter().enumerate() {
                let f = crate::noise::fbm(
                    u,
                    v,
                    l.base_cells,
                    l.octaves,
                    noise.persistence,
                    l.seed,
                    noise.interpolation,
                );
                texel[k] = 0.5 + 0.5 * f;
            }
            texels.push(texel);
        }
    }
    CloudImage { size: n, texels }.stored(noise.format, rounding)
}

/// The layers' scroll offsets at `time` (s), texture widths in [0, 1): computed in f64 so that
/// hours of scrolling lose no precision.
#[must_use]
pub fn layer_offsets(layers: &[CloudLayer], wind_speed: f32, time: f64) -> Vec<[f32; 2]> {
    layers
        .iter()
        .map(|l| {
            l.velocity
                .map(|v| (f64::from(v) * f64::from(wind_speed) * time).rem_euclid(1.0) as f32)
        })
        .collect()
}

/// The layers' mix weights, normalised to unit length (`w/|w|`): the mix of independent
/// layers then keeps the contrast of one layer, where an average would flatten it by √(Σw²)/Σw
/// (0.57 for four layers), and adding layers adds detail, not greyness.
#[must_use]
pub fn mix_weights(layers: &[CloudLayer]) -> Vec<f32> {
    let norm = layers
        .iter()
        .map(|l| l.weight * l.weight)
        .sum::<f32>()
        .sqrt();
    layers.iter().map(|l| l.weight / norm).collect()
}

/// The mix of the scrolled layers at `uv`, `0.5 + Σ wₖ(lₖ − 0.5)` with [`mix_weights`], clamped
/// to [0, 1] (mirror of `cloud_noise_at`).
#[must_use]
pub fn cloud_noise_at(
    image: &CloudImage,
    weights: &[f32],
    offsets: &[[f32; 2]],
    uv: [f32; 2],
) -> f32 {
    let mut sum = 0.0;
    for (k, (w, o)) in weights.iter().zip(offsets).enumerate() {
        sum += w * (image.layers_at([uv[0] + o[0], uv[1] + o[1]])[k] - 0.5);
    }
    (0.5 + sum).clamp(0.0, 1.0)
}

/// The shaped, mixed clouds flat over the texture at `time` (s), per texel `[mixed noise,
/// coverage, opacity, 1]`: the CPU mirror of `shaders/clouds/shade.wgsl`.
#[must_use]
pub fn shade_reference(image: &CloudImage, clouds: &Clouds, time: f64) -> CloudImage {
    let layers = clouds.noise.layers();
    let offsets = layer_offsets(&layers, clouds.wind_speed, time);
    let weights = mix_weights(&layers);
    let n = image.size;
    let texels = (0..n * n)
        .map(|i| {
            let uv = [
                ((i % n) as f32 + 0.5) / n as f32,
                ((i / n) as f32 + 0.5) / n as f32,
            ];
            let v = cloud_noise_at(image, &weights, &offsets, uv);
            let c = cloud_coverage(v, clouds.cover, clouds.sharpness);
            [v, c, cloud_opacity(c, clouds.thickness), 1.0]
        })
        .collect();
    CloudImage { size: n, texels }
}

/// Keep in sync with `CloudParams` in `shaders/common/clouds.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct CloudParams {
    /// Scroll offsets of layers 0 and 1 (xy, zw), texture widths.
    pub offsets01: [f32; 4],
    /// Scroll offsets of layers 2 and 3.
    pub offsets23: [f32; 4],
    /// Mix weights (unit length), 0 for absent layers.
    pub weights: [f32; 4],
    /// Texture side.
    pub size: u32,
    /// Layers.
    pub layers: u32,
    /// Cover.
    pub cover: f32,
    /// Sharpness.
    pub sharpness: f32,
    /// Optical thickness.
    pub thickness: f32,
    /// WGSL's 16-byte struct alignment.
    pub _pad: [f32; 3],
}
const _: () = assert!(size_of::<CloudParams>() == 80);
const _: () = assert!(offset_of!(CloudParams, size) == 48);
const _: () = assert!(offset_of!(CloudParams, thickness) == 64);

impl CloudParams {
    /// The uniforms for drawing `clouds` at `time` (s).
    #[must_use]
    pub fn new(clouds: &Clouds, time: f64) -> Self {
        let layers = clouds.noise.layers();
        let offsets = layer_offsets(&layers, clouds.wind_speed, time);
        let o = |k: usize| offsets.get(k).copied().unwrap_or([0.0; 2]);
        let weights = mix_weights(&layers);
        Self {
            offsets01: [o(0)[0], o(0)[1], o(1)[0], o(1)[1]],
            offsets23: [o(2)[0], o(2)[1], o(3)[0], o(3)[1]],
            weights: std::array::from_fn(|k| weights.get(k).copied().unwrap_or(0.0)),
            size: clouds.noise.size,
            layers: layers.len() as u32,
            cover: clouds.cover,
            sharpness: clouds.sharpness,
            thickness: clouds.thickness,
            _pad: [0.0; 3],
        }
    }
}
