//! The sky dome renderer: the paper's pipeline (dome, LUT sky, scrolled clouds) as an embeddable
//! wgpu renderer, its headless use, and its CPU reference.

pub mod camera;
pub mod cpu;
pub mod dome;
pub mod exposure;
pub mod headless;
pub mod shading;
pub mod sky;
pub mod uniforms;

pub use camera::{Camera, SkyView};
pub use sky::{SkyRenderer, SkyTarget, UpdateReport};
