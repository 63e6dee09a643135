//! WGSL sources, built into the library, and the preprocessor that assembles them.
//!
//! Two directives, resolved the same way at runtime and in `tests/shader_validation.rs`:
//! - `#include "common/x.wgsl"` on a line of its own pastes that file, once per shader (later
//!   includes of the same file are dropped, so common files can include what they use);
//! - `{{NAME}}` is replaced by a value from the caller (LUT sizes and formats come from settings,
//!   never from WGSL constants).

use std::collections::HashSet;

/// `(path, source)` of a file under `shaders/`, built in.
macro_rules! shader {
    ($path:literal) => {
        ($path, include_str!(concat!("../shaders/", $path)))
    };
}

/// Every shader file under `shaders/`, by path relative to that folder.
pub const SOURCES: &[(&str, &str)] = &[
    shader!("common/params.wgsl"),
    shader!("common/geometry.wgsl"),
    shader!("common/phase.wgsl"),
    shader!("common/bands.wgsl"),
    shader!("common/hoffman.wgsl"),
    shader!("common/mapping.wgsl"),
    shader!("common/physical.wgsl"),
    shader!("common/preetham.wgsl"),
    shader!("common/hosek_wilkie.wgsl"),
    shader!("common/sky.wgsl"),
    shader!("common/lut_bindings.wgsl"),
    shader!("common/probe_output.wgsl"),
    shader!("common/noise.wgsl"),
    shader!("common/clouds.wgsl"),
    shader!("common/panorama.wgsl"),
    shader!("common/aerial.wgsl"),
    shader!("common/display.wgsl"),
    shader!("common/stars.wgsl"),
    shader!("common/shading.wgsl"),
    shader!("common/dome_bindings.wgsl"),
    shader!("common/fullscreen.wgsl"),
    shader!("common/lighting.wgsl"),
    shader!("hoffman/extinction.wgsl"),
    shader!("hoffman/inscatter.wgsl"),
    shader!("physical/optical_depth.wgsl"),
    shader!("physical/multiple.wgsl"),
    shader!("physical/multiple_bands.wgsl"),
    shader!("physical/inscatter.wgsl"),
    shader!("physical/extinction.wgsl"),
    shader!("probe/sky.wgsl"),
    shader!("probe/sky_slice.wgsl"),
    shader!("probe/half_rounding.wgsl"),
    shader!("clouds/bake.wgsl"),
    shader!("clouds/shade.wgsl"),
    shader!("clouds/mix.wgsl"),
    shader!("frame/sky_dome.wgsl"),
    shader!("frame/sprites.wgsl"),
    shader!("frame/meter.wgsl"),
    shader!("frame/sky_slice.wgsl"),
    shader!("frame/panorama.wgsl"),
    shader!("frame/lighting.wgsl"),
    shader!("frame/aerial.wgsl"),
];

/// Why a shader could not be assembled.
#[derive(Debug, thiserror::Error)]
pub enum ShaderError {
    /// An `#include` or entry name that is not in the built-in shaders (`shaders/`).
    #[error("shader `{0}` is not in skydome::shaders::SOURCES")]
    Missing(String),
    /// A `{{NAME}}` left without a value.
    #[error("shader `{shader}` uses `{{{{{name}}}}}`, which the caller did not define")]
    Undefined {
        /// The top-level shader.
        shader: String,
        /// The placeholder.
        name: String,
    },
}

/// The assembled source of the shader `name` (e.g. `"probe/sky.wgsl"`), with `defines` substituted.
pub fn assemble(name: &str, defines: &[(&str, &str)]) -> Result<String, ShaderError> {
    let (_, text) = SOURCES
        .iter()
        .find(|(n, _)| *n == name)
        .ok_or_else(|| ShaderError::Missing(name.to_string()))?;
    assemble_source(name, text, defines)
}

/// A shader of the host's own, `source` (`name` in errors), with its `#include
/// "common/…"` lines resolved from the built-in shaders (`common/lighting.wgsl`, `common/aerial.wgsl`)
/// and `defines` substituted.
pub fn assemble_source(
    name: &str,
    source: &str,
    defines: &[(&str, &str)],
) -> Result<String, ShaderError> {
    let mut out = String::new();
    let mut seen = HashSet::new();
    expand(source, &mut seen, &mut out)?;
    for (key, value) in defines {
        out = out.replace(&format!("{{{{{key}}}}}"), value);
    }
    if let Some(start) = out.find("{{") {
        let rest = &out[start + 2..];
        let name_end = rest.find("}}").unwrap_or(rest.len());
        return Err(ShaderError::Undefined {
            shader: name.to_string(),
            name: rest[..name_end].to_string(),
        });
    }
    Ok(out)
}

/// Pastes the file `name` of [`SOURCES`], once.
fn include(
    name: &str,
    seen: &mut HashSet<&'static str>,
    out: &mut String,
) -> Result<(), ShaderError> {
    let (key, text) = SOURCES
        .iter()
        .find(|(n, _)| *n == name)
        .ok_or_else(|| ShaderError::Missing(name.to_string()))?;
    if !seen.insert(key) {
        return Ok(());
    }
    expand(text, seen, out)
}

/// `text` with its includes pasted.
fn expand(
    text: &str,
    seen: &mut HashSet<&'static str>,
    out: &mut String,
) -> Result<(), ShaderError> {
    for line in text.lines() {
        match line.trim().strip_prefix("#include") {
            Some(arg) => include(arg.trim().trim_matches('"'), seen, out)?,
            None => {
                out.push_str(line);
                out.push('\n');
            }
        }
    }
    Ok(())
}

/// The entry-point shaders (everything outside `common/`).
pub fn entry_shaders() -> impl Iterator<Item = &'static str> {
    SOURCES
        .iter()
        .map(|(n, _)| *n)
        .filter(|n| !n.starts_with("common/"))
}
