//! skydome: a physically based sky dome whose heavy work runs in WGSL compute passes.
//!
//! The paper's model (Yang et al., "An Efficient Approach to Real-Time Sky Simulation", after
//! Hoffman & Preetham) is baked into lookup tables indexed by view and sun zenith angles; the
//! per-pixel phase functions, the scrolled cloud layers and the sun disk are applied when the
//! dome is drawn. A host makes one [`SkyRenderer`] for its target format, records
//! [`SkyRenderer::prepare`] (the re-bakes that changed parameters need, the frame's compute
//! passes) into its own encoder once a frame, and [`SkyRenderer::draw`] into its own render
//! pass once a view. Every GPU output has an f64 CPU reference ([`model`]), and the tests
//! compare the two.
//!
//! ```no_run
//! use skydome::{Camera, GpuContext, SkyParams, SkyRenderer, SkyTarget};
//!
//! let ctx = GpuContext::new()?;
//! let params = SkyParams::from_preset(&skydome::preset::Preset::builtin("clear")?)?;
//! let target = SkyTarget::color(wgpu::TextureFormat::Rgba16Float);
//! let mut sky = SkyRenderer::new(&ctx, target, &params)?;
//! let camera = Camera { azimuth: 180.0, elevation: 20.0, fov_y: 70.0, width: 640, height: 360 };
//! let texture = ctx.device.create_texture(&wgpu::TextureDescriptor {
//!     label: Some("frame"),
//!     size: wgpu::Extent3d { width: 640, height: 360, depth_or_array_layers: 1 },
//!     mip_level_count: 1,
//!     sample_count: 1,
//!     dimension: wgpu::TextureDimension::D2,
//!     format: target.format,
//!     usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
//!     view_formats: &[],
//! });
//! let view = texture.create_view(&Default::default());
//! let mut encoder = ctx.device.create_command_encoder(&Default::default());
//! sky.prepare(&mut encoder, &params, 0.0)?; // re-bakes only what changed
//! let prepared = sky.prepare_view(&(&camera).into())?;
//! {
//!     let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
//!         color_attachments: &[Some(wgpu::RenderPassColorAttachment {
//!             view: &view,
//!             depth_slice: None,
//!             resolve_target: None,
//!             ops: wgpu::Operations::default(),
//!         })],
//!         ..Default::default()
//!     });
//!     sky.draw(&mut pass, &target, &prepared)?; // records only
//! }
//! ctx.queue.submit([encoder.finish()]);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! The public face is what a host uses: the renderer, its parameters, views, targets and
//! errors; the scene's [`lighting`] and [`aerial`] perspective; [`assemble_source`] for a host
//! shader that includes skydome's WGSL; asynchronous readback ([`gpu::readback`]); and the CPU
//! reference ([`model`], [`lut::reference`]). The passes, the CPU mirrors of the frame's
//! shaders, blocking readback and the other internals the project's own tools and tests reach
//! into are public only with the `internals` feature, which carries no semver promise.

#![warn(missing_docs)]
// Every type a public signature names must be nameable by the host: an internal type leaking
// through the public face is a warning, not a silent dead end in the docs.
#![warn(unnameable_types)]

/// Declares an internal module: public with the `internals` feature (for skydome's tools,
/// tests, benchmark harness and browser page), crate-private without it. Its items are `pub`
/// for those users, so in a build without the feature the ones only they use are not dead code.
macro_rules! internal {
    ($(#[$attr:meta])* mod $name:ident;) => {
        $(#[$attr])*
        #[cfg(feature = "internals")]
        pub mod $name;
        $(#[$attr])*
        #[cfg(not(feature = "internals"))]
        #[allow(dead_code, unused_imports, unreachable_pub)]
        pub(crate) mod $name;
    };
}

pub mod astro;
pub mod atmosphere;
internal!(
    mod atomic_file;
);
pub mod clouds;
pub mod colour;
pub mod error;
pub mod format;
internal!(
    mod frame;
);
pub mod gpu;
pub mod lut;
#[cfg(feature = "files")]
pub mod lut_file;
pub mod metrics;
pub mod model;
internal!(
    mod noise;
);
mod parallel;
internal!(
    mod passes;
);
pub mod preset;
pub mod quality;
pub mod render;
pub mod scene;
pub mod stars;
internal!(
    mod shaders;
);

pub use atmosphere::Atmosphere;
pub use error::{Error, LutFileError, ParamError};
pub use frame::{aerial, cpu, lighting};
pub use gpu::GpuContext;
pub use lut::{LutSettings, Method};
pub use quality::Quality;
pub use render::{Camera, PreparedView, SkyRenderer, SkyTarget, SkyView, UpdateReport};
pub use scene::SkyParams;
pub use shaders::{assemble_source, ShaderError};
