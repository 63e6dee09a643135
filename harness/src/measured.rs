//! Measured skies (`tests/data/measured-skies/README.md`: the spectral radiance of a clear sky
//! in 81 directions, measured by a spectroradiometer), drawn by the renderer in those
//! directions through the path the dome's pixels take, and how far the two are apart: what
//! `skydome measured` prints and the tests hold. The aerosol that brings a model closest to a
//! capture is fitted here too ([`fit_aerosol`]).

use std::path::Path;

use anyhow::{bail, Context};
use glam::DVec3;
use skydome::astro::{sun_distance, UtcTime};
use skydome::atmosphere::Aerosol;
use skydome::colour::{ciede2000, lab, samples_to_xyz, spectrum_to_xyz, D65_WHITE};
use skydome::lut::Method;
use skydome::model::geometry::direction;
use skydome::model::Rgb;
use skydome::preset::Preset;
use skydome::quality::Quality;
use skydome::{GpuContext, ParamError, SkyParams, SkyRenderer};

use crate::headless::draw_directions;

/// One measured direction.
pub struct Sample {
    /// Where it looks (east, north, up).
    pub view: [f64; 3],
    /// Radiance at 680, 550, 440 nm (the model's channels), W·m⁻²·sr⁻¹·nm⁻¹.
    pub rgb: Rgb,
    /// CIE XYZ of the whole spectrum.
    pub xyz: DVec3,
}

/// One capture: the sun, and the directions.
pub struct Capture {
    /// The capture's name (`capture.id`, or the file's).
    pub id: String,
    /// The sun's zenith angle and azimuth, degrees.
    pub sun_zenith: f64,
    /// Degrees clockwise from north.
    pub sun_azimuth: f64,
    /// When the scan began (`capture.utc`), if the file says.
    pub utc: Option<UtcTime>,
    /// The directions scanned.
    pub samples: Vec<Sample>,
}

fn number(v: &serde_json::Value, key: &str, file: &Path) -> anyhow::Result<f64> {
    v.get(key)
        .and_then(serde_json::Value::as_f64)
        .with_context(|| format!("{}: `{key}` is missing or not a number", file.display()))
}

/// The array of numbers under `key` of `v`, refused whole if any entry is not a number.
fn numbers(v: &serde_json::Value, key: &str, file: &Path, at: &str) -> anyhow::Result<Vec<f64>> {
    v.get(key)
        .and_then(serde_json::Value::as_array)
        .and_then(|a| a.iter().map(serde_json::Value::as_f64).collect())
        .with_context(|| {
            format!(
                "{}: {at}`{key}` is missing or not an array of numbers",
                file.display()
            )
        })
}

/// Reads a capture; every error names the file and the key.
pub fn load(file: &Path) -> anyhow::Result<Capture> {
    let text =
        std::fs::read_to_string(file).with_context(|| format!("reading {}", file.display()))?;
    let v: serde_json::Value =
        serde_json::from_str(&text).with_context(|| format!("{}: not JSON", file.display()))?;
    let sun = v
        .get("sun")
        .with_context(|| format!("{}: no `sun`", file.display()))?;
    let nm = numbers(&v, "spectrum_nm", file, "")?;
    let directions = v
        .get("directions")
        .and_then(serde_json::Value::as_array)
        .with_context(|| format!("{}: no `directions` array", file.display()))?;
    let mut samples = Vec::new();
    for (i, d) in directions.iter().enumerate() {
        let at = |key: &str| number(d, key, file).with_context(|| format!("direction {i}"));
        let spectrum = numbers(d, "spectrum", file, &format!("direction {i}: "))?;
        if spectrum.len() != nm.len() || nm.len() < 2 {
            bail!(
                "{}: direction {i}: {} spectrum values for {} wavelengths",
                file.display(),
                spectrum.len(),
                nm.len()
            );
        }
        let (zenith, azimuth) = (at("view_zenith")?, at("view_azimuth")?);
        samples.push(Sample {
            view: direction(zenith.to_radians(), azimuth.to_radians()),
            rgb: [
                at("radiance_680")?,
                at("radiance_550")?,
                at("radiance_440")?,
            ],
            xyz: spectrum_to_xyz(|l| skydome::colour::spectrum::interpolate(&nm, &spectrum, l)),
        });
    }
    if samples.is_empty() {
        bail!("{}: no directions", file.display());
    }
    let id = v
        .pointer("/capture/id")
        .and_then(serde_json::Value::as_str)
        .map_or_else(|| file.display().to_string(), str::to_owned);
    let utc = v
        .pointer("/capture/utc")
        .map(|t| {
            t.as_str()
                .context("not a string")
                .and_then(|t| Ok(UtcTime::parse_iso8601(t)?))
                .with_context(|| format!("{}: `capture.utc`", file.display()))
        })
        .transpose()?;
    Ok(Capture {
        id,
        sun_zenith: number(sun, "zenith", file)?,
        sun_azimuth: number(sun, "azimuth", file)?,
        utc,
        samples,
    })
}

/// The scene of `preset` under `capture`'s sky, drawn by `method` as named (no automatic
/// choice): the capture's sun, its light at the Earth's distance from it that day
/// ([`sun_distance`]: May's is 2.6 % under the mean distance's), no clouds, moon or stars.
pub fn capture_params(
    preset: &Preset,
    capture: &Capture,
    method: Method,
) -> Result<SkyParams, ParamError> {
    let mut p = preset.clone();
    p.render.quality = Quality::Fixed;
    p.render.lut.method = method;
    p.sun.date = None;
    p.sun.zenith = capture.sun_zenith;
    p.sun.azimuth = capture.sun_azimuth;
    if let Some(utc) = &capture.utc {
        let near = sun_distance(utc).powi(-2);
        p.atmosphere.sun_irradiance = p.atmosphere.sun_irradiance.map(|e| e * near);
    }
    p.moon.visible = false;
    p.clouds.cover = 0.0;
    p.render.star_brightness = 0.0;
    SkyParams::from_preset(&p)
}

/// The sky `params` draws in each of the capture's directions, by `sky` (a renderer of a float
/// target): one 1×1 HDR render per direction, looking exactly there (the pixel's centre ray),
/// in one submit; the model's samples back.
pub fn drawn(
    ctx: &GpuContext,
    sky: &mut SkyRenderer,
    params: &SkyParams,
    capture: &Capture,
) -> anyhow::Result<Vec<Rgb>> {
    let views: Vec<_> = capture.samples.iter().map(|s| (s.view, 0.0)).collect();
    let (pixels, light) = draw_directions(ctx, sky, params, &views)?;
    let physical = light.physical();
    Ok(pixels
        .iter()
        .map(|px| (physical * DVec3::from_array(px.map(f64::from))).to_array())
        .collect())
}

/// How far one method's sky is from a capture.
#[derive(Debug, serde::Serialize)]
pub struct Figures {
    /// The mean |relative error| over directions and channels.
    pub mean_abs_rel: f64,
    /// The largest.
    pub max_abs_rel: f64,
    /// The mean relative error per channel (680, 550, 440 nm), signed.
    pub mean_signed: Rgb,
    /// The root-mean-square error per channel, W·m⁻²·sr⁻¹·nm⁻¹.
    pub rmse: Rgb,
    /// The factor that best scales the model onto the sky.
    pub level: f64,
    /// The mean |relative error| once the model is scaled by `level`.
    pub shape: f64,
    /// The mean ΔE2000 of the colour at the sky's luminance (D65 white).
    pub delta_e_mean: f64,
    /// The largest.
    pub delta_e_max: f64,
}

/// Colour at a fixed luminance (Y = 0.4 of the white's 1: L* 69.5), in CIELAB.
pub fn chromatic_lab(xyz: DVec3) -> [f64; 3] {
    lab(xyz * (0.4 / xyz.y.max(1e-30)), D65_WHITE)
}

/// The mean and max ΔE2000 over a capture's directions of `xyz` (a direction's index to its
/// colour) against the sky's, both at the same luminance.
pub fn colour_figures(capture: &Capture, xyz: impl Fn(usize) -> DVec3) -> (f64, f64) {
    let de: Vec<f64> = capture
        .samples
        .iter()
        .enumerate()
        .map(|(i, s)| ciede2000(chromatic_lab(xyz(i)), chromatic_lab(s.xyz)))
        .collect();
    let mean = de.iter().sum::<f64>() / de.len() as f64;
    (mean, de.iter().copied().fold(0.0, f64::max))
}

/// How far `model` (the radiance in each of the capture's directions) is from the capture.
pub fn figures(capture: &Capture, model: &[Rgb]) -> Figures {
    let n = capture.samples.len() as f64;
    let mut rel = Vec::new();
    let (mut signed, mut square) = ([0.0; 3], [0.0; 3]);
    for (s, m) in capture.samples.iter().zip(model) {
        for c in 0..3 {
            let e = (m[c] - s.rgb[c]) / s.rgb[c];
            rel.push(e);
            signed[c] += e / n;
            square[c] += (m[c] - s.rgb[c]).powi(2) / n;
        }
    }
    // Least squares of k·m/s against 1: k = Σ r / Σ r².
    let ratios: Vec<f64> = rel.iter().map(|e| 1.0 + e).collect();
    let level = ratios.iter().sum::<f64>() / ratios.iter().map(|r| r * r).sum::<f64>();
    let shape = ratios.iter().map(|r| (level * r - 1.0).abs()).sum::<f64>() / ratios.len() as f64;
    let to_xyz = samples_to_xyz();
    let (delta_e_mean, delta_e_max) =
        colour_figures(capture, |i| to_xyz * DVec3::from_array(model[i]));
    Figures {
        mean_abs_rel: rel.iter().map(|e| e.abs()).sum::<f64>() / rel.len() as f64,
        max_abs_rel: rel.iter().copied().fold(0.0, |m, e| e.abs().max(m)),
        mean_signed: signed,
        rmse: square.map(f64::sqrt),
        level,
        shape,
        delta_e_mean,
        delta_e_max,
    }
}

/// The aerosol that brings a scene's sky closest to a capture, and how close.
#[derive(Debug, serde::Serialize)]
pub struct AerosolFit {
    /// The fitted aerosol.
    pub aerosol: Aerosol,
    /// The mean squared relative error it leaves, over directions and channels.
    pub mean_square_rel: f64,
    /// Scenes drawn to find it.
    pub evaluations: usize,
}

/// The ranges a fit searches: optical depth at 550 nm, Ångström exponent, single-scattering
/// albedo (the common ones of AERONET's clear-sky retrievals, inside [`Aerosol::validate`]'s).
const FIT_RANGE: [(f64, f64); 3] = [(0.005, 1.5), (-0.5, 3.0), (0.6, 1.0)];

/// Fits the aerosol (its optical depth, Ångström exponent and single-scattering albedo: three
/// free parameters) of `params`' atmosphere to `capture`, through the drawn path of `sky` (a
/// renderer of a float target, its pipelines compiled once; each scene re-bakes the LUTs). The
/// measure is the mean squared relative error over directions and channels, so the level and
/// the colour both count; the search is Nelder–Mead from the atmosphere's own aerosol, inside
/// [`FIT_RANGE`], to a spread of 1e-5 of the simplex's values or 120 scenes.
pub fn fit_aerosol(
    ctx: &GpuContext,
    sky: &mut SkyRenderer,
    params: &SkyParams,
    capture: &Capture,
) -> anyhow::Result<AerosolFit> {
    let to_aerosol = |x: [f64; 3]| {
        let [t, a, w] = std::array::from_fn(|i| x[i].clamp(FIT_RANGE[i].0, FIT_RANGE[i].1));
        Aerosol {
            optical_depth: t,
            angstrom: a,
            single_scattering_albedo: w,
        }
    };
    let mut evaluations = 0;
    let mut error = |x: [f64; 3]| -> anyhow::Result<f64> {
        evaluations += 1;
        let mut p = params.clone();
        p.atmosphere.aerosol = Some(to_aerosol(x));
        p.atmosphere.turbidity = None;
        let model = drawn(ctx, sky, &p, capture)?;
        let sum: f64 = capture
            .samples
            .iter()
            .zip(&model)
            .flat_map(|(s, m)| m.iter().zip(s.rgb).map(|(m, s)| (m / s - 1.0).powi(2)))
            .sum();
        // Outside the range the clamped scene is drawn, and the distance is a penalty, so the
        // simplex walks back in.
        let outside: f64 = (0..3)
            .map(|i| (x[i] - x[i].clamp(FIT_RANGE[i].0, FIT_RANGE[i].1)).powi(2))
            .sum();
        Ok(sum / (3 * capture.samples.len()) as f64 + outside)
    };
    let start = params.atmosphere.aerosol_effective();
    let start = [
        start.optical_depth,
        start.angstrom,
        start.single_scattering_albedo,
    ]
    .map(|v| if v.is_finite() { v } else { 0.0 });
    let start: [f64; 3] = std::array::from_fn(|i| start[i].clamp(FIT_RANGE[i].0, FIT_RANGE[i].1));
    let steps = [0.1, 0.5, 0.05];
    let (best, value) = nelder_mead(&mut error, start, steps, 1e-5, 120)?;
    Ok(AerosolFit {
        aerosol: to_aerosol(best),
        mean_square_rel: value,
        evaluations,
    })
}

/// Nelder–Mead's simplex search for the minimum of `f` from `start` (the first simplex steps
/// `steps` along each axis), with the standard coefficients (reflection 1, expansion 2,
/// contraction ½, shrink ½), until the simplex's values spread less than `tolerance` or `f`
/// has been evaluated `budget` times.
fn nelder_mead<const N: usize>(
    f: &mut impl FnMut([f64; N]) -> anyhow::Result<f64>,
    start: [f64; N],
    steps: [f64; N],
    tolerance: f64,
    budget: usize,
) -> anyhow::Result<([f64; N], f64)> {
    let mut simplex = vec![(start, f(start)?)];
    for i in 0..N {
        let mut x = start;
        x[i] += steps[i];
        simplex.push((x, f(x)?));
    }
    let mut used = N + 1;
    let towards =
        |a: [f64; N], b: [f64; N], t: f64| std::array::from_fn(|i| a[i] + t * (b[i] - a[i]));
    loop {
        simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
        if simplex[N].1 - simplex[0].1 < tolerance || used >= budget {
            return Ok(simplex[0]);
        }
        let centroid: [f64; N] =
            std::array::from_fn(|i| simplex[..N].iter().map(|(x, _)| x[i]).sum::<f64>() / N as f64);
        let worst = simplex[N];
        let reflected = towards(centroid, worst.0, -1.0);
        let r = f(reflected)?;
        used += 1;
        if r < simplex[0].1 {
            let expanded = towards(centroid, worst.0, -2.0);
            let e = f(expanded)?;
            used += 1;
            simplex[N] = if e < r { (expanded, e) } else { (reflected, r) };
        } else if r < simplex[N - 1].1 {
            simplex[N] = (reflected, r);
        } else {
            let contracted = towards(centroid, worst.0, 0.5);
            let c = f(contracted)?;
            used += 1;
            if c < worst.1 {
                simplex[N] = (contracted, c);
            } else {
                let best = simplex[0].0;
                for v in &mut simplex[1..] {
                    let x = towards(best, v.0, 0.5);
                    *v = (x, f(x)?);
                    used += 1;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use skydome::preset::Preset;

    fn captures() -> std::path::PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/data/measured-skies")
    }

    /// The capture's date sets the sunlight: 2013-05-27 16:00 UT is 1.013 au from the sun
    /// (aphelion is 5 weeks later), 2.6 % less light than at the mean distance.
    #[test]
    fn the_captures_date_sets_its_sunlight() {
        let capture = super::load(&captures().join("2013-05-27_1200.json")).unwrap();
        let r = skydome::astro::sun_distance(capture.utc.as_ref().unwrap());
        assert!((1.0125..1.0135).contains(&r), "{r} au");
        let preset = Preset::builtin("clear").unwrap();
        let p = super::capture_params(&preset, &capture, skydome::lut::Method::Physical).unwrap();
        for (got, mean) in p
            .atmosphere
            .sun_irradiance
            .iter()
            .zip(preset.atmosphere.sun_irradiance)
        {
            assert!(
                (got / mean - 1.0 / (r * r)).abs() < 1e-12,
                "{got} from {mean}"
            );
        }
    }

    /// A date that cannot be read is refused by file and key, not taken as no date.
    #[test]
    fn a_bad_capture_date_names_the_file_and_the_key() {
        let text = std::fs::read_to_string(captures().join("2013-05-27_1200.json")).unwrap();
        let bad = text.replace("\"utc\":\"2013-05-27T16:00:00Z\"", "\"utc\":\"noon\"");
        assert!(
            bad != text,
            "the capture's `utc` is where the test looks for it"
        );
        let file =
            std::env::temp_dir().join(format!("skydome-bad-utc-{}.json", std::process::id()));
        std::fs::write(&file, bad).unwrap();
        let err = format!("{:#}", super::load(&file).err().expect("refused"));
        std::fs::remove_file(&file).unwrap();
        assert!(
            err.contains("skydome-bad-utc") && err.contains("capture.utc") && err.contains("noon"),
            "{err}"
        );
    }

    #[test]
    fn nelder_mead_finds_a_quadratics_minimum() {
        let mut f = |x: [f64; 3]| -> anyhow::Result<f64> {
            Ok((x[0] - 0.3).powi(2) + 2.0 * (x[1] + 1.0).powi(2) + 0.5 * (x[2] - 2.0).powi(2))
        };
        let (x, v) = super::nelder_mead(&mut f, [0.0; 3], [0.5; 3], 1e-12, 500).unwrap();
        for (got, want) in x.iter().zip([0.3, -1.0, 2.0]) {
            assert!((got - want).abs() < 1e-4, "{x:?}");
        }
        assert!(v < 1e-8, "{v}");
    }
}
