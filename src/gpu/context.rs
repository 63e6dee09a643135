//! Adapter and device choice.

use std::sync::{Arc, Mutex};

use crate::Error;

/// A device and queue, with what skydome learnt about the adapter.
#[derive(Clone, Debug)]
pub struct GpuContext {
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
    /// Name, backend and type of the adapter.
    pub info: wgpu::AdapterInfo,
    /// Whether passes can be timed with timestamp queries (else timing falls back to wall time).
    pub timestamps: bool,
    /// Why the device was lost, once it has been (set by wgpu's device-lost callback, or by the
    /// host through [`Self::record_device_lost`]).
    lost: Arc<Mutex<Option<String>>>,
    /// Whether [`Self::checked`] opens an error scope (tools, tests) or leaves validation errors
    /// to the device's own handler (a host's frame path: popping a scope is a wait).
    scopes: bool,
}

/// The value of `future` if it is ready without waiting (polled once, nothing parked): what
/// native wgpu's adapter requests, error scopes and completed mappings give.
pub(crate) fn ready_now<F: std::future::Future>(future: F) -> Option<F::Output> {
    let mut future = std::pin::pin!(future);
    let mut cx = std::task::Context::from_waker(std::task::Waker::noop());
    match future.as_mut().poll(&mut cx) {
        std::task::Poll::Ready(value) => Some(value),
        std::task::Poll::Pending => None,
    }
}

/// Preference order of adapter types: hardware first, software last.
fn rank(kind: wgpu::DeviceType) -> u8 {
    match kind {
        wgpu::DeviceType::DiscreteGpu => 0,
        wgpu::DeviceType::IntegratedGpu => 1,
        wgpu::DeviceType::VirtualGpu => 2,
        wgpu::DeviceType::Other => 3,
        wgpu::DeviceType::Cpu => 4,
    }
}

fn record_lost(lost: &Mutex<Option<String>>, reason: wgpu::DeviceLostReason, message: &str) {
    if let Ok(mut lost) = lost.lock() {
        *lost = Some(format!("{reason:?}: {message}"));
    }
}

impl GpuContext {
    /// Opens the best adapter on the backends that `WGPU_BACKEND` allows (all by default):
    /// a hardware GPU if there is one, else a software rasterizer (lavapipe, llvmpipe). Native
    /// wgpu answers adapter and device requests at once, so nothing waits; in a browser, where
    /// they are promises, use [`Self::new_async`].
    pub fn new() -> Result<Self, Error> {
        ready_now(Self::new_async()).unwrap_or_else(|| {
            Err(Error::Operation {
                during: "opening the GPU".into(),
                message: "the adapter request did not resolve at once (a browser): \
                          await GpuContext::new_async instead"
                    .into(),
            })
        })
    }

    /// [`Self::new`] for async callers.
    pub async fn new_async() -> Result<Self, Error> {
        let desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
        let backends = desc.backends;
        let instance = wgpu::Instance::new(desc);
        let mut adapters = instance.enumerate_adapters(backends).await;
        adapters.sort_by_key(|a| rank(a.get_info().device_type));
        let adapter = adapters
            .into_iter()
            .find(|a| {
                a.get_downlevel_capabilities()
                    .flags
                    .contains(wgpu::DownlevelFlags::COMPUTE_SHADERS)
            })
            .ok_or_else(|| Error::NoAdapter {
                backends: format!("{backends:?}"),
            })?;
        Self::from_adapter(adapter).await
    }

    /// Opens a device on a given adapter.
    pub async fn from_adapter(adapter: wgpu::Adapter) -> Result<Self, Error> {
        let info = adapter.get_info();
        let name = format!("{} ({:?})", info.name, info.backend);
        let caps = adapter.get_downlevel_capabilities();
        if !caps.flags.contains(wgpu::DownlevelFlags::COMPUTE_SHADERS) {
            return Err(Error::Unsupported {
                adapter: name,
                missing: "compute shaders".into(),
            });
        }
        // Optional features, taken where the adapter has them.
        let required_features = adapter.features()
            & (wgpu::Features::TIMESTAMP_QUERY
                | wgpu::Features::FLOAT32_FILTERABLE
                | wgpu::Features::FLOAT32_BLENDABLE);
        let (device, queue) = adapter
            .request_device(&wgpu::DeviceDescriptor {
                label: Some("skydome device"),
                required_features,
                required_limits: adapter.limits(),
                experimental_features: wgpu::ExperimentalFeatures::disabled(),
                memory_hints: wgpu::MemoryHints::Performance,
                trace: wgpu::Trace::Off,
            })
            .await
            .map_err(|cause| Error::Device {
                adapter: name,
                cause,
            })?;
        // skydome owns this device: its loss callback and error scopes are skydome's too; but
        // in a browser nothing may wait for a scope (validation errors go to the console).
        let scopes = cfg!(not(target_arch = "wasm32"));
        let ctx = Self::from_device(device, queue, info).with_error_scopes(scopes);
        // The record alone, not the context: a device holding itself would never be freed.
        let lost = Arc::clone(&ctx.lost);
        ctx.device.set_device_lost_callback(move |reason, message| {
            record_lost(&lost, reason, &message);
        });
        Ok(ctx)
    }

    /// Wraps a device and queue the host already has (its adapter `info` is only used in
    /// reports). It leaves the device as it is: the host's device-lost callback stays (forward a
    /// loss with [`Self::record_device_lost`] from it, so skydome's calls fail with
    /// [`Error::DeviceLost`]), and validation errors go to the host's handler (no error scopes,
    /// which would wait: see [`Self::with_error_scopes`]). Timestamps are used if the device has
    /// `TIMESTAMP_QUERY` enabled.
    #[must_use]
    pub fn from_device(device: wgpu::Device, queue: wgpu::Queue, info: wgpu::AdapterInfo) -> Self {
        let timestamps = device.features().contains(wgpu::Features::TIMESTAMP_QUERY);
        Self {
            device,
            queue,
            info,
            timestamps,
            lost: Arc::new(Mutex::new(None)),
            scopes: false,
        }
    }

    /// Whether skydome's GPU calls run inside a validation error scope and return what it caught
    /// as [`Error::Operation`]. On for [`Self::new`] and [`Self::from_adapter`] (tools), off for
    /// [`Self::from_device`] and in the browser: popping a scope blocks (on the web it cannot),
    /// so a host's frame path leaves it off.
    #[must_use]
    pub fn with_error_scopes(mut self, on: bool) -> Self {
        self.scopes = on;
        self
    }

    /// Records that the device was lost; call it from the host's device-lost callback. Every
    /// later GPU call of skydome's then fails with [`Error::DeviceLost`].
    pub fn record_device_lost(&self, reason: wgpu::DeviceLostReason, message: &str) {
        record_lost(&self.lost, reason, message);
    }

    /// Why the device was lost, if it was: every later GPU call of skydome's then fails with
    /// [`Error::DeviceLost`].
    #[must_use]
    pub fn lost(&self) -> Option<String> {
        self.lost.lock().ok().and_then(|l| l.clone())
    }

    /// `Err(DeviceLost)` once the device is gone.
    pub fn alive(&self, during: &str) -> Result<(), Error> {
        match self.lost() {
            Some(reason) => Err(Error::DeviceLost {
                during: during.to_string(),
                reason,
            }),
            None => Ok(()),
        }
    }

    /// Adapter name and backend, for reports.
    #[must_use]
    pub fn describe(&self) -> String {
        format!(
            "{} ({:?}, {:?})",
            self.info.name, self.info.backend, self.info.device_type
        )
    }

    /// Largest 2D texture side of the device.
    #[must_use]
    pub fn max_texture_dimension(&self) -> u32 {
        self.device.limits().max_texture_dimension_2d
    }

    /// Runs `f` inside a validation error scope and turns a captured error into [`Error`]
    /// (without scopes, [`Self::with_error_scopes`], it only checks that the device lives).
    pub fn checked<T>(&self, during: &str, f: impl FnOnce() -> T) -> Result<T, Error> {
        self.alive(during)?;
        if !self.scopes {
            return Ok(f());
        }
        let scope = self.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let value = f();
        // Native wgpu validates each call as it is made: the scope's future is ready at once.
        // (Scopes are off in a browser, where it would be a promise.)
        let error = ready_now(scope.pop()).flatten();
        self.alive(during)?;
        match error {
            None => Ok(value),
            Some(e) => Err(Error::Operation {
                during: during.to_string(),
                message: e.to_string(),
            }),
        }
    }

    /// Blocks until the queue is idle: for tools and tests, never called in the frame path.
    pub fn wait(&self, during: &str) -> Result<(), Error> {
        self.alive(during)?;
        let polled = self.device.poll(wgpu::PollType::wait_indefinitely());
        self.alive(during)?;
        polled.map(|_| ()).map_err(|e| Error::Operation {
            during: during.to_string(),
            message: e.to_string(),
        })
    }

    /// A compute pipeline from an assembled shader, with an explicit bind group layout.
    pub(crate) fn compute_pipeline(
        &self,
        shader: &str,
        defines: &[(&str, &str)],
        layout: &wgpu::BindGroupLayout,
    ) -> Result<wgpu::ComputePipeline, Error> {
        self.compute_pipeline_with(shader, defines, layout, &[])
    }

    /// [`Self::compute_pipeline`] with values for the shader's `override` constants.
    pub(crate) fn compute_pipeline_with(
        &self,
        shader: &str,
        defines: &[(&str, &str)],
        layout: &wgpu::BindGroupLayout,
        constants: &[(&str, f64)],
    ) -> Result<wgpu::ComputePipeline, Error> {
        let source = crate::shaders::assemble(shader, defines).map_err(|e| Error::Operation {
            during: format!("assembling {shader}"),
            message: e.to_string(),
        })?;
        self.checked(&format!("compiling {shader}"), || {
            let module = self
                .device
                .create_shader_module(wgpu::ShaderModuleDescriptor {
                    label: Some(shader),
                    source: wgpu::ShaderSource::Wgsl(source.into()),
                });
            let pipeline_layout =
                self.device
                    .create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                        label: Some(shader),
                        bind_group_layouts: &[Some(layout)],
                        immediate_size: 0,
                    });
            self.device
                .create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                    label: Some(shader),
                    layout: Some(&pipeline_layout),
                    module: &module,
                    entry_point: Some("main"),
                    compilation_options: wgpu::PipelineCompilationOptions {
                        constants,
                        ..Default::default()
                    },
                    cache: None,
                })
        })
    }
}
