//! The f64 references' loops over texels and path chunks: on rayon's pool with the `parallel`
//! feature (the default), on the calling thread without it (a browser page has no threads).

/// `f(i)` for every `i` in `0..n`, in order of `i`.
pub(crate) fn map<T: Send>(n: u32, f: impl Fn(u32) -> T + Sync + Send) -> Vec<T> {
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        (0..n).into_par_iter().map(f).collect()
    }
    #[cfg(not(feature = "parallel"))]
    {
        (0..n).map(f).collect()
    }
}
