//! skydome: a physically based sky dome whose heavy work runs in WGSL compute passes.
//!
//! The paper's model (Yang et al., "An Efficient Approach to Real-Time Sky Simulation", after
//! Hoffman & Preetham) is baked into lookup tables indexed by view and sun zenith angles
//! ([`LutBaker`]); the per-pixel phase functions and the sun disk are applied when the sky
//! is sampled (`shaders/common/sky.wgsl`). Every GPU output has an f64 CPU reference
//! ([`model`]), and the tests compare the two.
//!
//! ```no_run
//! use skydome::{atmosphere::Atmosphere, gpu::GpuContext, passes::{LutBaker, Prober}, lut::LutSettings};
//! use skydome::model::geometry::direction;
//!
//! let ctx = GpuContext::new()?;
//! let mut baker = LutBaker::new(&ctx, LutSettings::default())?;
//! baker.update(&Atmosphere::default())?; // bakes; later calls re-bake only on relevant change
//! let f32x3 = |v: [f64; 3]| v.map(|x| x as f32);
//! let view = f32x3(direction(80f64.to_radians(), 0.0));
//! let sun = f32x3(direction(60f64.to_radians(), 180f64.to_radians()));
//! let sky = Prober::new(&ctx)?.probe(&baker, &[(view, sun)])?;
//! println!("radiance {:?} W/m²/sr/nm", &sky[0].radiance[..3]);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#![warn(missing_docs)]

pub mod astro;
pub mod atmosphere;
pub mod atomic_file;
pub mod bench;
pub mod clouds;
pub mod colour;
pub mod error;
pub mod format;
pub mod frame;
pub mod gpu;
pub mod lut;
#[cfg(feature = "files")]
pub mod lut_file;
pub mod metrics;
pub mod model;
pub mod noise;
mod parallel;
pub mod passes;
pub mod preset;
pub mod quality;
pub mod render;
pub mod scene;
pub mod shaders;

pub use atmosphere::Atmosphere;
pub use error::{Error, LutFileError, ParamError};
pub use gpu::GpuContext;
pub use lut::{LutSettings, Method};
pub use passes::{CloudBaker, LutBaker};
pub use quality::Quality;
pub use render::{Camera, PreparedView, SkyRenderer, SkyTarget, SkyView, UpdateReport};
pub use scene::SkyParams;
