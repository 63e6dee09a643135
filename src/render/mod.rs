//! The sky dome renderer: the paper's pipeline (dome, LUT sky, scrolled clouds) as an embeddable
//! wgpu renderer, and its headless use. Its passes are in [`crate::passes`], the frame's CPU
//! side and mirrors in [`crate::frame`].

mod graph;
pub mod headless;
mod receipts;
pub mod sky;

pub use crate::frame::{Camera, SkyView};
pub use crate::passes::frame::sky_dome::SkyTarget;
pub use sky::{PreparedView, SkyRenderer, UpdateReport};
