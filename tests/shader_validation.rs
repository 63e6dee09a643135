//! Every WGSL file validates with naga after the same include resolution the runtime uses, and
//! the uniform structs agree with their Rust mirrors. No GPU needed.

use std::collections::BTreeSet;
use std::path::Path;

use skydome::format::StorageFormat;
use skydome::frame::lighting::lighting_rule_define;
use skydome::model::quadrature::MultipleRule;
use skydome::passes::params::{atmosphere_params_offsets, ATMOSPHERE_PARAMS_SIZE};
use skydome::shaders::{assemble, entry_shaders, SOURCES};

fn wgsl_files(dir: &Path, prefix: &str, out: &mut BTreeSet<String>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let name = format!("{prefix}{}", path.file_name().unwrap().to_string_lossy());
        if path.is_dir() {
            wgsl_files(&path, &format!("{name}/"), out);
        } else if name.ends_with(".wgsl") {
            out.insert(name);
        }
    }
}

#[test]
fn every_shader_file_is_built_in() {
    let mut on_disk = BTreeSet::new();
    wgsl_files(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders"),
        "",
        &mut on_disk,
    );
    let built_in: BTreeSet<String> = SOURCES.iter().map(|(n, _)| n.to_string()).collect();
    assert_eq!(
        on_disk, built_in,
        "shaders/ and skydome::shaders::SOURCES list different files"
    );
}

fn validate(name: &str, source: &str) -> naga::Module {
    let module = naga::front::wgsl::parse_str(source)
        .unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(source)));
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::empty(),
    )
    .validate(&module)
    .unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(source)));
    module
}

#[test]
fn every_entry_shader_validates_for_every_lut_format() {
    let mut count = 0;
    for name in entry_shaders() {
        for format in [StorageFormat::Rgba32Float, StorageFormat::Rgba16Float] {
            let f = format.wgsl_name();
            let (rule, nodes) = MultipleRule::new(8).define();
            let (probe, probe_nodes) = lighting_rule_define();
            // The LUT passes' variants with and without the band table, one with each format;
            // the band pass's three stages (the ground row, the first pass, a later one).
            let use_bands = if format == StorageFormat::Rgba32Float {
                "true"
            } else {
                "false"
            };
            let stages: &[&str] = if name.ends_with("multiple_bands.wgsl") {
                &["0", "1", "2"]
            } else {
                &["2"]
            };
            for stage in stages {
                let defines = [
                    (probe, probe_nodes.as_str()),
                    ("LUT_FORMAT", f),
                    ("CLOUD_FORMAT", f),
                    (rule, nodes.as_str()),
                    ("USE_BANDS", use_bands),
                    ("BAND_STAGE", stage),
                ];
                let source = assemble(name, &defines).unwrap();
                validate(name, &source);
                count += 1;
            }
        }
    }
    assert!(count >= 10, "only {count} shader variants validated");
}

#[test]
fn a_broken_include_or_placeholder_is_an_error() {
    let e = assemble("nope.wgsl", &[]).unwrap_err().to_string();
    assert!(e.contains("nope.wgsl"), "{e}");
    let e = assemble("hoffman/inscatter.wgsl", &[])
        .unwrap_err()
        .to_string();
    assert!(e.contains("LUT_FORMAT"), "{e}");
}

#[test]
fn atmosphere_params_layout_matches_the_rust_struct() {
    let source = assemble("probe/sky.wgsl", &[]).unwrap();
    let module = validate("probe/sky.wgsl", &source);
    let (_, ty) = module
        .types
        .iter()
        .find(|(_, t)| t.name.as_deref() == Some("AtmosphereParams"))
        .expect("AtmosphereParams in probe/sky.wgsl");
    let naga::TypeInner::Struct { members, span } = &ty.inner else {
        panic!("AtmosphereParams is not a struct");
    };
    assert_eq!(*span as usize, ATMOSPHERE_PARAMS_SIZE);
    for (name, offset) in atmosphere_params_offsets() {
        let member = members
            .iter()
            .find(|m| m.name.as_deref() == Some(name))
            .unwrap_or_else(|| panic!("WGSL AtmosphereParams has no `{name}`"));
        assert_eq!(member.offset as usize, offset, "offset of `{name}`");
    }
}

#[test]
fn preethams_daylight_constants_are_the_mirrors() {
    // The WGSL keeps the daylight basis at the channels and its luminous integrals as literals;
    // they must be the f64 model's (to f32's 7 digits).
    use skydome::model::preetham::{daylight_luminous_integrals, DAYLIGHT_AT_CHANNELS};
    let source = SOURCES
        .iter()
        .find(|(n, _)| *n == "common/preetham.wgsl")
        .unwrap()
        .1;
    let literal = |name: &str| -> [f64; 3] {
        let start = source
            .find(&format!("const {name}: vec3f = vec3f("))
            .unwrap_or_else(|| panic!("{name} is not in preetham.wgsl"));
        let rest = &source[start..];
        let args = &rest[rest.find("vec3f(").unwrap() + 6..rest.find(");").unwrap()];
        let v: Vec<f64> = args.split(',').map(|a| a.trim().parse().unwrap()).collect();
        [v[0], v[1], v[2]]
    };
    let luminous = daylight_luminous_integrals();
    for (name, want) in [
        ("PREETHAM_S0", DAYLIGHT_AT_CHANNELS[0]),
        ("PREETHAM_S1", DAYLIGHT_AT_CHANNELS[1]),
        ("PREETHAM_S2", DAYLIGHT_AT_CHANNELS[2]),
        ("PREETHAM_LUMINOUS", luminous),
    ] {
        let got = literal(name);
        for c in 0..3 {
            assert!(
                (got[c] - want[c]).abs() <= 1e-6 * want[c].abs().max(1.0),
                "{name}[{c}]: WGSL {} vs Rust {}",
                got[c],
                want[c]
            );
        }
    }
}

/// The members of the WGSL struct `name` in `shader` and its size, as naga lays them out.
fn wgsl_layout(shader: &str, name: &str) -> (Vec<(String, usize)>, usize) {
    let (rule, nodes) = MultipleRule::new(8).define();
    let (probe, probe_nodes) = lighting_rule_define();
    let f = StorageFormat::Rgba16Float.wgsl_name();
    let defines = [
        (probe, probe_nodes.as_str()),
        ("LUT_FORMAT", f),
        ("CLOUD_FORMAT", f),
        (rule, nodes.as_str()),
    ];
    let module = validate(shader, &assemble(shader, &defines).unwrap());
    let (_, ty) = module
        .types
        .iter()
        .find(|(_, t)| t.name.as_deref() == Some(name))
        .unwrap_or_else(|| panic!("{name} in {shader}"));
    let naga::TypeInner::Struct { members, span } = &ty.inner else {
        panic!("{name} is not a struct");
    };
    let members = members
        .iter()
        .map(|m| (m.name.clone().unwrap_or_default(), m.offset as usize))
        .collect();
    (members, *span as usize)
}

/// Asserts that the Rust struct has the WGSL struct of the same name, its size and, member by
/// member (padding aside), its offsets: the fields named are all the WGSL struct has. Returns
/// the name, for the check that no shared struct is left out.
macro_rules! same_layout {
    ($shader:literal, $rust:ty, [$($field:ident),* $(,)?]) => {{
        let path = stringify!($rust);
        let name = path.rsplit("::").next().unwrap().trim();
        let (members, span) = wgsl_layout($shader, name);
        assert_eq!(span, std::mem::size_of::<$rust>(), "size of {name}");
        let rust = [$((stringify!($field), std::mem::offset_of!($rust, $field))),*];
        let wgsl: Vec<_> = members.iter().filter(|(n, _)| !n.starts_with('_')).collect();
        assert_eq!(wgsl.len(), rust.len(), "{name}: {wgsl:?}");
        for ((field, offset), (wname, woffset)) in rust.iter().zip(&wgsl) {
            assert_eq!((*field, *offset), (wname.as_str(), *woffset), "{name}");
        }
        name.to_string()
    }};
}

/// Every define an entry shader takes, for rgba32float storage and the band passes' later
/// variant (the one that reads the band table).
fn rgba32_defines() -> Vec<(&'static str, String)> {
    let (rule, nodes) = MultipleRule::new(8).define();
    let (probe, probe_nodes) = lighting_rule_define();
    let f = StorageFormat::Rgba32Float.wgsl_name().to_string();
    vec![
        (probe, probe_nodes),
        ("LUT_FORMAT", f.clone()),
        ("CLOUD_FORMAT", f),
        (rule, nodes),
        ("USE_BANDS", "true".into()),
        ("BAND_STAGE", "2".into()),
    ]
}

/// The names of the structs the entry shaders bind as uniform or storage buffers (or arrays of
/// them): every one crosses from Rust to WGSL, so every one needs a Rust twin.
fn bound_structs() -> BTreeSet<String> {
    let owned = rgba32_defines();
    let defines: Vec<(&str, &str)> = owned.iter().map(|(k, v)| (*k, v.as_str())).collect();
    let mut names = BTreeSet::new();
    for shader in entry_shaders() {
        let module = validate(shader, &assemble(shader, &defines).unwrap());
        for (_, var) in module.global_variables.iter() {
            if !matches!(
                var.space,
                naga::AddressSpace::Uniform | naga::AddressSpace::Storage { .. }
            ) {
                continue;
            }
            let mut ty = &module.types[var.ty];
            if let naga::TypeInner::Array { base, .. } = ty.inner {
                ty = &module.types[base];
            }
            if let (naga::TypeInner::Struct { .. }, Some(name)) = (&ty.inner, &ty.name) {
                names.insert(name.clone());
            }
        }
    }
    names
}

#[test]
fn every_bound_struct_has_a_rust_twin_of_its_name_and_layout() {
    use skydome::clouds::CloudParams;
    use skydome::frame::aerial::AerialParams;
    use skydome::frame::lighting::SkyLighting;
    use skydome::frame::uniforms::{FrameParams, SkyLight};
    use skydome::passes::clouds::bake::CloudBakeParams;
    use skydome::passes::frame::lighting::LightingRows;
    use skydome::passes::frame::meter::MeterParams;
    use skydome::passes::frame::sky_slice::SliceLights;
    use skydome::passes::params::AtmosphereParams;
    use skydome::passes::probe::{sky::ProbeInput, ProbeOutput};
    let mut checked = BTreeSet::new();
    checked.insert(same_layout!(
        "frame/sky_dome.wgsl",
        FrameParams,
        [
            view_proj,
            sun,
            moon,
            ambient,
            ground_albedo,
            colour,
            exposure,
            cloud_height,
            cloud_tile,
            star_brightness,
            pixel_size,
            moon_angular_radius,
            dither_seed,
            far_depth,
            panorama_size,
            linear_max,
            panorama_horizon,
            panorama_sky,
            panorama_ground,
            icrs_from_enu,
            night_glow,
            planets,
            planet_colours,
            hosek_wilkie,
            ln_extinction_up,
        ]
    ));
    checked.insert(same_layout!(
        "frame/sky_dome.wgsl",
        SkyLight,
        [ambient, sun, moon, ln_extinction_up, colour, exposure]
    ));
    checked.insert(same_layout!(
        "frame/sky_dome.wgsl",
        CloudParams,
        [offsets01, offsets23, weights, size, layers, cover, sharpness, thickness]
    ));
    checked.insert(same_layout!(
        "clouds/bake.wgsl",
        CloudBakeParams,
        [
            base_cells,
            octaves,
            seeds,
            size,
            layers,
            interpolation,
            persistence
        ]
    ));
    // The slice pass and the probe's drawn path both declare it.
    for shader in ["frame/sky_slice.wgsl", "probe/sky_slice.wgsl"] {
        let (members, span) = wgsl_layout(shader, "SliceLights");
        assert_eq!(span, std::mem::size_of::<SliceLights>(), "{shader}");
        assert_eq!(members, [("sun".to_string(), 0), ("moon".to_string(), 16)]);
    }
    checked.insert("SliceLights".to_string());
    checked.insert(same_layout!("probe/sky.wgsl", ProbeInput, [view, sun]));
    checked.insert(same_layout!(
        "probe/sky.wgsl",
        ProbeOutput,
        [extinction, inscatter, radiance, sun_transmittance]
    ));
    checked.insert(same_layout!(
        "frame/lighting.wgsl",
        SkyLighting,
        [
            sh,
            sun,
            moon,
            sun_direction,
            moon_direction,
            horizontal,
            colour,
            exposure
        ]
    ));
    checked.insert(same_layout!(
        "frame/lighting.wgsl",
        LightingRows,
        [first_row]
    ));
    checked.insert(same_layout!(
        "frame/aerial.wgsl",
        AerialParams,
        [sun, moon, mu_horizon, size, slices, distance]
    ));
    checked.insert(same_layout!(
        "frame/meter.wgsl",
        MeterParams,
        [
            sun,
            moon,
            probes,
            colour,
            compensation,
            auto_exposure,
            night_glow,
            hosek_wilkie
        ]
    ));
    // AtmosphereParams: its members are checked one by one in
    // atmosphere_params_layout_matches_the_rust_struct; here its size under its own name.
    let (_, span) = wgsl_layout("hoffman/inscatter.wgsl", "AtmosphereParams");
    assert_eq!(span, std::mem::size_of::<AtmosphereParams>());
    checked.insert("AtmosphereParams".to_string());
    let bound = bound_structs();
    let missing: Vec<_> = bound.difference(&checked).collect();
    assert!(
        missing.is_empty(),
        "bound structs without a checked Rust twin: {missing:?}"
    );
    assert!(
        bound.len() >= 12,
        "only {} bound structs found",
        bound.len()
    );
}

/// The value of the WGSL constant `name` as naga reads `file` (a common file, parsed alone:
/// constants do not depend on includes).
fn wgsl_constant(file: &str, name: &str) -> f64 {
    let source = SOURCES.iter().find(|(n, _)| *n == file).unwrap().1;
    let source: String = source
        .lines()
        .filter(|l| l.starts_with("const ") || l.starts_with("override "))
        .filter(|l| !l.contains("{{"))
        .map(|l| format!("{l}\n"))
        .collect();
    let module = naga::front::wgsl::parse_str(&source)
        .unwrap_or_else(|e| panic!("{file}: {}", e.emit_to_string(&source)));
    let (_, constant) = module
        .constants
        .iter()
        .find(|(_, c)| c.name.as_deref() == Some(name))
        .unwrap_or_else(|| panic!("`const {name}` is not in {file}"));
    match module.global_expressions[constant.init] {
        naga::Expression::Literal(naga::Literal::F32(v)) => f64::from(v),
        naga::Expression::Literal(naga::Literal::U32(v)) => f64::from(v),
        ref e => panic!("{file}: {name} is not a literal: {e:?}"),
    }
}

/// The elements of the WGSL `const NAME = array<f32, N>(…)` (on one line) of `file`.
fn wgsl_array(file: &str, name: &str) -> Vec<f64> {
    let source = SOURCES.iter().find(|(n, _)| *n == file).unwrap().1;
    let line = source
        .lines()
        .find(|l| l.starts_with(&format!("const {name} = array<f32")))
        .unwrap_or_else(|| panic!("`const {name} = array<f32, N>(…)` is not in {file}"));
    let module = naga::front::wgsl::parse_str(line)
        .unwrap_or_else(|e| panic!("{file}: {}", e.emit_to_string(line)));
    let (_, constant) = module.constants.iter().next().unwrap();
    let naga::Expression::Compose { ref components, .. } = module.global_expressions[constant.init]
    else {
        panic!("{file}: {name} is not an array of literals");
    };
    components
        .iter()
        .map(|&c| match module.global_expressions[c] {
            naga::Expression::Literal(naga::Literal::F32(v)) => f64::from(v),
            naga::Expression::Literal(naga::Literal::AbstractFloat(v)) => v,
            naga::Expression::Literal(naga::Literal::AbstractInt(v)) => v as f64,
            ref e => panic!("{file}: an element of {name} is not a literal: {e:?}"),
        })
        .collect()
}

#[test]
fn every_wgsl_table_with_a_rust_twin_has_its_values() {
    // The clamped cosine's zonal bands: a table the mirror computes (factorials, square roots)
    // and the shaders hold as literals, to f32's precision.
    use skydome::model::bands::zonal_irradiance;
    let pairs = [(
        "common/bands.wgsl",
        "ZONAL_IRRADIANCE",
        zonal_irradiance().to_vec(),
    )];
    for (file, name, rust) in pairs {
        let wgsl = wgsl_array(file, name);
        assert_eq!(wgsl.len(), rust.len(), "{file}: {name}'s length");
        for (i, (w, r)) in wgsl.iter().zip(&rust).enumerate() {
            assert!(
                (w - r).abs() <= 1e-7 * r.abs(),
                "{file}: {name}[{i}] = {w}, the Rust mirror has {r}"
            );
        }
    }
}

#[test]
fn every_wgsl_constant_with_a_rust_twin_has_its_value() {
    // One value, two languages: each WGSL constant read by naga against the Rust constant the
    // CPU mirror uses, to f32's precision.
    use skydome::frame::exposure::MOON_ALBEDO;
    use skydome::frame::shading::{CLOUD_G, LIMB_DARKENING};
    use skydome::lut::mapping::TWILIGHT_DEPTH;
    use skydome::model::bands::{MAX_BAND, MAX_COEFFICIENTS};
    use skydome::model::physical::{OZONE_CENTER, OZONE_HALF_WIDTH};
    let pairs = [
        ("common/shading.wgsl", "MOON_ALBEDO", MOON_ALBEDO),
        ("common/shading.wgsl", "LIMB_DARKENING", LIMB_DARKENING),
        (
            "common/stars.wgsl",
            "PSF_WIDTH",
            skydome::stars::field::PSF_WIDTH,
        ),
        (
            "common/stars.wgsl",
            "RATIO_STOPS",
            skydome::stars::field::RATIO_STOPS,
        ),
        (
            "frame/sprites.wgsl",
            "STAR_REACH",
            skydome::passes::frame::sprites::STAR_REACH,
        ),
        (
            "common/stars.wgsl",
            "STAR_TABLE_WIDTH",
            f64::from(skydome::stars::field::TABLE_WIDTH),
        ),
        ("common/shading.wgsl", "CLOUD_G", CLOUD_G),
        (
            "common/display.wgsl",
            "SRGB_STEP_A",
            skydome::frame::display::SRGB_STEP_A,
        ),
        (
            "common/display.wgsl",
            "SRGB_STEP_B",
            skydome::frame::display::SRGB_STEP_B,
        ),
        ("common/mapping.wgsl", "TWILIGHT_DEPTH", TWILIGHT_DEPTH),
        ("common/physical.wgsl", "OZONE_CENTER", OZONE_CENTER),
        ("common/physical.wgsl", "OZONE_HALF_WIDTH", OZONE_HALF_WIDTH),
        ("common/bands.wgsl", "MAX_FIELD_BAND", MAX_BAND as f64),
        (
            "common/bands.wgsl",
            "MAX_BAND_COEFFICIENTS",
            MAX_COEFFICIENTS as f64,
        ),
        ("common/phase.wgsl", "PI", std::f64::consts::PI),
    ];
    for (file, name, rust) in pairs {
        let wgsl = wgsl_constant(file, name);
        assert!(
            (wgsl - rust).abs() <= 1e-7 * rust.abs(),
            "{file}: {name} = {wgsl}, the Rust mirror has {rust}"
        );
    }
}

/// What a WGSL global bound in a group is, in the terms of [`Kind`], as naga reads it: the
/// address space or the handle's type, and for a float texture whether a sampler filters it.
fn wgsl_kind(
    module: &naga::Module,
    info: &naga::valid::ModuleInfo,
    handle: naga::Handle<naga::GlobalVariable>,
) -> String {
    let var = &module.global_variables[handle];
    match (var.space, &module.types[var.ty].inner) {
        (naga::AddressSpace::Uniform, _) => "uniform".into(),
        (naga::AddressSpace::Storage { access }, _) => {
            format!(
                "storage read_only={}",
                !access.contains(naga::StorageAccess::STORE)
            )
        }
        (_, naga::TypeInner::Sampler { comparison: false }) => "sampler".into(),
        (
            _,
            naga::TypeInner::Image {
                dim: naga::ImageDimension::D2,
                arrayed: false,
                class,
            },
        ) => match class {
            naga::ImageClass::Sampled {
                kind: naga::ScalarKind::Float,
                multi: false,
            } => {
                let sampled = (0..module.entry_points.len()).any(|i| {
                    info.get_entry_point(i)
                        .sampling_set
                        .iter()
                        .any(|k| k.image == handle)
                });
                if sampled {
                    "filterable texture"
                } else {
                    "texture"
                }
                .into()
            }
            naga::ImageClass::Sampled {
                kind: naga::ScalarKind::Uint,
                multi: false,
            } => "uint texture".into(),
            naga::ImageClass::Storage { access, .. }
                if access.contains(naga::StorageAccess::STORE) =>
            {
                "storage texture".into()
            }
            other => format!("{other:?}"),
        },
        (space, ty) => format!("{space:?} {ty:?}"),
    }
}

#[test]
fn every_bind_group_table_is_its_shaders_declaration() {
    // Each pass binds by the names of its table (skydome::passes::ALL), so its table must be
    // what the shader declares: the same names at the same bindings (0, 1, … with no gaps),
    // each of the kind the table says — a sampled texture filterable exactly where a sampler
    // reads it (naga's sampling analysis, through the functions it is passed to).
    use skydome::gpu::bindings::Kind;
    let owned = rgba32_defines();
    let defines: Vec<(&str, &str)> = owned.iter().map(|(k, v)| (*k, v.as_str())).collect();
    let mut checked = 0;
    for table in skydome::passes::ALL {
        let source = assemble(table.shader, &defines).unwrap();
        let module = naga::front::wgsl::parse_str(&source).unwrap();
        let info = naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::all(),
        )
        .validate(&module)
        .unwrap();
        let mut declared: Vec<(u32, String, String)> = module
            .global_variables
            .iter()
            .filter_map(|(h, var)| {
                let b = var.binding.as_ref()?;
                (b.group == table.group).then(|| {
                    let name = var.name.clone().unwrap_or_default();
                    (b.binding, name, wgsl_kind(&module, &info, h))
                })
            })
            .collect();
        declared.sort();
        let want: Vec<(u32, String, String)> = (0u32..)
            .zip(table.entries)
            .map(|(i, (name, kind))| {
                let kind = match kind {
                    Kind::Uniform | Kind::DynamicUniform(_) => "uniform".to_string(),
                    Kind::Storage { read_only } => format!("storage read_only={read_only}"),
                    Kind::Texture => "texture".into(),
                    Kind::FilterableTexture => "filterable texture".into(),
                    Kind::UintTexture => "uint texture".into(),
                    Kind::StorageTexture => "storage texture".into(),
                    Kind::Sampler => "sampler".into(),
                };
                (i, name.to_string(), kind)
            })
            .collect();
        assert_eq!(
            declared, want,
            "{} group {}: the shader declares (left), the table says (right)",
            table.shader, table.group
        );
        checked += 1;
    }
    assert!(checked >= 20, "only {checked} tables");
}
