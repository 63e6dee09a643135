// One triangle that covers the target: the vertex stage of the passes that write a texture
// texel by texel (clouds/mix.wgsl, frame/panorama.wgsl), where the fragment's position is the
// texel's centre.
@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f {
    let corner = vec2f(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4f(corner * 2.0 - 1.0, 0.0, 1.0);
}
