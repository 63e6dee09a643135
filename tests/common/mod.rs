//! Shared test support: one GPU context per test binary, a small deterministic RNG, and the
//! error metric the accuracy tests use.
#![allow(dead_code)] // each test binary uses a different part of this module

use std::sync::OnceLock;

use skydome::gpu::GpuContext;

/// The GPU context for this test binary, or `None` (with a loud message) when there is no
/// adapter and `SKYDOME_REQUIRE_GPU` is unset. With `SKYDOME_REQUIRE_GPU` set (as `.ci/run`
/// does) a missing adapter fails the test.
pub fn gpu() -> Option<&'static GpuContext> {
    static CTX: OnceLock<Option<GpuContext>> = OnceLock::new();
    CTX.get_or_init(|| match GpuContext::new() {
        Ok(ctx) => {
            eprintln!("GPU tests run on {}", ctx.describe());
            Some(ctx)
        }
        Err(e) => {
            if std::env::var_os("SKYDOME_REQUIRE_GPU").is_some() {
                panic!("SKYDOME_REQUIRE_GPU is set but no GPU is usable: {e}");
            }
            eprintln!(
                "\n!!! SKIPPING GPU TEST: {e}\n!!! set SKYDOME_REQUIRE_GPU=1 to fail instead\n"
            );
            None
        }
    })
    .as_ref()
}

/// xorshift64*: deterministic, so a failure reproduces.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(seed.max(1))
    }

    /// Uniform in [0, 1).
    pub fn next_f64(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_f64()
    }
}

/// Relative error of `got` against the reference `want`, with an absolute floor: values below
/// `floor` are compared as if they were `floor`, so the metric stays finite where the sky goes
/// to zero (sun below the horizon) and f32 rounding of a vanishing value is not an error.
pub fn rel_err(got: f64, want: f64, floor: f64) -> f64 {
    (got - want).abs() / want.abs().max(floor)
}

pub fn f32x3(v: [f64; 3]) -> [f32; 3] {
    v.map(|x| x as f32)
}

/// An empty folder of this test process's own under the system's temporary folder.
pub fn temp_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("skydome-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Small LUTs of `method` (64×32, twilight 8, azimuth 4, 16 steps): quick to bake on a software
/// rasteriser, large enough for every axis to have a sky half, a ground half and a tail.
pub fn small_luts(method: skydome::lut::Method) -> skydome::lut::LutSettings {
    skydome::lut::LutSettings {
        method,
        view_size: 64,
        sun_size: 32,
        twilight_size: 8,
        azimuth_size: 4,
        samples: 16,
        ..skydome::lut::LutSettings::default()
    }
}
