//! Aerial perspective (`shaders/frame/aerial.wgsl`, `shaders/common/aerial.wgsl`): the volume
//! against the f64 integral along the same paths, the host's `apply_aerial_perspective` run on
//! the GPU against its CPU mirror, a path of zero length, and a distant object at the horizon.

mod common;

use common::gpu;
use skydome::frame::aerial::{texel_direction, AerialReference, AerialVolume};
use skydome::frame::display::to_colour;
use skydome::gpu::blocking::read_buffer_copy;
use skydome::gpu::GpuContext;
use skydome::lut::Method;
use skydome::model::geometry::direction;
use skydome::model::Aerial;
use skydome::preset::Preset;
use skydome::{SkyParams, SkyRenderer, SkyTarget};
use skydome_harness::headless::{read_aerial, update};

/// One test at a time on the device: on llvmpipe's GL a pipeline of the physical bake compiles
/// for over a second with wgpu's context lock held, which another thread gives up waiting for.
fn one_at_a_time() -> std::sync::MutexGuard<'static, ()> {
    static LOCK: std::sync::Mutex<()> = std::sync::Mutex::new(());
    LOCK.lock().unwrap_or_else(|e| e.into_inner())
}

fn params(name: &str, method: Method) -> SkyParams {
    let mut p = SkyParams::from_preset(&Preset::builtin(name).unwrap()).unwrap();
    p.render.lut.method = method;
    p.render.quality = skydome::quality::Quality::Fixed;
    p
}

/// A renderer that has baked `p`, its volume read back, and the exposure it was baked with.
fn baked(ctx: &GpuContext, p: &SkyParams) -> (SkyRenderer, AerialVolume, f64) {
    let target = SkyTarget::color(wgpu::TextureFormat::Rgba8Unorm);
    let mut renderer = SkyRenderer::new(ctx, target, p).unwrap();
    update(ctx, &mut renderer, p).unwrap();
    let volume = read_aerial(ctx, &renderer).unwrap();
    let exposure = volume.exposure;
    (renderer, volume, exposure)
}

#[test]
fn the_volume_matches_the_f64_integral_along_its_paths() {
    let _device = one_at_a_time();
    let Some(ctx) = gpu() else { return };
    let scenes = [
        ("clear", Method::Hoffman),
        ("hazy", Method::Hoffman),
        ("night", Method::Hoffman),
        ("clear", Method::Physical),
        ("sunset", Method::Physical),
    ];
    for (name, method) in scenes {
        let p = params(name, method);
        let (_, volume, exposure) = baked(ctx, &p);
        let s = p.render.aerial;
        // Every 8th direction, five slices from the nearest to the farthest.
        let mut errors = Vec::new();
        let mut worst_t: f64 = 0.0;
        let mut samples = Vec::new();
        for k in [0, 3, 7, 15, s.slices - 1] {
            for y in (0..s.size).step_by(8) {
                for x in (0..s.size).step_by(8) {
                    samples.push((k, x, y));
                }
            }
        }
        let reference = AerialReference::new(&p);
        // The volume holds colour (the meter's matrix applied to the model's samples).
        let want: Vec<_> = samples
            .iter()
            .map(|&(k, x, y)| {
                let a = reference.at(texel_direction(&p, (x, y)), s.slice_distance(k));
                Aerial {
                    inscatter: to_colour(&volume.colour, a.inscatter),
                    ..a
                }
            })
            .collect();
        let brightest = want.iter().flat_map(|a| a.inscatter).fold(0.0, f64::max);
        for (&(k, x, y), w) in samples.iter().zip(&want) {
            let i = ((k * s.size + y) * s.size + x) as usize;
            for c in 0..3 {
                let got = f64::from(volume.inscatter[i][c]) / exposure;
                // Relative to the texel's own light, but no finer than 1e-3 of the scene's
                // brightest (f16 keeps 11 bits; the darkest texels are the night's ground).
                let scale = w.inscatter[c].max(1e-3 * brightest);
                errors.push((got - w.inscatter[c]).abs() / scale);
                let t = f64::from(volume.transmittance[i][c]);
                worst_t = worst_t.max((t - w.transmittance[c]).abs());
            }
        }
        let mean = errors.iter().sum::<f64>() / errors.len() as f64;
        let max = errors.iter().copied().fold(0.0, f64::max);
        eprintln!(
            "{name} ({}): in-scattering mean {mean:.2e}, max {max:.2e}; transmittance max \
             {worst_t:.2e} (absolute), over {} texels",
            method.name(),
            samples.len()
        );
        // Hoffman: the closed form in f32 against f64, stored in f16 (5e-4): 2e-3 mean, 1e-2
        // max. Physical: four midpoint steps per slice against 256 over the whole path, in
        // f32 with the τ and Ψ tables interpolated as the f64 mirror does.
        let (mean_budget, max_budget) = match method {
            Method::Hoffman => (2e-3, 1e-2),
            _ => (1e-2, 5e-2),
        };
        assert!(mean < mean_budget, "{name}: mean {mean}");
        assert!(max < max_budget, "{name}: max {max}");
        assert!(worst_t < 5e-3, "{name}: transmittance {worst_t}");
    }
}

/// `apply_aerial_perspective` evaluated on the GPU through the renderer's host bind group, for
/// `queries` of (colour, direction, distance).
fn apply_on_gpu(
    ctx: &GpuContext,
    renderer: &SkyRenderer,
    queries: &[([f32; 3], [f64; 3], f32)],
) -> Vec<[f32; 3]> {
    use wgpu::util::DeviceExt;
    let source = "#include \"common/aerial.wgsl\"
@group(0) @binding(0) var<uniform> aerial: AerialParams;
@group(0) @binding(1) var aerial_inscatter: texture_2d<f32>;
@group(0) @binding(2) var aerial_transmittance: texture_2d<f32>;
@group(0) @binding(3) var aerial_sampler: sampler;
struct Query { color: vec4f, view: vec4f }
@group(1) @binding(0) var<storage, read> queries: array<Query>;
@group(1) @binding(1) var<storage, read_write> results: array<vec4f>;
@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) id: vec3u) {
    if (id.x >= arrayLength(&queries)) { return; }
    let q = queries[id.x];
    let c = apply_aerial_perspective(aerial, aerial_inscatter, aerial_transmittance, aerial_sampler, q.color.rgb, q.view.xyz, q.view.w);
    results[id.x] = vec4f(c, 0.0);
}";
    let shader = skydome::assemble_source("aerial test", source, &[]).unwrap();
    let device = &ctx.device;
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: None,
        source: wgpu::ShaderSource::Wgsl(shader.into()),
    });
    let data: Vec<[f32; 8]> = queries
        .iter()
        .map(|(c, v, d)| {
            [
                c[0],
                c[1],
                c[2],
                0.0,
                v[0] as f32,
                v[1] as f32,
                v[2] as f32,
                *d,
            ]
        })
        .collect();
    let input = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: None,
        contents: bytemuck::cast_slice(&data),
        usage: wgpu::BufferUsages::STORAGE,
    });
    let output = device.create_buffer(&wgpu::BufferDescriptor {
        label: None,
        size: (16 * queries.len()) as u64,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    });
    let storage = skydome::gpu::bindings::storage_buffer_entry;
    let io_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: None,
        entries: &[storage(0, true), storage(1, false)],
    });
    let io = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: None,
        layout: &io_layout,
        entries: &[
            wgpu::BindGroupEntry {
                binding: 0,
                resource: input.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: output.as_entire_binding(),
            },
        ],
    });
    let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: None,
        bind_group_layouts: &[Some(renderer.aerial_bind_group_layout()), Some(&io_layout)],
        immediate_size: 0,
    });
    let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: None,
        layout: Some(&layout),
        module: &module,
        entry_point: Some("main"),
        compilation_options: Default::default(),
        cache: None,
    });
    let mut encoder = device.create_command_encoder(&Default::default());
    {
        let mut pass = encoder.begin_compute_pass(&Default::default());
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, renderer.aerial_bind_group(), &[]);
        pass.set_bind_group(1, &io, &[]);
        pass.dispatch_workgroups((queries.len() as u32).div_ceil(64), 1, 1);
    }
    ctx.queue.submit([encoder.finish()]);
    let bytes = read_buffer_copy(ctx, &output).unwrap();
    bytemuck::cast_slice::<u8, [f32; 4]>(&bytes)
        .iter()
        .map(|v| [v[0], v[1], v[2]])
        .collect()
}

#[test]
fn the_hosts_function_matches_its_mirror_and_a_distant_object_fades_into_the_sky() {
    let _device = one_at_a_time();
    let Some(ctx) = gpu() else { return };
    for method in [Method::Hoffman, Method::Physical] {
        let p = params("clear", method);
        let (renderer, volume, exposure) = baked(ctx, &p);
        let d_max = f64::from(p.render.aerial.distance);
        // Directions all round, objects of three colours from the viewer out past the volume.
        let mut queries = Vec::new();
        for (i, elevation) in [-20.0f64, -2.0, 0.5, 3.0, 15.0, 60.0].iter().enumerate() {
            for azimuth in (0..12).map(|k| f64::from(k) * 30.0 + 7.0) {
                let view = direction((90.0 - elevation).to_radians(), azimuth.to_radians());
                for (j, d) in [0.0, 150.0, 2e3, 9.7e3, 4.1e4, d_max, 2.0 * d_max]
                    .iter()
                    .enumerate()
                {
                    let c = [0.02 * (i + j) as f32, 0.3, 0.9 - 0.1 * j as f32];
                    queries.push((c, view, *d as f32));
                }
            }
        }
        let got = apply_on_gpu(ctx, &renderer, &queries);
        let mut worst: f64 = 0.0;
        for ((color, view, d), g) in queries.iter().zip(&got) {
            let want = volume.apply(color.map(f64::from), *view, f64::from(*d));
            if *d == 0.0 {
                // A path of zero length changes nothing, exactly.
                assert_eq!(*g, *color, "{view:?}: {g:?} against {color:?}");
            }
            for c in 0..3 {
                let scale = want[c].abs().max(1e-3);
                worst = worst.max((f64::from(g[c]) - want[c]).abs() / scale);
            }
        }
        eprintln!(
            "clear ({}): apply_aerial_perspective on the GPU against its CPU mirror: max {worst:.2e} \
             over {} queries",
            method.name(),
            queries.len()
        );
        // The texture unit's bilinear weights: 8 fractional bits on the software rasterisers
        // (a 1/512 step of the texel difference) — 1 % of a value, at most, between neighbours
        // of a 64-texel map.
        assert!(worst < 1e-2, "{}: {worst}", method.name());

        // An object at the horizon (0.5° up) at the volume's distance, black: what reaches the
        // viewer is the air's light in front of it. The sky behind it is the air's light along
        // the whole ray, L_sky = L(d) + T(d)·L_beyond: the object fades into the sky but for
        // the air beyond it, dimmed by T(d). L_beyond is the light of a ray that starts 1.7 km
        // up: in the Hoffman layers no brighter than L_sky, in the physical tier's air up to 10 %
        // brighter (its sunlight is less dimmed aloft; measured 5 %). So
        // 0 ≤ L_sky − L(d) ≤ 1.1·T(d)·L_sky.
        // The sky: the same integral along the whole ray, to the top of the atmosphere.
        let reference = AerialReference::new(&p);
        for azimuth in [0.0f64, 90.0, 200.0, 300.0] {
            let view = direction(89.5f64.to_radians(), azimuth.to_radians());
            let sky =
                to_colour(&volume.colour, reference.at(view, 1e9).inscatter).map(|l| l * exposure);
            let air = volume.light(view, d_max);
            // Each colour channel mixes the three samples: bound it by the clearest of their
            // transmittances.
            let t = air.transmittance.iter().copied().fold(0.0, f64::max);
            for (c, sky) in sky.into_iter().enumerate() {
                let l = air.inscatter[c];
                eprintln!(
                    "  horizon az {azimuth}°, channel {c}: the object shows {:.1} % of the sky \
                     (T = {t:.3})",
                    100.0 * l / sky
                );
                // 1 % of the sky for the volume's interpolation and f16 storage.
                let gap = sky - l;
                assert!(
                    gap >= -0.01 * sky && gap <= 1.1 * t * sky + 0.01 * sky,
                    "az {azimuth}, channel {c}: sky {sky} air {l} T {t}"
                );
            }
        }
    }
}
