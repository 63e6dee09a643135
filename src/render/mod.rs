//! The sky dome renderer: the paper's pipeline (dome, LUT sky, scrolled clouds) as an embeddable
//! wgpu renderer. Its passes are in `passes/`, the frame's CPU side and mirrors in `frame/`.

mod graph;
mod receipts;
mod sky;

pub use crate::frame::{Camera, SkyView};
pub use crate::passes::frame::sky_dome::SkyTarget;
pub use sky::{PreparedView, SkyRenderer, UpdateReport};
