//! `shaders/frame/sky_slice.wgsl`: the LUTs resolved once per frame for the frame's sun and
//! moon, which the dome reads per pixel (`slice_sky` in `shaders/common/shading.wgsl`). The rows:
//! the slice's contract in `shaders/common/sky.wgsl`.
//!
//! CPU mirror: [`SkySlice`], the pass and the per-pixel interpolation both, computed from a copy
//! of the LUTs (the GPU's, read back, or [`crate::lut::reference::bake_reference`]'s).

use std::mem::size_of;

use bytemuck::{Pod, Zeroable};

use crate::atmosphere::Atmosphere;
use crate::lut::mapping::LutAxes;
use crate::lut::{LutData, LutImage, LutKind, LutSettings};
use crate::model::hoffman::Hoffman;
use crate::model::Rgb;
use crate::Error;

use crate::gpu::bindings::{after_luts, storage_texture, uniform_buffer, Bindings, Kind};
use crate::gpu::GpuContext;

use super::super::luts::LutBaker;

/// Keep in sync with `SliceLights` in `shaders/frame/sky_slice.wgsl` and `SliceLights` in
/// `shaders/probe/sky_slice.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct SliceLights {
    /// Sun direction.
    pub sun: [f32; 4],
    /// Moon direction; w its irradiance over the sun's (read by the probe, not the slice).
    pub moon: [f32; 4],
}
const _: () = assert!(size_of::<SliceLights>() == 32);

/// Texels of the slice: across, the view axis; down, three parts (Rayleigh, Mie, multiple) per
/// azimuth slice per light (sun, moon), then the transmittances and ln fEx.
#[must_use]
pub fn slice_size(settings: &LutSettings) -> (u32, u32) {
    (settings.view_size, 6 * settings.azimuths() + 2)
}

const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Float;

const ENTRIES: [(&str, Kind); 8] = after_luts([
    ("lights", Kind::Uniform),
    ("out_slice", Kind::StorageTexture),
]);

/// The bindings of `shaders/frame/sky_slice.wgsl`.
pub(crate) const BINDINGS: Bindings = Bindings {
    shader: "frame/sky_slice.wgsl",
    group: 0,
    entries: &ENTRIES,
};

/// The pass that resolves a [`LutBaker`]'s LUTs for a sun and a moon into the slice texture.
pub struct SkySlicePass {
    layout: wgpu::BindGroupLayout,
    pipeline: wgpu::ComputePipeline,
    texture: wgpu::Texture,
    group: wgpu::BindGroup,
    lights: wgpu::Buffer,
}

impl SkySlicePass {
    /// The pipeline and a slice texture for `luts`' settings.
    pub fn new(ctx: &GpuContext, luts: &LutBaker) -> Result<Self, Error> {
        let layout = BINDINGS.layout(&ctx.device, FORMAT);
        let pipeline = ctx.compute_pipeline(BINDINGS.shader, &[], &layout)?;
        let lights = uniform_buffer(
            &ctx.device,
            "slice lights",
            std::mem::size_of::<SliceLights>(),
        );
        let size = slice_size(luts.settings());
        let texture = storage_texture(&ctx.device, "sky slice", size, FORMAT);
        let group = Self::group(ctx, &layout, luts, &lights, &texture);
        Ok(Self {
            layout,
            pipeline,
            texture,
            group,
            lights,
        })
    }

    fn group(
        ctx: &GpuContext,
        layout: &wgpu::BindGroupLayout,
        luts: &LutBaker,
        lights: &wgpu::Buffer,
        texture: &wgpu::Texture,
    ) -> wgpu::BindGroup {
        let views = luts.views();
        let out = texture.create_view(&Default::default());
        let mut resources = vec![("params", luts.uniforms().as_entire_binding())];
        resources.extend(
            views
                .iter()
                .map(|(name, v)| (*name, wgpu::BindingResource::TextureView(v))),
        );
        resources.push(("lights", lights.as_entire_binding()));
        resources.push(("out_slice", wgpu::BindingResource::TextureView(&out)));
        BINDINGS.group(&ctx.device, layout, &resources)
    }

    /// Re-targets the slice at new LUT textures (resized with their settings).
    pub fn rebind(&mut self, ctx: &GpuContext, luts: &LutBaker) {
        let size = slice_size(luts.settings());
        if (self.texture.width(), self.texture.height()) != size {
            self.texture = storage_texture(&ctx.device, "sky slice", size, FORMAT);
        }
        self.group = Self::group(ctx, &self.layout, luts, &self.lights, &self.texture);
    }

    /// Records the pass that resolves the LUTs for `sun` and `moon` (unit vectors, east, up,
    /// north); `view_size` texels of the view axis.
    pub fn record(
        &self,
        ctx: &GpuContext,
        encoder: &mut wgpu::CommandEncoder,
        sun: [f64; 3],
        moon: [f64; 3],
        view_size: u32,
    ) {
        let v4 = |v: [f64; 3]| [v[0] as f32, v[1] as f32, v[2] as f32, 0.0];
        let u = SliceLights {
            sun: v4(sun),
            moon: v4(moon),
        };
        ctx.queue
            .write_buffer(&self.lights, 0, bytemuck::bytes_of(&u));
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("sky slice"),
            timestamp_writes: None,
        });
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &self.group, &[]);
        pass.dispatch_workgroups(view_size.div_ceil(64), 1, 1);
    }

    /// The slice texture (rgba32float, [`slice_size`]).
    #[must_use]
    pub fn texture(&self) -> &wgpu::Texture {
        &self.texture
    }
}

/// Lower texel and weight of a coordinate between texel centres `lo` and `hi` (`axis_lerp`).
fn axis_lerp(coord: f64, lo: i32, hi: i32) -> (i32, f64) {
    let i0 = (coord.floor() as i32).clamp(lo, hi - 1);
    (i0, (coord - f64::from(i0)).clamp(0.0, 1.0))
}

fn ln_texel(t: &LutImage, x: i32, y: i32) -> Rgb {
    t.texel(x as u32, y as u32)
        .map(|v| f64::from(v).max(1e-37).ln())
}

fn lerp(a: Rgb, b: Rgb, t: f64) -> Rgb {
    std::array::from_fn(|c| a[c] + (b[c] - a[c]) * t)
}

fn exp(v: Rgb) -> Rgb {
    v.map(f64::exp)
}

/// The sky of one direction from the slice (`SliceSky` in `shaders/common/shading.wgsl`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SliceSky {
    /// fEx along the view ray.
    pub extinction: Rgb,
    /// The sun's and the moon's light scattered into the view ray.
    pub inscatter: Rgb,
    /// The sun's transmittance to the viewer times its visibility.
    pub sun_transmittance: Rgb,
    /// The moon's likewise, times its irradiance over the sun's.
    pub moon_transmittance: Rgb,
}

/// The f64 mirror of the slice: [`Self::bake`] is `frame/sky_slice.wgsl`, [`Self::slice_sky`]
/// `slice_sky`.
#[derive(Clone, Debug)]
pub struct SkySlice {
    axes: LutAxes,
    model: Hoffman,
    physical: bool,
    width: u32,
    /// Row-major RGBA texels, [`slice_size`].
    texels: Vec<[f64; 4]>,
}

impl SkySlice {
    /// Resolves `luts` (baked for `atm` with `settings`) for `sun` and `moon`.
    #[must_use]
    pub fn bake(
        atm: &Atmosphere,
        settings: &LutSettings,
        luts: &LutData,
        sun: [f64; 3],
        moon: [f64; 3],
    ) -> Self {
        let axes = LutAxes::new(atm, settings);
        let model = Hoffman::new(atm);
        let physical = settings.method.is_physical();
        let (width, height) = slice_size(settings);
        let azimuths = settings.azimuths() as i32;
        let rows = settings.sun_rows() as i32;
        let mut texels = vec![[0.0; 4]; (width * height) as usize];
        let mut store = |x: i32, row: i32, v: Rgb, a: f64| {
            texels[(row as u32 * width + x as u32) as usize] = [v[0], v[1], v[2], a];
        };
        // sample_column: the sun axis in log space, from row `first`, its last rows' fall
        // carried on past the end.
        let column = |t: &LutImage, x: i32, cs: f64, first: i32| {
            let (j, w) = axis_lerp(cs, 0, rows - 1);
            let (lo, hi) = (ln_texel(t, x, first + j), ln_texel(t, x, first + j + 1));
            let beyond = (cs - f64::from(rows - 1)).max(0.0);
            let line = lerp(lo, hi, w);
            exp(std::array::from_fn(|c| {
                line[c] + (hi[c] - lo[c]).min(0.0) * beyond
            }))
        };
        let transmittance = |dir: [f64; 3]| {
            let cs = axes.sun_coord_from_mu(dir[1]);
            let t = luts.get(LutKind::ExtinctionSun);
            let (i, w) = axis_lerp(cs, 0, rows - 1);
            let v = exp(lerp(ln_texel(t, i, 0), ln_texel(t, i + 1, 0), w));
            (v, model.sun_visibility(dir[1]))
        };
        for x in 0..width as i32 {
            for (light, dir) in [sun, moon].into_iter().enumerate() {
                let cs = axes.sun_coord_from_mu(dir[1]);
                let vis = if physical {
                    1.0
                } else {
                    model.sun_visibility(dir[1])
                };
                for a in 0..azimuths {
                    let first = a * rows;
                    let row = 3 * (light as i32 * azimuths + a);
                    let part = |k: LutKind| column(luts.get(k), x, cs, first).map(|v| v * vis);
                    store(x, row, part(LutKind::InscatterRayleigh), 0.0);
                    store(x, row + 1, part(LutKind::InscatterMie), 0.0);
                    let multiple = if physical {
                        column(luts.get(LutKind::InscatterMultiple), x, cs, first)
                    } else {
                        [0.0; 3]
                    };
                    store(x, row + 2, multiple, 0.0);
                }
            }
            let ln_view = ln_texel(luts.get(LutKind::ExtinctionView), x, 0);
            store(x, 6 * azimuths + 1, ln_view, 0.0);
        }
        for (x, dir) in [sun, moon].into_iter().enumerate() {
            let (t, vis) = transmittance(dir);
            store(x as i32, 6 * azimuths, t, vis);
        }
        Self {
            axes,
            model,
            physical,
            width,
            texels,
        }
    }

    /// The texel at `(x, row)`.
    #[must_use]
    pub fn texel(&self, x: u32, row: u32) -> [f64; 4] {
        self.texels[(row * self.width + x) as usize]
    }

    /// All texels, row-major ([`slice_size`]).
    #[must_use]
    pub fn texels(&self) -> &[[f64; 4]] {
        &self.texels
    }

    fn rgb(&self, x: i32, row: i32) -> Rgb {
        let t = self.texel(x as u32, row as u32);
        [t[0], t[1], t[2]]
    }

    /// The three parts of `light`, azimuth slice `a`, view texel `x` (`slice_parts`).
    fn parts(&self, light: i32, a: i32, x: i32) -> [Rgb; 3] {
        let row = 3 * (light * self.axes.azimuth_size as i32 + a);
        [0, 1, 2].map(|k| self.rgb(x, row + k))
    }

    /// `slice_light`: the light of `light` (0 sun, 1 moon) from direction `dir` scattered into
    /// `view`, between view texels `i`, `i + 1` at weight `t`.
    fn light(&self, light: i32, i: i32, t: f64, view: [f64; 3], dir: [f64; 3]) -> Rgb {
        let mix = |a: [Rgb; 3], b: [Rgb; 3], w: f64| [0, 1, 2].map(|k| lerp(a[k], b[k], w));
        let (a, wa) = if self.physical {
            let coord = self.axes.azimuth_coord(view, dir);
            axis_lerp(coord, 0, self.axes.azimuth_size as i32 - 1)
        } else {
            (0, 0.0)
        };
        let mut parts = mix(self.parts(light, a, i), self.parts(light, a, i + 1), t);
        if self.physical {
            let next = mix(
                self.parts(light, a + 1, i),
                self.parts(light, a + 1, i + 1),
                t,
            );
            parts = mix(parts, next, wa);
        }
        let chord: f64 = (0..3).map(|c| (view[c] - dir[c]).powi(2)).sum();
        let (pr, pm) = self.model.phases(0.5 * chord);
        std::array::from_fn(|c| parts[0][c] * pr + parts[1][c] * pm + parts[2][c])
    }

    /// The sky in `view` (unit, east, up, north) with the sun at `sun` (the
    /// direction it was baked for) and the moon at `moon` with its irradiance over the sun's
    /// (`None`: no moon).
    #[must_use]
    pub fn slice_sky(
        &self,
        view: [f64; 3],
        sun: [f64; 3],
        moon: Option<([f64; 3], f64)>,
    ) -> SliceSky {
        let cv = self.axes.view_coord_from_mu(view[1]);
        let n = (self.width / 2) as i32;
        let (lo, hi) = if cv < f64::from(n) {
            (0, n - 1)
        } else {
            (n, 2 * n - 1)
        };
        let (i, t) = axis_lerp(cv, lo, hi);
        let rows = 6 * self.axes.azimuth_size as i32;
        let ln_extinction = lerp(self.rgb(i, rows + 1), self.rgb(i + 1, rows + 1), t);
        let sun_light = self.texel(0, rows as u32);
        let mut inscatter = self.light(0, i, t, view, sun);
        let mut moon_transmittance = [0.0; 3];
        if let Some((dir, ratio)) = moon {
            let m = self.light(1, i, t, view, dir);
            let moon_light = self.texel(1, rows as u32);
            for c in 0..3 {
                inscatter[c] += ratio * m[c];
                moon_transmittance[c] = moon_light[c] * moon_light[3] * ratio;
            }
        }
        SliceSky {
            extinction: exp(ln_extinction),
            inscatter,
            sun_transmittance: std::array::from_fn(|c| sun_light[c] * sun_light[3]),
            moon_transmittance,
        }
    }
}
