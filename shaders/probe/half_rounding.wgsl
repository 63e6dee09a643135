// How this device rounds f32 to f16 when it stores into an rgba16float texture (WebGPU and
// Vulkan leave it to the implementation): src/gpu/readback.rs writes 1 + 3/4 of an f16 step,
// which rounds to 1 + 1 step to nearest and to 1 toward zero.
@group(0) @binding(0) var<uniform> value: vec4f;
@group(0) @binding(1) var out: texture_storage_2d<rgba16float, write>;

@compute @workgroup_size(1)
fn main() {
    textureStore(out, vec2i(0, 0), value);
}
