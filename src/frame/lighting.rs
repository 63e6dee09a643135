//! The sky's light for the host's scene (`shaders/frame/lighting.wgsl`, once a frame): the sun's
//! and the moon's irradiance at the viewer after the atmosphere, and the sky's irradiance on any
//! normal as second-order spherical harmonics, from the same sky the dome draws (clouds
//! included; the sun and moon disks excluded, as they arrive as the directional lights). Here:
//! the basis, the directions and the projection the shader uses, the buffer's layout, and the
//! f64 reference that the tests hold the GPU to.
//!
//! Directions are the sky's (east, up, north) axes: a host turns its world normal into them with
//! the inverse of the `world_from_enu` it gives [`super::SkyView::from_host`].

use std::f64::consts::PI;
use std::mem::size_of;

use bytemuck::{Pod, Zeroable};

use crate::clouds::CloudImage;
use crate::gpu::readback::map_buffer;
use crate::model::Rgb;
use crate::scene::SkyParams;

use super::shading::shade_directions;
use super::uniforms::{SceneLight, ShaderFeatures};
use crate::Error;

/// The probe's rows: Gauss–Legendre nodes of the up component.
pub const LIGHTING_ROWS: u32 = 32;
/// While only the clouds' drift changes the sky, the probe measures one share of its rows in
/// this many at a turn, in order: every row is at most this many turns old.
pub const LIGHTING_SPREAD: u32 = 4;
const _: () = assert!(LIGHTING_ROWS.is_multiple_of(LIGHTING_SPREAD));

/// How far drifting clouds move, in texels of the cloud texture, before the probe takes its
/// next turn: the first frame whose layers lie this far from the last turn's. A row is then
/// at most `LIGHTING_SPREAD` turns of drift old, each this step plus at most one frame's
/// drift. A texel of drift moves the probe's harmonics by at most 0.8 % of band 0 (the clear
/// preset's clouds, f64 mirror; 0.14 % overcast), so at 60 frames a second and the default
/// wind (a turn every 4 frames, rows at most 0.6 texel old) the host's light follows the
/// clouds to 0.5 %, for a quarter of the probes a frame the clouds' every move would cost.
pub const LIGHTING_STEP: f64 = 0.125;

/// Azimuths per row, equally spaced: the probe's columns.
pub const LIGHTING_COLUMNS: u32 = 64;

/// The rows' up components and weights (dμ, summing to 2), one source for the shader
/// ([`lighting_rule_define`]): Gauss–Legendre in μ and equal steps in azimuth integrate every
/// product of two harmonics of bands 0–2 exactly (degree ≤ 4 in μ, ≤ 4 in the azimuth), so
/// the projection of a sky adds no error of its own but where the sky itself is not smooth.
#[must_use]
pub fn lighting_rows() -> Vec<(f64, f64)> {
    crate::model::quadrature::gauss_legendre(LIGHTING_ROWS)
        .into_iter()
        .map(|(u, w)| (1.0 - 2.0 * u, 2.0 * w))
        .collect()
}

/// The `k`-th of the probe's `LIGHTING_ROWS × LIGHTING_COLUMNS` directions (`lighting_direction` of
/// `shaders/frame/lighting.wgsl`) and the solid angle it stands for: row `k / LIGHTING_COLUMNS` (its
/// node's up component, from near 1 down to near −1), column `k % LIGHTING_COLUMNS` at the middle
/// of its azimuth step from north through east.
#[must_use]
pub fn lighting_direction(rows: &[(f64, f64)], k: u32) -> ([f64; 3], f64) {
    let (row, column) = (k / LIGHTING_COLUMNS, k % LIGHTING_COLUMNS);
    let (up, weight) = rows[row as usize];
    let azimuth = 2.0 * PI * (f64::from(column) + 0.5) / f64::from(LIGHTING_COLUMNS);
    let side = (1.0 - up * up).max(0.0).sqrt();
    let d = [side * azimuth.sin(), up, side * azimuth.cos()];
    (d, weight * 2.0 * PI / f64::from(LIGHTING_COLUMNS))
}

/// The `{{LIGHTING_RULE}}` define of `shaders/frame/lighting.wgsl`: the row and column counts and
/// the rows' (up, weight).
#[must_use]
pub fn lighting_rule_define() -> (&'static str, String) {
    let nodes: Vec<String> = lighting_rows()
        .iter()
        .map(|(u, w)| format!("vec2f({u:e}, {w:e})"))
        .collect();
    let text = format!(
        "const LIGHTING_ROWS: u32 = {LIGHTING_ROWS}u;\nconst LIGHTING_COLUMNS: u32 = {LIGHTING_COLUMNS}u;\n\
         const LIGHTING_NODES = array<vec2f, {LIGHTING_ROWS}>({});",
        nodes.join(", ")
    );
    ("LIGHTING_RULE", text)
}

/// The nine real spherical harmonics of bands 0–2 at unit `d` = (x, y, z) (`sh9` of the WGSL):
/// Y₀₀; Y₁₋₁ ∝ y, Y₁₀ ∝ z, Y₁₁ ∝ x; Y₂₋₂ ∝ xy, Y₂₋₁ ∝ yz, Y₂₀ ∝ 3z² − 1, Y₂₁ ∝ xz,
/// Y₂₂ ∝ x² − y², orthonormal over the sphere.
#[must_use]
pub fn sh9([x, y, z]: [f64; 3]) -> [f64; 9] {
    let (c0, c1, c2) = (
        0.5 / PI.sqrt(),
        (3.0 / (4.0 * PI)).sqrt(),
        (15.0 / (4.0 * PI)).sqrt(),
    );
    let c20 = (5.0 / (16.0 * PI)).sqrt();
    [
        c0,
        c1 * y,
        c1 * z,
        c1 * x,
        c2 * x * y,
        c2 * y * z,
        c20 * (3.0 * z * z - 1.0),
        c2 * x * z,
        0.5 * c2 * (x * x - y * y),
    ]
}

/// The clamped cosine's coefficient per band, π, 2π/3, π/4 (Ramamoorthi & Hanrahan 2001): a
/// radiance's coefficients times these are the irradiance's.
pub const COSINE_BANDS: [f64; 3] = [PI, 2.0 * PI / 3.0, PI / 4.0];

/// The band of coefficient `j` of [`sh9`].
#[must_use]
pub fn band(j: usize) -> usize {
    match j {
        0 => 0,
        1..=3 => 1,
        _ => 2,
    }
}

/// The irradiance coefficients of the radiance `radiance(d)`, integrated over the probe's
/// directions as the shader does.
#[must_use]
pub fn project(radiance: &[Rgb]) -> [Rgb; 9] {
    let mut sh = [[0.0; 3]; 9];
    let rows = lighting_rows();
    for (k, l) in radiance.iter().enumerate() {
        let (d, weight) = lighting_direction(&rows, k as u32);
        let y = sh9(d);
        for (j, coefficient) in sh.iter_mut().enumerate() {
            let w = weight * y[j] * COSINE_BANDS[band(j)];
            for c in 0..3 {
                coefficient[c] += w * l[c];
            }
        }
    }
    sh
}

/// The irradiance on a surface of unit normal `n` from irradiance coefficients `sh`.
#[must_use]
pub fn irradiance(sh: &[Rgb; 9], n: [f64; 3]) -> Rgb {
    let y = sh9(n);
    std::array::from_fn(|c| (0..9).map(|j| sh[j][c] * y[j]).sum())
}

/// The light the sky gives the scene, as [`crate::SkyRenderer::lighting_buffer`] holds it.
/// Keep in sync with `SkyLighting` in `shaders/common/lighting.wgsl`.
///
/// Every value is **exposed**: linear sRGB white-balanced to the scene (`render.white_balance`:
/// [`Self::colour`] times the model's samples at 680, 550 and 440 nm, so Y is in
/// W·m⁻²·nm⁻¹), times [`Self::exposure`] — the unit of the dome's pixels on an HDR target and of
/// the aerial volume's in-scattering, so a host lights its objects in the units of the sky
/// behind them (a white Lambert surface facing the sun shows `sun / π`).
/// [`Self::physical`] undoes both for the physical samples.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct SkyLighting {
    /// The sky's exposed irradiance on normal n is Σ sh\[j\]·Y_j(n) ([`sh9`]; w unused).
    pub sh: [[f32; 4]; 9],
    /// The sun's exposed irradiance at the viewer on a surface facing it, after the atmosphere
    /// (zero once it has set; w unused).
    pub sun: [f32; 4],
    /// The moon's likewise (0 without a moon).
    pub moon: [f32; 4],
    /// Unit direction towards the sun in the sky's (east, up, north) axes; w is 1 while the
    /// sun is above the viewer's horizon, else 0.
    pub sun_direction: [f32; 4],
    /// The moon's likewise (w 0 without a moon).
    pub moon_direction: [f32; 4],
    /// The sky's exposed irradiance on a horizontal surface (the harmonics at the zenith).
    pub horizontal: [f32; 4],
    /// The colour matrix every value carries, by columns (w unused): the model's samples →
    /// white-balanced linear sRGB.
    pub colour: [[f32; 4]; 3],
    /// The multiplier every value carries: the meter's exposure (`render.auto_exposure`, or
    /// `render.exposure_ev` on the fixed exposure).
    pub exposure: f32,
    /// Padding to the struct's 16-byte alignment.
    pub _pad: [f32; 3],
}
const _: () = assert!(size_of::<SkyLighting>() == 288);

impl SkyLighting {
    /// The struct from a readback of the buffer.
    #[must_use]
    pub fn from_bytes(bytes: &[u8]) -> Option<Self> {
        bytemuck::try_pod_read_unaligned(bytes.get(..size_of::<Self>())?).ok()
    }

    /// The harmonics in f64 (exposed).
    #[must_use]
    pub fn coefficients(&self) -> [Rgb; 9] {
        self.sh.map(|c| [c[0], c[1], c[2]].map(f64::from))
    }

    /// The harmonics, the sun's and the moon's irradiance in physical units (W·m⁻²·nm⁻¹ at the
    /// model's three wavelengths): the colour matrix undone and the exposure divided out, as
    /// [`lighting_reference`] gives them.
    #[must_use]
    pub fn physical(&self) -> LightingReference {
        let samples = super::display::physical_from_exposed(&self.colour, self.exposure);
        let rgb = |v: [f32; 4]| {
            (samples * glam::DVec3::new(v[0].into(), v[1].into(), v[2].into())).to_array()
        };
        LightingReference {
            sh: self.sh.map(rgb),
            sun: rgb(self.sun),
            moon: rgb(self.moon),
            exposure: f64::from(self.exposure),
        }
    }
}

/// A copy of [`crate::SkyRenderer::lighting_buffer`] recorded into the host's encoder
/// ([`crate::SkyRenderer::copy_lighting`]): read it after the submit, without waiting.
pub struct LightingReadback {
    buffer: wgpu::Buffer,
}

impl LightingReadback {
    pub(crate) fn record(
        device: &wgpu::Device,
        encoder: &mut wgpu::CommandEncoder,
        lighting: &wgpu::Buffer,
    ) -> Self {
        let size = size_of::<SkyLighting>() as u64;
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("sky lighting readback"),
            size,
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        encoder.copy_buffer_to_buffer(lighting, 0, &buffer, 0, size);
        Self { buffer }
    }

    /// Call after the submit that carries the copy: the future resolves once the GPU is done
    /// (in a browser when the page yields; natively when the host polls the device).
    pub fn read(self) -> impl std::future::Future<Output = Result<SkyLighting, Error>> {
        let mapped = map_buffer(&self.buffer, size_of::<SkyLighting>() as u64);
        async move {
            let bytes = mapped.await?;
            SkyLighting::from_bytes(&bytes).ok_or_else(|| Error::Operation {
                during: "reading the sky's lighting back".into(),
                message: format!("{} bytes, not a SkyLighting", bytes.len()),
            })
        }
    }
}

/// [`SkyLighting`]'s values from the f64 model of the scene's method, the CPU mirrors of the
/// cloud bake and of the dome's shading, over the probe's directions.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightingReference {
    /// The irradiance coefficients, W·m⁻²·nm⁻¹.
    pub sh: [Rgb; 9],
    /// The sun's irradiance at the viewer.
    pub sun: Rgb,
    /// The moon's.
    pub moon: Rgb,
    /// The scene's exposure (the f64 model's meter): multiply by it for [`SkyLighting`]'s unit.
    pub exposure: f64,
}

/// The scene's light at `time` in f64 (`clouds`: the baked cloud texture, or None to bake it
/// with the CPU mirror).
#[must_use]
pub fn lighting_reference(
    params: &SkyParams,
    time: f64,
    clouds: Option<&CloudImage>,
) -> LightingReference {
    let (params, model) = super::quality::drawn_model(params);
    let params = &params;
    let features = lighting_features(ShaderFeatures::for_scene(params));
    let rows = lighting_rows();
    let directions: Vec<[f64; 3]> = (0..LIGHTING_ROWS * LIGHTING_COLUMNS)
        .map(|k| lighting_direction(&rows, k).0)
        .collect();
    let radiance = shade_directions(
        params,
        time,
        clouds,
        model.as_ref(),
        features,
        &directions,
    );
    let light = SceneLight::new(params, model.as_ref());
    let esun = model.sun_irradiance();
    // As the meter takes them: the transmittances of the zenith's sample (they do not depend
    // on the view).
    let toward = |d: [f64; 3]| model.sample([0.0, 1.0, 0.0], d).sun_transmittance;
    let sun = toward(light.sun);
    let moon = toward(light.moon.0);
    LightingReference {
        sh: project(&radiance),
        sun: std::array::from_fn(|c| esun[c] * sun[c]),
        moon: std::array::from_fn(|c| esun[c] * moon[c] * light.moon.1),
        exposure: light.exposure,
    }
}

/// The terms the probe reads: the dome's, less the disks and the stars (the directional lights
/// carry the sun and the moon), the per-vertex air (the probe evaluates per direction) and the
/// tone map (it measures radiance).
pub(crate) fn lighting_features(features: ShaderFeatures) -> ShaderFeatures {
    ShaderFeatures {
        disks: false,
        stars: false,
        display: true,
        vertex_air: false,
        tone_map: crate::colour::ToneMap::default(),
        ..features
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The probe's radiance for a function of direction.
    fn sampled(f: impl Fn([f64; 3]) -> f64) -> Vec<Rgb> {
        let rows = lighting_rows();
        (0..LIGHTING_ROWS * LIGHTING_COLUMNS)
            .map(|k| [f(lighting_direction(&rows, k).0); 3])
            .collect()
    }

    #[test]
    fn the_basis_is_orthonormal_over_the_probe() {
        // Exact for these degrees (Gauss–Legendre in μ, equal steps in azimuth): rounding only.
        let rows = lighting_rows();
        for i in 0..9 {
            for j in 0..9 {
                let dot: f64 = (0..LIGHTING_ROWS * LIGHTING_COLUMNS)
                    .map(|k| {
                        let (d, w) = lighting_direction(&rows, k);
                        let y = sh9(d);
                        w * y[i] * y[j]
                    })
                    .sum();
                let want = if i == j { 1.0 } else { 0.0 };
                assert!((dot - want).abs() < 1e-12, "<Y{i}, Y{j}> = {dot}");
            }
        }
    }

    #[test]
    fn a_uniform_sky_gives_pi_times_its_radiance_on_every_normal() {
        // ∫ L max(0, n·d) dω = πL: the constant is band 0 alone, integrated exactly.
        let sh = project(&sampled(|_| 2.0));
        for n in [
            [0.0, 1.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, -1.0, 0.0],
            [0.6, 0.0, 0.8],
        ] {
            let e = irradiance(&sh, n)[1];
            assert!((e - 2.0 * PI).abs() < 1e-9, "{n:?}: {e}");
        }
    }

    #[test]
    fn a_sky_linear_in_height_gives_its_closed_form() {
        // L = a + b·up: E(n) = πa + (2π/3)·b·n_up, bands 0 and 1 alone, integrated exactly.
        let (a, b) = (1.0, 0.5);
        let sh = project(&sampled(|d| a + b * d[1]));
        for n in [
            [0.0, 1.0, 0.0],
            [0.0, -1.0, 0.0],
            [0.8, 0.6, 0.0],
            [0.0, 0.0, 1.0],
        ] {
            let e = irradiance(&sh, n)[0];
            let want = PI * a + 2.0 * PI / 3.0 * b * n[1];
            assert!((e - want).abs() < 1e-12 * want, "{n:?}: {e} against {want}");
        }
    }
}
