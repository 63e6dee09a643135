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
    /// The storage format a wgpu texture format is, `None` for one that is not float RGBA.
    #[must_use]
    pub fn of_texture(format: wgpu::TextureFormat) -> Option<Self> {
        [Self::Rgba32Float, Self::Rgba16Float]
            .into_iter()
            .find(|s| s.texture_format() == format)
    }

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

/// How a device rounds an f32 to f16 when a shader stores it into an rgba16float texture: the
/// WebGPU and Vulkan specifications leave it to the implementation (Mesa's software GPUs
/// truncate; most hardware rounds to nearest even). A mirror that stores as the GPU does takes
/// the device's (`passes::probe::half_rounding`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum HalfRounding {
    /// To the nearest f16, ties to even (IEEE 754's default).
    #[default]
    NearestEven,
    /// Toward zero (truncation of the significand).
    TowardZero,
}

impl HalfRounding {
    /// `v` as an f16 holds it, rounded this way.
    #[must_use]
    pub fn round(self, v: f32) -> f32 {
        let nearest = half::f16::from_f32(v);
        match self {
            Self::TowardZero if v.is_finite() && nearest.to_f32().abs() > v.abs() => {
                // One f16 step toward zero: the bit pattern of a magnitude, minus one.
                half::f16::from_bits(nearest.to_bits() - 1).to_f32()
            }
            _ => nearest.to_f32(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::HalfRounding;

    #[test]
    fn truncation_steps_toward_zero_where_nearest_rounds_away() {
        let ulp = 2f32.powi(-10); // f16 step in [1, 2)
        let v = 1.0 + 0.75 * ulp;
        assert_eq!(HalfRounding::NearestEven.round(v), 1.0 + ulp);
        assert_eq!(HalfRounding::TowardZero.round(v), 1.0);
        assert_eq!(HalfRounding::TowardZero.round(-v), -1.0);
        assert_eq!(HalfRounding::TowardZero.round(1.0 + 0.25 * ulp), 1.0);
        assert_eq!(HalfRounding::TowardZero.round(0.5), 0.5);
    }
}
