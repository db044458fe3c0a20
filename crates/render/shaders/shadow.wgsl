// Depth-only pass from the light: the robot's triangles into the shadow map.

struct Globals {
    clip_from_world: mat4x4<f32>,
    light_clip_from_world: mat4x4<f32>,
    eye_world: vec4<f32>,
    light_direction: vec4<f32>,
    params: vec4<f32>,
};

@group(0) @binding(0) var<uniform> globals: Globals;

@vertex
fn vs_shadow(@location(0) position: vec3<f32>) -> @builtin(position) vec4<f32> {
    return globals.light_clip_from_world * vec4<f32>(position, 1.0);
}
