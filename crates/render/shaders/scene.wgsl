// The lit scene: robot, plane with its metric grid, overlays, ghost. One vertex format for everything; the
// `material` attribute picks the shading (0 lit, 1 grid plane, 2 unlit). The parts of the plane no shadow
// reaches have their own entry points (`vs_plane`, `fs_plane`): on the software rasterisers a fragment pays for
// every value interpolated and every shadow lookup, and those pieces cover most of the picture.

struct Globals {
    clip_from_world: mat4x4<f32>,
    light_clip_from_world: mat4x4<f32>,
    eye_world: vec4<f32>,
    light_direction: vec4<f32>, // direction the light travels, world
    params: vec4<f32>,          // x: 1 / shadow map size, y: minor grid fade distance (m), z: the plane's
                                // light factor where unshadowed (it is flat), w: ambient light factor
};

// True for plain 8-bit targets, which hold gamma-encoded colour (the shader encodes); false for sRGB targets
// (the hardware encodes). A pipeline constant: the software rasterisers would run both sides of a branch.
override GAMMA_OUTPUT: bool = false;

@group(0) @binding(0) var<uniform> globals: Globals;
@group(0) @binding(1) var shadow_map: texture_depth_2d;
@group(0) @binding(2) var shadow_sampler: sampler_comparison;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec4<f32>,
    @location(3) uv: vec2<f32>,
    @location(4) material: u32,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec4<f32>,
    @location(3) uv: vec2<f32>,
    @location(4) @interpolate(flat) material: u32,
};

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    var out: VertexOut;
    out.clip = globals.clip_from_world * vec4<f32>(v.position, 1.0);
    out.world = v.position;
    out.normal = v.normal;
    out.color = v.color;
    out.uv = v.uv;
    out.material = v.material;
    return out;
}

// Fraction of light reaching `world` (1 = lit).
fn shadow_factor(world: vec3<f32>) -> f32 {
    let p = globals.light_clip_from_world * vec4<f32>(world, 1.0);
    let ndc = p.xyz / p.w;
    let uv = vec2<f32>(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5);
    if (uv.x < 0.0 || uv.x > 1.0 || uv.y < 0.0 || uv.y > 1.0 || ndc.z > 1.0) {
        return 1.0;
    }
    // One comparison tap with linear filtering is a 2×2 PCF in hardware (and in llvmpipe).
    return textureSampleCompareLevel(shadow_map, shadow_sampler, uv, ndc.z - 0.0015);
}

// Anti-aliased grid line coverage for lines every `spacing` metres, `width_px` wide on screen.
fn grid_line(uv: vec2<f32>, spacing: f32, width_px: f32, fw: vec2<f32>) -> f32 {
    let g = uv / spacing;
    let d = abs(fract(g - 0.5) - 0.5) / max(fw / spacing, vec2<f32>(1e-6));
    let line = min(d.x, d.y);
    return 1.0 - clamp(line - 0.5 * width_px + 0.5, 0.0, 1.0);
}

// The plane's colour with its grid: 1 m and 0.25 m lines (the fine ones fade with distance), the x axis red
// and the y axis green. `fw` is fwidth(uv).
fn grid_color(base: vec3<f32>, uv: vec2<f32>, world: vec3<f32>, fw: vec2<f32>) -> vec3<f32> {
    let major = grid_line(uv, 1.0, 1.6, fw);
    let distance = length(world - globals.eye_world.xyz);
    let fade = clamp(1.0 - distance / globals.params.y, 0.0, 1.0);
    let minor = grid_line(uv, 0.25, 1.0, fw) * fade * 0.5;
    let axis_x = 1.0 - clamp(abs(uv.y) / max(fw.y, 1e-6) - 1.0, 0.0, 1.0);
    let axis_y = 1.0 - clamp(abs(uv.x) / max(fw.x, 1e-6) - 1.0, 0.0, 1.0);
    var rgb = base;
    rgb = mix(rgb, vec3<f32>(0.30, 0.32, 0.36), max(minor, 0.0));
    rgb = mix(rgb, vec3<f32>(0.10, 0.11, 0.13), major * 0.8);
    rgb = mix(rgb, vec3<f32>(0.55, 0.05, 0.05), axis_x);
    rgb = mix(rgb, vec3<f32>(0.05, 0.35, 0.05), axis_y);
    return rgb;
}

// Linear colour of a fragment.
fn shade(in: VertexOut) -> vec4<f32> {
    // Derivatives first, in uniform control flow.
    let fw = fwidth(in.uv);
    var base = in.color;
    if (in.material == 2u) {
        return base;
    }
    if (in.material == 1u) {
        base = vec4<f32>(grid_color(base.rgb, in.uv, in.world, fw), base.a);
    }
    var n = normalize(in.normal);
    if (dot(n, globals.eye_world.xyz - in.world) < 0.0) {
        n = -n;
    }
    let diffuse = max(dot(n, -globals.light_direction.xyz), 0.0);
    let lit = shadow_factor(in.world);
    let ambient = globals.params.w;
    let shade = ambient + (1.0 - ambient) * diffuse * lit;
    return vec4<f32>(base.rgb * shade, base.a);
}

fn gamma_from_linear(rgb: vec3<f32>) -> vec3<f32> {
    let lower = rgb * 12.92;
    let higher = 1.055 * pow(rgb, vec3<f32>(1.0 / 2.4)) - 0.055;
    return select(higher, lower, rgb < vec3<f32>(0.0031308));
}

// The colour written: linear for sRGB targets, gamma-encoded for plain 8-bit ones.
fn target_color(linear: vec4<f32>) -> vec4<f32> {
    if (GAMMA_OUTPUT) {
        return vec4<f32>(gamma_from_linear(max(linear.rgb, vec3<f32>(0.0))), linear.a);
    }
    return linear;
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    return target_color(shade(in));
}

// The plane where no shadow reaches: flat, so its light factor is one number (`globals.params.z`); only the
// position and the plane coordinates are interpolated.
struct PlaneOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) uv: vec2<f32>,
    @location(2) @interpolate(flat) color: vec4<f32>,
};

@vertex
fn vs_plane(v: VertexIn) -> PlaneOut {
    var out: PlaneOut;
    out.clip = globals.clip_from_world * vec4<f32>(v.position, 1.0);
    out.world = v.position;
    out.uv = v.uv;
    out.color = v.color;
    return out;
}

@fragment
fn fs_plane(in: PlaneOut) -> @location(0) vec4<f32> {
    let fw = fwidth(in.uv);
    let rgb = grid_color(in.color.rgb, in.uv, in.world, fw) * globals.params.z;
    return target_color(vec4<f32>(rgb, in.color.a));
}
