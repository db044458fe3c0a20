// egui's meshes: premultiplied, gamma-encoded vertex colours times an Rgba8Unorm texture.
//
// Deliberately minimal. egui-wgpu's own shader also carries a "predictable texture filtering" path (four
// textureLoads with integer wrap arithmetic) behind a uniform branch; Mesa's llvmpipe/lavapipe execute both sides
// of such a branch under a mask, so that dead path cost about 30 ms per 1280×800 frame on this project's CI
// machine. Here each target kind gets its own entry point instead of a branch.

struct Locals {
    screen_size_points: vec2<f32>,
    padding: vec2<f32>,
};
@group(0) @binding(0) var<uniform> locals: Locals;
@group(1) @binding(0) var texture_color: texture_2d<f32>;
@group(1) @binding(1) var texture_sampler: sampler;

struct VertexOut {
    @builtin(position) position: vec4<f32>,
    @location(0) uv: vec2<f32>,
    @location(1) color: vec4<f32>, // premultiplied, gamma-encoded
};

@vertex
fn vs_main(
    @location(0) position_points: vec2<f32>,
    @location(1) uv: vec2<f32>,
    @location(2) color: vec4<f32>,
) -> VertexOut {
    var out: VertexOut;
    out.position = vec4<f32>(
        2.0 * position_points.x / locals.screen_size_points.x - 1.0,
        1.0 - 2.0 * position_points.y / locals.screen_size_points.y,
        0.0,
        1.0,
    );
    out.uv = uv;
    out.color = color;
    return out;
}

// For targets without sRGB encoding: blend in gamma space, as egui's colours are designed for.
@fragment
fn fs_gamma_target(in: VertexOut) -> @location(0) vec4<f32> {
    return in.color * textureSample(texture_color, texture_sampler, in.uv);
}

fn linear_from_gamma(srgb: vec3<f32>) -> vec3<f32> {
    let lower = srgb / 12.92;
    let higher = pow((srgb + 0.055) / 1.055, vec3<f32>(2.4));
    return select(higher, lower, srgb < vec3<f32>(0.04045));
}

// For sRGB targets (the offscreen frames): the hardware encodes, so hand it linear colour.
@fragment
fn fs_srgb_target(in: VertexOut) -> @location(0) vec4<f32> {
    let gamma = in.color * textureSample(texture_color, texture_sampler, in.uv);
    return vec4<f32>(linear_from_gamma(gamma.rgb), gamma.a);
}
