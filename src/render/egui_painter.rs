//! Paints egui's tessellated output with wgpu into any texture view: the viewer's window surface, its
//! screenshots and the headless HUD all go through here.
//!
//! Why not `egui_wgpu::Renderer`: its fragment shader keeps a "predictable texture filtering" path behind a
//! uniform branch, and Mesa's software rasterisers (llvmpipe, lavapipe), which this project's users and CI run
//! on, execute both sides of such a branch. That cost about 30 ms per 1280×800 viewer frame; this painter's
//! shader (`shaders/egui.wgsl`) has one entry point per target kind and no branch. It also lets the viewer show
//! its 3D scene as an ordinary egui image ([`EguiPainter::set_native_texture`]).

use std::collections::HashMap;

use egui::epaint::{ClippedPrimitive, ImageData, Primitive, TextureId, Vertex, textures};

/// The size of the target being painted.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScreenSize {
    /// Width and height of the target, physical pixels.
    pub size_px: [u32; 2],
    /// Physical pixels per egui point (the HiDPI scale factor), typically 1 to 3.
    pub pixels_per_point: f32,
}

impl ScreenSize {
    fn size_points(&self) -> [f32; 2] {
        [
            self.size_px[0] as f32 / self.pixels_per_point,
            self.size_px[1] as f32 / self.pixels_per_point,
        ]
    }
}

#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
struct Locals {
    screen_size_points: [f32; 2],
    padding: [f32; 2],
}

struct PainterTexture {
    /// `None` for a texture owned by the caller ([`EguiPainter::set_native_texture`]).
    texture: Option<wgpu::Texture>,
    bind_group: wgpu::BindGroup,
    options: textures::TextureOptions,
}

/// One draw call: a mesh's index range in the shared buffers, its base vertex, texture and scissor rectangle.
struct Draw {
    indices: std::ops::Range<u32>,
    base_vertex: i32,
    texture: TextureId,
    scissor_px: [u32; 4],
}

/// Draws egui meshes; owns egui's textures on the GPU.
pub struct EguiPainter {
    device: wgpu::Device,
    queue: wgpu::Queue,
    pipeline: wgpu::RenderPipeline,
    locals_buffer: wgpu::Buffer,
    locals_bind_group: wgpu::BindGroup,
    texture_layout: wgpu::BindGroupLayout,
    textures: HashMap<TextureId, PainterTexture>,
    samplers: HashMap<textures::TextureOptions, wgpu::Sampler>,
    vertex_buffer: wgpu::Buffer,
    index_buffer: wgpu::Buffer,
    draws: Vec<Draw>,
    vertex_staging: Vec<Vertex>,
    index_staging: Vec<u32>,
}

const VERTEX_ATTRIBUTES: [wgpu::VertexAttribute; 3] =
    wgpu::vertex_attr_array![0 => Float32x2, 1 => Float32x2, 2 => Unorm8x4];

impl EguiPainter {
    /// A painter for targets of `target_format`. For sRGB formats the shader hands the hardware linear colour;
    /// for the others it blends in gamma space, as egui's colours are designed for.
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        target_format: wgpu::TextureFormat,
    ) -> Self {
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("egui.wgsl"),
            source: wgpu::ShaderSource::Wgsl(include_str!("../../shaders/egui.wgsl").into()),
        });
        let locals_buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("egui locals"),
            size: std::mem::size_of::<Locals>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let locals_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("egui locals"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            }],
        });
        let locals_bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("egui locals"),
            layout: &locals_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: locals_buffer.as_entire_binding(),
            }],
        });
        let texture_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("egui texture"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: true },
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                    count: None,
                },
            ],
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("egui"),
            bind_group_layouts: &[Some(&locals_layout), Some(&texture_layout)],
            immediate_size: 0,
        });
        let fragment_entry = if target_format.is_srgb() {
            "fs_srgb_target"
        } else {
            "fs_gamma_target"
        };
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("egui"),
            layout: Some(&layout),
            vertex: wgpu::VertexState {
                module: &shader,
                entry_point: Some("vs_main"),
                compilation_options: wgpu::PipelineCompilationOptions::default(),
                buffers: &[Some(wgpu::VertexBufferLayout {
                    array_stride: std::mem::size_of::<Vertex>() as u64,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    attributes: &VERTEX_ATTRIBUTES,
                })],
            },
            primitive: wgpu::PrimitiveState {
                topology: wgpu::PrimitiveTopology::TriangleList,
                cull_mode: None,
                ..Default::default()
            },
            depth_stencil: None,
            multisample: wgpu::MultisampleState::default(),
            fragment: Some(wgpu::FragmentState {
                module: &shader,
                entry_point: Some(fragment_entry),
                compilation_options: wgpu::PipelineCompilationOptions::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format: target_format,
                    // egui's colours are premultiplied.
                    blend: Some(wgpu::BlendState {
                        color: wgpu::BlendComponent {
                            src_factor: wgpu::BlendFactor::One,
                            dst_factor: wgpu::BlendFactor::OneMinusSrcAlpha,
                            operation: wgpu::BlendOperation::Add,
                        },
                        alpha: wgpu::BlendComponent {
                            src_factor: wgpu::BlendFactor::OneMinusDstAlpha,
                            dst_factor: wgpu::BlendFactor::One,
                            operation: wgpu::BlendOperation::Add,
                        },
                    }),
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        });
        Self {
            device: device.clone(),
            queue: queue.clone(),
            pipeline,
            locals_buffer,
            locals_bind_group,
            texture_layout,
            textures: HashMap::new(),
            samplers: HashMap::new(),
            vertex_buffer: Self::buffer(device, 1 << 16, wgpu::BufferUsages::VERTEX),
            index_buffer: Self::buffer(device, 1 << 16, wgpu::BufferUsages::INDEX),
            draws: Vec::new(),
            vertex_staging: Vec::new(),
            index_staging: Vec::new(),
        }
    }

    fn buffer(device: &wgpu::Device, size: u64, usage: wgpu::BufferUsages) -> wgpu::Buffer {
        device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("egui mesh"),
            size,
            usage: usage | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        })
    }

    fn sampler(&mut self, options: textures::TextureOptions) -> wgpu::Sampler {
        let device = &self.device;
        self.samplers
            .entry(options)
            .or_insert_with(|| {
                let filter = |f| match f {
                    textures::TextureFilter::Nearest => wgpu::FilterMode::Nearest,
                    textures::TextureFilter::Linear => wgpu::FilterMode::Linear,
                };
                let address = match options.wrap_mode {
                    textures::TextureWrapMode::ClampToEdge => wgpu::AddressMode::ClampToEdge,
                    textures::TextureWrapMode::Repeat => wgpu::AddressMode::Repeat,
                    textures::TextureWrapMode::MirroredRepeat => wgpu::AddressMode::MirrorRepeat,
                };
                device.create_sampler(&wgpu::SamplerDescriptor {
                    label: Some("egui"),
                    address_mode_u: address,
                    address_mode_v: address,
                    mag_filter: filter(options.magnification),
                    min_filter: filter(options.minification),
                    ..Default::default()
                })
            })
            .clone()
    }

    fn bind_group(
        &mut self,
        view: &wgpu::TextureView,
        options: textures::TextureOptions,
    ) -> wgpu::BindGroup {
        let sampler = self.sampler(options);
        self.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("egui texture"),
            layout: &self.texture_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(view),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::Sampler(&sampler),
                },
            ],
        })
    }

    /// Applies egui's texture uploads (whole images and patches). Call before [`Self::paint`]; call
    /// [`Self::free_textures`] with the same delta after it.
    pub fn update_textures(&mut self, delta: &egui::TexturesDelta) {
        for (id, deltas) in &delta.set {
            for image_delta in deltas {
                self.apply(*id, image_delta);
            }
        }
    }

    fn apply(&mut self, id: TextureId, image_delta: &egui::epaint::ImageDelta) {
        let id = &id;
        let ImageData::Color(image) = &image_delta.image;
        let [width, height] = image.size.map(|s| s as u32);
        if width == 0 || height == 0 {
            return;
        }
        let size = wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        };
        let patch_origin = image_delta.pos.and_then(|[x, y]| {
            self.textures
                .get(id)
                .and_then(|t| t.texture.as_ref())
                .map(|_| wgpu::Origin3d {
                    x: x as u32,
                    y: y as u32,
                    z: 0,
                })
        });
        let view = match (patch_origin, self.textures.get(id)) {
            (None, _) => None,
            (Some(_), Some(existing)) if existing.options != image_delta.options => existing
                .texture
                .as_ref()
                .map(|t| t.create_view(&wgpu::TextureViewDescriptor::default())),
            (Some(_), _) => None,
        };
        if let Some(view) = view {
            // A patch with new sampling options: same texture, new sampler.
            let bind_group = self.bind_group(&view, image_delta.options);
            if let Some(existing) = self.textures.get_mut(id) {
                existing.bind_group = bind_group;
                existing.options = image_delta.options;
            }
        }
        if patch_origin.is_none() {
            let texture = self.device.create_texture(&wgpu::TextureDescriptor {
                label: Some("egui texture"),
                size,
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: wgpu::TextureFormat::Rgba8Unorm,
                usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
                view_formats: &[],
            });
            let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
            let bind_group = self.bind_group(&view, image_delta.options);
            self.textures.insert(
                *id,
                PainterTexture {
                    texture: Some(texture),
                    bind_group,
                    options: image_delta.options,
                },
            );
        }
        let Some(texture) = self.textures.get(id).and_then(|t| t.texture.as_ref()) else {
            return;
        };
        self.queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture,
                mip_level: 0,
                origin: patch_origin.unwrap_or(wgpu::Origin3d::ZERO),
                aspect: wgpu::TextureAspect::All,
            },
            bytemuck::cast_slice(&image.pixels),
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(4 * width),
                rows_per_image: Some(height),
            },
            size,
        );
    }

    /// Frees the textures egui no longer needs. Call after [`Self::paint`].
    pub fn free_textures(&mut self, delta: &egui::TexturesDelta) {
        for id in &delta.free {
            self.textures.remove(id);
        }
    }

    /// Makes `view` (a texture the caller renders, gamma-encoded Rgba8Unorm or Bgra8Unorm content) drawable
    /// as the egui image `id`, e.g. the viewer's 3D scene. Call again when the caller re-creates the texture.
    pub fn set_native_texture(&mut self, id: TextureId, view: &wgpu::TextureView) {
        let options = textures::TextureOptions::NEAREST;
        let bind_group = self.bind_group(view, options);
        self.textures.insert(
            id,
            PainterTexture {
                texture: None,
                bind_group,
                options,
            },
        );
    }

    /// Uploads the meshes of `primitives` and draws them over what `view` holds (`load` decides whether it is
    /// cleared first).
    pub fn paint(
        &mut self,
        encoder: &mut wgpu::CommandEncoder,
        view: &wgpu::TextureView,
        load: wgpu::LoadOp<wgpu::Color>,
        primitives: &[ClippedPrimitive],
        screen: ScreenSize,
    ) {
        let locals = Locals {
            screen_size_points: screen.size_points(),
            padding: [0.0; 2],
        };
        let (device, queue) = (self.device.clone(), self.queue.clone());
        queue.write_buffer(&self.locals_buffer, 0, bytemuck::bytes_of(&locals));
        self.prepare(primitives, screen);
        if !self.index_staging.is_empty() {
            let vertex_bytes: &[u8] = bytemuck::cast_slice(&self.vertex_staging);
            let index_bytes: &[u8] = bytemuck::cast_slice(&self.index_staging);
            if vertex_bytes.len() as u64 > self.vertex_buffer.size() {
                let size = (vertex_bytes.len() as u64).next_power_of_two();
                self.vertex_buffer = Self::buffer(&device, size, wgpu::BufferUsages::VERTEX);
            }
            if index_bytes.len() as u64 > self.index_buffer.size() {
                let size = (index_bytes.len() as u64).next_power_of_two();
                self.index_buffer = Self::buffer(&device, size, wgpu::BufferUsages::INDEX);
            }
            queue.write_buffer(&self.vertex_buffer, 0, vertex_bytes);
            queue.write_buffer(&self.index_buffer, 0, index_bytes);
        }
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("egui"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load,
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        if self.draws.is_empty() {
            return;
        }
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &self.locals_bind_group, &[]);
        pass.set_vertex_buffer(0, self.vertex_buffer.slice(..));
        pass.set_index_buffer(self.index_buffer.slice(..), wgpu::IndexFormat::Uint32);
        for draw in &self.draws {
            let Some(texture) = self.textures.get(&draw.texture) else {
                continue;
            };
            let [x, y, w, h] = draw.scissor_px;
            pass.set_scissor_rect(x, y, w, h);
            pass.set_bind_group(1, &texture.bind_group, &[]);
            pass.draw_indexed(draw.indices.clone(), draw.base_vertex, 0..1);
        }
    }

    /// Gathers the meshes into one vertex and one index list, with a draw per mesh clipped to the target.
    fn prepare(&mut self, primitives: &[ClippedPrimitive], screen: ScreenSize) {
        self.draws.clear();
        self.vertex_staging.clear();
        self.index_staging.clear();
        let [width, height] = screen.size_px;
        for primitive in primitives {
            let Primitive::Mesh(mesh) = &primitive.primitive else {
                continue;
            };
            if mesh.indices.is_empty() {
                continue;
            }
            let ppp = screen.pixels_per_point;
            let clip = primitive.clip_rect;
            let x0 = ((clip.min.x * ppp).round().max(0.0) as u32).min(width);
            let y0 = ((clip.min.y * ppp).round().max(0.0) as u32).min(height);
            let x1 = ((clip.max.x * ppp).round().max(0.0) as u32).min(width);
            let y1 = ((clip.max.y * ppp).round().max(0.0) as u32).min(height);
            if x1 <= x0 || y1 <= y0 {
                continue;
            }
            let first_index = self.index_staging.len() as u32;
            let base_vertex = self.vertex_staging.len() as i32;
            self.vertex_staging.extend_from_slice(&mesh.vertices);
            self.index_staging.extend_from_slice(&mesh.indices);
            self.draws.push(Draw {
                indices: first_index..self.index_staging.len() as u32,
                base_vertex,
                texture: mesh.texture_id,
                scissor_px: [x0, y0, x1 - x0, y1 - y0],
            });
        }
    }
}
