//! The sky in a host's HDR pipeline: one exposed unit for the dome's pixels and the light it
//! hands out, every preset (night and twilight included) in half floats against the CPU
//! reference, a rejected frame that heals, and misuse refused with skydome's own error.
mod common;

use common::gpu;
use skydome::format::StorageFormat;
use skydome::frame::cpu::{render_views_hdr, HdrImage};
use skydome::frame::lighting::{band, irradiance, sh9, SkyLighting, COSINE_BANDS};
use skydome::frame::quality::fixed_at;
use skydome::gpu::blocking::{read_buffer_copy, read_texture_rgba};
use skydome::lut::Method;
use skydome::metrics::psnr;
use skydome::model::Rgb;
use skydome::preset::Preset;
use skydome::{Camera, Error, GpuContext, SkyParams, SkyRenderer, SkyTarget, SkyView};

const HDR: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
const DEPTH: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

fn preset(name: &str) -> SkyParams {
    SkyParams::from_preset(&Preset::builtin(name).unwrap()).unwrap()
}

/// A host's context on the shared device: no error scopes of skydome's.
fn host() -> Option<GpuContext> {
    let ctx = gpu()?;
    Some(GpuContext::from_device(
        ctx.device.clone(),
        ctx.queue.clone(),
        ctx.info.clone(),
    ))
}

fn camera(azimuth: f32, elevation: f32, fov_y: f32, (width, height): (u32, u32)) -> Camera {
    Camera {
        azimuth,
        elevation,
        fov_y,
        width,
        height,
    }
}

fn target_texture(
    ctx: &GpuContext,
    format: wgpu::TextureFormat,
    size: (u32, u32),
) -> wgpu::Texture {
    skydome::gpu::bindings::render_texture(&ctx.device, "host HDR target", size, format)
}

fn pass<'a>(
    encoder: &'a mut wgpu::CommandEncoder,
    view: &'a wgpu::TextureView,
) -> wgpu::RenderPass<'a> {
    encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
            view,
            depth_slice: None,
            resolve_target: None,
            ops: wgpu::Operations {
                load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                store: wgpu::StoreOp::Store,
            },
        })],
        ..Default::default()
    })
}

/// One host frame into Rgba16Float targets: prepare, each camera drawn into its own target,
/// `extra` recorded last (the host's own work), one submit; the exposed pixels read back.
fn frame(
    ctx: &GpuContext,
    sky: &mut SkyRenderer,
    p: &SkyParams,
    cameras: &[Camera],
    extra: impl FnOnce(&mut wgpu::CommandEncoder),
) -> (skydome::UpdateReport, Vec<Vec<Rgb>>) {
    let targets: Vec<_> = cameras
        .iter()
        .map(|c| target_texture(ctx, HDR, (c.width, c.height)))
        .collect();
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    let report = sky.prepare(&mut encoder, p, 0.0).unwrap();
    for (camera, texture) in cameras.iter().zip(&targets) {
        let view = texture.create_view(&Default::default());
        let mut pass = pass(&mut encoder, &view);
        let prepared = sky.prepare_view(&camera.into()).unwrap();
        sky.draw(&mut pass, &SkyTarget::color(HDR), &prepared)
            .unwrap();
    }
    extra(&mut encoder);
    ctx.queue.submit([encoder.finish()]);
    ctx.wait("a host frame").unwrap();
    let images = targets
        .iter()
        .map(|t| {
            read_texture_rgba(ctx, t, StorageFormat::Rgba16Float)
                .unwrap()
                .iter()
                .map(|p| [p[0], p[1], p[2]].map(f64::from))
                .collect()
        })
        .collect();
    (report, images)
}

/// The CPU's exposed pixels of each camera (one f64 model for all of them).
fn reference(p: &SkyParams, cameras: &[Camera]) -> Vec<HdrImage> {
    let views: Vec<_> = cameras.iter().map(skydome::SkyView::from).collect();
    render_views_hdr(p, &views, 0.0, None)
}

/// `p` as `sky` drew it: the budget's choice it holds, fixed.
fn drawn_by(sky: &SkyRenderer, p: &SkyParams) -> SkyParams {
    sky.quality_choice()
        .map_or_else(|| p.clone(), |choice| fixed_at(p, choice))
}

/// PSNR of the GPU's exposed pixels against the CPU's, both shown through the display
/// transform as they are (each at its own meter's exposure, as a host would show them).
fn against(got: &[Rgb], want: &HdrImage) -> f64 {
    for (i, px) in got.iter().enumerate() {
        assert!(
            px.iter().all(|v| v.is_finite() && *v >= 0.0),
            "pixel {i}: {px:?}"
        );
    }
    psnr(got, &want.exposed, 1.0)
}

#[test]
fn every_preset_fits_a_half_float_target() {
    let Some(ctx) = host() else { return };
    // Every preset, and the clear sky at dusk and in deep twilight (sun 3°, 6° and 10° down;
    // the physical tier, whose twilight has light).
    let mut scenes: Vec<(String, SkyParams)> = skydome::preset::BUILTIN
        .iter()
        .map(|(n, _)| (n.to_string(), preset(n)))
        .collect();
    for (zenith, method) in [
        (93.0, Method::Physical),
        (96.0, Method::Physical),
        (100.0, Method::Physical),
        (96.0, Method::Hoffman),
    ] {
        let mut p = preset("clear");
        p.sun.zenith = zenith;
        p.render.lut.method = method;
        p.render.quality = skydome::quality::Quality::Fixed;
        scenes.push((format!("clear, {}, sun zenith {zenith}°", method.name()), p));
    }
    let cameras = [
        camera(180.0, 15.0, 70.0, (96, 64)),
        camera(0.0, 60.0, 70.0, (96, 64)),
    ];
    // One renderer for every scene, as a host keeps one: each prepare re-bakes what changed.
    let mut sky = SkyRenderer::new(&ctx, SkyTarget::color(HDR), &scenes[0].1).unwrap();
    for (name, p) in scenes {
        let (_, images) = frame(&ctx, &mut sky, &p, &cameras, |_| {});
        let wants = reference(&drawn_by(&sky, &p), &cameras);
        for ((camera, image), want) in cameras.iter().zip(&images).zip(&wants) {
            let db = against(image, want);
            eprintln!(
                "{name} (azimuth {}): {db:.1} dB in Rgba16Float",
                camera.azimuth
            );
            // Exposed before it is stored, the night keeps half precision's 11 bits as the day
            // does; the rest is the LUT path's own error (tests/render.rs holds the 8-bit
            // frames to 50 dB). Without the exposure the night was 28 dB here (87-94 % of its
            // values underflowed to 0).
            assert!(db >= 45.0, "{name}: {db:.1} dB");
        }
    }
}

#[test]
fn the_suns_disk_stays_finite_in_half_floats() {
    use skydome::frame::uniforms::largest_value;
    let Some(ctx) = host() else { return };
    let half_max = f64::from(largest_value(HDR));
    let (mut clamped, mut held) = (0, 0);
    // The sun high, low and setting (its disk dimmed and reddened by the air), each pixel's
    // centre ray inside the disk (a 0.1° pixel on a 0.53° disk).
    let mut sky = SkyRenderer::new(&ctx, SkyTarget::color(HDR), &preset("clear")).unwrap();
    for zenith in [30.0, 80.0, 89.0] {
        let mut p = preset("clear");
        p.sun.zenith = zenith;
        let at_sun = camera(p.sun.azimuth as f32, (90.0 - zenith) as f32, 0.1, (1, 1));
        let (_, images) = frame(&ctx, &mut sky, &p, &[at_sun], |_| {});
        let got = images[0][0];
        let want =
            render_views_hdr(&drawn_by(&sky, &p), &[(&at_sun).into()], 0.0, None)[0].exposed[0];
        eprintln!("sun at {zenith}°: {got:?} in Rgba16Float, {want:?} exposed");
        // Each channel is the CPU's value where it fits: the disk's radiance through the
        // air, exposed (to the half float's 2^-11 and the two meters' exposures, the GPU's
        // and the f64 model's, which agree to 1 %: measured 0.1-0.7 % in the presets). Where
        // it does not (by day the disk is 3× past it), the largest finite half float, never
        // infinity, which a host's bloom or average turns into NaN. (lavapipe and llvmpipe
        // saturate the conversion themselves; the clamp makes it so on every GPU.)
        for c in 0..3 {
            let expect = want[c].min(half_max);
            if want[c] > half_max {
                clamped += 1;
            } else {
                held += 1;
            }
            assert!(
                got[c].is_finite() && (got[c] - expect).abs() <= 0.01 * expect,
                "sun at {zenith}°, channel {c}: {} against {expect}",
                got[c]
            );
        }
    }
    // Both cases were seen: a disk past a half float, and one inside it.
    assert!(clamped > 0 && held > 0, "{clamped} clamped, {held} held");
}

/// A texel's direction and solid angle.
type Texel = ([f64; 3], f64);

/// The cube's six faces (90° cameras) and, for each texel, its direction and solid angle.
fn cube_faces(n: u32) -> (Vec<Camera>, Vec<Vec<Texel>>) {
    let faces = [
        (0.0, 0.0),
        (90.0, 0.0),
        (180.0, 0.0),
        (270.0, 0.0),
        (0.0, 90.0),
        (0.0, -90.0),
    ];
    let cameras: Vec<Camera> = faces
        .iter()
        .map(|&(az, el)| camera(az, el, 90.0, (n, n)))
        .collect();
    // The solid angle of the face's rectangle from the centre to (x, y) on the unit-distance
    // plane, whose differences give a texel's exact solid angle.
    let corner = |x: f64, y: f64| (x * y).atan2((x * x + y * y + 1.0).sqrt());
    let texels = cameras
        .iter()
        .map(|c| {
            let inv = c.view_proj().as_dmat4().inverse();
            (0..n * n)
                .map(|i| {
                    let (x, y) = (f64::from(i % n), f64::from(i / n));
                    let s = |t: f64| t / f64::from(n) * 2.0 - 1.0;
                    let (x0, x1, y0, y1) = (s(x), s(x + 1.0), s(y), s(y + 1.0));
                    let omega = corner(x1, y1) - corner(x0, y1) - corner(x1, y0) + corner(x0, y0);
                    let ndc = glam::DVec3::new(s(x + 0.5), -s(y + 0.5), 0.5);
                    let d = inv.project_point3(ndc).normalize().to_array();
                    (d, omega)
                })
                .collect()
        })
        .collect();
    (cameras, texels)
}

/// A white Lambert patch of normal `n` lit by the sky's harmonics, in WGSL as a host writes it
/// (`#include "common/lighting.wgsl"`, the lighting buffer bound as a uniform).
fn lambert_patches(ctx: &GpuContext, sky: &SkyRenderer, normals: &[[f32; 3]]) -> Vec<Rgb> {
    let source = skydome::assemble_source(
        "lambert patch",
        "#include \"common/lighting.wgsl\"
        @group(0) @binding(0) var<uniform> lighting: SkyLighting;
        @group(0) @binding(1) var<storage, read> normals: array<vec4f>;
        @group(0) @binding(2) var<storage, read_write> shown: array<vec4f>;
        @compute @workgroup_size(1)
        fn main(@builtin(global_invocation_id) id: vec3u) {
            // A white Lambert surface: its radiance is its irradiance over π.
            let n = normals[id.x].xyz;
            shown[id.x] = vec4f(sky_irradiance(lighting, n) / 3.14159265, 0.0);
        }",
        &[],
    )
    .unwrap();
    let device = &ctx.device;
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("lambert patch"),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    });
    let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some("lambert patch"),
        layout: None,
        module: &module,
        entry_point: Some("main"),
        compilation_options: Default::default(),
        cache: None,
    });
    use wgpu::util::DeviceExt;
    let data: Vec<[f32; 4]> = normals.iter().map(|n| [n[0], n[1], n[2], 0.0]).collect();
    let normals_buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("normals"),
        contents: bytemuck::cast_slice(&data),
        usage: wgpu::BufferUsages::STORAGE,
    });
    let shown = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("shown"),
        size: 16 * data.len() as u64,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    });
    let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: None,
        layout: &pipeline.get_bind_group_layout(0),
        entries: &[
            wgpu::BindGroupEntry {
                binding: 0,
                resource: sky.lighting_buffer().as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: normals_buffer.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 2,
                resource: shown.as_entire_binding(),
            },
        ],
    });
    let mut encoder = device.create_command_encoder(&Default::default());
    {
        let mut pass = encoder.begin_compute_pass(&Default::default());
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &group, &[]);
        pass.dispatch_workgroups(data.len() as u32, 1, 1);
    }
    ctx.queue.submit([encoder.finish()]);
    let bytes = read_buffer_copy(ctx, &shown).unwrap();
    bytemuck::cast_slice::<u8, [f32; 4]>(&bytes)
        .iter()
        .map(|v| [v[0], v[1], v[2]].map(f64::from))
        .collect()
}

#[test]
fn a_lambert_patch_lit_from_sky_lighting_matches_the_domes_own_pixels() {
    let Some(ctx) = host() else { return };
    let n = 48;
    let (cameras, texels) = cube_faces(n);
    let mut sky = SkyRenderer::new(&ctx, SkyTarget::color(HDR), &preset("clear")).unwrap();
    for name in ["clear", "sunset", "night"] {
        let p = preset(name);
        let (_, faces) = frame(&ctx, &mut sky, &p, &cameras, |_| {});
        let lighting =
            SkyLighting::from_bytes(&read_buffer_copy(&ctx, sky.lighting_buffer()).unwrap())
                .unwrap();
        let sun = lighting.sun_direction.map(f64::from);
        let moon = lighting.moon_direction.map(f64::from);
        // Normals: up, towards the sun's azimuth and away from it (these see the ground too).
        let horizontal = |s: f64| {
            let (x, z) = (sun[0], sun[2]);
            let l = (x * x + z * z).sqrt().max(1e-9);
            [s * x / l, 0.0, s * z / l]
        };
        let normals = [[0.0, 1.0, 0.0], horizontal(1.0), horizontal(-1.0)];
        let shown = lambert_patches(&ctx, &sky, &normals.map(|v| v.map(|x| x as f32)));
        // The dome's exposed pixels, without the texels whose centre ray meets the sun's or
        // the moon's disk (0.27° and 0.26° in radius: the probe leaves the disks to the
        // directional lights), as (direction, dω, L).
        let near = |d: &[f64; 3], c: [f64; 4]| {
            d[0] * c[0] + d[1] * c[1] + d[2] * c[2] > 0.4f64.to_radians().cos()
        };
        let pixels: Vec<([f64; 3], f64, Rgb)> = faces
            .iter()
            .zip(&texels)
            .flat_map(|(face, texel)| face.iter().zip(texel).map(|(l, (d, o))| (*d, *o, *l)))
            .filter(|(d, _, _)| !(near(d, sun) || moon[3] > 0.0 && near(d, moon)))
            .collect();
        // Their irradiance harmonics, the probe's basis on the pixels' quadrature.
        let mut sh = [[0.0; 3]; 9];
        for (d, omega, l) in &pixels {
            let y = sh9(*d);
            for (j, coefficient) in sh.iter_mut().enumerate() {
                for c in 0..3 {
                    coefficient[c] += l[c] * y[j] * omega * COSINE_BANDS[band(j)];
                }
            }
        }
        let pi = std::f64::consts::PI;
        for (normal, patch) in normals.iter().zip(&shown) {
            // The same patch from the dome's pixels: exactly, Σ L cos θ dω / π, and through
            // the same nine harmonics the probe keeps.
            let mut exact = [0.0; 3];
            for (d, omega, l) in &pixels {
                let cos = (d[0] * normal[0] + d[1] * normal[1] + d[2] * normal[2]).max(0.0);
                for c in 0..3 {
                    exact[c] += l[c] * cos * omega / pi;
                }
            }
            let banded = irradiance(&sh, *normal).map(|e| e / pi);
            // Each channel's error over the patch's brightest channel: in colour a sunset's
            // blue is near 0 (even a little below: nine harmonics ring), and a ratio of two
            // near-zero numbers says nothing of what is seen.
            let off = |want: Rgb| {
                let level = want.iter().fold(1e-30, |m, v| v.max(m));
                (0..3)
                    .map(|c| (patch[c] - want[c]).abs() / level)
                    .fold(0.0, f64::max)
            };
            let (same_basis, truncated) = (off(banded), off(exact));
            eprintln!(
                "{name}, normal {normal:.2?}: patch {patch:.4?} from SkyLighting, {banded:.4?} \
                 from the dome's pixels in the same harmonics ({:.2} %), {exact:.4?} exactly \
                 ({:.2} %), exposure {:.3e}",
                100.0 * same_basis,
                100.0 * truncated,
                lighting.exposure
            );
            // Both exposed, in the same basis: the probe's 2048 directions against 6 × 48² half
            // floats. Measured 0.2-0.7 %, but 5.4 % facing a sun on the horizon, whose aureole
            // the probe samples at 5.6° steps of azimuth and the pixels at 1.9° (the probe's own
            // quadrature is held to its f64 twin to 1 % in tests/lighting.rs). In two units (the
            // dome's pixels plain radiance, the light × exposure) they were 5× apart at noon
            // and 10⁵× at night.
            assert!(same_basis < 0.06, "{name}, normal {normal:?}: {same_basis}");
            // Against the exact integral the harmonics lose the clamped cosine's bands above 2
            // (Ramamoorthi and Hanrahan 2001): within 2 % for the day's smooth sky, but a sunset's
            // light, a thin glow just above the horizon towards the sun, rings: measured 4.7 %
            // upwards and 9.3 % facing away from the sun. A limit of nine coefficients, the
            // budget 12 %.
            assert!(truncated < 0.12, "{name}, normal {normal:?}: {truncated}");
        }
    }
}

#[test]
fn a_rejected_frame_is_baked_again() {
    let Some(ctx) = host() else { return };
    let cameras = [camera(150.0, 10.0, 70.0, (96, 64))];
    let first = preset("clear");
    let mut second = preset("clear");
    second.atmosphere.turbidity = Some(4.0);
    second.sun.zenith = 75.0;
    let mut sky = SkyRenderer::new(&ctx, SkyTarget::color(HDR), &first).unwrap();
    let (report, _) = frame(&ctx, &mut sky, &first, &cameras, |_| {});
    assert!(report.luts_baked && report.air_baked);
    // The host's frame carrying the re-bake is rejected: its own invalid copy (past the end of
    // a buffer) invalidates the encoder that holds skydome's bake as well.
    let small = ctx.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("host buffer"),
        size: 16,
        usage: wgpu::BufferUsages::COPY_SRC | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let scope = ctx.device.push_error_scope(wgpu::ErrorFilter::Validation);
    let (report, _) = frame(&ctx, &mut sky, &second, &cameras, |encoder| {
        encoder.copy_buffer_to_buffer(&small, 0, &small, 256, 16);
    });
    let error = pollster::block_on(scope.pop());
    assert!(error.is_some(), "the host's copy was not rejected");
    assert!(report.luts_baked, "the rejected frame carried the re-bake");
    // The next frame finds the bake's receipt unrun and bakes everything again.
    let (report, images) = frame(&ctx, &mut sky, &second, &cameras, |_| {});
    assert!(
        report.luts_baked && report.medium_baked && report.clouds_baked && report.air_baked,
        "after a rejected frame: {report:?}"
    );
    let want = &reference(&second, &cameras[..1])[0];
    let db = against(&images[0], want);
    eprintln!("the frame after the rejected one: {db:.1} dB against the scene asked for");
    // The LUT path against the CPU reference. The default quality draws this hazy scene with
    // the physical tier's smallest LUTs (64 view texels), whose interpolation near the horizon
    // measures 45 dB here; the old sky, left in place by a bake counted before it ran, was
    // 17-23 dB. 40 dB tells the two apart with room for the backends' rounding.
    let floor = 40.0;
    assert!(db >= floor, "{db:.1} dB");
    // Then nothing is baked again, until the host says its textures cannot be trusted.
    let (report, _) = frame(&ctx, &mut sky, &second, &cameras, |_| {});
    assert_eq!(report, skydome::UpdateReport::default());
    sky.invalidate();
    let (report, images) = frame(&ctx, &mut sky, &second, &cameras, |_| {});
    assert!(report.luts_baked && report.clouds_baked && report.air_baked);
    let db = against(&images[0], want);
    assert!(db >= floor, "after invalidate: {db:.1} dB");
}

#[test]
fn misuse_is_refused_with_skydomes_own_error() {
    let Some(ctx) = host() else { return };
    let p = preset("clear");
    let setup = SkyTarget::color(HDR).with_depth(DEPTH, true);
    let mut sky = SkyRenderer::new(&ctx, setup, &p).unwrap();
    let size = (32, 32);
    let color = target_texture(&ctx, HDR, size);
    let cv = color.create_view(&Default::default());
    let good: SkyView = (&camera(0.0, 20.0, 70.0, size)).into();
    fn message<T: std::fmt::Debug>(r: Result<T, Error>) -> String {
        r.unwrap_err().to_string()
    }

    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    let e = message(sky.prepare_view(&good));
    assert!(e.contains("before any prepare"), "{e}");
    sky.prepare(&mut encoder, &p, 0.0).unwrap();
    let prepared = sky.prepare_view(&good).unwrap();
    {
        // Nothing reaches the pass when the draw is refused: it stays valid for the host.
        let mut pass = pass(&mut encoder, &cv);
        let cases = [
            (
                SkyTarget::color(wgpu::TextureFormat::Rgba8UnormSrgb).with_depth(DEPTH, true),
                "colour format",
            ),
            (SkyTarget::color(HDR), "depth format"),
            (
                SkyTarget::color(HDR).with_depth(wgpu::TextureFormat::Depth24Plus, true),
                "depth format",
            ),
            (
                SkyTarget::color(HDR).with_depth(DEPTH, false),
                "depth direction",
            ),
            (setup.with_samples(4), "sample count"),
        ];
        for (target, field) in cases {
            let e = message(sky.draw(&mut pass, &target, &prepared));
            assert!(
                e.contains(field) && e.contains("set up for"),
                "{field}: {e}"
            );
        }
        // A viewport of zero width or height, and a view that is not finite.
        let view = glam::Mat4::look_to_rh(glam::Vec3::ZERO, glam::Vec3::Z, glam::Vec3::Y);
        for (w, h) in [(0u32, 64u32), (64, 0), (0, 0)] {
            let aspect = w as f32 / h as f32;
            let projection = glam::Mat4::perspective_infinite_reverse_rh(1.0, aspect, 0.1);
            let v = SkyView::from_host(view, projection, glam::Mat3::IDENTITY, [w, h]);
            let e = message(sky.prepare_view(&v));
            assert!(e.contains("view.clip_from_enu"), "{w}x{h}: {e}");
        }
        let empty = SkyView {
            viewport: [0, 64],
            ..good
        };
        let e = message(sky.prepare_view(&empty));
        assert!(e.contains("view.viewport"), "{e}");
    }
    // A view prepared for a frame is not drawn in the next.
    sky.prepare(&mut encoder, &p, 1.0 / 60.0).unwrap();
    {
        let mut pass = pass(&mut encoder, &cv);
        let e = message(sky.draw(&mut pass, &setup, &prepared));
        assert!(e.contains("for this frame"), "{e}");
    }
    // The host's frame goes on: the refused draws recorded nothing.
    let scope = ctx.device.push_error_scope(wgpu::ErrorFilter::Validation);
    ctx.queue.submit([encoder.finish()]);
    assert!(pollster::block_on(scope.pop()).is_none());
}

#[test]
fn a_lost_device_is_a_clean_error_and_a_new_renderer_starts_over() {
    let Some(ctx) = host() else { return };
    let p = preset("clear");
    let cameras = [camera(180.0, 20.0, 70.0, (32, 32))];
    let mut sky = SkyRenderer::new(&ctx, SkyTarget::color(HDR), &p).unwrap();
    frame(&ctx, &mut sky, &p, &cameras, |_| {});
    // The host's device-lost callback forwards the loss (a context of the host's own: the
    // device itself stays usable for the other tests).
    ctx.record_device_lost(wgpu::DeviceLostReason::Unknown, "the driver was reset");
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    let e = sky.prepare(&mut encoder, &p, 0.0).unwrap_err();
    assert!(matches!(e, Error::DeviceLost { .. }), "{e}");
    let said = e.to_string();
    assert!(
        said.contains("the driver was reset") && said.contains("new GpuContext"),
        "{said}"
    );
    let prepared = sky.prepare_view(&(&cameras[0]).into());
    assert!(matches!(prepared, Err(Error::DeviceLost { .. })));
    drop(encoder);
    // The documented way back: a new context on a (here: the same, still working) device and
    // a new renderer, whose first prepare bakes everything.
    let fresh = host().unwrap();
    let mut sky = SkyRenderer::new(&fresh, SkyTarget::color(HDR), &p).unwrap();
    let (report, images) = frame(&fresh, &mut sky, &p, &cameras, |_| {});
    assert!(report.luts_baked && report.air_baked);
    assert!(against(&images[0], &reference(&p, &cameras[..1])[0]) >= 45.0);
}
