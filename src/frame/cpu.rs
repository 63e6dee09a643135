//! The same image as the GPU renderer, computed on the CPU from an f64 model (no LUTs) and the
//! CPU mirrors of the cloud bake and of the shading: slow, for comparison (`--cpu`, the tests,
//! the benchmark's reference images).

use crate::clouds::CloudImage;
use crate::model::{Rgb, SkyModel};
use crate::scene::SkyParams;

use super::display::{to_colour, Display};
use super::quality::drawn_model;
use super::shading::{reference_clouds, shade_rays, Ray};
use super::uniforms::{FrameParams, Output, ShaderFeatures};
/// The scene's light as the f64 model meters it: the reference of the renderer's meter.
pub use super::uniforms::SceneLight;
use super::{Camera, SkyView};

/// Renders `params` seen by `camera` at `time` into 8-bit sRGB RGBA, on all cores, with the f64
/// mirror of the scene's method ([`crate::lut::for_method`]). `clouds` is the baked cloud
/// texture (None: bake it here with the CPU mirror).
#[must_use]
pub fn render_cpu(
    params: &SkyParams,
    camera: &Camera,
    time: f64,
    clouds: Option<&CloudImage>,
) -> Vec<u8> {
    render_view_cpu(params, &camera.into(), time, clouds)
}

/// [`render_cpu`] for any [`SkyView`] (a host's camera), an image of its viewport's size.
#[must_use]
pub fn render_view_cpu(
    params: &SkyParams,
    view: &SkyView,
    time: f64,
    clouds: Option<&CloudImage>,
) -> Vec<u8> {
    let (params, model) = drawn_model(params);
    let params = &params;
    let light = SceneLight::new(params, model.as_ref());
    let frame = (time * 60.0).rem_euclid(f64::from(u32::MAX)) as u32;
    let f = FrameParams::new(params, &light, view, Output::Srgb, frame);
    let radiance = render_view_radiance(params, view, time, clouds, model.as_ref());
    let display = Display::for_scene(params);
    let w = view.viewport[0] as usize;
    radiance
        .iter()
        .enumerate()
        .flat_map(|(i, l)| {
            let rgb = display.pixel(
                *l,
                f64::from(f.exposure),
                f.dither_seed,
                (i % w) as u32,
                (i / w) as u32,
            );
            [rgb[0], rgb[1], rgb[2], 255]
        })
        .collect()
}

/// What a host's HDR target holds for one view, computed on the CPU ([`render_views_hdr`]).
#[derive(Clone, Debug, PartialEq)]
pub struct HdrImage {
    /// Width, pixels.
    pub width: u32,
    /// Height, pixels.
    pub height: u32,
    /// The scene's exposure, as the f64 model meters it.
    pub exposure: f64,
    /// Each pixel's colour times `exposure` (row-major, linear sRGB: the scene's colour matrix
    /// applied to the radiance at 680, 550, 440 nm): the exposed unit the renderer writes into
    /// a float target and hands out in `SkyLighting` and the aerial volume.
    pub exposed: Vec<Rgb>,
}

/// The reference for a host's own HDR views: what [`crate::SkyRenderer`] draws into a float
/// target (`Rgba16Float`, `Rgba32Float`) for `params` seen through each of `views` at `time`,
/// from the scene's f64 model ([`crate::lut::for_method`], built once for all of them) and the
/// CPU mirrors of the clouds and the shading, on all cores. `clouds`: the baked cloud texture,
/// or None to bake it here.
#[must_use]
pub fn render_views_hdr(
    params: &SkyParams,
    views: &[SkyView],
    time: f64,
    clouds: Option<&CloudImage>,
) -> Vec<HdrImage> {
    let (params, model) = drawn_model(params);
    let params = &params;
    let exposure = SceneLight::new(params, model.as_ref()).exposure;
    let colour = Display::for_scene(params).colour;
    // Baked once for every view.
    let baked;
    let clouds = match clouds {
        Some(c) => c,
        None => {
            baked = reference_clouds(params, ShaderFeatures::for_scene(params));
            &baked
        }
    };
    views
        .iter()
        .map(|view| HdrImage {
            width: view.viewport[0],
            height: view.viewport[1],
            exposure,
            exposed: render_view_radiance(params, view, time, Some(clouds), model.as_ref())
                .iter()
                .map(|l| to_colour(&colour, *l).map(|v| v * exposure))
                .collect(),
        })
        .collect()
}

/// The radiance of every pixel of `camera`'s view (row-major, W·m⁻²·sr⁻¹·nm⁻¹) with `model`'s
/// sky, on all cores.
#[must_use]
pub fn render_radiance(
    params: &SkyParams,
    camera: &Camera,
    time: f64,
    clouds: Option<&CloudImage>,
    model: &dyn SkyModel,
) -> Vec<Rgb> {
    render_view_radiance(params, &camera.into(), time, clouds, model)
}

/// [`render_radiance`] for any [`SkyView`] (a host's camera), an image of its viewport's size.
#[must_use]
pub fn render_view_radiance(
    params: &SkyParams,
    view: &SkyView,
    time: f64,
    clouds: Option<&CloudImage>,
    model: &dyn SkyModel,
) -> Vec<Rgb> {
    let [w, h] = view.viewport;
    let inv = view.clip_from_enu.as_dmat4().inverse();
    // The ray through a point of the image, in pixels from its top left corner, as the
    // rasteriser samples it.
    let at = |x: f64, y: f64| {
        let ndc = glam::DVec3::new(x / f64::from(w) * 2.0 - 1.0, 1.0 - y / f64::from(h) * 2.0, 0.5);
        inv.project_point3(ndc).normalize()
    };
    let rays: Vec<Ray> = (0..w * h)
        .map(|i| {
            let (x, y) = (f64::from(i % w) + 0.5, f64::from(i / w) + 0.5);
            // The footprint from central differences (the GPU's dpdx and dpdy).
            Ray {
                view: at(x, y).to_array(),
                dx: (at(x + 0.5, y) - at(x - 0.5, y)).to_array(),
                dy: (at(x, y + 0.5) - at(x, y - 0.5)).to_array(),
            }
        })
        .collect();
    let features = ShaderFeatures::for_scene(params);
    shade_rays(params, view, time, clouds, model, features, &rays)
}

