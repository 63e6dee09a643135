//! The Hoffman tier's LUT passes (`shaders/hoffman/`): the paper's closed forms, one texel per
//! invocation.

pub(crate) mod extinction;
pub(crate) mod inscatter;
