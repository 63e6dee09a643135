//! skydome in a web page: the library's [`SkyRenderer`] drawing into a WebGPU canvas, with the
//! LUTs and the clouds baked by its compute passes in the browser. HTML controls edit the scene
//! (`controls`), drag looks around, the wheel zooms; the figures line shows the frame rate, the
//! sky pass's GPU time (timestamp queries, where the browser has them) and the last re-bake.
//! Nothing waits: readbacks and timings resolve when the page yields to its event loop.
//!
//! The browser test (`web/tests/browser.rs`) drives the page through `report`, `capture` and
//! `measure`, which `index.html` puts on `window.skydome`. With `?test&…` in the address the
//! page renders a fixed scene (size, camera, time from the query) that the test renders beside
//! it with the native CPU reference.

#![cfg(target_arch = "wasm32")]

mod controls;

use std::cell::{Cell, RefCell};
use std::rc::Rc;

use skydome::gpu::bindings::render_texture;
use skydome::gpu::readback::{map_buffer, work_done, TextureCopy};
use skydome::gpu::timing::PassTimer;
use skydome::render::{Camera, SkyRenderer, SkyTarget};
use skydome::{GpuContext, SkyParams};
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use wasm_bindgen_futures::spawn_local;
use web_sys::HtmlCanvasElement;

use controls::{js_error, Panel};

/// Counts of what the frames re-baked, and the last re-bake's time.
#[derive(Default)]
struct Figures {
    luts: Cell<u32>,
    clouds: Cell<u32>,
    air: Cell<u32>,
    /// Submit to done of the last frame that baked the LUTs or the clouds, ms (the first
    /// includes the browser's shader compilation).
    bake_ms: Cell<Option<f64>>,
    /// The sky pass, ms (timestamps, else submit to done) and how it was measured.
    sky_ms: Cell<Option<(f64, bool)>>,
    timing: Cell<bool>,
    /// Frames submitted whose work the GPU has not finished yet.
    in_flight: Cell<u32>,
    /// When the GPU finished the last frames (ms, the last `FPS_WINDOW_MS`): the frame rate is
    /// the frames finished over that window, not a mean of instantaneous rates (which counts a
    /// frame that took twice as long at half the weight, and read 14 fps for 8.9 drawn).
    finished: RefCell<std::collections::VecDeque<f64>>,
}

/// At most this many frames wait on the GPU: an animation callback that finds them is skipped,
/// so the page never queues frames faster than the GPU finishes them (input stays one frame
/// behind at most).
const MAX_IN_FLIGHT: u32 = 1;

/// The window the frame rate is counted over, ms.
const FPS_WINDOW_MS: f64 = 2000.0;

impl Figures {
    /// Frames the GPU finished a second, over the last window.
    fn fps(&self) -> f64 {
        let finished = self.finished.borrow();
        match (finished.front(), finished.back()) {
            (Some(first), Some(last)) if last > first => {
                (finished.len() - 1) as f64 * 1e3 / (last - first)
            }
            _ => 0.0,
        }
    }
}

struct App {
    ctx: GpuContext,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    canvas: HtmlCanvasElement,
    renderer: SkyRenderer,
    params: SkyParams,
    camera: Camera,
    panel: Panel,
    /// The time of a scene fixed by the address (`?test&w=…&h=…&az=…&el=…&fov=…&t=…`, the
    /// browser test's; its size and camera too), or None: the page's own.
    fixed_time: Option<f64>,
    started_ms: f64,
    frames: u64,
    figures: Rc<Figures>,
    capture: Option<js_sys::Function>,
    drag: Option<(f64, f64)>,
    message: String,
    /// While `measure` runs: the page draws nothing, so that it times its own work alone.
    paused: bool,
    /// The panel's clock over a dated scene and the page time (ms) it started at: each frame
    /// moves the sun, the moon and the stars on.
    clock: Option<(controls::Clock, f64)>,
}

thread_local! {
    static APP: RefCell<Option<Rc<RefCell<App>>>> = const { RefCell::new(None) };
}

fn app() -> Result<Rc<RefCell<App>>, JsValue> {
    APP.with(|a| a.borrow().clone())
        .ok_or_else(|| JsValue::from_str("the sky has not started (see the page's message)"))
}

fn window() -> web_sys::Window {
    web_sys::window().expect("a page has a window")
}

fn now_ms() -> f64 {
    window().performance().map_or(0.0, |p| p.now())
}

fn set_text(id: &str, text: &str) {
    if let Some(e) = window().document().and_then(|d| d.get_element_by_id(id)) {
        e.set_text_content(Some(text));
    }
}

/// Starts the page: checks for WebGPU, opens the device, builds the renderer, wires the panel.
#[wasm_bindgen(start)]
pub async fn start() {
    std::panic::set_hook(Box::new(|info| {
        set_text("status", &format!("skydome stopped: {info}"));
        web_sys::console::error_1(&info.to_string().into());
    }));
    match run().await {
        Ok(()) => set_text("status", ""),
        Err(message) => {
            set_text("status", &message);
            web_sys::console::error_1(&message.clone().into());
            // Nothing is drawn: no control may look as if it did something.
            if let Some(doc) = window().document() {
                Panel::disable(&doc);
            }
        }
    }
}

/// The query value `key` of the address, as a number.
fn query(search: &str, key: &str) -> Option<f64> {
    search
        .trim_start_matches('?')
        .split('&')
        .filter_map(|kv| kv.split_once('='))
        .find(|(k, _)| *k == key)
        .and_then(|(_, v)| v.parse().ok())
}

async fn run() -> Result<(), String> {
    let doc = window().document().ok_or("no document")?;
    let gpu = js_sys::Reflect::get(&window().navigator(), &"gpu".into()).unwrap_or_default();
    if gpu.is_undefined() {
        return Err(
            "This browser has no WebGPU (navigator.gpu is missing), which skydome's \
                    compute passes need: use a recent Chrome, Edge, Firefox or Safari, with \
                    WebGPU enabled. Nothing is drawn."
                .into(),
        );
    }
    let canvas: HtmlCanvasElement = doc
        .get_element_by_id("sky")
        .and_then(|e| e.dyn_into().ok())
        .ok_or("the page has no canvas #sky")?;
    let search = window().location().search().unwrap_or_default();
    let test = search
        .trim_start_matches('?')
        .split('&')
        .any(|k| k == "test");
    let q = |key, default| query(&search, key).unwrap_or(default);
    let mut camera = Camera {
        azimuth: q("az", 180.0) as f32,
        elevation: q("el", 20.0) as f32,
        fov_y: q("fov", 70.0) as f32,
        width: 1,
        height: 1,
    };
    let fixed_time = test.then(|| {
        camera.width = q("w", 160.0) as u32;
        camera.height = q("h", 90.0) as u32;
        q("t", 0.0)
    });

    let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
        backends: wgpu::Backends::BROWSER_WEBGPU,
        ..wgpu::InstanceDescriptor::new_without_display_handle()
    });
    let surface = instance
        .create_surface(wgpu::SurfaceTarget::Canvas(canvas.clone()))
        .map_err(|e| format!("cannot draw into the canvas: {e}"))?;
    let adapter = instance
        .request_adapter(&wgpu::RequestAdapterOptions {
            compatible_surface: Some(&surface),
            ..Default::default()
        })
        .await
        .map_err(|e| {
            // wgpu's reasons name its own backends: for the console, not the page.
            web_sys::console::error_1(&format!("request_adapter: {e}").into());
            "This browser has WebGPU but no GPU adapter for it, which skydome's compute passes \
             need. Check that hardware acceleration is on (chrome://gpu tells). Nothing is drawn."
                .to_string()
        })?;
    let ctx = GpuContext::from_adapter(adapter.clone())
        .await
        .map_err(|e| e.to_string())?;
    let caps = surface.get_capabilities(&adapter);
    let format = *caps.formats.first().ok_or("the canvas offers no format")?;
    let config = wgpu::SurfaceConfiguration {
        // COPY_SRC: the test reads the canvas's own frame back.
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        format,
        color_space: wgpu::SurfaceColorSpace::Auto,
        width: camera.width,
        height: camera.height,
        present_mode: wgpu::PresentMode::Fifo,
        desired_maximum_frame_latency: 2,
        alpha_mode: wgpu::CompositeAlphaMode::Opaque,
        view_formats: vec![],
    };

    let panel = Panel::new(doc)?;
    panel.show_preset()?;
    let params = panel.scene()?;
    let clock = panel.clock()?.map(|c| (c, now_ms()));
    let renderer =
        SkyRenderer::new(&ctx, SkyTarget::color(format), &params).map_err(|e| e.to_string())?;
    set_text("adapter", &ctx.describe());
    let app = Rc::new(RefCell::new(App {
        ctx,
        surface,
        config,
        canvas,
        renderer,
        params,
        camera,
        panel,
        fixed_time,
        started_ms: now_ms(),
        frames: 0,
        figures: Rc::default(),
        capture: None,
        drag: None,
        message: String::new(),
        paused: false,
        clock,
    }));
    app.borrow_mut().resize();
    wire(&app)?;
    APP.with(|a| *a.borrow_mut() = Some(app.clone()));
    animate(app);
    Ok(())
}

/// Listens to the panel and the pointer.
fn wire(app: &Rc<RefCell<App>>) -> Result<(), String> {
    let on = |target: &web_sys::EventTarget, kind: &str, f: Box<dyn FnMut(web_sys::Event)>| {
        let closure = Closure::wrap(f);
        let added = target.add_event_listener_with_callback(kind, closure.as_ref().unchecked_ref());
        // The page lives as long as its listeners: never freed.
        closure.forget();
        added.map_err(js_error)
    };
    let a = app.borrow();
    let mut ids: Vec<&str> = controls::NUMBERS.iter().map(|(id, _)| *id).collect();
    ids.extend(controls::SELECTS);
    ids.extend(controls::CHECKBOXES);
    ids.push(controls::DATE);
    for id in ids {
        let target: web_sys::EventTarget = a
            .panel
            .input(id)
            .map_or_else(|_| a.panel.select(id).map(Into::into), |i| Ok(i.into()))?;
        let app = app.clone();
        let preset = id == "preset";
        on(
            &target,
            "change",
            Box::new(move |_| app.borrow_mut().edited(preset)),
        )?;
    }
    if a.fixed_time.is_some() {
        return Ok(());
    }
    let canvas: web_sys::EventTarget = a.canvas.clone().into();
    let app_ = app.clone();
    on(
        &canvas,
        "pointerdown",
        Box::new(move |e| {
            if let Some(e) = e.dyn_ref::<web_sys::PointerEvent>() {
                let mut a = app_.borrow_mut();
                let _ = a.canvas.set_pointer_capture(e.pointer_id());
                a.drag = Some((f64::from(e.client_x()), f64::from(e.client_y())));
            }
        }),
    )?;
    let app_ = app.clone();
    on(
        &canvas,
        "pointermove",
        Box::new(move |e| {
            let Some(e) = e.dyn_ref::<web_sys::PointerEvent>() else {
                return;
            };
            let mut a = app_.borrow_mut();
            let Some((x, y)) = a.drag else { return };
            let (nx, ny) = (f64::from(e.client_x()), f64::from(e.client_y()));
            // Degrees per CSS pixel: the field of view across the canvas's height.
            let scale = f64::from(a.camera.fov_y) / f64::from(a.canvas.client_height().max(1));
            let c = &mut a.camera;
            c.azimuth = (f64::from(c.azimuth) - (nx - x) * scale).rem_euclid(360.0) as f32;
            c.elevation = (f64::from(c.elevation) + (ny - y) * scale).clamp(-89.0, 89.0) as f32;
            a.drag = Some((nx, ny));
        }),
    )?;
    for kind in ["pointerup", "pointercancel"] {
        let app_ = app.clone();
        on(
            &canvas,
            kind,
            Box::new(move |_| app_.borrow_mut().drag = None),
        )?;
    }
    let app_ = app.clone();
    on(
        &canvas,
        "wheel",
        Box::new(move |e| {
            if let Some(e) = e.dyn_ref::<web_sys::WheelEvent>() {
                e.prevent_default();
                let c = &mut app_.borrow_mut().camera;
                c.fov_y =
                    (f64::from(c.fov_y) * (e.delta_y() * 1e-3).exp()).clamp(10.0, 120.0) as f32;
            }
        }),
    )
}

/// The animation-frame callback, which schedules itself again.
type Tick = Rc<RefCell<Option<Closure<dyn FnMut(f64)>>>>;

/// Draws a frame on every animation frame of the page.
fn animate(app: Rc<RefCell<App>>) {
    let tick: Tick = Rc::default();
    let next = tick.clone();
    *tick.borrow_mut() = Some(Closure::new(move |now: f64| {
        app.borrow_mut().frame(now);
        if let Some(f) = next.borrow().as_ref() {
            let _ = window().request_animation_frame(f.as_ref().unchecked_ref());
        }
    }));
    let first: Option<js_sys::Function> = tick
        .borrow()
        .as_ref()
        .map(|f| f.as_ref().unchecked_ref::<js_sys::Function>().clone());
    if let Some(f) = first {
        let _ = window().request_animation_frame(&f);
    }
}

impl App {
    /// A control changed: the scene it now describes, or the message why not (the sky keeps
    /// the last scene accepted).
    fn edited(&mut self, preset: bool) {
        let shown = if preset {
            self.panel.show_preset()
        } else {
            Ok(())
        };
        let read = shown.and_then(|()| Ok((self.panel.scene()?, self.panel.clock()?)));
        match read {
            Ok((p, clock)) => {
                self.params = p;
                self.clock = clock.map(|c| (c, now_ms()));
                self.say("");
            }
            Err(m) => self.say(&m),
        }
    }

    fn say(&mut self, message: &str) {
        self.message = message.to_string();
        set_text("message", message);
        self.panel.mark((!message.is_empty()).then_some(message));
    }

    /// Follows the canvas's size on the page (device pixels; at least 1×1), or the test's.
    fn resize(&mut self) {
        let (w, h) = match self.fixed_time {
            Some(_) => (self.camera.width, self.camera.height),
            None => {
                let ratio = window().device_pixel_ratio();
                let side = |css: i32| ((f64::from(css.max(0)) * ratio).round() as u32).max(1);
                let max = self.ctx.max_texture_dimension();
                (
                    side(self.canvas.client_width()).min(max),
                    side(self.canvas.client_height()).min(max),
                )
            }
        };
        if (w, h) != (self.config.width, self.config.height) || self.frames == 0 {
            self.canvas.set_width(w);
            self.canvas.set_height(h);
            self.config.width = w;
            self.config.height = h;
            self.camera.width = w;
            self.camera.height = h;
            self.surface.configure(&self.ctx.device, &self.config);
        }
    }

    fn frame(&mut self, now: f64) {
        if self.paused {
            return;
        }
        if let Some(reason) = self.ctx.lost() {
            self.say(&format!(
                "the GPU device was lost ({reason}): reload the page"
            ));
            return;
        }
        if self.figures.in_flight.get() >= MAX_IN_FLIGHT {
            // The GPU is still on the last frame: this callback would only queue another.
            return;
        }
        self.resize();
        let texture = match self.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t)
            | wgpu::CurrentSurfaceTexture::Suboptimal(t) => t,
            _ => {
                // Out of date or lost (a resize, a hidden tab): configure again, next frame.
                self.surface.configure(&self.ctx.device, &self.config);
                return;
            }
        };
        let time = self.fixed_time.unwrap_or((now - self.started_ms) * 1e-3);
        if let Some((clock, since)) = self.clock {
            let at = clock.at((now - since) * 1e-3);
            self.params.set_date(&at, clock.latitude, clock.longitude);
        }
        let ctx = self.ctx.clone();
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        let report = match self.renderer.prepare(&mut encoder, &self.params, time) {
            Ok(r) => r,
            Err(e) => {
                // Back to the scene last drawn; the message says why.
                self.params = self.renderer.params().clone();
                self.say(&e.to_string());
                return;
            }
        };
        let figures = self.figures.clone();
        let timer = (!figures.timing.get()).then(|| PassTimer::new(&ctx));
        {
            let view = texture.texture.create_view(&Default::default());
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
                timestamp_writes: timer.as_ref().and_then(|t| t.render_writes(true, true)),
                ..Default::default()
            });
            let target = self.renderer.target();
            let view = (&self.camera).into();
            let drawn = self.renderer.prepare_view(&view);
            if let Err(e) = drawn.and_then(|v| self.renderer.draw(&mut pass, &target, &v)) {
                drop(pass);
                self.say(&e.to_string());
                return;
            }
        }
        let mut timer = timer;
        if let Some(t) = &mut timer {
            t.resolve(&mut encoder);
        }
        let capture = self.capture.take().map(|resolve| {
            let copy = TextureCopy::record(&ctx.device, &mut encoder, &texture.texture, 4);
            (resolve, copy)
        });
        ctx.queue.submit([encoder.finish()]);
        ctx.queue.present(texture);
        self.frames += 1;
        figures.in_flight.set(figures.in_flight.get() + 1);
        {
            let (queue, figures) = (ctx.queue.clone(), figures.clone());
            spawn_local(async move {
                work_done(&queue).await;
                figures
                    .in_flight
                    .set(figures.in_flight.get().saturating_sub(1));
                let now = now_ms();
                let mut finished = figures.finished.borrow_mut();
                finished.push_back(now);
                while finished.front().is_some_and(|t| now - t > FPS_WINDOW_MS) {
                    finished.pop_front();
                }
            });
        }

        if report.luts_baked || report.clouds_baked {
            figures
                .luts
                .set(figures.luts.get() + u32::from(report.luts_baked));
            figures
                .clouds
                .set(figures.clouds.get() + u32::from(report.clouds_baked));
            let (queue, figures, started) = (ctx.queue.clone(), figures.clone(), now_ms());
            spawn_local(async move {
                work_done(&queue).await;
                figures.bake_ms.set(Some(now_ms() - started));
            });
        }
        figures
            .air
            .set(figures.air.get() + u32::from(report.air_baked));
        if let Some(timer) = timer {
            figures.timing.set(true);
            let (ctx, figures) = (ctx.clone(), figures.clone());
            spawn_local(async move {
                if let Ok(t) = timer.finish_async(&ctx).await {
                    let stamps = t.source == skydome::gpu::timing::TimingSource::Timestamps;
                    figures.sky_ms.set(Some((t.ms, stamps)));
                }
                figures.timing.set(false);
            });
        }
        if let Some((resolve, copy)) = capture {
            let bgra = self.config.format == wgpu::TextureFormat::Bgra8Unorm;
            spawn_local(async move {
                let result = match map_buffer(&copy.buffer, copy.size).await {
                    Ok(bytes) => {
                        let mut rgba = copy.unpad(&bytes);
                        if bgra {
                            rgba.chunks_exact_mut(4).for_each(|p| p.swap(0, 2));
                        }
                        JsValue::from(js_sys::Uint8Array::from(&rgba[..]))
                    }
                    Err(e) => JsValue::from_str(&e.to_string()),
                };
                let _ = resolve.call1(&JsValue::NULL, &result);
            });
        }

        if self.frames % 15 == 1 {
            set_text("figures", &self.figures_line());
        }
    }

    fn figures_line(&self) -> String {
        let f = &self.figures;
        let sky = match f.sky_ms.get() {
            Some((ms, true)) => format!("sky pass {ms:.2} ms (GPU timestamps)"),
            Some((ms, false)) => format!("sky frame {ms:.1} ms (submit to done)"),
            None => "sky pass: measuring".into(),
        };
        let bake = f
            .bake_ms
            .get()
            .map_or("—".into(), |ms| format!("{ms:.0} ms"));
        format!(
            "{:.0} fps · {}×{} · {sky} · last bake {bake} (submit to done) · LUT bakes {}, \
             cloud bakes {}",
            f.fps(),
            self.config.width,
            self.config.height,
            f.luts.get(),
            f.clouds.get()
        )
    }
}

/// What the page is doing, as JSON: the adapter, the frames drawn, what was baked, the figures
/// and the message shown.
#[wasm_bindgen]
pub fn report() -> Result<String, JsValue> {
    let app = app()?;
    let a = app.borrow();
    let f = &a.figures;
    let info = &a.ctx.info;
    Ok(serde_json::json!({
        "adapter": {
            "name": info.name,
            "backend": format!("{:?}", info.backend),
            "device_type": format!("{:?}", info.device_type),
            "timestamps": a.ctx.timestamps,
        },
        "format": format!("{:?}", a.config.format),
        "size": [a.config.width, a.config.height],
        "frames": a.frames,
        "luts_baked": f.luts.get(),
        "clouds_baked": f.clouds.get(),
        "air_baked": f.air.get(),
        "bake_ms": f.bake_ms.get(),
        "sky_ms": f.sky_ms.get().map(|(ms, _)| ms),
        "fps": a.figures.fps(),
        "message": a.message,
        "figures": a.figures_line(),
    })
    .to_string())
}

/// The next frame's canvas, read back: a promise of its RGBA8 pixels (row-major, the canvas's
/// size), or of an error message.
#[wasm_bindgen]
pub fn capture() -> Result<js_sys::Promise, JsValue> {
    let app = app()?;
    Ok(js_sys::Promise::new(&mut |resolve, _| {
        app.borrow_mut().capture = Some(resolve);
    }))
}

/// Times the page's scene on a renderer of its own (off screen, the canvas's format, `width` ×
/// `height`): `bakes` re-bakes of the LUTs (the atmosphere nudged by a part in a million, alternately up
/// and down) and `frames` frames, each from submit to done. JSON: `{"bake_ms": [..],
/// "frame_ms": [..]}`.
#[wasm_bindgen]
pub async fn measure(bakes: u32, frames: u32, width: u32, height: u32) -> Result<String, JsValue> {
    let app = app()?;
    let (ctx, params, camera, format) = {
        let mut a = app.borrow_mut();
        let camera = Camera {
            width,
            height,
            ..a.camera
        };
        camera
            .validate()
            .map_err(|e| JsValue::from_str(&e.to_string()))?;
        a.paused = true;
        (a.ctx.clone(), a.params.clone(), camera, a.config.format)
    };
    let measured = time_scene(&ctx, &params, &camera, format, bakes, frames).await;
    app.borrow_mut().paused = false;
    measured
}

async fn time_scene(
    ctx: &GpuContext,
    params: &SkyParams,
    camera: &Camera,
    format: wgpu::TextureFormat,
    bakes: u32,
    frames: u32,
) -> Result<String, JsValue> {
    let fail = |e: skydome::Error| JsValue::from_str(&e.to_string());
    let mut renderer = SkyRenderer::new(ctx, SkyTarget::color(format), params).map_err(fail)?;
    let size = (camera.width, camera.height);
    let texture = render_texture(&ctx.device, "measured frame", size, format);
    let view = texture.create_view(&Default::default());
    // One submission, from submit to done, ms; `draw`: with the sky pass.
    let run = |renderer: &mut SkyRenderer, p: &SkyParams, draw: bool| {
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        let mut report = renderer.prepare(&mut encoder, p, 0.0);
        if draw && report.is_ok() {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations::default(),
                })],
                ..Default::default()
            });
            let target = renderer.target();
            let drawn = renderer.prepare_view(&camera.into());
            if let Err(e) = drawn.and_then(|v| renderer.draw(&mut pass, &target, &v)) {
                report = Err(e);
            }
        }
        let started = now_ms();
        ctx.queue.submit([encoder.finish()]);
        let done = work_done(&ctx.queue);
        async move {
            done.await;
            report.map(|r| (r, now_ms() - started))
        }
    };
    // The first frame compiles and bakes everything: not timed.
    run(&mut renderer, params, true).await.map_err(fail)?;
    let mut bake_ms = Vec::new();
    for i in 0..bakes {
        let mut p = params.clone();
        let nudge = if i % 2 == 0 { 1.0 + 1e-6 } else { 1.0 };
        p.atmosphere.rayleigh_scattering = p.atmosphere.rayleigh_scattering.map(|b| b * nudge);
        let (report, ms) = run(&mut renderer, &p, false).await.map_err(fail)?;
        if !report.luts_baked {
            return Err(JsValue::from_str(
                "a nudged atmosphere did not re-bake the LUTs",
            ));
        }
        bake_ms.push(ms);
    }
    let mut frame_ms = Vec::new();
    for _ in 0..frames {
        frame_ms.push(run(&mut renderer, params, true).await.map_err(fail)?.1);
    }
    Ok(serde_json::json!({ "bake_ms": bake_ms, "frame_ms": frame_ms }).to_string())
}
