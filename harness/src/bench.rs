//! What `skydome bench` measures: the fixed scene set, the f64 reference images
//! (cached on disk by a hash of everything they depend on), and the error of one method and
//! LUT configuration against them. `Quality::Auto` and the tests use the same measurement.
//!
//! Each scene is a clear or hazy day with the sun at one elevation, from noon to twilight, seen
//! by two cameras (towards the sun and away from it, 100° field of view, centred 30° up, from
//! 20° below the horizon to 80° above it) with no clouds, moon or stars: the sky alone.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use skydome::astro::SkyPosition;
use skydome::atmosphere::Atmosphere;
use skydome::frame::cpu::render_radiance;
use skydome::frame::uniforms::SceneLight;
use skydome::metrics::{compare, ImageError};
use skydome::model::bands;
use skydome::model::full_reference::{DirectionGrid, FullReference};
use skydome::model::physical::{Physical, PhysicalSettings, Table};
use skydome::model::Rgb;
use skydome::quality::{BenchScene, Haze};
use skydome::{Camera, Error, GpuContext, LutSettings, SkyParams, SkyRenderer, SkyTarget};

use crate::headless::{render_frame, update};

/// Relative errors are taken against at least this share of the scene's mean radiance.
pub const ERROR_FLOOR: f64 = 1e-3;

/// A bench scene's parameters for a method and LUT configuration.
#[must_use]
pub fn scene_params(scene: &BenchScene, lut: LutSettings) -> SkyParams {
    let mut p = SkyParams::from_preset(&skydome::preset::Preset::default())
        .expect("the default preset is valid");
    p.atmosphere = scene.haze.atmosphere();
    p.sun = SkyPosition {
        zenith: 90.0 - scene.sun_elevation,
        azimuth: 180.0,
    };
    p.moon = None;
    p.clouds.cover = 0.0;
    p.render.star_brightness = 0.0;
    p.render.lut = lut;
    p.render.quality = skydome::quality::Quality::Fixed;
    p
}

/// The two cameras of every bench scene, `width × height` each.
#[must_use]
pub fn cameras(width: u32, height: u32) -> [Camera; 2] {
    [180.0, 0.0].map(|azimuth| Camera {
        azimuth,
        elevation: 30.0,
        fov_y: 100.0,
        width,
        height,
    })
}

/// The scene set: sun elevations from noon to twilight, clear and hazy (`quick`: three clear
/// ones).
#[must_use]
pub fn scenes(quick: bool) -> Vec<BenchScene> {
    let (elevations, hazes): (&[f64], &[Haze]) = if quick {
        (&[45.0, 5.0, -4.0], &[Haze::Clear])
    } else {
        (
            &[60.0, 20.0, 5.0, 0.0, -3.0, -8.0],
            &[Haze::Clear, Haze::Hazy],
        )
    };
    hazes
        .iter()
        .flat_map(|&haze| {
            elevations.iter().map(move |&sun_elevation| BenchScene {
                sun_elevation,
                haze,
            })
        })
        .collect()
}

/// The reference images of one scene: radiance per pixel of each camera, and the exposure of
/// the reference sky (for the perceptual metric).
#[derive(Clone, Debug, PartialEq)]
pub struct Reference {
    /// Pixels across and down, per camera.
    pub size: (u32, u32),
    /// One radiance image per camera.
    pub images: Vec<Vec<Rgb>>,
    /// The display exposure the reference's sky meters.
    pub exposure: f64,
}

/// Builds reference images, one f64 model per atmosphere, caching them in `cache` (if given)
/// under a hash of the atmosphere, the sun, the cameras, the reference settings and the paths.
/// With `paths` > 0 the images are the full multiple-scattering reference
/// ([`FullReference`], traced on [`reference_grid`]), else the reference model alone.
pub struct References {
    cache: Option<PathBuf>,
    paths: u32,
    models: HashMap<String, Physical>,
}

/// Bumped whenever the reference model changes what it computes (invalidates caches).
const REFERENCE_VERSION: u32 = 5;

/// The view directions a scene's multiple scattering is traced at: zenith angles from the
/// zenith to 20° below the horizon (the cameras' reach), crowded at the horizon, where the
/// correction turns; azimuths from the sun every 22.5°.
#[must_use]
pub fn reference_grid() -> DirectionGrid {
    DirectionGrid {
        zenith: vec![
            0.0, 20.0, 40.0, 55.0, 70.0, 80.0, 85.0, 88.0, 89.5, 90.5, 92.0, 95.0, 100.0, 110.0,
        ],
        azimuth: (0..=8).map(|i| 22.5 * f64::from(i)).collect(),
    }
}

fn fnv1a(text: &str) -> u64 {
    text.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

impl References {
    /// References cached in `cache` (created if missing), or computed every time with `None`;
    /// `paths` per channel at every node of [`reference_grid`] (0: the model alone).
    #[must_use]
    pub fn new(cache: Option<&Path>, paths: u32) -> Self {
        Self {
            cache: cache.map(Path::to_path_buf),
            paths,
            models: HashMap::new(),
        }
    }

    /// The reference images of `scene` at `width × height` per camera.
    pub fn get(&mut self, scene: &BenchScene, width: u32, height: u32) -> Reference {
        let params = scene_params(scene, LutSettings::default());
        let cameras = cameras(width, height);
        let key = serde_json::json!({
            "version": REFERENCE_VERSION,
            "atmosphere": params.atmosphere,
            "sun": [params.sun.zenith, params.sun.azimuth],
            "cameras": cameras.map(|c| [c.azimuth, c.elevation, c.fov_y]),
            "size": [width, height],
            "settings": format!("{:?}", PhysicalSettings::reference()),
            "paths": self.paths,
            "grid": format!("{:?}", reference_grid()),
        })
        .to_string();
        let file = self
            .cache
            .as_ref()
            .map(|d| d.join(format!("reference-{:016x}.bin", fnv1a(&key))));
        let cached = file.as_deref().and_then(|f| read_cached(f, cameras.len()));
        if let Some(r) = cached.filter(|r| r.images[0].len() == (width * height) as usize) {
            return Reference {
                size: (width, height),
                ..r
            };
        }
        let atm_key = serde_json::to_string(&params.atmosphere).unwrap_or_default();
        let cache = self.cache.as_deref();
        let model = self
            .models
            .entry(atm_key)
            .or_insert_with(|| reference_model(&params.atmosphere, cache));
        let sun = SceneLight::geometry(&params).sun;
        let full = FullReference::trace(model.clone(), sun, reference_grid(), self.paths);
        let reference = Reference {
            size: (width, height),
            images: cameras
                .iter()
                .map(|c| render_radiance(&params, c, 0.0, None, &full))
                .collect(),
            exposure: SceneLight::new(&params, &full).exposure,
        };
        if let Some(f) = &file {
            // A cache that cannot be written only costs time next run.
            let _ = write_cached(f, &reference);
        }
        reference
    }
}

/// The f64 physical reference model of `atm` ([`Physical::reference`]), its tables cached in
/// `cache` (if given) under a hash of the atmosphere and the reference settings: building them
/// takes a minute on two cores, reading them back milliseconds.
#[must_use]
pub fn reference_model(atm: &Atmosphere, cache: Option<&Path>) -> Physical {
    let settings = PhysicalSettings::reference();
    let key = serde_json::json!({
        "version": REFERENCE_VERSION,
        "atmosphere": atm,
        "settings": format!("{settings:?}"),
    })
    .to_string();
    let file = cache.map(|d| d.join(format!("reference-model-{:016x}.bin", fnv1a(&key))));
    let (mw, mh) = settings.multiple_size;
    let sizes = [
        settings.optical_depth_size,
        settings.multiple_size,
        (bands::tiles(settings.field_band as usize) as u32 * mw, mh),
    ];
    if let Some([t, m, b]) = file.as_deref().and_then(|f| read_tables(f, sizes)) {
        return Physical::from_tables(atm, settings, t, m, Some(b));
    }
    let model = Physical::reference(atm);
    if let (Some(f), Some(bands)) = (&file, &model.bands) {
        // A cache that cannot be written only costs time next run.
        let _ = write_f64s(
            f,
            [&model.transmittance, &model.multiple, bands]
                .iter()
                .flat_map(|t| t.texels.iter().flatten().copied()),
        );
    }
    model
}

/// Tables of the given sizes from a file of f64 values, `None` if it is missing, short, long
/// or not finite.
fn read_tables<const N: usize>(path: &Path, sizes: [(u32, u32); N]) -> Option<[Table; N]> {
    let values = read_f64s(path)?;
    let lengths = sizes.map(|(w, h)| 3 * (w * h) as usize);
    if values.len() != lengths.iter().sum::<usize>() || !values.iter().all(|v| v.is_finite()) {
        return None;
    }
    let mut rest = values.as_slice();
    Some(sizes.map(|(width, height)| {
        let (v, tail) = rest.split_at(3 * (width * height) as usize);
        rest = tail;
        Table {
            width,
            height,
            texels: v.chunks(3).map(|p| [p[0], p[1], p[2]]).collect(),
        }
    }))
}

fn read_f64s(path: &Path) -> Option<Vec<f64>> {
    let bytes = std::fs::read(path).ok()?;
    Some(
        bytes
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().unwrap_or([0; 8])))
            .collect(),
    )
}

fn write_f64s(path: &Path, values: impl Iterator<Item = f64>) -> std::io::Result<()> {
    let bytes: Vec<u8> = values.flat_map(f64::to_le_bytes).collect();
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir)?;
    }
    skydome::atomic_file::write_bytes(path, bytes).map_err(std::io::Error::other)
}

fn read_cached(path: &Path, images: usize) -> Option<Reference> {
    let values = read_f64s(path)?;
    let (&exposure, rest) = values.split_first()?;
    if rest.is_empty() || rest.len() % (3 * images) != 0 || !rest.iter().all(|v| v.is_finite()) {
        return None;
    }
    let per = rest.len() / images;
    Some(Reference {
        size: (0, 0),
        images: rest
            .chunks(per)
            .map(|c| c.chunks(3).map(|p| [p[0], p[1], p[2]]).collect())
            .collect(),
        exposure,
    })
}

fn write_cached(path: &Path, r: &Reference) -> std::io::Result<()> {
    let values = std::iter::once(r.exposure).chain(r.images.iter().flatten().flatten().copied());
    write_f64s(path, values)
}

/// Renders `scene` with `renderer` (made for a [`radiance_format`] target; updated to the scene
/// here) and compares it with `reference`.
pub fn measure(
    ctx: &GpuContext,
    renderer: &mut SkyRenderer,
    scene: &BenchScene,
    lut: LutSettings,
    reference: &Reference,
) -> Result<ImageError, Error> {
    update(ctx, renderer, &scene_params(scene, lut))?;
    let (mut got, mut want) = (Vec::new(), Vec::new());
    let (w, h) = reference.size;
    for (camera, image) in cameras(w, h).iter().zip(&reference.images) {
        let frame = render_frame(ctx, renderer, camera, 0.0)?;
        got.extend(
            frame
                .radiance
                .iter()
                .map(|p| [f64::from(p[0]), f64::from(p[1]), f64::from(p[2])]),
        );
        want.extend_from_slice(image);
    }
    Ok(compare(&got, &want, reference.exposure, ERROR_FLOOR))
}

/// The format radiance is measured in: `Rgba32Float`, or `Rgba16Float` on the GL backend, which
/// cannot render to 32-bit float targets (f16 keeps 4.9e-4 of a value, under the 1e-3 floor
/// of the error metrics).
#[must_use]
pub fn radiance_format(ctx: &GpuContext) -> wgpu::TextureFormat {
    if ctx.info.backend == wgpu::Backend::Gl {
        wgpu::TextureFormat::Rgba16Float
    } else {
        wgpu::TextureFormat::Rgba32Float
    }
}

/// A renderer for measuring: radiance into [`radiance_format`].
pub fn measuring_renderer(
    ctx: &GpuContext,
    scene: &BenchScene,
    lut: LutSettings,
) -> Result<SkyRenderer, Error> {
    SkyRenderer::new(
        ctx,
        SkyTarget::color(radiance_format(ctx)),
        &scene_params(scene, lut),
    )
}
