//! The physical tier's LUT passes (`shaders/physical/`), in the order they run: the medium's
//! tables (τ, Ψ, the light field's bands), then the sky LUTs seen from the viewer.

pub(crate) mod extinction;
pub(crate) mod inscatter;
pub(crate) mod multiple;
pub(crate) mod multiple_bands;
pub(crate) mod optical_depth;
