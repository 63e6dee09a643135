//! The frame on the CPU side: the camera, the scene's light and shader terms, the display
//! transform, and the f64 mirrors of the frame shaders' common code (`shaders/common/shading.wgsl`,
//! `display.wgsl`, `panorama.wgsl`, `lighting.wgsl`, `aerial.wgsl`) with the CPU reference of a
//! whole frame.

pub mod aerial;
pub mod camera;
pub mod cpu;
pub mod display;
pub mod dome;
pub mod exposure;
pub mod lighting;
pub mod night_glow;
pub mod panorama;
pub mod quality;
pub mod shading;
pub mod uniforms;

pub use camera::{Camera, SkyView};
