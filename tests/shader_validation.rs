//! Every WGSL file validates with naga after the same include resolution the runtime uses, and
//! the uniform structs agree with their Rust mirrors. No GPU needed.

use std::collections::BTreeSet;
use std::path::Path;

use skydome::format::StorageFormat;
use skydome::gpu::uniforms::{atmosphere_uniform_offsets, ATMOSPHERE_UNIFORMS_SIZE};
use skydome::model::quadrature::MultipleRule;
use skydome::render::lighting::probe_rule_define;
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
            let (probe, probe_nodes) = probe_rule_define();
            // The band pass's two variants (its first pass reads Ψ), one with each format.
            let use_bands = if format == StorageFormat::Rgba32Float {
                "true"
            } else {
                "false"
            };
            let defines = [
                (probe, probe_nodes.as_str()),
                ("LUT_FORMAT", f),
                ("CLOUD_FORMAT", f),
                (rule, nodes.as_str()),
                ("USE_BANDS", use_bands),
            ];
            let source = assemble(name, &defines).unwrap();
            validate(name, &source);
            count += 1;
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
    assert_eq!(*span as usize, ATMOSPHERE_UNIFORMS_SIZE);
    for (name, offset) in atmosphere_uniform_offsets() {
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
    let (probe, probe_nodes) = probe_rule_define();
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

/// Asserts that the Rust struct has the WGSL struct's size and, member by member (padding
/// aside), its offsets: the fields named are all the WGSL struct has.
macro_rules! same_layout {
    ($shader:literal, $wgsl:literal, $rust:ty, [$($field:ident),* $(,)?]) => {{
        let (members, span) = wgsl_layout($shader, $wgsl);
        assert_eq!(span, std::mem::size_of::<$rust>(), "size of {}", $wgsl);
        let rust = [$((stringify!($field), std::mem::offset_of!($rust, $field))),*];
        let wgsl: Vec<_> = members.iter().filter(|(n, _)| !n.starts_with('_')).collect();
        assert_eq!(wgsl.len(), rust.len(), "{}: {wgsl:?}", $wgsl);
        for ((name, offset), (wname, woffset)) in rust.iter().zip(&wgsl) {
            assert_eq!((*name, *offset), (wname.as_str(), *woffset), "{}", $wgsl);
        }
    }};
}

#[test]
fn every_uniform_struct_has_its_wgsl_layout() {
    use skydome::gpu::uniforms::{CloudBakeUniforms, CloudShadeUniforms, SliceUniforms};
    use skydome::render::uniforms::{FrameUniforms, MeterUniforms, SkyLightUniforms};
    same_layout!(
        "frame/sky_dome.wgsl",
        "FrameParams",
        FrameUniforms,
        [
            view_proj,
            sun,
            moon,
            ambient,
            ground_albedo,
            colour,
            exposure,
            output,
            cloud_height,
            cloud_tile,
            pixel_radius,
            star_brightness,
            moon_angular_radius,
            dither_seed,
            far_depth,
            panorama_size,
            tone_map,
        ]
    );
    same_layout!(
        "frame/sky_dome.wgsl",
        "SkyLight",
        SkyLightUniforms,
        [ambient, sun, moon, colour, exposure]
    );
    same_layout!(
        "frame/sky_dome.wgsl",
        "CloudParams",
        CloudShadeUniforms,
        [offsets01, offsets23, weights, size, layers, cover, sharpness, thickness]
    );
    same_layout!(
        "clouds/bake.wgsl",
        "CloudBakeParams",
        CloudBakeUniforms,
        [
            base_cells,
            octaves,
            seeds,
            size,
            layers,
            interpolation,
            persistence
        ]
    );
    same_layout!(
        "frame/sky_slice.wgsl",
        "SliceLights",
        SliceUniforms,
        [sun, moon]
    );
    same_layout!(
        "probe/sky_slice.wgsl",
        "ProbeLights",
        SliceUniforms,
        [sun, moon]
    );
    same_layout!(
        "probe/sky.wgsl",
        "ProbeOutput",
        skydome::gpu::ProbeResult,
        [extinction, inscatter, radiance, sun_transmittance]
    );
    same_layout!(
        "frame/lighting.wgsl",
        "SkyLighting",
        skydome::render::lighting::SkyLighting,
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
    );
    same_layout!(
        "frame/lighting.wgsl",
        "ProbeRows",
        skydome::render::lighting::ProbeRows,
        [first_row]
    );
    same_layout!(
        "frame/aerial.wgsl",
        "AerialParams",
        skydome::render::aerial::AerialUniforms,
        [sun, moon, mu_horizon, size, slices, distance]
    );
    same_layout!(
        "frame/meter.wgsl",
        "MeterParams",
        MeterUniforms,
        [sun, moon, probes, colour, compensation, auto_exposure]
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

#[test]
fn every_wgsl_constant_with_a_rust_twin_has_its_value() {
    // One value, two languages: each WGSL constant read by naga against the Rust constant the
    // CPU mirror uses, to f32's precision.
    use skydome::lut::mapping::TWILIGHT_DEPTH;
    use skydome::model::bands::COEFFICIENTS;
    use skydome::model::physical::{OZONE_CENTER, OZONE_HALF_WIDTH};
    use skydome::render::exposure::MOON_ALBEDO;
    use skydome::render::shading::{CLOUD_G, LIMB_DARKENING, STAR_CELLS, STAR_DENSITY};
    use skydome::render::uniforms::STAR_MAG0;
    let pairs = [
        ("common/shading.wgsl", "MOON_ALBEDO", MOON_ALBEDO),
        ("common/shading.wgsl", "LIMB_DARKENING", LIMB_DARKENING),
        ("common/shading.wgsl", "STAR_CELLS", STAR_CELLS),
        ("common/shading.wgsl", "STAR_DENSITY", STAR_DENSITY),
        ("common/shading.wgsl", "STAR_MAG0", STAR_MAG0),
        ("common/shading.wgsl", "CLOUD_G", CLOUD_G),
        ("common/mapping.wgsl", "TWILIGHT_DEPTH", TWILIGHT_DEPTH),
        ("common/physical.wgsl", "OZONE_CENTER", OZONE_CENTER),
        ("common/physical.wgsl", "OZONE_HALF_WIDTH", OZONE_HALF_WIDTH),
        (
            "common/bands.wgsl",
            "BAND_COEFFICIENTS",
            COEFFICIENTS as f64,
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
    let (rule, nodes) = MultipleRule::new(8).define();
    let (probe, probe_nodes) = probe_rule_define();
    let f = StorageFormat::Rgba32Float.wgsl_name();
    let defines = [
        (probe, probe_nodes.as_str()),
        ("LUT_FORMAT", f),
        ("CLOUD_FORMAT", f),
        (rule, nodes.as_str()),
        ("USE_BANDS", "true"),
    ];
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
