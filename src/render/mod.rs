//! The sky dome renderer: the paper's pipeline (dome, LUT sky, scrolled clouds) as an embeddable
//! wgpu renderer, its headless use, and its CPU reference.

pub mod aerial;
pub mod camera;
pub mod cloud_mix;
pub mod cpu;
pub mod display;
pub mod dome;
pub mod exposure;
pub mod headless;
pub mod lighting;
pub mod panorama;
pub mod quality;
mod receipts;
pub mod shading;
pub mod sky;
pub mod uniforms;
mod variants;

pub use camera::{Camera, SkyView};
pub use sky::{SkyRenderer, SkyTarget, UpdateReport};
