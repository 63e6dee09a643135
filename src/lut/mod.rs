//! The scattering LUTs: their settings, their axes, and their texels in host memory.

pub mod mapping;
pub mod reference;

use serde::{Deserialize, Serialize};

use crate::error::ParamError;
use crate::format::StorageFormat;
use crate::model::bands::MAX_BAND;
use crate::model::fitted::Fitted;
use crate::model::hoffman::Hoffman;
use crate::model::hosek_wilkie::HosekWilkie;
use crate::model::physical::{Physical, PhysicalSettings};
use crate::model::preetham::Preetham;
use crate::model::SkyModel;

/// How the sky is computed: from which tables, or per pixel.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// The paper's homogeneous Hoffman–Preetham model, baked into LUTs.
    #[default]
    Hoffman,
    /// Exponential profiles, ray-marched single scattering and Hillaire's multiple scattering,
    /// baked into LUTs (transmittance, multiple scattering, sky by view × sun × azimuth).
    Physical,
    /// The Hoffman–Preetham model evaluated per pixel (no LUT).
    HoffmanPixel,
    /// Single scattering ray-marched per pixel with `samples` steps (no LUT).
    Raymarch,
    /// Preetham's analytic daylight model per pixel (the paper's Fig. 8d).
    Preetham,
    /// Hošek and Wilkie's analytic spectral sky model per pixel (the analytic sky most
    /// renderers use).
    HosekWilkie,
}

impl Method {
    /// Every method, cheapest family first.
    pub const ALL: [Method; 6] = [
        Self::Hoffman,
        Self::Physical,
        Self::HoffmanPixel,
        Self::Raymarch,
        Self::Preetham,
        Self::HosekWilkie,
    ];

    /// The name in TOML and on the command line.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Hoffman => "hoffman",
            Self::Physical => "physical",
            Self::HoffmanPixel => "hoffman-pixel",
            Self::Raymarch => "raymarch",
            Self::Preetham => "preetham",
            Self::HosekWilkie => "hosek-wilkie",
        }
    }

    /// Parses [`Self::name`].
    pub fn from_name(name: &str) -> Result<Self, ParamError> {
        Self::ALL
            .into_iter()
            .find(|m| m.name() == name)
            .ok_or_else(|| ParamError::Range {
                field: "method".into(),
                value: name.into(),
                allowed: Self::ALL.map(Self::name).join(", "),
            })
    }

    /// The code of `SKY_METHOD` in `shaders/common/shading.wgsl` (0: from the LUT slice).
    #[must_use]
    pub fn shader_code(self) -> u32 {
        match self {
            Self::Hoffman | Self::Physical => 0,
            Self::HoffmanPixel => 1,
            Self::Raymarch => 2,
            Self::Preetham => 3,
            Self::HosekWilkie => 4,
        }
    }

    /// Whether it samples baked LUTs.
    #[must_use]
    pub fn uses_luts(self) -> bool {
        matches!(self, Self::Hoffman | Self::Physical)
    }

    /// Whether its LUTs have the azimuth and twilight axes.
    #[must_use]
    pub fn is_physical(self) -> bool {
        self == Self::Physical
    }
}

/// Method, sizes and format of the LUTs: the one place they are set (and the benchmark's sweep
/// axes).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LutSettings {
    /// How the sky is computed. Default `hoffman`.
    pub method: Method,
    /// Texels along the view-zenith axis, sky and ground halves together: even, ≥ 4.
    /// Default 256 (128 per half).
    pub view_size: u32,
    /// Texels along the sun-zenith axis, ≥ 2. Default 128.
    pub sun_size: u32,
    /// Physical tier: texels along the sun-zenith axis below the horizon, down to 18° below
    /// it (twilight), ≥ 2. Default 32 (0.56° apart: at 16 the sky at twilight errs by 20 %
    /// between texels).
    pub twilight_size: u32,
    /// Physical tier: texels along the azimuth from the sun (0 to 180°), ≥ 2. Default 16.
    pub azimuth_size: u32,
    /// Ray-march steps of the physical bake and of the per-pixel ray-march, 1 to 1024.
    /// Default 32.
    pub samples: u32,
    /// Storage format. Default `rgba32float`.
    pub format: StorageFormat,
    /// LUT methods: texels around the horizon of the panorama, the air baked once per scene
    /// change for every direction (as many rows of elevation; `shaders/frame/panorama.wgsl`),
    /// which the dome fetches instead of evaluating the air per pixel. Even, 8 to half the
    /// device's largest texture; 0 evaluates it per pixel. Default 256 (1.4° apart).
    pub panorama: u32,
    /// The paper's own choice, for comparison: the air evaluated at the dome's vertices (15°
    /// apart) and interpolated across its triangles (then `panorama` is not used). Cheap, but
    /// it smears the horizon and the Mie peak (the benchmark's `per-vertex` rows). Default off.
    pub per_vertex: bool,
    /// Physical tier: passes of the multiple-scattering light field's bands, 0 to 8
    /// (`model::bands`): 0 scatters all but the first order isotropically (Hillaire's `Ψ`),
    /// each pass lets one more order take the real phases. Default 2 (against the path-traced
    /// reference in clear air: 1.3–3.5 % mean error by day with 0, within 1 % with 2).
    pub band_passes: u32,
    /// Physical tier: the highest band of that light field, 1 to 8. Default 2, which holds
    /// clear air's broad aureole; a haze's sharp forward peak needs more, and more orders
    /// (`band_passes`) and `multiple_steps` with it (docs/measurements.md, "What the haze
    /// needs"). Each band adds `band + 1` coefficients to what every march step fetches.
    pub field_band: u32,
    /// Physical tier: midpoint steps along each direction of the multiple scattering's sphere
    /// integral (`Ψ` and the band passes), 4 to 128. Default 12 (Hillaire's; at 12 a converged
    /// hazy field is 1.4 % dark in red at noon, at 32 it is within 0.2 %).
    pub multiple_steps: u32,
}

impl Default for LutSettings {
    fn default() -> Self {
        Self {
            method: Method::Hoffman,
            view_size: 256,
            sun_size: 128,
            twilight_size: 32,
            azimuth_size: 16,
            samples: 32,
            format: StorageFormat::Rgba32Float,
            panorama: 256,
            per_vertex: false,
            band_passes: 2,
            field_band: 2,
            multiple_steps: 12,
        }
    }
}

impl LutSettings {
    /// Checks the sizes; `max_dimension` is the device's largest 2D texture ([`crate::gpu::PORTABLE_TEXTURE_SIZE`] when unknown).
    pub fn validate(&self, max_dimension: u32) -> Result<(), ParamError> {
        let view_ok = self.view_size >= 4 && self.view_size.is_multiple_of(2);
        if !view_ok || self.view_size > max_dimension {
            return Err(ParamError::Range {
                field: "lut.view_size".into(),
                value: self.view_size.to_string(),
                allowed: format!("an even number, 4 <= n <= {max_dimension}"),
            });
        }
        let count = |field: &str, v: u32, lo: u32, hi: u32| {
            if (lo..=hi).contains(&v) {
                Ok(())
            } else {
                Err(ParamError::Range {
                    field: format!("lut.{field}"),
                    value: v.to_string(),
                    allowed: format!("{lo} <= n <= {hi}"),
                })
            }
        };
        count("sun_size", self.sun_size, 2, max_dimension)?;
        count("twilight_size", self.twilight_size, 2, 1024)?;
        count("azimuth_size", self.azimuth_size, 2, 256)?;
        count("samples", self.samples, 1, 1024)?;
        count("band_passes", self.band_passes, 0, 8)?;
        count("field_band", self.field_band, 1, MAX_BAND as u32)?;
        // The bands table holds a tile of the Ψ table's width for each coefficient and the
        // aureole's M(s): at band 8, 46 × 64 = 2944 texels.
        let tile_width = self.physical_settings().multiple_size.0;
        let bands_width = tile_width * crate::model::bands::tiles(self.field_band as usize) as u32;
        if self.has_band_passes() && bands_width > max_dimension {
            return Err(ParamError::Range {
                field: "lut.field_band".into(),
                value: self.field_band.to_string(),
                allowed: format!(
                    "a bands table of (field_band + 1)(field_band + 2)/2 + 1 tiles of \
                     {tile_width} texels ({bands_width} here) within the device's largest \
                     texture, {max_dimension}"
                ),
            });
        }
        count("multiple_steps", self.multiple_steps, 4, 128)?;
        let panorama_ok = self.panorama == 0
            || (self.panorama >= 8
                && self.panorama.is_multiple_of(2)
                && 2 * self.panorama <= max_dimension);
        if !panorama_ok {
            return Err(ParamError::Range {
                field: "lut.panorama".into(),
                value: self.panorama.to_string(),
                allowed: format!("0 (off) or an even number, 8 <= n <= {}", max_dimension / 2),
            });
        }
        let (_, rows) = LutKind::InscatterRayleigh.size(self);
        if rows > max_dimension {
            return Err(ParamError::Range {
                field: "lut.azimuth_size".into(),
                value: self.azimuth_size.to_string(),
                allowed: format!(
                    "(sun_size + twilight_size) * azimuth_size <= {max_dimension}, the device's \
                     largest texture"
                ),
            });
        }
        Ok(())
    }

    /// The physical tier at the benchmark's middle size: 128×64 view × sun, 32 twilight and 16
    /// azimuth texels, 32 steps (1 % from noon to 8° of solar depression, `luts/bench`).
    #[must_use]
    pub fn physical() -> Self {
        Self {
            method: Method::Physical,
            view_size: 128,
            sun_size: 64,
            twilight_size: 32,
            azimuth_size: 16,
            samples: 32,
            ..Self::default()
        }
    }

    /// Texels along the sun axis: above the horizon, and for the physical tier below it.
    #[must_use]
    pub fn sun_rows(&self) -> u32 {
        if self.method.is_physical() {
            self.sun_size + self.twilight_size
        } else {
            self.sun_size
        }
    }

    /// Azimuth slices of the in-scattering LUTs (1 unless physical).
    #[must_use]
    pub fn azimuths(&self) -> u32 {
        if self.method.is_physical() {
            self.azimuth_size
        } else {
            1
        }
    }

    /// Bytes of every texture the method keeps on the GPU (LUTs and intermediate tables).
    #[must_use]
    pub fn memory_bytes(&self) -> u64 {
        if !self.method.uses_luts() {
            return 0;
        }
        let texel = u64::from(self.format.bytes_per_texel());
        let luts: u64 = LutKind::ALL
            .iter()
            .map(|k| {
                let (w, h) = k.size(self);
                u64::from(w) * u64::from(h) * texel
            })
            .sum();
        // The physical tier's transmittance (256×64) and Ψ (64×32) tables, rgba32float.
        let tables = if self.method.is_physical() {
            (256 * 64 + 64 * 32) * 16
        } else {
            0
        };
        // The panorama: two W × W rgba16float textures.
        let panorama = 2 * u64::from(self.panorama).pow(2) * 8;
        luts + tables + panorama
    }
}

/// The LUTs. Each is an RGB image; the axes are described by [`mapping::LutAxes`]. The
/// in-scattering LUTs stack their azimuth slices down the image: row `a·sun_rows + j` is sun
/// texel `j` of azimuth slice `a`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum LutKind {
    /// `fEx` by view zenith: `view_size × 1`.
    ExtinctionView,
    /// `fEx` by sun zenith (the sun's colour): `sun_size × 1`.
    ExtinctionSun,
    /// Rayleigh in-scattering without phase, W·m⁻²·nm⁻¹ per unit phase: `view_size × sun_size`.
    InscatterRayleigh,
    /// Mie in-scattering without phase: `view_size × sun_size`.
    InscatterMie,
    /// Multiple scattering (physical tier; a 1×1 zero texel otherwise).
    InscatterMultiple,
}

impl LutKind {
    /// All of them, in file and binding order.
    pub const ALL: [LutKind; 5] = [
        Self::ExtinctionView,
        Self::ExtinctionSun,
        Self::InscatterRayleigh,
        Self::InscatterMie,
        Self::InscatterMultiple,
    ];

    /// Position in [`Self::ALL`] (and binding order).
    #[must_use]
    pub fn index(self) -> usize {
        self as usize
    }

    /// File stem and label.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::ExtinctionView => "extinction_view",
            Self::ExtinctionSun => "extinction_sun",
            Self::InscatterRayleigh => "inscatter_rayleigh",
            Self::InscatterMie => "inscatter_mie",
            Self::InscatterMultiple => "inscatter_multiple",
        }
    }

    /// The name of the texture in the shaders that read this LUT (`extinction_view_lut`, …).
    #[must_use]
    pub const fn binding_name(self) -> &'static str {
        match self {
            Self::ExtinctionView => "extinction_view_lut",
            Self::ExtinctionSun => "extinction_sun_lut",
            Self::InscatterRayleigh => "inscatter_rayleigh_lut",
            Self::InscatterMie => "inscatter_mie_lut",
            Self::InscatterMultiple => "inscatter_multiple_lut",
        }
    }

    /// `(width, height)` in texels.
    #[must_use]
    pub fn size(self, settings: &LutSettings) -> (u32, u32) {
        match self {
            _ if !settings.method.uses_luts() => (1, 1),
            Self::ExtinctionView => (settings.view_size, 1),
            Self::ExtinctionSun => (settings.sun_rows(), 1),
            Self::InscatterMultiple if !settings.method.is_physical() => (1, 1),
            Self::InscatterRayleigh | Self::InscatterMie | Self::InscatterMultiple => (
                settings.view_size,
                settings.sun_rows() * settings.azimuths(),
            ),
        }
    }

    /// What the texels hold and how the axes run, for file headers.
    #[must_use]
    pub fn description(self) -> &'static str {
        match self {
            Self::ExtinctionView => {
                "fEx = exp(-tau) along the view ray (stops at the ground); x: view axis"
            }
            Self::ExtinctionSun => "fEx = exp(-tau) towards the sun (planet ignored); x: sun axis",
            Self::InscatterRayleigh => {
                "Esun*fEx(mu_s)*betaR*(1-fEx(mu))/betaEx, W/m2/nm, times phaseR and sun \
                 visibility gives radiance; x: view axis, y: sun axis"
            }
            Self::InscatterMie => {
                "Esun*fEx(mu_s)*betaM*(1-fEx(mu))/betaEx, W/m2/nm, times phaseHG and sun \
                 visibility gives radiance; x: view axis, y: sun axis"
            }
            Self::InscatterMultiple => {
                "multiple scattering, isotropic radiance W/m2/sr/nm (physical tier; zero \
                 otherwise); x: view axis, y: sun axis, azimuth slices stacked"
            }
        }
    }
}

/// One LUT in host memory: RGB texels, row-major, `y` along the sun axis.
#[derive(Clone, Debug, PartialEq)]
pub struct LutImage {
    /// Texels across.
    pub width: u32,
    /// Texels down.
    pub height: u32,
    /// `width × height` RGB values.
    pub texels: Vec<[f32; 3]>,
}

impl LutImage {
    /// The texel at `(x, y)`.
    #[must_use]
    pub fn texel(&self, x: u32, y: u32) -> [f32; 3] {
        self.texels[(y * self.width + x) as usize]
    }
}

/// All the LUTs, in [`LutKind::ALL`] order.
#[derive(Clone, Debug, PartialEq)]
pub struct LutData {
    /// The images, indexed like [`LutKind::ALL`].
    pub images: [LutImage; 5],
}

impl LutData {
    /// One LUT.
    #[must_use]
    pub fn get(&self, kind: LutKind) -> &LutImage {
        &self.images[kind.index()]
    }
}

/// The f64 model that mirrors what a method computes on the GPU, at the same step counts: the
/// Hoffman model for both Hoffman methods, the physical model with the GPU's tables, the direct
/// ray-march, Preetham's and Hosek–Wilkie's models. (The judge of them all is [`Physical::reference`].)
#[must_use]
pub fn for_method(atm: &crate::atmosphere::Atmosphere, lut: &LutSettings) -> Box<dyn SkyModel> {
    match lut.method {
        Method::Hoffman | Method::HoffmanPixel => Box::new(Hoffman::new(atm)),
        Method::Physical => Box::new(Physical::new(atm, lut.physical_settings())),
        Method::Raymarch => Box::new(Physical::direct(atm, lut.samples)),
        Method::Preetham => Box::new(Fitted::new(Preetham::new(atm), atm)),
        Method::HosekWilkie => Box::new(Fitted::new(HosekWilkie::new(atm), atm)),
    }
}

impl LutSettings {
    /// The light field a haze needs: band 8, six band passes of 32 steps a direction, and at
    /// least 64 steps along the sky LUT's view rays. Against the path-traced reference in haze
    /// of optical depth 0.5 it takes the physical tier's mean error by day from 2.0–8.4 % to
    /// 0.5–1.4 %, within the clear air's goals at every sun but 80° from the zenith
    /// (docs/measurements.md, "What the haze needs"). Not chosen by
    /// [`crate::quality::Quality::Auto`] from the aerosol yet: its bake is many times the
    /// default field's, and so is its f64 mirror's, which every CPU reference of a hazy scene
    /// builds.
    #[must_use]
    pub fn haze_field(self) -> Self {
        Self {
            field_band: 8,
            band_passes: 6,
            multiple_steps: 32,
            samples: self.samples.max(64),
            ..self
        }
    }

    /// What the GPU bake of LUTs with these steps and band passes uses
    /// ([`PhysicalSettings::gpu`]).
    #[must_use]
    pub fn physical_settings(&self) -> PhysicalSettings {
        PhysicalSettings {
            band_passes: self.band_passes,
            field_band: self.field_band,
            multiple_steps: self.multiple_steps,
            ..PhysicalSettings::gpu(self.samples)
        }
    }

    /// Whether the physical tier's multiple scattering runs the band passes, which take the
    /// real phases (the re-bake key, the Mie forward peak, the aerial volume read them).
    #[must_use]
    pub fn has_band_passes(&self) -> bool {
        self.method.is_physical() && self.band_passes > 0
    }
}
