//! The quality a scene is drawn at: a [`Quality::Auto`] budget resolved to the benchmark
//! table's choice, for the renderer and, through [`as_drawn`], for the CPU references that
//! mirror it.

use std::sync::OnceLock;

use crate::lut::LutSettings;
use crate::quality::{BenchTable, Choice, Quality};
use crate::scene::SkyParams;
use crate::Error;

/// `render.quality = auto` without a usable benchmark table to choose from.
fn unusable_table(reason: String) -> Error {
    Error::Param(crate::error::ParamError::Invalid {
        field: "render.quality".into(),
        value: "auto".into(),
        reason,
    })
}

/// The benchmark table shipped with the crate, parsed once.
pub(crate) fn shipped_table() -> Result<&'static BenchTable, Error> {
    static TABLE: OnceLock<Result<BenchTable, String>> = OnceLock::new();
    TABLE
        .get_or_init(|| BenchTable::shipped().map_err(|e| e.to_string()))
        .as_ref()
        .map_err(|e| unusable_table(e.clone()))
}

/// `params` as a renderer with the shipped benchmark table draws them: a [`Quality::Auto`]
/// budget resolved to its configuration, a fixed quality as it is. The CPU references
/// ([`super::cpu`], [`super::lighting::lighting_reference`], [`super::aerial::AerialReference`])
/// mirror this.
#[must_use]
pub fn as_drawn(params: &SkyParams) -> SkyParams {
    // The shipped table is compiled in and read by every renderer's constructor, which reports
    // an unusable one; here it can only be the same table.
    shipped_table()
        .and_then(|table| resolve_quality(params, table, None))
        .map_or_else(|_| params.clone(), |(resolved, _)| resolved)
}

/// [`as_drawn`] and the f64 model of the method it draws ([`crate::lut::for_method`]): what a
/// CPU reference of a drawn frame evaluates.
#[must_use]
pub fn drawn_model(params: &SkyParams) -> (SkyParams, Box<dyn crate::model::SkyModel>) {
    let drawn = as_drawn(params);
    let model = crate::lut::for_method(&drawn.atmosphere, &drawn.render.lut);
    (drawn, model)
}

/// `params` with [`Quality::Auto`] resolved to `table`'s choice for this scene, holding the
/// `current` settings while they stay good enough ([`BenchTable::choose_holding`]).
pub(crate) fn resolve_quality(
    params: &SkyParams,
    table: &BenchTable,
    current: Option<&LutSettings>,
) -> Result<(SkyParams, Option<Choice>), Error> {
    let Quality::Auto { max_error } = params.render.quality else {
        return Ok((params.clone(), None));
    };
    let sun_elevation = 90.0 - params.sun.zenith;
    let turbidity = params.atmosphere.turbidity_effective();
    let choice = table
        .choose_holding(max_error, sun_elevation, turbidity, current)
        .ok_or_else(|| unusable_table("the benchmark table has no rows".into()))?;
    let mut resolved = params.clone();
    resolved.render.lut = chosen_lut(params, &choice);
    Ok((resolved, Some(choice)))
}

/// `choice`'s configuration in `params`' storage format.
fn chosen_lut(params: &SkyParams, choice: &Choice) -> LutSettings {
    LutSettings {
        format: params.render.lut.format,
        ..choice.row.lut
    }
}

/// `params` fixed at `choice`, the one a renderer made ([`crate::SkyRenderer::quality_choice`]):
/// what it draws, for a CPU reference. A renderer holds its last choice while that stays good
/// enough, where [`as_drawn`] resolves afresh and may choose another.
#[must_use]
pub fn fixed_at(params: &SkyParams, choice: &Choice) -> SkyParams {
    let mut fixed = params.clone();
    fixed.render.lut = chosen_lut(params, choice);
    fixed.render.quality = Quality::Fixed;
    fixed
}
