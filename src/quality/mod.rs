//! Model no more than a scene needs: the benchmark's table (shipped as `src/quality/bench.json`:
//! the `bench.json` of a `skydome bench` run, copied here to ship it) and [`Quality::Auto`], which picks from it the cheapest method
//! and LUT configuration whose measured error stays within a budget for the current scene.

use serde::{Deserialize, Serialize};

use crate::atmosphere::{Atmosphere, EARTH_OZONE};
use crate::error::ParamError;
use crate::lut::LutSettings;
use crate::metrics::ImageError;

/// How the renderer chooses its method.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase", deny_unknown_fields)]
pub enum Quality {
    /// Exactly `render.lut`.
    Fixed,
    /// The cheapest configuration of the benchmark table whose relative RMSE against the f64
    /// reference stays at most `max_error` in the scenes nearest to this one.
    Auto {
        /// Error budget (relative RMSE of radiance), e.g. 0.05.
        max_error: f64,
    },
}

impl Quality {
    /// The default budget, relative RMSE against the full multiple-scattering reference: 5 %,
    /// under what a viewer tells apart in a sky's smooth gradients (the benchmark's ΔE00 of the
    /// rows within it is 0.5–1.5), and met in every clear scene of the table by the physical
    /// tier's smallest LUTs, where the paper's tier errs by 40–100 %.
    pub const DEFAULT_BUDGET: f64 = 0.05;

    /// Checks the budget.
    pub fn validate(&self) -> Result<(), ParamError> {
        match self {
            Self::Auto { max_error } if !(1e-6..=10.0).contains(max_error) => {
                Err(ParamError::Range {
                    field: "render.quality.auto.max_error".into(),
                    value: format!("{max_error:?}"),
                    allowed: "1e-6 <= x <= 10 (relative RMSE)".into(),
                })
            }
            _ => Ok(()),
        }
    }
}

/// The method a scene needs: [`Quality::Auto`] within [`Quality::DEFAULT_BUDGET`]. A preset
/// that names `render.lut.method` without a `render.quality` is drawn with the method it names
/// ([`crate::preset::Preset::from_toml`]).
impl Default for Quality {
    fn default() -> Self {
        Self::Auto {
            max_error: Self::DEFAULT_BUDGET,
        }
    }
}

/// The haze of a scene.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Haze {
    /// The default clear day (turbidity ≈ 1.04 from βM).
    Clear,
    /// Turbidity 5, g = 0.76 (the `hazy` preset).
    Hazy,
}

impl Haze {
    /// The atmosphere.
    #[must_use]
    pub fn atmosphere(self) -> Atmosphere {
        let clear = Atmosphere {
            ozone_absorption: EARTH_OZONE,
            ..Atmosphere::default()
        };
        match self {
            Self::Clear => clear,
            Self::Hazy => Atmosphere {
                turbidity: Some(5.0),
                mie_g: 0.76,
                ..clear
            },
        }
    }
}

/// One scene of the set.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BenchScene {
    /// Sun elevation above the horizon, degrees (negative: twilight).
    pub sun_elevation: f64,
    /// The air.
    pub haze: Haze,
}

impl BenchScene {
    /// A short name, e.g. `clear+20`.
    #[must_use]
    pub fn name(&self) -> String {
        let haze = match self.haze {
            Haze::Clear => "clear",
            Haze::Hazy => "hazy",
        };
        format!("{haze}{:+}", self.sun_elevation)
    }
}

/// One scene's error for one configuration.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SceneError {
    /// The scene.
    pub scene: BenchScene,
    /// Its error.
    pub error: ImageError,
}

/// One configuration of the benchmark.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BenchRow {
    /// A short label, e.g. `physical 128x64x16 s32`.
    pub label: String,
    /// Method and LUT settings.
    pub lut: LutSettings,
    /// GPU bake time, ms (median).
    pub bake_ms: f64,
    /// Frame time of the sky alone (no clouds, moon or stars: the sky model's and the sun's
    /// cost) at the table's frame size, ms (median).
    pub frame_ms: f64,
    /// Frame time of the clear preset with its clouds, the whole composer, ms (median; 0 in
    /// tables older than the measurement).
    #[serde(default)]
    pub composed_ms: f64,
    /// GPU memory of the LUTs and tables, bytes.
    pub memory_bytes: u64,
    /// Mean relative RMSE, worst max relative error and mean ΔE00 over the scenes.
    pub error: ImageError,
    /// Per scene.
    pub scenes: Vec<SceneError>,
}

/// A peer comparison measured in the same run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Peer {
    /// What was compared.
    pub what: String,
    /// Ours, ms.
    pub ours_ms: f64,
    /// Theirs, ms.
    pub theirs_ms: f64,
    /// Who "theirs" is.
    pub theirs: String,
}

/// The benchmark's output.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BenchTable {
    /// The adapter it ran on.
    pub adapter: String,
    /// Frame-time image size.
    pub frame_size: (u32, u32),
    /// Per-camera size of the error images.
    pub error_size: (u32, u32),
    /// Whether it was the `--quick` run.
    pub quick: bool,
    /// The configurations.
    pub rows: Vec<BenchRow>,
    /// CPU against GPU bakes, our clouds against the `noise` crate.
    pub peers: Vec<Peer>,
    /// Where a frame's time goes: the clear preset with clouds at the frame size, with every
    /// term, without each, and with none (empty in older tables).
    #[serde(default)]
    pub ablation: Vec<Ablation>,
}

/// One row of the ablation table.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Ablation {
    /// Which terms were compiled in, e.g. `without the clouds`.
    pub terms: String,
    /// Frame time, ms (median).
    pub ms: f64,
}

/// What [`BenchTable::choose`] picked, and why.
#[derive(Clone, Debug, PartialEq)]
pub struct Choice {
    /// The configuration.
    pub row: BenchRow,
    /// Its error in the scenes nearest to the current one (the worst of them).
    pub error: f64,
    /// Whether it meets the budget (false: nothing did, this is the most accurate).
    pub meets_budget: bool,
    /// The scenes the choice was judged on.
    pub judged_on: Vec<String>,
}

impl Choice {
    /// One line for a user: what, why.
    #[must_use]
    pub fn explain(&self, max_error: f64) -> String {
        let verdict = if self.meets_budget {
            format!("the cheapest within {max_error:.3}")
        } else {
            format!("nothing met {max_error:.3}; the most accurate")
        };
        format!(
            "{}: {verdict} (error {:.4} in {}, {:.2} ms/frame)",
            self.row.label,
            self.error,
            self.judged_on.join(", "),
            self.row.frame_ms
        )
    }
}

/// How far past the error budget an automatic choice holds before it is changed (and how clearly
/// inside it a cheaper one must be to replace it).
pub const HOLD: f64 = 1.25;

impl BenchTable {
    /// The table shipped with the crate (`src/quality/bench.json`): a full run on Mesa lavapipe
    /// (a software rasteriser on 2 cores). Its costs rank methods as a CPU-bound adapter does; a
    /// host on other hardware loads its own run of `skydome bench` ([`Self::from_json`]).
    pub fn shipped() -> Result<Self, ParamError> {
        Self::from_json(include_str!("bench.json"), "src/quality/bench.json")
    }

    /// A table from the text of a `bench.json` that `skydome bench` wrote; `source` names it in
    /// the error.
    pub fn from_json(text: &str, source: &str) -> Result<Self, ParamError> {
        serde_json::from_str(text).map_err(|e| ParamError::Parse {
            source_name: source.into(),
            message: format!("not the benchmark's JSON ({e}); regenerate it with `skydome bench`"),
        })
    }

    /// The scenes nearest to a sun elevation (degrees) and a turbidity: the table's haze level
    /// nearest in turbidity, and the one or two sun elevations that bracket it.
    #[must_use]
    pub fn nearest_scenes(&self, sun_elevation: f64, turbidity: f64) -> Vec<BenchScene> {
        let Some(row) = self.rows.first() else {
            return Vec::new();
        };
        let haze_turbidity = |h: Haze| h.atmosphere().turbidity_effective();
        let mut hazes: Vec<Haze> = row.scenes.iter().map(|s| s.scene.haze).collect();
        hazes.dedup();
        let Some(haze) = hazes.into_iter().min_by(|a, b| {
            let d = |h: &Haze| (haze_turbidity(*h) - turbidity).abs();
            d(a).total_cmp(&d(b))
        }) else {
            return Vec::new();
        };
        let mut elevations: Vec<f64> = row
            .scenes
            .iter()
            .filter(|s| s.scene.haze == haze)
            .map(|s| s.scene.sun_elevation)
            .collect();
        elevations.sort_by(f64::total_cmp);
        let below = elevations.iter().rev().find(|&&e| e <= sun_elevation);
        let above = elevations.iter().find(|&&e| e >= sun_elevation);
        let mut picked: Vec<f64> = [below, above].into_iter().flatten().copied().collect();
        if picked.is_empty() {
            picked.extend(elevations.first());
        }
        picked.dedup();
        picked
            .into_iter()
            .map(|sun_elevation| BenchScene {
                sun_elevation,
                haze,
            })
            .collect()
    }

    /// The error of `row` in `scenes` (the worst of them; infinite if the row lacks one).
    #[must_use]
    pub fn error_in(row: &BenchRow, scenes: &[BenchScene]) -> f64 {
        scenes
            .iter()
            .map(|s| {
                row.scenes
                    .iter()
                    .find(|e| e.scene == *s)
                    .map_or(f64::INFINITY, |e| e.error.rel_rmse)
            })
            .fold(0.0, f64::max)
    }

    /// The median frame time of a row's family: rows that run the same fragment shader (a
    /// method; the ray-march per sample count), whose LUT sizes cannot change it — so the
    /// machine's ±10 % noise does not reorder them.
    #[must_use]
    pub fn family_frame_ms(&self, row: &BenchRow) -> f64 {
        // What decides the fragment shader: the method, the ray-march's steps, and whether the
        // air comes from the panorama (its size changes only the bake) or the vertices.
        let family = |r: &BenchRow| {
            let samples = if r.lut.method == crate::lut::Method::Raymarch {
                r.lut.samples
            } else {
                0
            };
            let air = (r.lut.per_vertex, r.lut.panorama > 0 && !r.lut.per_vertex);
            (r.lut.method, samples, air)
        };
        let mut times: Vec<f64> = self
            .rows
            .iter()
            .filter(|r| family(r) == family(row))
            .map(|r| r.frame_ms)
            .collect();
        times.sort_by(f64::total_cmp);
        times.get(times.len() / 2).copied().unwrap_or(row.frame_ms)
    }

    /// The rows ordered by cost: their family's frame time, then GPU memory, then bake time.
    #[must_use]
    pub fn by_cost(&self) -> Vec<&BenchRow> {
        let mut rows: Vec<&BenchRow> = self.rows.iter().collect();
        let key = |r: &BenchRow| (self.family_frame_ms(r), r.memory_bytes as f64, r.bake_ms);
        rows.sort_by(|a, b| {
            key(a)
                .partial_cmp(&key(b))
                .unwrap_or(std::cmp::Ordering::Equal)
        });
        rows
    }

    /// [`Self::choose`] with hysteresis: the row of `current` (the settings chosen before) holds
    /// while its error stays within `HOLD`× the budget and no row is both cheaper and clearly
    /// (`HOLD`× ) within it, so a scene near the boundary between two table scenes does not
    /// switch configurations (a new baker, pipelines and a bake) back and forth.
    #[must_use]
    pub fn choose_holding(
        &self,
        max_error: f64,
        sun_elevation: f64,
        turbidity: f64,
        current: Option<&LutSettings>,
    ) -> Option<Choice> {
        let best = self.choose(max_error, sun_elevation, turbidity)?;
        let Some(row) = current.and_then(|c| self.rows.iter().find(|r| r.lut == *c)) else {
            return Some(best);
        };
        let scenes = self.nearest_scenes(sun_elevation, turbidity);
        let error = Self::error_in(row, &scenes);
        let cost = |r: &BenchRow| self.family_frame_ms(r);
        let clearly_cheaper =
            best.meets_budget && best.error * HOLD <= max_error && cost(&best.row) < cost(row);
        if error <= max_error * HOLD && !clearly_cheaper {
            return Some(Choice {
                row: row.clone(),
                error,
                meets_budget: error <= max_error,
                judged_on: best.judged_on,
            });
        }
        Some(best)
    }

    /// The cheapest row whose error in the scenes nearest to (`sun_elevation`, `turbidity`) is
    /// at most `max_error`; the most accurate one if none is. `None` for an empty table.
    #[must_use]
    pub fn choose(&self, max_error: f64, sun_elevation: f64, turbidity: f64) -> Option<Choice> {
        let scenes = self.nearest_scenes(sun_elevation, turbidity);
        let judged_on = scenes.iter().map(BenchScene::name).collect();
        let rows = self.by_cost();
        let make = |row: &BenchRow, meets_budget| Choice {
            row: row.clone(),
            error: Self::error_in(row, &scenes),
            meets_budget,
            judged_on,
        };
        if let Some(row) = rows
            .iter()
            .find(|r| Self::error_in(r, &scenes) <= max_error)
        {
            return Some(make(row, true));
        }
        rows.into_iter()
            .min_by(|a, b| Self::error_in(a, &scenes).total_cmp(&Self::error_in(b, &scenes)))
            .map(|row| make(row, false))
    }
}
