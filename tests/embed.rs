//! The renderer as a host embeds it: the host's device and encoder (one submit a frame, a
//! re-bake inside it), the host's camera (any rotation, reverse or standard Z), its depth buffer
//! and MSAA, many views in one frame, the light metered on the GPU, re-bakes keyed per pass.
mod common;

use common::gpu;
use glam::{Mat3, Mat4, Vec3};
use skydome::frame::cpu::{render_cpu, render_view_cpu};
use skydome::frame::uniforms::{SceneLight, SkyLight};
use skydome::gpu::blocking::{read_buffer_copy, read_texture_bytes};
use skydome::metrics::psnr_rgba8 as psnr;
use skydome::{Camera, GpuContext, LutSettings, SkyParams, SkyRenderer, SkyTarget, SkyView};

const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
const DEPTH: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
const SIZE: (u32, u32) = (96, 64);

/// A host's context on the shared device: no error scopes, its own loss callback untouched.
fn host() -> Option<GpuContext> {
    let ctx = gpu()?;
    Some(GpuContext::from_device(
        ctx.device.clone(),
        ctx.queue.clone(),
        ctx.info.clone(),
    ))
}

fn camera(azimuth: f32, elevation: f32) -> Camera {
    Camera {
        azimuth,
        elevation,
        fov_y: 70.0,
        width: SIZE.0,
        height: SIZE.1,
    }
}

fn texture(ctx: &GpuContext, format: wgpu::TextureFormat, samples: u32) -> wgpu::Texture {
    ctx.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("host target"),
        size: wgpu::Extent3d {
            width: SIZE.0,
            height: SIZE.1,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: samples,
        dimension: wgpu::TextureDimension::D2,
        format,
        // A multisampled texture is a render attachment only: wgpu's GL backend cannot make one
        // that is also copied (it would be a non-multisample GL target, and the pass draws
        // nothing).
        usage: if samples > 1 {
            wgpu::TextureUsages::RENDER_ATTACHMENT
        } else {
            wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC
        },
        view_formats: &[],
    })
}

fn color_pass<'a>(
    encoder: &'a mut wgpu::CommandEncoder,
    view: &'a wgpu::TextureView,
    resolve: Option<&'a wgpu::TextureView>,
    depth: Option<(&'a wgpu::TextureView, f32)>,
) -> wgpu::RenderPass<'a> {
    encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
            view,
            depth_slice: None,
            resolve_target: resolve,
            ops: wgpu::Operations {
                load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                store: wgpu::StoreOp::Store,
            },
        })],
        depth_stencil_attachment: depth.map(|(view, clear)| {
            wgpu::RenderPassDepthStencilAttachment {
                view,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(clear),
                    store: wgpu::StoreOp::Store,
                }),
                stencil_ops: None,
            }
        }),
        ..Default::default()
    })
}

/// One host frame: prepare `params`, draw each view into a texture of its own, one submit.
fn frame(
    ctx: &GpuContext,
    sky: &mut SkyRenderer,
    params: &SkyParams,
    views: &[SkyView],
) -> (skydome::UpdateReport, Vec<Vec<u8>>) {
    let targets: Vec<wgpu::Texture> = views.iter().map(|_| texture(ctx, FORMAT, 1)).collect();
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    let report = sky.prepare(&mut encoder, params, 0.0).unwrap();
    for (view, target) in views.iter().zip(&targets) {
        let tv = target.create_view(&Default::default());
        let mut pass = color_pass(&mut encoder, &tv, None, None);
        let prepared = sky.prepare_view(view).unwrap();
        sky.draw(&mut pass, &sky.target(), &prepared).unwrap();
    }
    ctx.queue.submit([encoder.finish()]);
    let images = targets
        .iter()
        .map(|t| read_texture_bytes(ctx, t, 4).unwrap())
        .collect();
    (report, images)
}

// GPU against the CPU reference: the budget of tests/render.rs (50 dB, an RMS error of 0.8
// 8-bit levels: LUT interpolation, the f16 cloud texture, f32 shading and dither; a wrong
// sky, a 2 % colour shift alone, is about 34 dB).
const REFERENCE_DB: f64 = 50.0;

#[test]
fn a_rebake_is_recorded_into_the_hosts_frame_and_submitted_once() {
    let Some(ctx) = host() else { return };
    let mut p = SkyParams::default();
    p.clouds.noise.size = 128;
    let cam = camera(180.0, 20.0);
    let mut sky = SkyRenderer::new(&ctx, SkyTarget::color(FORMAT), &p).unwrap();
    let (first, _) = frame(&ctx, &mut sky, &p, &[(&cam).into()]);
    assert!(first.luts_baked && first.clouds_baked, "{first:?}");
    // A weather change: new haze and a new cloud seed, baked in the frame that shows them.
    p.atmosphere.turbidity = Some(4.0);
    p.clouds.noise.seed = 11;
    let (report, images) = frame(&ctx, &mut sky, &p, &[(&cam).into()]);
    assert!(report.luts_baked && report.clouds_baked, "{report:?}");
    let db = psnr(&images[0], &render_cpu(&p, &cam, 0.0, None));
    eprintln!("frame with a re-bake vs CPU reference: {db:.1} dB");
    assert!(db > REFERENCE_DB, "{db:.1} dB");
}

#[test]
fn a_cloud_change_keeps_the_air_and_a_sun_move_resolves_it() {
    let Some(ctx) = host() else { return };
    let mut p = SkyParams::default();
    let cam = camera(180.0, 35.0);
    let mut sky = SkyRenderer::new(&ctx, SkyTarget::color(FORMAT), &p).unwrap();
    let (first, _) = frame(&ctx, &mut sky, &p, &[(&cam).into()]);
    assert!(first.air_baked, "{first:?}");
    // A cloud slider: the slice, the meter and the panorama stay; the image is still right.
    p.clouds.cover = 0.6;
    p.clouds.sharpness = 4.0;
    let (report, images) = frame(&ctx, &mut sky, &p, &[(&cam).into()]);
    assert!(!report.air_baked && !report.luts_baked, "{report:?}");
    let db = psnr(&images[0], &render_cpu(&p, &cam, 0.0, None));
    eprintln!("after a cloud change, vs CPU reference: {db:.1} dB");
    assert!(db > REFERENCE_DB, "{db:.1} dB");
    // The sun moves: the air is resolved again (the LUTs are not re-baked).
    p.sun.zenith = 70.0;
    let (report, images) = frame(&ctx, &mut sky, &p, &[(&cam).into()]);
    assert!(report.air_baked && !report.luts_baked, "{report:?}");
    let db = psnr(&images[0], &render_cpu(&p, &cam, 0.0, None));
    assert!(db > REFERENCE_DB, "after a sun move: {db:.1} dB");
}

#[test]
fn two_views_in_one_frame_each_match_the_cpu_reference() {
    let Some(ctx) = host() else { return };
    let p = SkyParams::default();
    let cams = [camera(180.0, 20.0), camera(20.0, 55.0)];
    let mut sky = SkyRenderer::new(&ctx, SkyTarget::color(FORMAT), &p).unwrap();
    // Nine views: more than the ring's first four slots, so it grows mid-frame.
    let views: Vec<SkyView> = (0..9).map(|i| (&cams[i % 2]).into()).collect();
    let (_, images) = frame(&ctx, &mut sky, &p, &views);
    for (i, image) in images.iter().enumerate() {
        let db = psnr(image, &render_cpu(&p, &cams[i % 2], 0.0, None));
        assert!(db > REFERENCE_DB, "view {i}: {db:.1} dB");
    }
    assert!(psnr(&images[0], &images[1]) < 30.0, "the two views differ");
}

/// A right-handed, y-up host world with north at −z, and a camera in it looking `yaw` degrees
/// from north towards east, `pitch` up, rolled `roll` degrees.
fn host_view(yaw: f32, pitch: f32, roll: f32, reverse_z: bool) -> SkyView {
    let rotation = Mat4::from_rotation_z(roll.to_radians())
        * Mat4::from_rotation_x(-pitch.to_radians())
        * Mat4::from_rotation_y(yaw.to_radians());
    // Translation too: the sky must ignore it.
    let view = rotation * Mat4::from_translation(Vec3::new(-30.0, -2.0, 500.0));
    let aspect = SIZE.0 as f32 / SIZE.1 as f32;
    let projection = if reverse_z {
        Mat4::perspective_infinite_reverse_rh(70f32.to_radians(), aspect, 0.1)
    } else {
        Mat4::perspective_rh(70f32.to_radians(), aspect, 0.1, 1000.0)
    };
    let world_from_enu = Mat3::from_diagonal(Vec3::new(1.0, 1.0, -1.0));
    SkyView::from_host(view, projection, world_from_enu, [SIZE.0, SIZE.1])
}

#[test]
fn a_rolled_host_camera_matches_the_cpu_reference() {
    let Some(ctx) = host() else { return };
    let p = SkyParams::default();
    let mut sky = SkyRenderer::new(&ctx, SkyTarget::color(FORMAT), &p).unwrap();
    let (rolled, level) = (
        host_view(200.0, 25.0, 30.0, false),
        host_view(200.0, 25.0, 0.0, false),
    );
    let (_, images) = frame(&ctx, &mut sky, &p, &[rolled, level]);
    let db = psnr(&images[0], &render_view_cpu(&p, &rolled, 0.0, None));
    eprintln!("rolled host camera vs CPU reference: {db:.1} dB");
    assert!(db > REFERENCE_DB, "{db:.1} dB");
    // The level view looks where the Camera convenience looks (yaw = azimuth, pitch = elevation).
    let db = psnr(&images[1], &render_cpu(&p, &camera(200.0, 25.0), 0.0, None));
    assert!(db > REFERENCE_DB, "level host camera vs Camera: {db:.1} dB");
    assert!(psnr(&images[0], &images[1]) < 30.0, "the roll shows");
}

/// Clip-space quad over the left half at depth 0.5, in a flat colour.
const OBJECT: &str = "
@vertex fn vs(@builtin(vertex_index) v: u32) -> @builtin(position) vec4f {
    return vec4f(-1.0 + f32(v & 1u), -1.0 + 2.0 * f32(v >> 1u), 0.5, 1.0);
}
@fragment fn fs() -> @location(0) vec4f { return vec4f(1.0, 0.0, 1.0, 1.0); }";

fn object_pipeline(
    ctx: &GpuContext,
    compare: wgpu::CompareFunction,
    samples: u32,
) -> wgpu::RenderPipeline {
    let module = ctx
        .device
        .create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("host object"),
            source: wgpu::ShaderSource::Wgsl(OBJECT.into()),
        });
    ctx.device
        .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("host object"),
            layout: None,
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: None,
                compilation_options: Default::default(),
                buffers: &[],
            },
            primitive: wgpu::PrimitiveState {
                topology: wgpu::PrimitiveTopology::TriangleStrip,
                ..Default::default()
            },
            depth_stencil: Some(wgpu::DepthStencilState {
                format: DEPTH,
                depth_write_enabled: Some(true),
                depth_compare: Some(compare),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: wgpu::MultisampleState {
                count: samples,
                ..Default::default()
            },
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: None,
                compilation_options: Default::default(),
                targets: &[Some(FORMAT.into())],
            }),
            multiview_mask: None,
            cache: None,
        })
}

/// The host's frame: an object at mid depth, then the sky, into a target with `samples`
/// samples (resolved), standard or reverse Z.
fn host_frame(ctx: &GpuContext, reverse_z: bool, samples: u32) -> Vec<u8> {
    let p = SkyParams::default();
    let target = SkyTarget::color(FORMAT)
        .with_depth(DEPTH, reverse_z)
        .with_samples(samples);
    let mut sky = SkyRenderer::new(ctx, target, &p).unwrap();
    let (compare, clear) = if reverse_z {
        (wgpu::CompareFunction::Greater, 0.0)
    } else {
        (wgpu::CompareFunction::Less, 1.0)
    };
    let object = object_pipeline(ctx, compare, samples);
    let resolved = texture(ctx, FORMAT, 1);
    let msaa = (samples > 1).then(|| texture(ctx, FORMAT, samples));
    let depth = texture(ctx, DEPTH, samples);
    let (rv, dv) = (
        resolved.create_view(&Default::default()),
        depth.create_view(&Default::default()),
    );
    let mv = msaa.as_ref().map(|t| t.create_view(&Default::default()));
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    sky.prepare(&mut encoder, &p, 0.0).unwrap();
    {
        let (view, resolve) = match &mv {
            Some(m) => (m, Some(&rv)),
            None => (&rv, None),
        };
        let mut pass = color_pass(&mut encoder, view, resolve, Some((&dv, clear)));
        pass.set_pipeline(&object);
        pass.draw(0..4, 0..1);
        let prepared = sky
            .prepare_view(&host_view(180.0, 20.0, 0.0, reverse_z))
            .unwrap();
        sky.draw(&mut pass, &target, &prepared).unwrap();
    }
    ctx.queue.submit([encoder.finish()]);
    read_texture_bytes(ctx, &resolved, 4).unwrap()
}

#[test]
fn the_sky_stays_behind_the_hosts_objects_under_reverse_and_standard_z() {
    let Some(ctx) = host() else { return };
    let p = SkyParams::default();
    let want = render_view_cpu(&p, &host_view(180.0, 20.0, 0.0, false), 0.0, None);
    for reverse_z in [true, false] {
        let got = host_frame(&ctx, reverse_z, 1);
        let half = SIZE.0 as usize / 2;
        let (mut object, mut sky_got, mut sky_want) = (0, Vec::new(), Vec::new());
        for (i, (g, w)) in got.chunks(4).zip(want.chunks(4)).enumerate() {
            if i % SIZE.0 as usize >= half {
                sky_got.extend_from_slice(g);
                sky_want.extend_from_slice(w);
            } else if g[..3] == [255, 0, 255] {
                object += 1;
            }
        }
        // Every pixel of the object's half is the object's (the sky never drew over it)…
        assert_eq!(object, half * SIZE.1 as usize, "reverse_z {reverse_z}");
        // …and the other half is the sky, where the depth was clear.
        let db = psnr(&sky_got, &sky_want);
        assert!(db > REFERENCE_DB, "reverse_z {reverse_z}: sky {db:.1} dB");
    }
}

#[test]
fn msaa_4x_resolves_to_the_single_sample_image() {
    let Some(ctx) = host() else { return };
    let (one, four) = (host_frame(&ctx, true, 1), host_frame(&ctx, true, 4));
    // The sky is shaded once per pixel at its centre (no per-sample shading), so the resolve
    // averages equal samples; only the object's edge column, half covered, may differ.
    let db = psnr(&one, &four);
    eprintln!("MSAA 4x vs 1x: {db:.1} dB");
    let differing = one
        .chunks(4)
        .zip(four.chunks(4))
        .filter(|(a, b)| a != b)
        .count();
    assert!(
        differing <= SIZE.1 as usize * 2,
        "{differing} pixels differ"
    );
}

#[test]
fn the_gpu_meter_matches_the_f64_light() {
    let Some(ctx) = host() else { return };
    for name in ["clear", "sunset", "night", "hazy"] {
        let preset = skydome::preset::Preset::builtin(name).unwrap();
        // As drawn: the sunset's quality budget chooses the physical tier, the model follows.
        let (p, model) =
            skydome::frame::quality::drawn_model(&SkyParams::from_preset(&preset).unwrap());
        let mut sky = SkyRenderer::new(&ctx, SkyTarget::color(FORMAT), &p).unwrap();
        frame(&ctx, &mut sky, &p, &[]);
        let bytes = read_buffer_copy(&ctx, sky.meter_buffer()).unwrap();
        let got: SkyLight = bytemuck::pod_read_unaligned(&bytes);
        let want = SceneLight::new(&p, model.as_ref());
        // The meter samples the LUT slice where the f64 model is exact: the sampled-sky budget
        // of tests/gpu_lut.rs (1 % per direction) bounds the ambient (the zenith's and four
        // low directions' radiance) and the mean of the five alike.
        let rel = |g: f32, w: f64| (f64::from(g) - w).abs() / w.abs().max(1e-30);
        // On the physical tier (the sunset's choice, 64×32 tables, the sun 0.5° up) the drawn
        // path's max against its f64 mirror is larger near the horizon: 2.3 % by day
        // (tests/sky_slice.rs); measured 1.4 % (ambient) and 1.2 % (exposure).
        let budget = if p.render.lut.method == skydome::lut::Method::Physical {
            0.023
        } else {
            0.01
        };
        for c in 0..3 {
            let e = rel(got.ambient[c], want.ambient[c]);
            assert!(
                e < budget,
                "{name}: ambient[{c}] {} vs {} ({e:.4})",
                got.ambient[c],
                want.ambient[c]
            );
        }
        let e = rel(got.exposure, want.exposure);
        assert!(
            e < budget,
            "{name}: exposure {} vs {} ({e:.4})",
            got.exposure,
            want.exposure
        );
        // ln fEx straight up (the clouds' air): the slice holds it in f32 on its own row at the
        // zenith, no interpolation (measured at most 1.6e-7 on lavapipe); 1e-4 leaves a
        // backend's f32 exp and log their rounding, and fails any other direction or term.
        for c in 0..3 {
            let (g, w) = (got.ln_extinction_up[c], want.ln_extinction_up[c]);
            let e = (f64::from(g) - w).abs();
            assert!(e < 1e-4, "{name}: ln fEx up[{c}] {g} vs {w} ({e:.2e})");
        }
    }
}

#[test]
fn the_physical_tier_rebakes_only_the_passes_a_change_reaches() {
    let Some(ctx) = host() else { return };
    let mut p = SkyParams::default();
    p.render.lut = LutSettings::physical();
    p.render.quality = skydome::quality::Quality::Fixed;
    let mut sky = SkyRenderer::new(&ctx, SkyTarget::color(FORMAT), &p).unwrap();
    let (first, _) = frame(&ctx, &mut sky, &p, &[]);
    assert!(first.luts_baked && first.medium_baked, "{first:?}");
    // A new viewer altitude: the sky LUTs, not the medium's τ and Ψ tables.
    p.atmosphere.viewer_altitude = 2000.0;
    let (report, _) = frame(&ctx, &mut sky, &p, &[]);
    assert!(report.luts_baked && !report.medium_baked, "{report:?}");
    assert_eq!(sky.luts().medium_generation(), 1);
    // New haze: all of it.
    p.atmosphere.turbidity = Some(3.0);
    let (report, _) = frame(&ctx, &mut sky, &p, &[]);
    assert!(report.luts_baked && report.medium_baked, "{report:?}");
    // The tables kept across the altitude change are the right ones: the light metered from
    // the re-baked sky matches the f64 physical model at that altitude.
    p.atmosphere.viewer_altitude = 5000.0;
    frame(&ctx, &mut sky, &p, &[]);
    let bytes = read_buffer_copy(&ctx, sky.meter_buffer()).unwrap();
    let got: SkyLight = bytemuck::pod_read_unaligned(&bytes);
    let model = skydome::lut::for_method(&p.atmosphere, &p.render.lut);
    let want = SceneLight::new(&p, model.as_ref()).ambient;
    for (c, (g, w)) in got.ambient.iter().zip(want).enumerate() {
        // The ambient is the zenith's radiance and four directions' 20° up: each within the
        // drawn path's by-day max against the physical tier's f64 mirror, 2.3 %
        // (tests/sky_slice.rs; the zenith alone measured 0.01–0.14 %, the ambient 1.3 % here,
        // 5 km up).
        let e = (f64::from(*g) - w).abs() / w;
        eprintln!("physical ambient[{c}] error {e:.4}");
        assert!(e < 0.023, "ambient[{c}] {g} vs {w} ({e:.4})");
    }
}
