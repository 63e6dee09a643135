//! `shaders/frame/sprites.wgsl`: the sprites of the sun's and the moon's disks, the planets and the
//! stars, drawn over the dome in the host's pass through the dome's bind group: the star table on
//! the GPU, the sprites' index buffer and pipelines, and which of them a view draws.
//!
//! CPU mirror: [`crate::stars::field::star_light`], and for the disks the composition of
//! [`crate::frame::shading`].

use std::collections::HashMap;
use std::ops::Range;

use glam::{DMat3, DVec3};

use super::sky_dome::{host_pipeline, SkyTarget};
use crate::frame::uniforms::ShaderFeatures;
use crate::frame::SkyView;
use crate::gpu::bindings::data_texture;
use crate::gpu::GpuContext;
use crate::passes::variants::shader_module;
use crate::stars::field::{StarField, PSF_WIDTH, TABLE_WIDTH};
use crate::Error;

/// Indices of one sprite (two triangles over its four vertices).
const QUAD: u32 = 6;
/// The sprites before the table's stars (`DISKS`, `PLANETS` in the shader): the sun's and the
/// moon's disks, then the planets.
const DISKS: u32 = 2;
const PLANETS: u32 = 4;
const FIRST_STAR: u32 = DISKS + PLANETS;
/// How far refraction can raise a star (rad): 0.6°, more than its 35′ at the horizon.
const REFRACTION: f64 = 0.6 * std::f64::consts::PI / 180.0;
/// How far a sprite reaches from its star along each screen axis, pixels (`STAR_REACH` in the
/// shader): half its box and half a pixel, and 5 % for the projection's curvature over the quad.
pub const STAR_REACH: f64 = 1.05 * (0.5 * PSF_WIDTH + 0.5);

/// The sprites: the star table ([`StarField`]) as they read it (an `Rgba32Uint` texture of
/// the dome's bind group) and their index buffer, uploaded once, and a pipeline per set of the
/// scene's terms (the pixel they change is the dome's, with the body in).
pub(crate) struct Sprites {
    pub(crate) table: wgpu::Texture,
    indices: wgpu::Buffer,
    module: wgpu::ShaderModule,
    layout: wgpu::PipelineLayout,
    pipelines: HashMap<ShaderFeatures, wgpu::RenderPipeline>,
}

impl Sprites {
    /// The sprites over the dome's bind group layout `dome`.
    pub(crate) fn new(ctx: &GpuContext, dome: &wgpu::BindGroupLayout) -> Result<Self, Error> {
        use wgpu::util::DeviceExt;
        let field = StarField::shared();
        // The last row padded with dark stars, which the sprites skip.
        let size = (TABLE_WIDTH, field.table_rows());
        let format = wgpu::TextureFormat::Rgba32Uint;
        // Sprite k's vertices are 4k … 4k + 3 (`vs_main`), its triangles (0, 1, 2), (2, 1, 3).
        let sprites = FIRST_STAR + field.table.len() as u32;
        let indices: Vec<u32> = (0..sprites)
            .flat_map(|k| [0, 1, 2, 2, 1, 3].map(|c| 4 * k + c))
            .collect();
        let (module, layout) = shader_module(ctx, "frame/sprites.wgsl", &[], &[dome])?;
        Ok(Self {
            table: data_texture(ctx, "stars", size, format, &field.texels()),
            indices: ctx
                .device
                .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some("star sprites"),
                    contents: bytemuck::cast_slice(&indices),
                    usage: wgpu::BufferUsages::INDEX,
                }),
            module,
            layout,
            pipelines: HashMap::new(),
        })
    }

    /// Builds the pipeline for the scene's terms `features` into `target` if it is new. Every
    /// sprite over a pixel writes its whole value (the dome's, with the disks, or the star and
    /// its companions, in): the target keeps the largest (blend max), or where it cannot blend on
    /// this device, the last.
    pub(crate) fn prepare(
        &mut self,
        ctx: &GpuContext,
        target: &SkyTarget,
        features: ShaderFeatures,
    ) -> Result<(), Error> {
        if self.pipelines.contains_key(&features) {
            return Ok(());
        }
        let blendable = target
            .format
            .guaranteed_format_features(ctx.device.features())
            .flags
            .contains(wgpu::TextureFormatFeatureFlags::BLENDABLE);
        let max = wgpu::BlendComponent {
            src_factor: wgpu::BlendFactor::One,
            dst_factor: wgpu::BlendFactor::One,
            operation: wgpu::BlendOperation::Max,
        };
        let blend = blendable.then_some(wgpu::BlendState {
            color: max,
            alpha: max,
        });
        let shader = ("star sprites", (&self.module, &self.layout));
        let pipeline = host_pipeline(ctx, shader, target, features, (&[], blend))?;
        self.pipelines.insert(features, pipeline);
        Ok(())
    }

    /// The pipeline for the scene's terms `features`, once prepared.
    pub(crate) fn pipeline(&self, features: ShaderFeatures) -> Option<&wgpu::RenderPipeline> {
        self.pipelines.get(&features)
    }

    /// Records the sprites of `ranges` ([`visible`]) into `pass`, whose dome bind group is set,
    /// with `pipeline` (of [`Self::pipeline`]).
    pub(crate) fn draw(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        pipeline: &wgpu::RenderPipeline,
        ranges: &[Range<u32>],
    ) {
        pass.set_pipeline(pipeline);
        pass.set_index_buffer(self.indices.slice(..), wgpu::IndexFormat::Uint32);
        for range in ranges {
            pass.draw_indexed(range.clone(), 0, 0..1);
        }
    }
}

/// The index ranges of the sprites `view` draws under the scene's terms `features`: the disks'
/// where they are sprites ([`ShaderFeatures::disk_sprites`]; the shader hides a disk the scene
/// lacks), and where the stars show, the planets' and the stars' of every cell of the coarse
/// grid whose cone reaches into the view's frustum (widened by the sprites' reach and by
/// refraction) above the horizon `mu_horizon`, adjacent ranges merged. A software GPU runs its
/// vertex shader on one thread: the nine thousand stars cost more there than the pixels they
/// light, while a view sees an eighth of the sky.
pub(crate) fn visible(
    features: ShaderFeatures,
    view: &SkyView,
    icrs_from_enu: DMat3,
    mu_horizon: f64,
) -> Vec<Range<u32>> {
    let mut ranges: Vec<Range<u32>> = Vec::with_capacity(16);
    let mut add = |r: Range<u32>| match ranges.last_mut() {
        Some(last) if last.end == r.start => last.end = r.end,
        _ => ranges.push(r),
    };
    if features.disk_sprites() {
        add(0..DISKS * QUAD);
    }
    if features.stars {
        add(DISKS * QUAD..FIRST_STAR * QUAD);
        for stars in stars_in_view(view, icrs_from_enu, mu_horizon) {
            add((FIRST_STAR + stars.start) * QUAD..(FIRST_STAR + stars.end) * QUAD);
        }
    }
    ranges
}

/// The table's stars of the cells of the coarse grid whose cone reaches into `view`'s frustum,
/// widened by the sprites' reach and by refraction, above the horizon `mu_horizon`.
fn stars_in_view(
    view: &SkyView,
    icrs_from_enu: DMat3,
    mu_horizon: f64,
) -> impl Iterator<Item = Range<u32>> {
    let (clip_from_enu, viewport) = (view.clip_from_enu, view.viewport);
    let m = clip_from_enu.as_dmat4();
    // The rows of clip = M·(d, 0) act on directions: a clip plane is a plane through the eye.
    let row = |i: usize| DVec3::new(m.col(0)[i], m.col(1)[i], m.col(2)[i]);
    let (x, y, w) = (row(0), row(1), row(3));
    // The frustum's sides moved out by the sprites' reach: |x| ≤ (1 + kx)·w, |y| ≤ (1 + ky)·w.
    let [kx, ky] = viewport.map(|n| 2.0 * STAR_REACH / f64::from(n.max(1)));
    let sides = [
        (1.0 + kx) * w - x,
        (1.0 + kx) * w + x,
        (1.0 + ky) * w - y,
        (1.0 + ky) * w + y,
        w,
    ];
    let enu_from_icrs = icrs_from_enu.transpose();
    let seen = move |axis: DVec3, radius: f64| {
        let a = enu_from_icrs * axis;
        let r = radius + REFRACTION;
        // A cone about a reaches into {n·d ≥ 0} where n̂·a ≥ −sin r, and above the horizon
        // where its highest direction does.
        let highest = (a.y.clamp(-1.0, 1.0).asin() + r).min(std::f64::consts::FRAC_PI_2);
        sides
            .iter()
            .all(|n| n.length() == 0.0 || n.normalize().dot(a) >= -r.min(1.5).sin())
            && highest.sin() >= mu_horizon
    };
    StarField::shared()
        .sprite_cells
        .iter()
        .filter(move |cell| seen(cell.axis, cell.radius))
        .map(|cell| cell.stars.clone())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frame::Camera;
    use crate::stars::{apparent, catalogue};

    /// Every star that lands in a view (or within the sprites' reach of it) above the horizon is
    /// in a drawn range, for views all round the sky, and a 60° view draws a small share.
    #[test]
    fn a_view_draws_every_star_it_sees_and_few_others() {
        let field = StarField::shared();
        let time = crate::astro::UtcTime::parse_iso8601("2024-01-11T20:00:00Z").unwrap();
        let icrs_from_enu = crate::astro::enu_from_icrs(&time, 45.0, 10.0).transpose();
        let stars = catalogue();
        let mut shares = Vec::new();
        for (azimuth, elevation) in [(0.0, 10.0), (150.0, 35.0), (270.0, 60.0), (45.0, 89.0)] {
            let camera = Camera {
                azimuth,
                elevation,
                fov_y: 60.0,
                width: 640,
                height: 480,
            };
            let view_proj = camera.view_proj();
            let ranges: Vec<_> = stars_in_view(&(&camera).into(), icrs_from_enu, -0.01).collect();
            let drawn: u32 = ranges.iter().map(|r| r.len() as u32).sum();
            shares.push(f64::from(drawn) / stars.len() as f64);
            let m = view_proj.as_dmat4();
            for cell in &field.sprite_cells {
                let drawn = ranges.iter().any(|r| r.contains(&cell.stars.start));
                if drawn {
                    continue;
                }
                // An undrawn cell: none of its stars is in view.
                for t in &field.table[cell.stars.start as usize..cell.stars.end as usize] {
                    let [x, y] = [t[0], t[1]].map(|b| f64::from(f32::from_bits(b)));
                    let d = crate::stars::field::oct_decode(glam::DVec2::new(x, y));
                    let v = apparent(icrs_from_enu.transpose() * d);
                    let clip = m * v.extend(0.0);
                    let inside = clip.w > 0.0
                        && clip.x.abs() <= clip.w * 1.005
                        && clip.y.abs() <= clip.w * 1.005
                        && v.y >= -0.01;
                    assert!(!inside, "a star in view ({azimuth}°, {elevation}°) not drawn");
                }
            }
        }
        // A 60° × 80° view is 12 % of the sphere; its cells' cones add their own width (measured:
        // 10–16 %).
        for s in &shares {
            assert!(*s < 0.25, "{shares:?}");
        }
    }

    /// The disks come first and alone where the stars do not show; with the stars, the planets
    /// follow them in one range, and every range lies within the index buffer.
    #[test]
    fn the_disks_and_the_planets_lead_the_drawn_ranges() {
        let params = crate::scene::SkyParams::default();
        let day = ShaderFeatures::for_scene(&params);
        let camera = Camera {
            azimuth: 180.0,
            elevation: 20.0,
            fov_y: 60.0,
            width: 640,
            height: 480,
        };
        let view: SkyView = (&camera).into();
        let icrs = DMat3::IDENTITY;
        assert!(day.sun && !day.stars, "the default scene is a day's");
        assert_eq!(visible(day, &view, icrs, -0.01), vec![0..DISKS * QUAD]);
        let per_vertex = ShaderFeatures {
            vertex_air: true,
            ..day
        };
        assert!(visible(per_vertex, &view, icrs, -0.01).is_empty());
        let night = ShaderFeatures {
            stars: true,
            ..day
        };
        let ranges = visible(night, &view, icrs, -0.01);
        assert_eq!(ranges[0].start, 0);
        assert!(ranges[0].end >= FIRST_STAR * QUAD, "{ranges:?}");
        let sprites = FIRST_STAR + StarField::shared().table.len() as u32;
        assert!(ranges.iter().all(|r| r.end <= sprites * QUAD), "{ranges:?}");
    }
}
