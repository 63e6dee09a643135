//! Texture storage formats shared by the compute passes.

use serde::{Deserialize, Serialize};

/// Storage format of a float texture written by a compute pass (the LUTs, the cloud layers).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum StorageFormat {
    /// 32-bit float per channel. The LUTs' default: their values span 12 decades (the blue sun
    /// at the horizon is 1e-5 of the noon value), which f16 cannot hold without flushing to zero.
    #[default]
    Rgba32Float,
    /// 16-bit float per channel: half the memory, 3 significant digits, and values below 6e-5
    /// lose precision (f16 subnormals). The clouds' default: their texels lie in [0, 1].
    Rgba16Float,
}

impl StorageFormat {
    /// The wgpu texture format.
    #[must_use]
    pub fn texture_format(self) -> wgpu::TextureFormat {
        match self {
            Self::Rgba32Float => wgpu::TextureFormat::Rgba32Float,
            Self::Rgba16Float => wgpu::TextureFormat::Rgba16Float,
        }
    }

    /// Bytes per RGBA texel.
    #[must_use]
    pub fn bytes_per_texel(self) -> u32 {
        match self {
            Self::Rgba32Float => 16,
            Self::Rgba16Float => 8,
        }
    }

    /// The WGSL storage-texture format name.
    #[must_use]
    pub fn wgsl_name(self) -> &'static str {
        match self {
            Self::Rgba32Float => "rgba32float",
            Self::Rgba16Float => "rgba16float",
        }
    }

    /// Relative precision of one stored value (half an ulp): what a texel comparison can ask.
    #[must_use]
    pub fn relative_precision(self) -> f64 {
        match self {
            Self::Rgba32Float => f64::from(f32::EPSILON) / 2.0,
            Self::Rgba16Float => 2f64.powi(-11),
        }
    }
}
