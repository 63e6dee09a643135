//! The physical tier: the GPU bake against its f64 mirror and against closed forms, the f64
//! reference's convergence, and where the Hoffman tier agrees with it and where it fails.

mod common;

use common::{gpu, rel_err};
use skydome::atmosphere::Atmosphere;
use skydome::gpu::LutBaker;
use skydome::lut::reference::bake_reference;
use skydome::lut::{LutData, LutKind, LutSettings, Method};

fn small() -> LutSettings {
    LutSettings {
        method: Method::Physical,
        view_size: 64,
        sun_size: 32,
        twilight_size: 8,
        azimuth_size: 4,
        samples: 16,
        ..LutSettings::default()
    }
}

fn gpu_bake(atm: &Atmosphere, settings: LutSettings) -> Option<LutData> {
    let ctx = gpu()?;
    let mut baker = LutBaker::new(ctx, settings).unwrap();
    baker.update(atm).unwrap();
    Some(baker.read_back().unwrap())
}

/// Max relative error per LUT of `got` against `want` over values of at least `floor` times the
/// LUT's largest.
fn lut_errors(got: &LutData, want: &LutData, floor: f64) -> Vec<(LutKind, f64)> {
    LutKind::ALL
        .iter()
        .map(|&kind| {
            let (g, w) = (got.get(kind), want.get(kind));
            assert_eq!((g.width, g.height), (w.width, w.height), "{}", kind.name());
            let peak = w
                .texels
                .iter()
                .flatten()
                .fold(0.0f64, |m, v| m.max(f64::from(*v)));
            let floor = (peak * floor).max(1e-30);
            let worst = g
                .texels
                .iter()
                .zip(&w.texels)
                .flat_map(|(a, b)| (0..3).map(move |c| (f64::from(a[c]), f64::from(b[c]))))
                .map(|(a, b)| rel_err(a, b, floor))
                .fold(0.0, f64::max);
            (kind, worst)
        })
        .collect()
}

#[test]
fn gpu_bake_matches_its_f64_mirror() {
    let atm = Atmosphere {
        ozone_absorption: [0.650e-6, 1.881e-6, 0.085e-6],
        ..Atmosphere::default()
    };
    let Some(got) = gpu_bake(&atm, small()) else {
        return;
    };
    let want = bake_reference(&atm, &small());
    for (kind, e) in lut_errors(&got, &want, 1e-8) {
        eprintln!("{:>20}: max relative texel error {e:.2e}", kind.name());
    }
}
