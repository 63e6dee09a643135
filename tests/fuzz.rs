//! Bounded fuzzing of the two loaders that read files a user hands us: scene TOML
//! (`Preset::from_toml`, then `SkyParams::from_preset`) and LUT files (`lut_file::read_lut`).
//! Inputs are valid files mutated by bit flips, random bytes, insertions of tokens that mean
//! something to the format, deletions, splices and truncations; proptest draws them and shrinks
//! a failure to a minimal one. A loader must return a value that holds up, or an error that
//! names its input: never panic, and never allocate what a corrupt file merely claims.
//!
//! `SKYDOME_FUZZ_CASES` sets the inputs per loader (default: 3000 TOML and 600 LUT files, about
//! 10 s together in CI); each test prints how many it ran. Crashes found by longer runs are
//! kept as regression tests at the end of this file.

mod common;

use std::cell::RefCell;
use std::collections::BTreeMap;
use std::path::Path;

use common::temp_dir;
use proptest::prelude::*;
use proptest::sample::Index;
use proptest::test_runner::{Config, TestRunner};
use skydome::atmosphere::Atmosphere;
use skydome::lut::reference::bake_reference;
use skydome::lut::{LutKind, LutSettings, Method};
use skydome::lut_file::{read_lut, write_luts};
use skydome::model::geometry::direction;
use skydome::preset::{Preset, BUILTIN};
use skydome::scene::SkyParams;

#[derive(Clone, Debug)]
enum Mutation {
    Flip(Index, u8),
    Byte(Index, u8),
    Insert(Index, Index),
    Delete(Index, usize),
    Splice(Index, Index, usize),
    Truncate(Index),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (any::<Index>(), 0..8u8).prop_map(|(a, b)| Mutation::Flip(a, b)),
        (any::<Index>(), any::<u8>()).prop_map(|(a, b)| Mutation::Byte(a, b)),
        (any::<Index>(), any::<Index>()).prop_map(|(a, t)| Mutation::Insert(a, t)),
        (any::<Index>(), 1..16usize).prop_map(|(a, n)| Mutation::Delete(a, n)),
        (any::<Index>(), any::<Index>(), 1..64usize)
            .prop_map(|(a, b, n)| Mutation::Splice(a, b, n)),
        any::<Index>().prop_map(Mutation::Truncate),
    ]
}

/// `bytes` after `mutations`, `tokens` the dictionary insertions draw from.
fn mutate(mut bytes: Vec<u8>, mutations: &[Mutation], tokens: &[&[u8]]) -> Vec<u8> {
    for m in mutations {
        let n = bytes.len().max(1);
        match m {
            Mutation::Flip(at, bit) if !bytes.is_empty() => bytes[at.index(n)] ^= 1 << bit,
            Mutation::Byte(at, v) if !bytes.is_empty() => bytes[at.index(n)] = *v,
            Mutation::Insert(at, token) => {
                let at = at.index(bytes.len() + 1);
                let t = tokens[token.index(tokens.len())];
                bytes.splice(at..at, t.iter().copied());
            }
            Mutation::Delete(at, len) if !bytes.is_empty() => {
                let at = at.index(n);
                bytes.drain(at..(at + len).min(bytes.len()));
            }
            Mutation::Splice(from, to, len) if !bytes.is_empty() => {
                let from = from.index(n);
                let chunk = bytes[from..(from + len).min(bytes.len())].to_vec();
                let to = to.index(bytes.len() + 1);
                bytes.splice(to..to, chunk);
            }
            Mutation::Truncate(at) => bytes.truncate(at.index(bytes.len() + 1)),
            _ => {}
        }
    }
    bytes
}

fn cases(default: u32) -> u32 {
    std::env::var("SKYDOME_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// Runs `check` on `cases` inputs from `strategy` and prints how many ran and how each ended
/// (the outcome `check` names). Failures are not persisted to a file: a crash found becomes a
/// named regression test below.
fn fuzz<S: Strategy>(
    what: &str,
    cases: u32,
    strategy: S,
    check: impl Fn(S::Value) -> Result<&'static str, TestCaseError>,
) {
    let mut runner = TestRunner::new(Config {
        cases,
        failure_persistence: None,
        max_shrink_iters: 512,
        ..Config::default()
    });
    let outcomes = RefCell::new(BTreeMap::<&str, usize>::new());
    let result = runner.run(&strategy, |input| {
        *outcomes.borrow_mut().entry(check(input)?).or_default() += 1;
        Ok(())
    });
    if let Err(e) = result {
        panic!("{e}");
    }
    let outcomes = outcomes.into_inner();
    let ran: usize = outcomes.values().sum();
    eprintln!("fuzz: {ran} mutated {what}: {outcomes:?}");
}

/// Tokens that mean something in a scene file: structure, every table, keys, and the values
/// at the edges of what TOML and the schema take.
const TOML_TOKENS: &[&[u8]] = &[
    b"=",
    b"[",
    b"]",
    b"[[",
    b"]]",
    b"\"",
    b"'",
    b"'''",
    b"\"\"\"",
    b"#",
    b"\n",
    b",",
    b"{",
    b"}",
    b".",
    b"\\",
    b"\\u0000",
    b"\0",
    b"\xff",
    b"nan",
    b"+nan",
    b"inf",
    b"-inf",
    b"1e308",
    b"-1e308",
    b"1e-320",
    b"0",
    b"-0",
    b"-1",
    b"4294967296",
    b"18446744073709551616",
    b"1_000",
    b"0x10",
    b"true",
    b"1979-05-27T07:32:00Z",
    b"[atmosphere]",
    b"[clouds]",
    b"[clouds.noise]",
    b"[sun]",
    b"[moon]",
    b"[render]",
    b"[render.lut]",
    b"turbidity = ",
    b"mie_g = ",
    b"mie_g2_share = ",
    b"viewer_altitude = ",
    b"view_size = ",
    b"sun_size = ",
    b"samples = ",
    b"size = ",
    b"octaves = ",
    b"cover = ",
    b"date = ",
    b"zenith = ",
    b"exposure = ",
    b"method = ",
    b"\"physical\"",
    b"\"preetham\"",
    b"\"rgba16float\"",
    b"quality = ",
    b"{ auto = 0.05 }",
    b"max_error = ",
];

/// Checks one scene file: an error names it; a scene that loads holds up.
fn check_scene(text: &str) -> Result<&'static str, TestCaseError> {
    let preset = match Preset::from_toml(text, "fuzz.toml") {
        Ok(p) => p,
        Err(e) => {
            let msg = e.to_string();
            prop_assert!(msg.starts_with("fuzz.toml: ") && msg.len() > 11, "{msg}");
            return Ok(if msg.contains("TOML parse error") {
                "syntax or schema error"
            } else {
                "out of range"
            });
        }
    };
    let params = match SkyParams::from_preset(&preset) {
        Ok(p) => p,
        Err(e) => {
            prop_assert!(!e.to_string().is_empty());
            return Ok("bad scene");
        }
    };
    // Validation let it through, so every model must hold up on it. (The physical tier's
    // tables cost seconds to build; its mirror is covered by the property tests.)
    let lut = &params.render.lut;
    prop_assert!(lut.memory_bytes() < 1 << 40);
    if lut.method != Method::Physical {
        let model = skydome::lut::for_method(&params.atmosphere, lut);
        for (vz, sz) in [(0.0, 0.5), (1.5, 1.55), (1.6, 1.7), (3.0, 1.0)] {
            let s = model.sample(direction(vz, 0.0), direction(sz, 1.0));
            let all = [s.extinction, s.inscatter, s.radiance, s.sun_transmittance];
            prop_assert!(
                all.iter().flatten().all(|v| v.is_finite() && *v >= 0.0),
                "{preset:?}: {s:?}"
            );
        }
    }
    Ok("loaded")
}

#[test]
fn mutated_scene_files_load_or_name_the_problem() {
    let presets: Vec<&[u8]> = BUILTIN.iter().map(|(_, t)| t.as_bytes()).collect();
    let strategy = (0..presets.len(), prop::collection::vec(mutation(), 1..8));
    fuzz(
        "scene files",
        cases(3000),
        strategy,
        |(preset, mutations)| {
            let bytes = mutate(presets[preset].to_vec(), &mutations, TOML_TOKENS);
            check_scene(&String::from_utf8_lossy(&bytes))
        },
    );
}

/// Tokens that mean something in an OpenEXR file or its JSON header: attribute names and
/// types, sizes at the edges of i32, and JSON structure.
const EXR_TOKENS: &[&[u8]] = &[
    b"\x76\x2f\x31\x01",
    b"dataWindow\0box2i\0",
    b"displayWindow\0",
    b"channels\0chlist\0",
    b"compression\0",
    b"skydome\0string\0",
    b"\xff\xff\xff\x7f",
    b"\x00\x00\x00\x80",
    b"\xff\xff\xff\xff",
    b"\x00\x00\x00\x00",
    b"{",
    b"}",
    b"\"",
    b"\"version\":2",
    b"\"width\":",
    b"\"height\":",
    b"1e999",
    b"-1",
    b"null",
    b"\"lut\":\"extinction_view\"",
    b"\0",
];

#[test]
fn mutated_lut_files_load_or_name_the_problem() {
    let dir = temp_dir("fuzz-lut");
    let atm = Atmosphere::default();
    let settings = LutSettings {
        view_size: 16,
        sun_size: 8,
        twilight_size: 4,
        ..LutSettings::default()
    };
    write_luts(&dir, &bake_reference(&atm, &settings), &atm, &settings).unwrap();
    let kinds = [LutKind::ExtinctionView, LutKind::InscatterRayleigh];
    let files: Vec<Vec<u8>> = kinds
        .iter()
        .map(|k| std::fs::read(dir.join(format!("{}.exr", k.name()))).unwrap())
        .collect();
    let path = dir.join("mutated.exr");
    let strategy = (0..kinds.len(), prop::collection::vec(mutation(), 1..6));
    fuzz("LUT files", cases(600), strategy, |(which, mutations)| {
        std::fs::write(&path, mutate(files[which].clone(), &mutations, EXR_TOKENS)).unwrap();
        check_lut(&path, kinds[which])
    });
}

/// Checks one LUT file: an error names it; a LUT that loads is whole and in range.
fn check_lut(path: &Path, kind: LutKind) -> Result<&'static str, TestCaseError> {
    match read_lut(path, kind) {
        Ok((head, image)) => {
            prop_assert_eq!((image.width, image.height), (head.width, head.height));
            prop_assert_eq!(image.texels.len(), (head.width * head.height) as usize);
            let texels = image.texels.iter().flatten();
            prop_assert!(texels.into_iter().all(|v| v.is_finite() && *v >= 0.0));
            Ok("loaded")
        }
        Err(e) => {
            let msg = e.to_string();
            prop_assert!(msg.contains(&path.display().to_string()), "{msg}");
            Ok(if msg.contains("not a readable OpenEXR") {
                "not readable"
            } else if msg.contains("header") {
                "bad header"
            } else {
                "bad texels or size"
            })
        }
    }
}
