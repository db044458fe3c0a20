//! The wgpu renderer: a shadow pass and a lit, multisampled scene pass, into any [`wgpu::TextureView`].
//!
//! The window loop and the offscreen harness call the same [`Renderer::render`].

use glam::{Mat4, Vec3};
use mecanum_scene::mesh::Vertex;
use mecanum_scene::scene::{AMBIENT, FrameScene, SHADOW_MAP_SIZE};

/// The depth buffer format of the scene pass.
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

#[repr(C)]
#[derive(Debug, Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Globals {
    clip_from_world: [[f32; 4]; 4],
    light_clip_from_world: [[f32; 4]; 4],
    eye_world: [f32; 4],
    light_direction: [f32; 4],
    params: [f32; 4],
}

struct Targets {
    size: (u32, u32),
    msaa_view: Option<wgpu::TextureView>,
    depth_view: wgpu::TextureView,
}

/// Draws [`FrameScene`]s.
pub struct Renderer {
    device: wgpu::Device,
    queue: wgpu::Queue,
    color_format: wgpu::TextureFormat,
    msaa_samples: u32,
    scene_pipeline: wgpu::RenderPipeline,
    /// The plane beyond the shadow's reach (`vs_plane`/`fs_plane`).
    plane_pipeline: wgpu::RenderPipeline,
    ghost_pipeline: wgpu::RenderPipeline,
    shadow_pipeline: wgpu::RenderPipeline,
    globals_buffer: wgpu::Buffer,
    scene_bind_group: wgpu::BindGroup,
    shadow_bind_group: wgpu::BindGroup,
    shadow_view: wgpu::TextureView,
    vertex_buffer: wgpu::Buffer,
    vertex_capacity: u64,
    targets: Option<Targets>,
    staging: Vec<Vertex>,
}

const VERTEX_ATTRIBUTES: [wgpu::VertexAttribute; 5] = wgpu::vertex_attr_array![
    0 => Float32x3, 1 => Float32x3, 2 => Float32x4, 3 => Float32x2, 4 => Uint32
];
const POSITION_ONLY: [wgpu::VertexAttribute; 1] = wgpu::vertex_attr_array![0 => Float32x3];

impl Renderer {
    /// Creates pipelines for targets of `color_format` with `msaa_samples` (1 or 4).
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        color_format: wgpu::TextureFormat,
        msaa_samples: u32,
    ) -> Self {
        let scene_shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("scene.wgsl"),
            source: wgpu::ShaderSource::Wgsl(include_str!("../shaders/scene.wgsl").into()),
        });
        let shadow_shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("shadow.wgsl"),
            source: wgpu::ShaderSource::Wgsl(include_str!("../shaders/shadow.wgsl").into()),
        });
        let globals_buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("globals"),
            size: std::mem::size_of::<Globals>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let shadow_texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("shadow map"),
            size: wgpu::Extent3d {
                width: SHADOW_MAP_SIZE,
                height: SHADOW_MAP_SIZE,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: DEPTH_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        });
        let shadow_view = shadow_texture.create_view(&wgpu::TextureViewDescriptor::default());
        let shadow_sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("shadow sampler"),
            address_mode_u: wgpu::AddressMode::ClampToEdge,
            address_mode_v: wgpu::AddressMode::ClampToEdge,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            compare: Some(wgpu::CompareFunction::LessEqual),
            ..Default::default()
        });
        let uniform_entry = wgpu::BindGroupLayoutEntry {
            binding: 0,
            visibility: wgpu::ShaderStages::VERTEX | wgpu::ShaderStages::FRAGMENT,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        };
        let scene_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("scene"),
            entries: &[
                uniform_entry,
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Depth,
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 2,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Comparison),
                    count: None,
                },
            ],
        });
        let shadow_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("shadow"),
            entries: &[uniform_entry],
        });
        let scene_bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("scene"),
            layout: &scene_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: globals_buffer.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(&shadow_view),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::Sampler(&shadow_sampler),
                },
            ],
        });
        let shadow_bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("shadow"),
            layout: &shadow_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: globals_buffer.as_entire_binding(),
            }],
        });
        let scene_pipeline_layout =
            device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("scene"),
                bind_group_layouts: &[Some(&scene_layout)],
                immediate_size: 0,
            });
        let shadow_pipeline_layout =
            device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("shadow"),
                bind_group_layouts: &[Some(&shadow_layout)],
                immediate_size: 0,
            });
        let stride = std::mem::size_of::<Vertex>() as u64;
        let vertex_layout = [Some(wgpu::VertexBufferLayout {
            array_stride: stride,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &VERTEX_ATTRIBUTES,
        })];
        let primitive = wgpu::PrimitiveState {
            topology: wgpu::PrimitiveTopology::TriangleList,
            cull_mode: None,
            ..Default::default()
        };
        let gamma_output = [(
            "GAMMA_OUTPUT",
            if color_format.is_srgb() { 0.0 } else { 1.0 },
        )];
        let scene_pipeline_for = |blend: Option<wgpu::BlendState>,
                                  depth_write: bool,
                                  [vs, fs]: [&str; 2],
                                  label: &str| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(label),
                layout: Some(&scene_pipeline_layout),
                vertex: wgpu::VertexState {
                    module: &scene_shader,
                    entry_point: Some(vs),
                    compilation_options: Default::default(),
                    buffers: &vertex_layout,
                },
                primitive,
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: DEPTH_FORMAT,
                    depth_write_enabled: Some(depth_write),
                    depth_compare: Some(wgpu::CompareFunction::LessEqual),
                    stencil: Default::default(),
                    bias: Default::default(),
                }),
                multisample: wgpu::MultisampleState {
                    count: msaa_samples,
                    ..Default::default()
                },
                fragment: Some(wgpu::FragmentState {
                    module: &scene_shader,
                    entry_point: Some(fs),
                    compilation_options: wgpu::PipelineCompilationOptions {
                        constants: &gamma_output,
                        ..Default::default()
                    },
                    targets: &[Some(wgpu::ColorTargetState {
                        format: color_format,
                        blend,
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        let main = ["vs_main", "fs_main"];
        let scene_pipeline = scene_pipeline_for(None, true, main, "scene");
        let plane_pipeline =
            scene_pipeline_for(None, true, ["vs_plane", "fs_plane"], "plane, unshadowed");
        let ghost_pipeline =
            scene_pipeline_for(Some(wgpu::BlendState::ALPHA_BLENDING), false, main, "ghost");
        let shadow_vertex_layout = [Some(wgpu::VertexBufferLayout {
            array_stride: stride,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &POSITION_ONLY,
        })];
        let shadow_pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("shadow"),
            layout: Some(&shadow_pipeline_layout),
            vertex: wgpu::VertexState {
                module: &shadow_shader,
                entry_point: Some("vs_shadow"),
                compilation_options: Default::default(),
                buffers: &shadow_vertex_layout,
            },
            primitive,
            depth_stencil: Some(wgpu::DepthStencilState {
                format: DEPTH_FORMAT,
                depth_write_enabled: Some(true),
                depth_compare: Some(wgpu::CompareFunction::LessEqual),
                stencil: Default::default(),
                bias: wgpu::DepthBiasState {
                    constant: 2,
                    slope_scale: 2.0,
                    clamp: 0.0,
                },
            }),
            multisample: Default::default(),
            fragment: None,
            multiview_mask: None,
            cache: None,
        });
        let vertex_capacity = 1 << 20;
        let vertex_buffer = Self::vertex_buffer(device, vertex_capacity);
        Self {
            device: device.clone(),
            queue: queue.clone(),
            color_format,
            msaa_samples,
            scene_pipeline,
            plane_pipeline,
            ghost_pipeline,
            shadow_pipeline,
            globals_buffer,
            scene_bind_group,
            shadow_bind_group,
            shadow_view,
            vertex_buffer,
            vertex_capacity,
            targets: None,
            staging: Vec::new(),
        }
    }

    fn vertex_buffer(device: &wgpu::Device, size: u64) -> wgpu::Buffer {
        device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("vertices"),
            size,
            usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        })
    }

    /// The colour format this renderer draws into.
    pub fn color_format(&self) -> wgpu::TextureFormat {
        self.color_format
    }

    /// MSAA sample count.
    pub fn msaa_samples(&self) -> u32 {
        self.msaa_samples
    }

    fn ensure_targets(&mut self, size: (u32, u32)) {
        if self.targets.as_ref().is_some_and(|t| t.size == size) {
            return;
        }
        let extent = wgpu::Extent3d {
            width: size.0,
            height: size.1,
            depth_or_array_layers: 1,
        };
        let texture = |format, label| {
            self.device
                .create_texture(&wgpu::TextureDescriptor {
                    label: Some(label),
                    size: extent,
                    mip_level_count: 1,
                    sample_count: self.msaa_samples,
                    dimension: wgpu::TextureDimension::D2,
                    format,
                    usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                    view_formats: &[],
                })
                .create_view(&wgpu::TextureViewDescriptor::default())
        };
        let msaa_view = (self.msaa_samples > 1).then(|| texture(self.color_format, "msaa colour"));
        let depth_view = texture(DEPTH_FORMAT, "depth");
        self.targets = Some(Targets {
            size,
            msaa_view,
            depth_view,
        });
    }

    /// Records the frame into `encoder`, drawing into `view` of `size` pixels (the format given at creation).
    pub fn render(
        &mut self,
        encoder: &mut wgpu::CommandEncoder,
        view: &wgpu::TextureView,
        size: (u32, u32),
        scene: &FrameScene,
    ) {
        self.ensure_targets(size);
        let aspect = size.0 as f32 / size.1.max(1) as f32;
        let light = scene.light_direction.normalize_or(Vec3::NEG_Z);
        let up = if light.cross(Vec3::Z).length() < 1e-3 {
            Vec3::Y
        } else {
            Vec3::Z
        };
        let h = scene.shadow_half_extent_m;
        let light_view =
            Mat4::look_at_rh(scene.shadow_center - light * 20.0, scene.shadow_center, up);
        let light_clip = Mat4::orthographic_rh(-h, h, -h, h, 0.1, 40.0) * light_view;
        let globals = Globals {
            clip_from_world: scene.camera.clip_from_world(aspect).to_cols_array_2d(),
            light_clip_from_world: light_clip.to_cols_array_2d(),
            eye_world: scene.camera.eye.extend(1.0).to_array(),
            light_direction: light.extend(0.0).to_array(),
            params: [
                1.0 / SHADOW_MAP_SIZE as f32,
                14.0,
                unshadowed_plane_light(scene, light),
                AMBIENT,
            ],
        };
        self.queue
            .write_buffer(&self.globals_buffer, 0, bytemuck::bytes_of(&globals));
        self.staging.clear();
        let mut ranges: [std::ops::Range<u32>; 5] = std::array::from_fn(|_| 0..0);
        for (k, mesh) in [
            &scene.plane_unshadowed,
            &scene.plane,
            &scene.overlay,
            &scene.robot,
            &scene.ghost,
        ]
        .into_iter()
        .enumerate()
        {
            let start = self.staging.len() as u32;
            self.staging.extend_from_slice(&mesh.vertices);
            ranges[k] = start..self.staging.len() as u32;
        }
        let bytes: &[u8] = bytemuck::cast_slice(&self.staging);
        if bytes.len() as u64 > self.vertex_capacity {
            self.vertex_capacity = (bytes.len() as u64).next_power_of_two();
            self.vertex_buffer = Self::vertex_buffer(&self.device, self.vertex_capacity);
        }
        if !bytes.is_empty() {
            self.queue.write_buffer(&self.vertex_buffer, 0, bytes);
        }
        let [unshadowed, plane, _overlay, robot, ghost] = ranges;
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("shadow"),
                color_attachments: &[],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &self.shadow_view,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Store,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_pipeline(&self.shadow_pipeline);
            pass.set_bind_group(0, &self.shadow_bind_group, &[]);
            pass.set_vertex_buffer(0, self.vertex_buffer.slice(..));
            pass.draw(robot.clone(), 0..1);
        }
        let Some(targets) = &self.targets else {
            return;
        };
        let [r, g, b, a] = scene.clear_color;
        // Plain 8-bit targets hold gamma-encoded colour (the shader's `fs_gamma_target` encodes too).
        let encode = |c: f64| {
            if self.color_format.is_srgb() {
                c
            } else if c <= 0.0031308 {
                c * 12.92
            } else {
                1.055 * c.powf(1.0 / 2.4) - 0.055
            }
        };
        let (r, g, b) = (encode(r), encode(g), encode(b));
        let (color_view, resolve) = match &targets.msaa_view {
            Some(msaa) => (msaa, Some(view)),
            None => (view, None),
        };
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("scene"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: color_view,
                depth_slice: None,
                resolve_target: resolve,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color { r, g, b, a }),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &targets.depth_view,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Discard,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_bind_group(0, &self.scene_bind_group, &[]);
        pass.set_vertex_buffer(0, self.vertex_buffer.slice(..));
        if !unshadowed.is_empty() {
            pass.set_pipeline(&self.plane_pipeline);
            pass.draw(unshadowed, 0..1);
        }
        pass.set_pipeline(&self.scene_pipeline);
        // The shadowed plane, overlay and robot are contiguous and share the opaque pipeline.
        pass.draw(plane.start..robot.end, 0..1);
        if !ghost.is_empty() {
            pass.set_pipeline(&self.ghost_pipeline);
            pass.draw(ghost, 0..1);
        }
    }
}

/// The light factor of the plane where no shadow falls: ambient plus diffuse, the same at every point because
/// the plane is flat (its normal turned towards the eye, as the shader turns every normal).
fn unshadowed_plane_light(scene: &FrameScene, light: Vec3) -> f32 {
    let Some(v) = scene.plane_unshadowed.vertices.first() else {
        return 1.0;
    };
    let mut normal = Vec3::from(v.normal).normalize_or(Vec3::Z);
    if normal.dot(scene.camera.eye - Vec3::from(v.position)) < 0.0 {
        normal = -normal;
    }
    AMBIENT + (1.0 - AMBIENT) * normal.dot(-light).max(0.0)
}
