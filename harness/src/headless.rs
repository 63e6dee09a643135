//! Rendering without a window: into a texture, timed, read back to host memory. These are
//! blocking helpers for tools and tests (they submit and wait); a host records
//! [`SkyRenderer::prepare`] and [`SkyRenderer::draw`] into its own frame instead.

use skydome::format::StorageFormat;
use skydome::frame::aerial::AerialVolume;
use skydome::frame::uniforms::SkyLight;
use skydome::gpu::blocking::{read_buffer_copy, read_texture_bytes, read_texture_rgba};
use skydome::gpu::timing::{GpuTiming, PassTimer};
use skydome::{
    Camera, Error, GpuContext, SkyParams, SkyRenderer, SkyTarget, SkyView, UpdateReport,
};

/// A rendered image and how long the GPU took for the pass.
pub struct Frame {
    /// Width, pixels.
    pub width: u32,
    /// Height, pixels.
    pub height: u32,
    /// 8-bit sRGB RGBA for display targets; empty for HDR ones.
    pub rgba8: Vec<u8>,
    /// Linear RGBA radiance (W·m⁻²·sr⁻¹·nm⁻¹ at 680, 550, 440 nm) for HDR (Rgba16Float,
    /// Rgba32Float) targets: the target's exposed colour with the meter's colour matrix undone
    /// and [`Self::exposure`] divided out (a colour brought into the gamut comes back as
    /// [`skydome::frame::display::as_read_back`] says); empty for display ones.
    pub radiance: Vec<[f32; 4]>,
    /// The exposure the target's values carry (the meter's).
    pub exposure: f32,
    /// The frame's GPU time: its compute passes and the sky pass.
    pub timing: GpuTiming,
}

fn target(
    ctx: &GpuContext,
    renderer: &SkyRenderer,
    camera: &Camera,
) -> Result<wgpu::Texture, Error> {
    camera.validate()?;
    let max = ctx.max_texture_dimension();
    if camera.width > max || camera.height > max {
        return Err(Error::Limit {
            what: "image size".into(),
            detail: format!(
                "{}x{}, the device allows up to {max} per side",
                camera.width, camera.height
            ),
        });
    }
    Ok(ctx.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("headless target"),
        size: wgpu::Extent3d {
            width: camera.width,
            height: camera.height,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: renderer.target().format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    }))
}

/// The frame's preparation and one render pass of the sky into `texture`, timed from the first
/// pass the frame records to the end of the sky pass.
fn draw(
    ctx: &GpuContext,
    renderer: &mut SkyRenderer,
    texture: &wgpu::Texture,
    camera: &Camera,
    time: f64,
) -> Result<GpuTiming, Error> {
    let params = renderer.params().clone();
    draw_params(ctx, renderer, &params, texture, camera, time)
}

/// [`draw`] of `params` (which the renderer keeps from then on).
fn draw_params(
    ctx: &GpuContext,
    renderer: &mut SkyRenderer,
    params: &SkyParams,
    texture: &wgpu::Texture,
    camera: &Camera,
    time: f64,
) -> Result<GpuTiming, Error> {
    let view = texture.create_view(&Default::default());
    let mut timer = PassTimer::new(ctx);
    ctx.checked("rendering the sky", || {
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        // The span opens before the frame's own compute passes (the cloud mix; re-bakes when
        // something changed) and closes with the sky pass: the frame's whole GPU time.
        drop(encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("frame start"),
            timestamp_writes: timer.writes(true, false),
        }));
        renderer.prepare(&mut encoder, params, time)?;
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("sky"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: None,
                timestamp_writes: timer.render_writes(false, true),
                occlusion_query_set: None,
                multiview_mask: None,
            });
            let target = renderer.target();
            let prepared = renderer.prepare_view(&camera.into())?;
            renderer.draw(&mut pass, &target, &prepared)?;
        }
        timer.resolve(&mut encoder);
        ctx.queue.submit([encoder.finish()]);
        Ok::<(), Error>(())
    })??;
    timer.finish(ctx)
}

/// Renders `frames` frames (after one to warm the pipeline up) without reading them back, and
/// returns each frame's GPU time (its compute passes and the sky pass).
pub fn time_frames(
    ctx: &GpuContext,
    renderer: &mut SkyRenderer,
    camera: &Camera,
    frames: u32,
) -> Result<Vec<GpuTiming>, Error> {
    let params = renderer.params().clone();
    time_frames_of(ctx, renderer, &params, camera, frames)
}

/// [`time_frames`] of `params`: the renderer prepares them in its first (warm-up) frame, so
/// one renderer times several scenes that share its LUT settings (what differs re-bakes there).
pub fn time_frames_of(
    ctx: &GpuContext,
    renderer: &mut SkyRenderer,
    params: &SkyParams,
    camera: &Camera,
    frames: u32,
) -> Result<Vec<GpuTiming>, Error> {
    let texture = target(ctx, renderer, camera)?;
    draw_params(ctx, renderer, params, &texture, camera, 0.0)?;
    (0..frames)
        .map(|i| draw_params(ctx, renderer, params, &texture, camera, f64::from(i) / 60.0))
        .collect()
}

/// Renders one frame of `renderer` with `camera` at `time` into a new texture of the renderer's
/// target format (`Rgba8UnormSrgb`, or `Rgba16Float`/`Rgba32Float` for radiance) and reads it
/// back.
pub fn render_frame(
    ctx: &GpuContext,
    renderer: &mut SkyRenderer,
    camera: &Camera,
    time: f64,
) -> Result<Frame, Error> {
    let texture = target(ctx, renderer, camera)?;
    let timing = draw(ctx, renderer, &texture, camera, time)?;
    let format = renderer.target().format;
    let (w, h) = (camera.width, camera.height);
    let hdr = StorageFormat::of_texture(format);
    let light = read_meter(ctx, renderer)?;
    let (exposure, physical) = (light.exposure, light.physical());
    if let Some(storage) = hdr {
        let exposed = read_texture_rgba(ctx, &texture, storage)?;
        let radiance = exposed
            .iter()
            .map(|p| {
                let s = physical * glam::DVec3::new(p[0].into(), p[1].into(), p[2].into());
                [s.x as f32, s.y as f32, s.z as f32, p[3]]
            })
            .collect();
        return Ok(Frame {
            width: w,
            height: h,
            rgba8: Vec::new(),
            radiance,
            exposure,
            timing,
        });
    }
    let rgba8 = read_texture_bytes(ctx, &texture, 4)?;
    Ok(Frame {
        width: w,
        height: h,
        rgba8,
        radiance: Vec::new(),
        exposure,
        timing,
    })
}

/// The one pixel of each of `views` — a 1×1 view looking exactly along the direction (the
/// pixel's centre ray), its up vector turned by the angle (rad) about it — drawn in one frame by
/// a new renderer of `params` into the float target of `format` (`Rgba32Float`, or
/// `Rgba16Float` where the backend renders no 32-bit floats); the exposed colours and the
/// meter's light they carry (its [`SkyLight::physical`] takes them
/// back to the model's samples).
pub fn render_directions(
    ctx: &GpuContext,
    params: &SkyParams,
    format: wgpu::TextureFormat,
    views: &[([f64; 3], f64)],
) -> Result<(Vec<[f32; 3]>, SkyLight), Error> {
    let mut sky = SkyRenderer::new(ctx, SkyTarget::color(format), params)?;
    draw_directions(ctx, &mut sky, params, views)
}

/// [`render_directions`] by a renderer of the caller's (made for a float target), prepared for
/// `params` here: a run of scenes (a fit) compiles the pipelines once and re-bakes only what
/// each scene changes.
pub fn draw_directions(
    ctx: &GpuContext,
    sky: &mut SkyRenderer,
    params: &SkyParams,
    views: &[([f64; 3], f64)],
) -> Result<(Vec<[f32; 3]>, SkyLight), Error> {
    let target = sky.target();
    let format = target.format;
    let storage = StorageFormat::of_texture(format).ok_or_else(|| Error::Usage {
        what: "draw_directions".into(),
        detail: format!("{format:?} is not a float target (Rgba32Float, Rgba16Float)"),
    })?;
    let textures: Vec<_> = views
        .iter()
        .map(|_| skydome::gpu::bindings::render_texture(&ctx.device, "one pixel", (1, 1), format))
        .collect();
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    sky.prepare(&mut encoder, params, 0.0)?;
    for ((dir, spin), texture) in views.iter().zip(&textures) {
        let d = glam::DVec3::from_array(*dir).as_vec3();
        // Any up vector across the direction, turned by `spin` about it.
        let across = if d.y.abs() > 0.9 {
            glam::Vec3::Z
        } else {
            glam::Vec3::Y
        };
        let up = glam::Quat::from_axis_angle(d, *spin as f32) * d.cross(across).cross(d);
        let view = glam::Mat4::look_to_rh(glam::Vec3::ZERO, d, up.normalize());
        let projection = glam::Mat4::perspective_rh(1f32.to_radians(), 1.0, 0.1, 10.0);
        let sky_view = SkyView::from_host(view, projection, glam::Mat3::IDENTITY, [1, 1]);
        let tv = texture.create_view(&Default::default());
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &tv,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations::default(),
            })],
            ..Default::default()
        });
        let prepared = sky.prepare_view(&sky_view)?;
        sky.draw(&mut pass, &target, &prepared)?;
    }
    ctx.queue.submit([encoder.finish()]);
    let light = read_meter(ctx, sky)?;
    let pixels = textures
        .iter()
        .map(|t| {
            let px = read_texture_rgba(ctx, t, storage)?[0];
            Ok([px[0], px[1], px[2]])
        })
        .collect::<Result<_, Error>>()?;
    Ok((pixels, light))
}

/// The meter's output of the last prepare, read back (blocking).
pub fn read_meter(ctx: &GpuContext, renderer: &SkyRenderer) -> Result<SkyLight, Error> {
    let light = read_buffer_copy(ctx, renderer.meter_buffer())?;
    let size = std::mem::size_of::<SkyLight>();
    let bytes = light.get(..size).ok_or_else(|| Error::Operation {
        during: "reading the sky's light back".into(),
        message: format!("{} bytes", light.len()),
    })?;
    Ok(bytemuck::pod_read_unaligned(bytes))
}

/// The aerial-perspective volume of the last prepare, read back (blocking).
pub fn read_aerial(ctx: &GpuContext, renderer: &SkyRenderer) -> Result<AerialVolume, Error> {
    let [inscatter, transmittance] = renderer.aerial_textures();
    let read = |t| read_texture_rgba(ctx, t, StorageFormat::Rgba16Float);
    let light = read_meter(ctx, renderer)?;
    let params = renderer.params();
    Ok(AerialVolume {
        settings: params.render.aerial,
        mu_horizon: skydome::model::geometry::viewer_horizon(&params.atmosphere),
        exposure: f64::from(light.exposure),
        colour: skydome::frame::display::from_columns(&light.colour),
        inscatter: read(inscatter)?,
        transmittance: read(transmittance)?,
    })
}

/// [`SkyRenderer::prepare`] for `params` in an encoder of its own, submitted (not waited for):
/// for tools and tests, which have no frame to record into.
pub fn update(
    ctx: &GpuContext,
    renderer: &mut SkyRenderer,
    params: &SkyParams,
) -> Result<UpdateReport, Error> {
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    let report = ctx.checked("preparing the sky", || {
        renderer.prepare(&mut encoder, params, 0.0)
    })??;
    ctx.queue.submit([encoder.finish()]);
    Ok(report)
}
