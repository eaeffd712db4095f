//! The 3D view inside the window on the wgpu backend: an egui paint callback
//! ([`egui_wgpu::CallbackTrait`]) whose `prepare` renders the scene with the
//! [`Renderer`] into its own texture and whose `paint` copies that texture
//! into egui's render pass over the callback's rectangle.

use crate::camera::Camera;
use crate::meshes::MeshData;
use crate::render::Renderer;
use crate::scene::Scene;
use eframe::egui_wgpu::{self, CallbackResources, CallbackTrait, ScreenDescriptor};
use std::sync::Arc;

/// GPU resources of the view, kept in egui-wgpu's callback resources.
pub struct WgpuViewport {
    renderer: Renderer,
    blit: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
    /// The blit's bind group and the target generation it was made for.
    group: Option<(u64, wgpu::BindGroup)>,
}

impl WgpuViewport {
    /// Creates the resources on eframe's device and stores them where the callbacks find them.
    pub fn install(state: &egui_wgpu::RenderState, bones: &[MeshData]) {
        let device = &state.device;
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("viewer blit"),
            source: wgpu::ShaderSource::Wgsl(include_str!("blit.wgsl").into()),
        });
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("viewer blit"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Texture {
                        multisampled: false,
                        sample_type: wgpu::TextureSampleType::Float { filterable: true },
                        view_dimension: wgpu::TextureViewDimension::D2,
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
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("viewer blit"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let blit = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("viewer blit"),
            layout: Some(&pipeline_layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_main"),
                buffers: &[],
                compilation_options: Default::default(),
            },
            primitive: wgpu::PrimitiveState::default(),
            depth_stencil: None,
            multisample: wgpu::MultisampleState::default(),
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some(if state.target_format.is_srgb() {
                    "fs_linear"
                } else {
                    "fs_gamma"
                }),
                targets: &[Some(wgpu::ColorTargetState {
                    format: state.target_format,
                    blend: None,
                    write_mask: wgpu::ColorWrites::ALL,
                })],
                compilation_options: Default::default(),
            }),
            multiview_mask: None,
            cache: None,
        });
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("viewer blit"),
            ..Default::default()
        });
        let resources = WgpuViewport {
            renderer: Renderer::new(
                device,
                bones,
                crate::render::samples_for(&state.adapter.get_info()),
            ),
            blit,
            layout,
            sampler,
            group: None,
        };
        state.renderer.write().callback_resources.insert(resources);
    }
}

/// One frame of the 3D view: the scene, the camera and the size in pixels.
pub struct ViewportCallback {
    /// What to draw.
    pub scene: Arc<Scene>,
    /// From where.
    pub camera: Camera,
    /// Size of the view, physical pixels.
    pub size: [u32; 2],
}

impl CallbackTrait for ViewportCallback {
    fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        _screen: &ScreenDescriptor,
        encoder: &mut wgpu::CommandEncoder,
        resources: &mut CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        let Some(v) = resources.get_mut::<WgpuViewport>() else {
            return vec![];
        };
        v.renderer
            .prepare(device, queue, &self.scene, &self.camera, self.size);
        v.renderer.encode(encoder);
        if let Some((_, view, _, generation)) = v.renderer.output()
            && v.group.as_ref().is_none_or(|(g, _)| *g != generation)
        {
            let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("viewer blit"),
                layout: &v.layout,
                entries: &[
                    wgpu::BindGroupEntry {
                        binding: 0,
                        resource: wgpu::BindingResource::TextureView(view),
                    },
                    wgpu::BindGroupEntry {
                        binding: 1,
                        resource: wgpu::BindingResource::Sampler(&v.sampler),
                    },
                ],
            });
            v.group = Some((generation, group));
        }
        vec![]
    }

    fn paint(
        &self,
        _info: eframe::egui::PaintCallbackInfo,
        pass: &mut wgpu::RenderPass<'static>,
        resources: &CallbackResources,
    ) {
        let Some(v) = resources.get::<WgpuViewport>() else {
            return;
        };
        let Some((_, group)) = &v.group else { return };
        pass.set_pipeline(&v.blit);
        pass.set_bind_group(0, group, &[]);
        pass.draw(0..3, 0..1);
    }
}
