// What a probe gives per direction (probe/sky.wgsl, probe/sky_slice.wgsl); keep in sync with
// `ProbeOutput` in src/passes/probe/mod.rs (checked by tests/shader_validation.rs).
struct ProbeOutput {
    extinction: vec4f,
    inscatter: vec4f,
    radiance: vec4f,
    sun_transmittance: vec4f,
}
