//! `skydome demo`: the sky in a window (winit + wgpu) with an egui control panel. It draws with
//! exactly the library's `SkyRenderer`, as an embedding application would.

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

use anyhow::{anyhow, Context};
use clap::Args;
use skydome::astro::{SkyPosition, UtcTime};
use skydome::atmosphere::{Atmosphere, PhaseMode};
use skydome::gpu::bindings::render_texture;
use skydome::gpu::blocking::read_texture_bytes;
use skydome::gpu::timing::PassTimer;
use skydome::gpu::GpuContext;
use skydome::lut::Method;
use skydome::model::{hosek_wilkie, preetham};
use skydome::quality::Quality;
use skydome::render::{Camera, SkyRenderer, SkyTarget};
use skydome::scene::SkyParams;
use winit::application::ApplicationHandler;
use winit::event::{ElementState, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, EventLoop};
use winit::keyboard::{Key, NamedKey};
use winit::window::{Window, WindowId};

use crate::render::ViewArgs;
use crate::terrain::{Terrain, TerrainLight, DEPTH};

/// The demo's depth buffer, `size` (width, height).
fn depth_texture(device: &wgpu::Device, size: (u32, u32)) -> wgpu::Texture {
    render_texture(device, "depth", size, DEPTH)
}

#[derive(Args, Debug, Clone)]
pub struct DemoArgs {
    #[command(flatten)]
    pub view: ViewArgs,
    /// Window size, WIDTHxHEIGHT.
    #[arg(long, value_name = "WxH", default_value = "1280x720")]
    pub size: String,
    /// Run this many frames, then exit (for tests and screenshots).
    #[arg(long, value_name = "N")]
    pub frames: Option<u64>,
    /// Save the last frame (the sky and the scene, without the panel) as a PNG when exiting
    /// (with --frames) or on the S key.
    #[arg(long, value_name = "FILE.png")]
    pub screenshot: Option<PathBuf>,
    /// The scene under the sky: `off`, `sky` (hills and mountains to 60 km lit by the sky's
    /// sun, moon and ambient light and seen through its aerial perspective) or `guess` (the
    /// same lit by a fixed white light, no haze). The panel switches it too.
    #[arg(long, value_name = "off|sky|guess", default_value = "off", value_parser = parse_scene)]
    pub scene: Scene,
}

/// What [`DemoArgs::scene`] asks for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Scene {
    /// The terrain is drawn.
    pub shown: bool,
    /// How it is lit.
    pub light: TerrainLight,
}

fn parse_scene(s: &str) -> Result<Scene, String> {
    let lit = |sky| TerrainLight { sky, aerial: sky };
    match s {
        "off" => Ok(Scene {
            shown: false,
            light: lit(true),
        }),
        "sky" => Ok(Scene {
            shown: true,
            light: lit(true),
        }),
        "guess" => Ok(Scene {
            shown: true,
            light: lit(false),
        }),
        _ => Err(format!("`{s}` is not off, sky or guess")),
    }
}

fn load_font(ctx: &egui::Context) -> bool {
    // The charts' font (chart::FONT_PATHS): egui's bundled fonts are not in the registry this
    // project builds from.
    let Some(bytes) = crate::chart::FONT_PATHS
        .iter()
        .find_map(|p| std::fs::read(p).ok())
    else {
        return false;
    };
    let mut fonts = egui::FontDefinitions::empty();
    fonts
        .font_data
        .insert("ui".into(), Arc::new(egui::FontData::from_owned(bytes)));
    for family in [egui::FontFamily::Proportional, egui::FontFamily::Monospace] {
        fonts.families.insert(family, vec!["ui".into()]);
    }
    ctx.set_fonts(fonts);
    true
}

/// What the panel edits.
struct Controls {
    params: SkyParams,
    base: Atmosphere,
    use_date: bool,
    date: (i32, u32, u32),
    hours: f64,
    latitude: f64,
    longitude: f64,
    play: bool,
    hours_per_second: f64,
    rayleigh: f64,
    mie: f64,
    turbidity: f64,
    paper: bool,
    /// The terrain and what lights it.
    scene: Scene,
    /// Quality::Auto and its budget; what it chose.
    auto: bool,
    max_error: f64,
    note: String,
}

impl Controls {
    fn new(params: SkyParams, scene: Scene) -> Self {
        let base = params.atmosphere.clone();
        // The panel starts from the scene's own quality (the sunset preset gives a budget).
        let (auto, max_error) = match params.render.quality {
            Quality::Auto { max_error } => (true, max_error),
            Quality::Fixed => (false, Quality::DEFAULT_BUDGET),
        };
        Self {
            scene,
            turbidity: base.turbidity.unwrap_or(0.0),
            params,
            base,
            use_date: false,
            date: (2024, 6, 21),
            hours: 17.0,
            latitude: 48.85,
            longitude: 2.35,
            play: false,
            hours_per_second: 0.5,
            rayleigh: 1.0,
            mie: 1.0,
            paper: false,
            auto,
            max_error,
            note: String::new(),
        }
    }

    /// The parameters the panel describes now.
    fn resolve(&mut self) {
        let mut atm = self.base.clone();
        // The slider scales the air the preset gives, by its pressure or its coefficients.
        atm.rayleigh_scattering = self
            .base
            .rayleigh_scattering_effective()
            .map(|b| b * self.rayleigh);
        atm.surface_pressure = None;
        atm.mie_scattering = self.base.mie_scattering.map(|b| b * self.mie);
        atm.turbidity = (self.turbidity >= 1.0).then_some(self.turbidity);
        atm.mie_g = self.params.atmosphere.mie_g;
        atm.phase = if self.paper {
            PhaseMode::Paper
        } else {
            PhaseMode::Normalized
        };
        if atm.validate().is_ok() {
            self.params.atmosphere = atm;
        }
        self.params.render.quality = if self.auto {
            Quality::Auto {
                max_error: self.max_error,
            }
        } else {
            Quality::Fixed
        };
        if self.use_date {
            let t = UtcTime {
                year: self.date.0,
                month: self.date.1,
                day: self.date.2,
                hours: self.hours,
            };
            self.params.set_date(&t, self.latitude, self.longitude);
        }
    }

    fn ui(&mut self, ui: &mut egui::Ui, stats: &str) {
        ui.heading("skydome");
        ui.label(stats);
        ui.separator();
        ui.checkbox(&mut self.use_date, "sun and moon from date and place");
        if self.use_date {
            ui.horizontal(|ui| {
                ui.add(egui::DragValue::new(&mut self.date.0).range(1800..=2100));
                ui.add(egui::DragValue::new(&mut self.date.1).range(1..=12));
                ui.add(egui::DragValue::new(&mut self.date.2).range(1..=28));
            });
            ui.add(egui::Slider::new(&mut self.hours, 0.0..=23.99).text("time of day (UTC h)"));
            ui.horizontal(|ui| {
                ui.checkbox(&mut self.play, "play");
                ui.add(
                    egui::Slider::new(&mut self.hours_per_second, 0.01..=4.0)
                        .logarithmic(true)
                        .text("h/s"),
                );
            });
            ui.add(egui::Slider::new(&mut self.latitude, -89.0..=89.0).text("latitude"));
            ui.add(egui::Slider::new(&mut self.longitude, -180.0..=180.0).text("longitude"));
        } else {
            let sun: &mut SkyPosition = &mut self.params.sun;
            ui.add(egui::Slider::new(&mut sun.zenith, 0.0..=110.0).text("sun zenith °"));
            ui.add(egui::Slider::new(&mut sun.azimuth, 0.0..=360.0).text("sun azimuth °"));
        }
        ui.separator();
        ui.label("atmosphere (changes re-bake the LUTs)");
        ui.add(egui::Slider::new(&mut self.turbidity, 0.0..=10.0).text("turbidity (0: off)"));
        ui.add(egui::Slider::new(&mut self.rayleigh, 0.0..=4.0).text("Rayleigh ×"));
        ui.add(egui::Slider::new(&mut self.mie, 0.0..=10.0).text("Mie ×"));
        ui.add(egui::Slider::new(&mut self.params.atmosphere.mie_g, -0.95..=0.99).text("Mie g"));
        ui.checkbox(&mut self.paper, "the paper's phase constants");
        let lut = &mut self.params.render.lut;
        ui.add_enabled_ui(!self.auto, |ui| {
            egui::ComboBox::from_label("method")
                .selected_text(lut.method.name())
                .show_ui(ui, |ui| {
                    for m in Method::ALL {
                        ui.selectable_value(&mut lut.method, m, m.name());
                    }
                });
        });
        ui.horizontal(|ui| {
            ui.checkbox(&mut self.auto, "auto, error ≤");
            ui.add(
                egui::Slider::new(&mut self.max_error, 0.005..=1.0)
                    .logarithmic(true)
                    .text("rel. RMSE"),
            );
        });
        if !self.note.is_empty() {
            ui.label(&self.note);
        }
        // The sizes, like the method, are the budget's to choose under auto.
        ui.add_enabled_ui(!self.auto, |ui| {
            egui::ComboBox::from_label("LUT view × sun")
                .selected_text(format!("{} × {}", lut.view_size, lut.sun_size))
                .show_ui(ui, |ui| {
                    for (v, s) in [(64, 32), (128, 64), (256, 128), (512, 256)] {
                        ui.selectable_value(
                            &mut (lut.view_size, lut.sun_size),
                            (v, s),
                            format!("{v} × {s}"),
                        )
                        .clicked()
                        .then(|| (lut.view_size, lut.sun_size) = (v, s));
                    }
                });
        });
        ui.separator();
        ui.label("clouds");
        let c = &mut self.params.clouds;
        ui.add(egui::Slider::new(&mut c.cover, 0.0..=1.0).text("cover"));
        ui.add(egui::Slider::new(&mut c.thickness, 0.0..=20.0).text("thickness"));
        ui.add(egui::Slider::new(&mut c.sharpness, 0.5..=40.0).text("sharpness"));
        ui.add(egui::Slider::new(&mut c.wind_speed, 0.0..=0.05).text("wind"));
        ui.separator();
        let r = &mut self.params.render;
        ui.checkbox(&mut r.auto_exposure, "auto exposure");
        ui.add(egui::Slider::new(&mut r.exposure_ev, -8.0..=8.0).text("exposure EV"));
        ui.separator();
        let scene = &mut self.scene;
        ui.checkbox(&mut scene.shown, "terrain");
        ui.add_enabled_ui(scene.shown, |ui| {
            ui.checkbox(
                &mut scene.light.sky,
                "lit by the sky (sun, moon, ambient SH)",
            );
            ui.checkbox(&mut scene.light.aerial, "aerial perspective");
        });
        ui.label("drag: look around · wheel: zoom · S: screenshot · Esc: quit");
    }
}

struct Running {
    window: Arc<Window>,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    ctx: GpuContext,
    renderer: SkyRenderer,
    terrain: Terrain,
    depth: wgpu::Texture,
    egui_ctx: egui::Context,
    egui_state: egui_winit::State,
    egui_renderer: egui_wgpu::Renderer,
    has_font: bool,
    controls: Controls,
    camera: Camera,
    drag: Option<(f64, f64)>,
    cursor: (f64, f64),
    started: Instant,
    last_frame: Instant,
    fps: f64,
    gpu_ms: f64,
    /// Render-thread time of the last prepare that re-baked, ms (the GPU work it recorded
    /// runs in the frame's submission).
    bake_ms: f64,
    frames: u64,
}

struct App {
    args: DemoArgs,
    params: SkyParams,
    running: Option<Running>,
    error: Option<anyhow::Error>,
}

impl App {
    fn start(&mut self, event_loop: &ActiveEventLoop) -> anyhow::Result<Running> {
        let (w, h) = crate::render::parse_size(&self.args.size)?;
        let window = Arc::new(
            event_loop
                .create_window(
                    Window::default_attributes()
                        .with_title("skydome")
                        .with_inner_size(winit::dpi::PhysicalSize::new(w, h)),
                )
                .context("cannot open a window")?,
        );
        let display = Box::new(event_loop.owned_display_handle());
        let instance = wgpu::Instance::new(
            wgpu::InstanceDescriptor::new_with_display_handle_from_env(display),
        );
        let surface = instance
            .create_surface(window.clone())
            .context("cannot create a surface for the window")?;
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            force_fallback_adapter: false,
            compatible_surface: Some(&surface),
            apply_limit_buckets: false,
        }))
        .map_err(|e| {
            anyhow!("no GPU adapter can draw to this window ({e}); install mesa-vulkan-drivers")
        })?;
        let ctx = pollster::block_on(GpuContext::from_adapter(adapter.clone()))?;
        let caps = surface.get_capabilities(&adapter);
        // A plain unorm format lets the sky shader encode sRGB itself (3 pows, not 6).
        let format = caps
            .formats
            .iter()
            .copied()
            .find(|f| {
                matches!(
                    f,
                    wgpu::TextureFormat::Bgra8Unorm | wgpu::TextureFormat::Rgba8Unorm
                )
            })
            .or_else(|| caps.formats.first().copied())
            .ok_or_else(|| anyhow!("the window's surface offers no format"))?;
        let size = window.inner_size();
        let config = wgpu::SurfaceConfiguration {
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            format,
            color_space: wgpu::SurfaceColorSpace::Auto,
            width: size.width.max(1),
            height: size.height.max(1),
            present_mode: wgpu::PresentMode::AutoNoVsync,
            desired_maximum_frame_latency: 2,
            alpha_mode: caps
                .alpha_modes
                .first()
                .copied()
                .unwrap_or(wgpu::CompositeAlphaMode::Auto),
            view_formats: vec![],
        };
        surface.configure(&ctx.device, &config);
        let target = SkyTarget::color(format).with_depth(DEPTH, false);
        let renderer = SkyRenderer::new(&ctx, target, &self.params)?;
        let terrain = Terrain::new(&ctx.device, format, &renderer)?;
        let depth = depth_texture(&ctx.device, (config.width, config.height));
        let egui_ctx = egui::Context::default();
        let has_font = load_font(&egui_ctx);
        if !has_font {
            eprintln!(
                "warning: no font found ({}), so no control panel: install fonts-dejavu-core",
                crate::chart::FONT_PATHS[0]
            );
        }
        let egui_state = egui_winit::State::new(
            egui_ctx.clone(),
            egui::ViewportId::ROOT,
            event_loop,
            Some(window.scale_factor() as f32),
            None,
            Some(ctx.max_texture_dimension() as usize),
        );
        let egui_renderer =
            egui_wgpu::Renderer::new(&ctx.device, format, egui_wgpu::RendererOptions::default());
        let camera = self.args.view.camera(config.width, config.height)?;
        let bake_ms = 0.0;
        Ok(Running {
            window,
            surface,
            config,
            ctx,
            renderer,
            terrain,
            depth,
            egui_ctx,
            egui_state,
            egui_renderer,
            has_font,
            controls: Controls::new(self.params.clone(), self.args.scene),
            camera,
            drag: None,
            cursor: (0.0, 0.0),
            started: Instant::now(),
            last_frame: Instant::now(),
            fps: 0.0,
            gpu_ms: 0.0,
            bake_ms,
            frames: 0,
        })
    }
}

impl Running {
    /// Records the sky and the scene into `color` (with the demo's depth buffer `depth`).
    fn draw_scene(
        &mut self,
        encoder: &mut wgpu::CommandEncoder,
        color: &wgpu::TextureView,
        depth: &wgpu::TextureView,
        timer: Option<&PassTimer>,
    ) -> Result<(), skydome::Error> {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("sky"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: color,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: depth,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Discard,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: timer.and_then(|t| t.render_writes(true, true)),
            occlusion_query_set: None,
            multiview_mask: None,
        });
        let scene = self.controls.scene;
        if scene.shown {
            let queue = &self.ctx.queue;
            self.terrain
                .draw(queue, &mut pass, &self.renderer, &self.camera, scene.light);
        }
        let target = self.renderer.target();
        let prepared = self.renderer.prepare_view(&(&self.camera).into())?;
        self.renderer.draw(&mut pass, &target, &prepared)
    }

    /// Saves this frame's sky and scene (no panel), rendered off screen.
    fn screenshot(&mut self, path: &std::path::Path) -> anyhow::Result<()> {
        let (w, h) = (self.config.width, self.config.height);
        let color = render_texture(&self.ctx.device, "screenshot", (w, h), self.config.format);
        let depth = depth_texture(&self.ctx.device, (w, h));
        let mut encoder = self.ctx.device.create_command_encoder(&Default::default());
        let t = self.started.elapsed().as_secs_f64();
        self.renderer
            .prepare(&mut encoder, &self.controls.params, t)?;
        let (cv, dv) = (
            color.create_view(&Default::default()),
            depth.create_view(&Default::default()),
        );
        self.draw_scene(&mut encoder, &cv, &dv, None)?;
        self.ctx.queue.submit([encoder.finish()]);
        let mut rgba = read_texture_bytes(&self.ctx, &color, 4)?;
        if matches!(
            self.config.format,
            wgpu::TextureFormat::Bgra8Unorm | wgpu::TextureFormat::Bgra8UnormSrgb
        ) {
            rgba.chunks_mut(4).for_each(|p| p.swap(0, 2));
        }
        let image = image::RgbaImage::from_raw(w, h, rgba).context("screenshot size")?;
        skydome::atomic_file::write_atomically(path, |tmp| image.save(tmp))?;
        println!("saved {}", path.display());
        Ok(())
    }

    fn resize(&mut self, width: u32, height: u32) {
        // Minimised or 0×0: keep the old configuration and draw nothing until it has a size.
        if width == 0 || height == 0 {
            return;
        }
        // A surface cannot be larger than the device's largest texture: configure at most that.
        let max = self.ctx.max_texture_dimension();
        let (width, height) = (width.min(max), height.min(max));
        self.config.width = width;
        self.config.height = height;
        self.surface.configure(&self.ctx.device, &self.config);
        self.depth = depth_texture(&self.ctx.device, (width, height));
        self.camera.width = width;
        self.camera.height = height;
    }

    fn frame(&mut self) -> anyhow::Result<()> {
        // A lost device (driver reset, GPU removed) takes everything made on it: stop with the
        // reason rather than spin on a surface that can never be drawn.
        self.ctx.alive("the demo's frame")?;
        if self.config.width == 0
            || self.config.height == 0
            || self.window.is_minimized() == Some(true)
        {
            return Ok(());
        }
        let now = Instant::now();
        let dt = now.duration_since(self.last_frame).as_secs_f64();
        self.last_frame = now;
        self.fps = if self.fps == 0.0 {
            1.0 / dt.max(1e-6)
        } else {
            0.9 * self.fps + 0.1 / dt.max(1e-6)
        };
        if self.controls.play {
            self.controls.hours =
                (self.controls.hours + dt * self.controls.hours_per_second).rem_euclid(24.0);
        }
        // The panel.
        let stats = format!(
            "{:.0} fps · sky pass {:.2} ms (GPU) · last re-bake {:.2} ms (CPU, recorded)\n{}",
            self.fps,
            self.gpu_ms,
            self.bake_ms,
            self.ctx.describe()
        );
        let input = self.egui_state.take_egui_input(&self.window);
        let controls = &mut self.controls;
        let has_font = self.has_font;
        let mut output = self.egui_ctx.run_ui(input, |ui| {
            if has_font {
                egui::Panel::left("controls")
                    .default_size(300.0)
                    .show(ui, |ui| {
                        egui::ScrollArea::vertical().show(ui, |ui| controls.ui(ui, &stats));
                    });
            }
        });
        self.egui_state
            .handle_platform_output(&self.window, output.platform_output);
        // egui's texture changes, applied now (a frame skipped below must not lose them): the
        // textures it frees are not used by this frame's shapes.
        let mut deltas = std::mem::take(&mut output.textures_delta);
        for (id, set) in &deltas.set {
            for delta in set {
                self.egui_renderer
                    .update_texture(&self.ctx.device, &self.ctx.queue, *id, delta);
            }
        }
        for id in &deltas.free {
            self.egui_renderer.free_texture(id);
        }
        deltas.clear();
        if !has_font {
            self.window.set_title(&format!("skydome — {stats}"));
        }
        self.controls.resolve();
        let mut encoder = self.ctx.device.create_command_encoder(&Default::default());
        let prepared = Instant::now();
        let report = self.renderer.prepare(
            &mut encoder,
            &self.controls.params,
            self.started.elapsed().as_secs_f64(),
        )?;
        if report.luts_baked || report.clouds_baked {
            self.bake_ms = prepared.elapsed().as_secs_f64() * 1e3;
        }
        let choice = self.renderer.quality_choice();
        let params = self.renderer.params();
        let method = choice.map_or(params.render.lut.method, |c| c.row.lut.method);
        let outside = match method {
            Method::Preetham => preetham::scene_note(&params.atmosphere, params.sun.zenith),
            Method::HosekWilkie => hosek_wilkie::scene_note(&params.atmosphere, params.sun.zenith),
            _ => None,
        };
        self.controls.note = [choice.map(|c| c.explain(self.controls.max_error)), outside]
            .into_iter()
            .flatten()
            .collect::<Vec<_>>()
            .join("\n");

        let texture = match self.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t)
            | wgpu::CurrentSurfaceTexture::Suboptimal(t) => t,
            wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                // Lost or out of date (resized, display change): reconfigure and try next frame.
                self.surface.configure(&self.ctx.device, &self.config);
                return Ok(());
            }
            // Occluded or slow: skip this frame, the next redraw tries again.
            wgpu::CurrentSurfaceTexture::Timeout | wgpu::CurrentSurfaceTexture::Occluded => {
                return Ok(())
            }
            other => return Err(anyhow!("cannot get the next frame: {other:?}")),
        };
        let view = texture.texture.create_view(&Default::default());
        let pixels_per_point = self.egui_ctx.pixels_per_point();
        let screen = egui_wgpu::ScreenDescriptor {
            size_in_pixels: [self.config.width, self.config.height],
            pixels_per_point,
        };
        let primitives = self.egui_ctx.tessellate(output.shapes, pixels_per_point);
        self.egui_renderer.update_buffers(
            &self.ctx.device,
            &self.ctx.queue,
            &mut encoder,
            &primitives,
            &screen,
        );
        let mut timer = PassTimer::new(&self.ctx);
        {
            let depth = self.depth.create_view(&Default::default());
            self.draw_scene(&mut encoder, &view, &depth, Some(&timer))?;
            let attachment = |load| {
                Some(wgpu::RenderPassColorAttachment {
                    view: &view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load,
                        store: wgpu::StoreOp::Store,
                    },
                })
            };
            let mut ui_pass = encoder
                .begin_render_pass(&wgpu::RenderPassDescriptor {
                    label: Some("ui"),
                    color_attachments: &[attachment(wgpu::LoadOp::Load)],
                    depth_stencil_attachment: None,
                    timestamp_writes: None,
                    occlusion_query_set: None,
                    multiview_mask: None,
                })
                .forget_lifetime();
            self.egui_renderer
                .render(&mut ui_pass, &primitives, &screen);
        }
        timer.resolve(&mut encoder);
        self.ctx.queue.submit([encoder.finish()]);
        self.gpu_ms = timer.finish(&self.ctx)?.ms;
        self.window.pre_present_notify();
        self.ctx.queue.present(texture);
        self.frames += 1;
        Ok(())
    }

    fn event(&mut self, event: &WindowEvent) -> Option<Action> {
        let response = self.egui_state.on_window_event(&self.window, event);
        match event {
            WindowEvent::CloseRequested => return Some(Action::Quit),
            WindowEvent::Resized(size) => self.resize(size.width, size.height),
            WindowEvent::RedrawRequested => return Some(Action::Redraw),
            _ if response.consumed => {}
            WindowEvent::KeyboardInput { event, .. } if event.state == ElementState::Pressed => {
                match &event.logical_key {
                    Key::Named(NamedKey::Escape) => return Some(Action::Quit),
                    Key::Character(c) if c.as_str().eq_ignore_ascii_case("s") => {
                        return Some(Action::Screenshot)
                    }
                    _ => {}
                }
            }
            WindowEvent::MouseInput {
                state,
                button: MouseButton::Left,
                ..
            } => {
                self.drag = (*state == ElementState::Pressed).then_some(self.cursor);
            }
            WindowEvent::CursorMoved { position, .. } => {
                self.cursor = (position.x, position.y);
                if let Some((x, y)) = self.drag {
                    let per_pixel = self.camera.fov_y / self.config.height.max(1) as f32;
                    self.camera.azimuth = (self.camera.azimuth
                        - (position.x - x) as f32 * per_pixel)
                        .rem_euclid(360.0);
                    self.camera.elevation = (self.camera.elevation
                        + (position.y - y) as f32 * per_pixel)
                        .clamp(-89.0, 89.0);
                    self.drag = Some(self.cursor);
                }
            }
            WindowEvent::MouseWheel { delta, .. } => {
                let steps = match delta {
                    MouseScrollDelta::LineDelta(_, y) => *y,
                    MouseScrollDelta::PixelDelta(p) => p.y as f32 / 50.0,
                };
                self.camera.fov_y = (self.camera.fov_y * 0.9f32.powf(steps)).clamp(5.0, 120.0);
            }
            _ => {}
        }
        None
    }
}

enum Action {
    Quit,
    Redraw,
    Screenshot,
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.running.is_some() {
            return;
        }
        match self.start(event_loop) {
            Ok(r) => {
                r.window.request_redraw();
                self.running = Some(r);
            }
            Err(e) => {
                self.error = Some(e);
                event_loop.exit();
            }
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _: WindowId, event: WindowEvent) {
        let Some(r) = self.running.as_mut() else {
            return;
        };
        let result = match r.event(&event) {
            None => Ok(()),
            Some(Action::Quit) => {
                event_loop.exit();
                Ok(())
            }
            Some(Action::Screenshot) => {
                let path = self
                    .args
                    .screenshot
                    .clone()
                    .unwrap_or_else(|| format!("skydome-{}.png", r.frames).into());
                r.screenshot(&path)
            }
            Some(Action::Redraw) => r.frame().and_then(|()| {
                if self.args.frames.is_some_and(|n| r.frames >= n) {
                    if let Some(path) = &self.args.screenshot {
                        r.screenshot(path)?;
                    }
                    event_loop.exit();
                } else {
                    r.window.request_redraw();
                }
                Ok(())
            }),
        };
        if let Err(e) = result {
            self.error = Some(e);
            event_loop.exit();
        }
    }
}

/// Whether a display to open windows on is configured.
#[must_use]
pub fn display_available() -> bool {
    std::env::var_os("DISPLAY").is_some() || std::env::var_os("WAYLAND_DISPLAY").is_some()
}

pub fn run(args: &DemoArgs) -> anyhow::Result<()> {
    let params = args.view.params()?;
    let event_loop =
        EventLoop::new().map_err(|e| anyhow!("cannot open the display ({e}); is DISPLAY set?"))?;
    let mut app = App {
        args: args.clone(),
        params,
        running: None,
        error: None,
    };
    event_loop
        .run_app(&mut app)
        .context("the window's event loop failed")?;
    match app.error {
        Some(e) => Err(e),
        None => Ok(()),
    }
}
