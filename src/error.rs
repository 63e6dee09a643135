//! Error types of the library. Every message names the input (field, file, adapter) and what is
//! allowed, so a user can fix the input without reading the code.

use std::path::PathBuf;

/// A parameter file or value that cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum ParamError {
    /// A field is NaN, infinite or outside its documented range.
    #[error("{field} = {value} is out of range: allowed {allowed}")]
    Range {
        /// Dotted field name, e.g. `atmosphere.mie_g`.
        field: String,
        /// The rejected value as written.
        value: String,
        /// The allowed range, with units.
        allowed: String,
    },
    /// A field whose text cannot be read (a date that is not ISO 8601, a day that does not
    /// exist).
    #[error("{field} = {value}: {reason}")]
    Invalid {
        /// Dotted field name, e.g. `sun.date`.
        field: String,
        /// The rejected value as written.
        value: String,
        /// What is wrong and what is expected.
        reason: String,
    },
    /// A parameter file that is not valid TOML for this schema (syntax, unknown key, wrong type).
    #[error("{source_name}: {message}")]
    Parse {
        /// File path or preset name.
        source_name: String,
        /// What is wrong, with line and column where the parser gives them.
        message: String,
    },
    /// A parameter file that cannot be read.
    #[error("cannot read parameter file {path}: {cause}")]
    Io {
        /// The file.
        path: PathBuf,
        /// Why (in the message, so not also an error `source` that would print twice).
        cause: std::io::Error,
    },
    /// `--preset NAME` with a name that is not built in.
    #[error("unknown preset `{name}`: the presets are {available}")]
    UnknownPreset {
        /// The name asked for.
        name: String,
        /// Comma-separated list of the built-in presets.
        available: String,
    },
}

impl ParamError {
    /// The error with its field named inside `table` (`mie_g` → `atmosphere.mie_g`).
    #[must_use]
    pub fn within(self, table: &str) -> Self {
        match self {
            Self::Range {
                field,
                value,
                allowed,
            } => Self::Range {
                field: format!("{table}.{field}"),
                value,
                allowed,
            },
            other => other,
        }
    }

    pub(crate) fn range(field: &str, value: f64, allowed: String) -> Self {
        Self::Range {
            field: field.to_string(),
            value: format!("{value:?}"),
            allowed,
        }
    }
}

/// skydome's one error type: no usable GPU, a GPU operation that failed, parameters or a LUT
/// file that cannot be used. Every message names the input and what is allowed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// No adapter on any enabled backend.
    #[error(
        "no GPU adapter found on backends {backends}. Install a driver; with no hardware GPU, \
         Mesa's software Vulkan driver works: `apt-get install mesa-vulkan-drivers libvulkan1` \
         (or try `WGPU_BACKEND=gl` for llvmpipe over EGL)"
    )]
    NoAdapter {
        /// The backends that were searched (from `WGPU_BACKEND`, or all).
        backends: String,
    },
    /// An adapter that lacks something skydome needs.
    #[error("GPU adapter `{adapter}` cannot be used: {missing}")]
    Unsupported {
        /// Adapter name and backend.
        adapter: String,
        /// What it lacks.
        missing: String,
    },
    /// The device could not be created.
    #[error("cannot create a device on `{adapter}`: {cause}")]
    Device {
        /// Adapter name and backend.
        adapter: String,
        /// Why.
        cause: wgpu::RequestDeviceError,
    },
    /// Parameters that cannot be used (named by field, with what is allowed on this device).
    #[error(transparent)]
    Param(#[from] ParamError),
    /// A request that exceeds the device (texture too large, …).
    #[error("{what} is beyond this device's limit: {detail}")]
    Limit {
        /// The setting, e.g. `lut.view_size`.
        what: String,
        /// The value and the limit.
        detail: String,
    },
    /// The device was lost (driver reset, GPU removed, device destroyed): nothing made on it
    /// can be used again. To rebuild, request a new device, wrap it in a new
    /// [`crate::gpu::GpuContext`] and create a new [`crate::SkyRenderer`] from it (its first
    /// prepare bakes everything).
    #[error(
        "the GPU device was lost during {during} ({reason}): nothing made on it can be used \
         again; request a new device, then create a new GpuContext and SkyRenderer from it \
         (or restart skydome). If it recurs, check the GPU driver"
    )]
    DeviceLost {
        /// What was running.
        during: String,
        /// The driver's reason.
        reason: String,
    },
    /// A LUT file that cannot be written, read or used (named by path).
    #[error(transparent)]
    LutFile(#[from] LutFileError),
    /// A call the renderer refuses: a render pass or view that does not match what it was set
    /// up for, or a call out of order (a draw before any prepare).
    #[error("{what}: {detail}")]
    Usage {
        /// The call and what it was given, e.g. `SkyRenderer::draw: the pass's depth format`.
        what: String,
        /// What is wrong and what is allowed.
        detail: String,
    },
    /// A validation or runtime error reported by wgpu.
    #[error("GPU error during {during}: {message}")]
    Operation {
        /// Which pass or transfer.
        during: String,
        /// wgpu's message.
        message: String,
    },
}

/// A LUT file that cannot be written, read or used.
#[derive(Debug, thiserror::Error)]
pub enum LutFileError {
    /// The file could not be read or written.
    #[error("{path}: {message}")]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        message: String,
    },
    /// The file is readable but is not the LUT it should be.
    #[error("{path}: {message}")]
    Invalid {
        /// The file.
        path: PathBuf,
        /// What does not match, and what was expected.
        message: String,
    },
}
