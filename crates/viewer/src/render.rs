//! The wgpu renderer of the 3D view. It draws a [`Scene`] into its own
//! colour + depth target (4× MSAA resolved into an `Rgba8Unorm` texture on a
//! GPU; on a software adapter, where multisampling costs the CPU in full,
//! one sample drawn straight into that texture, see [`samples_for`]),
//! which the window shows through a paint callback ([`crate::viewport`]) and
//! the headless path reads back ([`crate::offscreen`]). One renderer per
//! device; it knows nothing of windows.

use crate::camera::Camera;
use crate::meshes::{self, MeshData};
use crate::scene::{Instance, SKY, Scene, Shape};
use glam::Vec3;
use wgpu::util::DeviceExt;

/// Format of the resolved image (display-space colours).
pub const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// Multisampling on hardware adapters.
const GPU_SAMPLES: u32 = 4;

/// Samples per pixel for an adapter: [`GPU_SAMPLES`], or 1 on a software
/// rasteriser (`DeviceType::Cpu`, e.g. lavapipe or llvmpipe).
pub fn samples_for(info: &wgpu::AdapterInfo) -> u32 {
    if info.device_type == wgpu::DeviceType::Cpu {
        1
    } else {
        GPU_SAMPLES
    }
}
/// Direction toward the light (world), normalised in the shader's use.
const LIGHT: Vec3 = Vec3::new(-0.35, 0.85, 0.4);

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Globals {
    view_proj: [[f32; 4]; 4],
    light: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Vertex {
    position: [f32; 3],
    normal: [f32; 3],
}

struct GpuMesh {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    count: u32,
}

impl GpuMesh {
    fn new(device: &wgpu::Device, m: &MeshData) -> GpuMesh {
        let v: Vec<Vertex> = m
            .positions
            .iter()
            .zip(&m.normals)
            .map(|(p, n)| Vertex {
                position: *p,
                normal: *n,
            })
            .collect();
        GpuMesh {
            vertices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("mesh vertices"),
                contents: bytemuck::cast_slice(&v),
                usage: wgpu::BufferUsages::VERTEX,
            }),
            indices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("mesh indices"),
                contents: bytemuck::cast_slice(&m.indices),
                usage: wgpu::BufferUsages::INDEX,
            }),
            count: m.indices.len() as u32,
        }
    }
}

/// The render target of one size.
struct Target {
    size: [u32; 2],
    /// The multisampled colour target (`None` with one sample: the pass draws into `resolved`).
    msaa: Option<wgpu::TextureView>,
    depth: wgpu::TextureView,
    resolved: wgpu::Texture,
    resolved_view: wgpu::TextureView,
}

/// A growable GPU buffer.
struct Stream {
    buffer: wgpu::Buffer,
    usage: wgpu::BufferUsages,
    label: &'static str,
}

impl Stream {
    fn new(device: &wgpu::Device, label: &'static str, usage: wgpu::BufferUsages) -> Stream {
        let usage = usage | wgpu::BufferUsages::COPY_DST;
        Stream {
            buffer: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: 4096,
                usage,
                mapped_at_creation: false,
            }),
            usage,
            label,
        }
    }

    fn write(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, bytes: &[u8]) {
        if bytes.len() as u64 > self.buffer.size() {
            let size = (bytes.len() as u64).next_power_of_two();
            self.buffer = device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(self.label),
                size,
                usage: self.usage,
                mapped_at_creation: false,
            });
        }
        if !bytes.is_empty() {
            queue.write_buffer(&self.buffer, 0, bytes);
        }
    }
}

/// The 3D renderer.
pub struct Renderer {
    meshes: Vec<GpuMesh>,
    bones: usize,
    triangles: wgpu::RenderPipeline,
    lines: wgpu::RenderPipeline,
    globals: wgpu::Buffer,
    globals_group: wgpu::BindGroup,
    instances: Stream,
    line_vertices: Stream,
    /// (mesh, instance range) per draw of the prepared scene.
    draws: Vec<(usize, std::ops::Range<u32>)>,
    line_count: u32,
    target: Option<Target>,
    generation: u64,
    samples: u32,
}

impl Renderer {
    /// A renderer for `device` with one bone mesh per body (model order),
    /// drawing with `samples` per pixel (see [`samples_for`]).
    pub fn new(device: &wgpu::Device, bones: &[MeshData], samples: u32) -> Renderer {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("viewer scene"),
            source: wgpu::ShaderSource::Wgsl(include_str!("shader.wgsl").into()),
        });
        let globals = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("globals"),
            size: std::mem::size_of::<Globals>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("globals"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX | wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            }],
        });
        let globals_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("globals"),
            layout: &layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: globals.as_entire_binding(),
            }],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("viewer scene"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let vertex_layout = wgpu::VertexBufferLayout {
            array_stride: std::mem::size_of::<Vertex>() as u64,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3],
        };
        let instance_layout = wgpu::VertexBufferLayout {
            array_stride: std::mem::size_of::<Instance>() as u64,
            step_mode: wgpu::VertexStepMode::Instance,
            attributes: &wgpu::vertex_attr_array![2 => Float32x4, 3 => Float32x4, 4 => Float32x4, 5 => Float32x4, 6 => Float32x4],
        };
        let pipeline =
            |topology, entry: &str, buffers: &[Option<wgpu::VertexBufferLayout>], label| {
                device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                    label: Some(label),
                    layout: Some(&pipeline_layout),
                    vertex: wgpu::VertexState {
                        module: &module,
                        entry_point: Some(entry),
                        buffers,
                        compilation_options: Default::default(),
                    },
                    primitive: wgpu::PrimitiveState {
                        topology,
                        cull_mode: None,
                        ..Default::default()
                    },
                    depth_stencil: Some(wgpu::DepthStencilState {
                        format: DEPTH_FORMAT,
                        depth_write_enabled: Some(true),
                        depth_compare: Some(wgpu::CompareFunction::Less),
                        stencil: Default::default(),
                        bias: Default::default(),
                    }),
                    multisample: wgpu::MultisampleState {
                        count: samples,
                        mask: !0,
                        alpha_to_coverage_enabled: false,
                    },
                    fragment: Some(wgpu::FragmentState {
                        module: &module,
                        entry_point: Some("fs_main"),
                        targets: &[Some(wgpu::ColorTargetState {
                            format: COLOR_FORMAT,
                            blend: None,
                            write_mask: wgpu::ColorWrites::ALL,
                        })],
                        compilation_options: Default::default(),
                    }),
                    multiview_mask: None,
                    cache: None,
                })
            };
        let triangles = pipeline(
            wgpu::PrimitiveTopology::TriangleList,
            "vs_main",
            &[Some(vertex_layout.clone()), Some(instance_layout)],
            "viewer triangles",
        );
        let lines = pipeline(
            wgpu::PrimitiveTopology::LineList,
            "vs_line",
            &[Some(vertex_layout)],
            "viewer lines",
        );
        let mut meshes: Vec<GpuMesh> = bones.iter().map(|m| GpuMesh::new(device, m)).collect();
        for m in [
            meshes::cylinder(),
            meshes::sphere(),
            meshes::cone(),
            meshes::cube(),
            meshes::quad(),
        ] {
            meshes.push(GpuMesh::new(device, &m));
        }
        Renderer {
            meshes,
            bones: bones.len(),
            triangles,
            lines,
            globals,
            globals_group,
            instances: Stream::new(device, "instances", wgpu::BufferUsages::VERTEX),
            line_vertices: Stream::new(device, "line vertices", wgpu::BufferUsages::VERTEX),
            draws: vec![],
            line_count: 0,
            target: None,
            generation: 0,
            samples,
        }
    }

    fn mesh_index(&self, s: Shape) -> Option<usize> {
        match s {
            Shape::Bone(b) => (b < self.bones).then_some(b),
            Shape::Cylinder => Some(self.bones),
            Shape::Sphere => Some(self.bones + 1),
            Shape::Cone => Some(self.bones + 2),
            Shape::Cube => Some(self.bones + 3),
            Shape::Quad => Some(self.bones + 4),
        }
    }

    /// Uploads `scene` seen by `camera` for an image of `size` pixels
    /// (recreating the target when the size changed).
    pub fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        scene: &Scene,
        camera: &Camera,
        size: [u32; 2],
    ) {
        let size = [size[0].max(1), size[1].max(1)];
        if self.target.as_ref().is_none_or(|t| t.size != size) {
            self.target = Some(create_target(device, size, self.samples));
            self.generation += 1;
        }
        let view_proj = camera.view_proj(size[0] as f32 / size[1] as f32);
        let g = Globals {
            view_proj: view_proj.to_cols_array_2d(),
            light: LIGHT.normalize().extend(0.0).to_array(),
        };
        queue.write_buffer(&self.globals, 0, bytemuck::bytes_of(&g));
        // Group instances by mesh, keeping the scene's order within each mesh.
        let mut order: Vec<(usize, Instance)> = scene
            .instances
            .iter()
            .filter_map(|(s, i)| self.mesh_index(*s).map(|m| (m, *i)))
            .collect();
        order.sort_by_key(|(m, _)| *m);
        self.draws.clear();
        for (k, (m, _)) in order.iter().enumerate() {
            match self.draws.last_mut() {
                Some((last, r)) if last == m => r.end = k as u32 + 1,
                _ => self.draws.push((*m, k as u32..k as u32 + 1)),
            }
        }
        let data: Vec<Instance> = order.into_iter().map(|(_, i)| i).collect();
        self.instances
            .write(device, queue, bytemuck::cast_slice(&data));
        // Lines: position and colour per vertex (the normal slot carries the colour).
        let lines: Vec<Vertex> = scene
            .lines
            .iter()
            .map(|(p, c)| Vertex {
                position: *p,
                normal: [c[0], c[1], c[2]],
            })
            .collect();
        self.line_count = lines.len() as u32 & !1;
        self.line_vertices
            .write(device, queue, bytemuck::cast_slice(&lines));
    }

    /// Records the scene pass (after [`Renderer::prepare`]) into `encoder`.
    pub fn encode(&self, encoder: &mut wgpu::CommandEncoder) {
        let Some(t) = &self.target else { return };
        let [r, g, b, a] = SKY.map(f64::from);
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("viewer scene"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: t.msaa.as_ref().unwrap_or(&t.resolved_view),
                depth_slice: None,
                resolve_target: t.msaa.as_ref().map(|_| &t.resolved_view),
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color { r, g, b, a }),
                    store: if t.msaa.is_some() {
                        wgpu::StoreOp::Discard
                    } else {
                        wgpu::StoreOp::Store
                    },
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &t.depth,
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
        pass.set_bind_group(0, &self.globals_group, &[]);
        pass.set_pipeline(&self.triangles);
        pass.set_vertex_buffer(1, self.instances.buffer.slice(..));
        for (m, range) in &self.draws {
            let mesh = &self.meshes[*m];
            pass.set_vertex_buffer(0, mesh.vertices.slice(..));
            pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
            pass.draw_indexed(0..mesh.count, 0, range.clone());
        }
        if self.line_count > 0 {
            pass.set_pipeline(&self.lines);
            pass.set_vertex_buffer(0, self.line_vertices.buffer.slice(..));
            pass.draw(0..self.line_count, 0..1);
        }
    }

    /// The resolved image of the last pass, with its size and a number that
    /// changes whenever the texture is recreated.
    pub fn output(&self) -> Option<(&wgpu::Texture, &wgpu::TextureView, [u32; 2], u64)> {
        self.target
            .as_ref()
            .map(|t| (&t.resolved, &t.resolved_view, t.size, self.generation))
    }
}

fn create_target(device: &wgpu::Device, size: [u32; 2], samples: u32) -> Target {
    let extent = wgpu::Extent3d {
        width: size[0],
        height: size[1],
        depth_or_array_layers: 1,
    };
    let texture = |label, format, samples, usage| {
        device.create_texture(&wgpu::TextureDescriptor {
            label: Some(label),
            size: extent,
            mip_level_count: 1,
            sample_count: samples,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage,
            view_formats: &[],
        })
    };
    let msaa = (samples > 1).then(|| {
        texture(
            "scene msaa",
            COLOR_FORMAT,
            samples,
            wgpu::TextureUsages::RENDER_ATTACHMENT,
        )
        .create_view(&Default::default())
    });
    let depth = texture(
        "scene depth",
        DEPTH_FORMAT,
        samples,
        wgpu::TextureUsages::RENDER_ATTACHMENT,
    )
    .create_view(&Default::default());
    let resolved = texture(
        "scene",
        COLOR_FORMAT,
        1,
        wgpu::TextureUsages::RENDER_ATTACHMENT
            | wgpu::TextureUsages::TEXTURE_BINDING
            | wgpu::TextureUsages::COPY_SRC,
    );
    let resolved_view = resolved.create_view(&Default::default());
    Target {
        size,
        msaa,
        depth,
        resolved,
        resolved_view,
    }
}
