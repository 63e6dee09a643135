//! The frame passes (`shaders/frame/`), in the order a prepare records them: the sky slice, the
//! meter, the panorama and the aerial volume (the air), then the dome's draw (and its sprites': the disks, the planets, the stars) and the lighting
//! pass that reads the dome's bind group.

pub mod aerial;
pub mod lighting;
pub mod meter;
pub mod panorama;
pub mod sky_dome;
pub mod sky_slice;
pub mod sprites;
