//! The cloud passes (`shaders/clouds/`): the noise bake, the mix of the scrolled layers the dome
//! fetches, and the flat preview of the shaped clouds.

pub mod bake;
pub mod mix;
pub mod shade;
