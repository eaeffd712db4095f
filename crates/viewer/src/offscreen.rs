//! Offscreen rendering without a window: a wgpu device of its own (lavapipe
//! on a machine without a GPU), the [`Renderer`] drawing into its texture,
//! and a read-back into an RGBA image. Used by `viewer --headless`, by the
//! glow (OpenGL) window path, and by the tests.

use crate::camera::Camera;
use crate::error::ViewerError;
use crate::meshes::MeshData;
use crate::render::Renderer;
use crate::scene::Scene;

/// A headless device with a renderer.
pub struct Offscreen {
    device: wgpu::Device,
    queue: wgpu::Queue,
    renderer: Renderer,
    /// The adapter's name and backend, e.g. "llvmpipe (LLVM 15.0.6, 256 bits) (Vulkan)".
    pub adapter: String,
}

impl Offscreen {
    /// Opens the default adapter (honouring `WGPU_BACKEND` and friends);
    /// `primary_only` leaves out the OpenGL backend (needed next to a glow
    /// window, whose GL context is current on this thread). Errs, saying so,
    /// when the machine has no adapter.
    pub fn new(bones: &[MeshData], primary_only: bool) -> Result<Offscreen, ViewerError> {
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
        if primary_only {
            desc.backends &= wgpu::Backends::PRIMARY;
        }
        let instance = wgpu::Instance::new(desc);
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            ..Default::default()
        }))
        .map_err(ViewerError::NoAdapter)?;
        let info = adapter.get_info();
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("viewer offscreen"),
            ..Default::default()
        }))
        .map_err(|source| ViewerError::NoDevice {
            adapter: info.name.clone(),
            source,
        })?;
        let renderer = Renderer::new(&device, bones, crate::render::samples_for(&info));
        Ok(Offscreen {
            device,
            queue,
            renderer,
            adapter: format!("{} ({:?})", info.name, info.backend),
        })
    }

    /// Renders `scene` seen by `camera` at `width` × `height` and reads it back.
    pub fn render(
        &mut self,
        scene: &Scene,
        camera: &Camera,
        width: u32,
        height: u32,
    ) -> Result<image::RgbaImage, ViewerError> {
        self.renderer
            .prepare(&self.device, &self.queue, scene, camera, [width, height]);
        let mut encoder = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("offscreen"),
            });
        self.renderer.encode(&mut encoder);
        let (texture, _, [w, h], _) = self.renderer.output().ok_or(ViewerError::NoTarget)?;
        let row = (w * 4).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT)
            * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let buffer = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size: u64::from(row * h),
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        encoder.copy_texture_to_buffer(
            texture.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &buffer,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(row),
                    rows_per_image: Some(h),
                },
            },
            wgpu::Extent3d {
                width: w,
                height: h,
                depth_or_array_layers: 1,
            },
        );
        self.queue.submit([encoder.finish()]);
        let slice = buffer.slice(..);
        slice.map_async(wgpu::MapMode::Read, |_| {});
        self.device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(ViewerError::Poll)?;
        let mapped = slice.get_mapped_range().map_err(ViewerError::ReadBack)?;
        let mut pixels = Vec::with_capacity((w * h * 4) as usize);
        for y in 0..h as usize {
            pixels.extend_from_slice(&mapped[y * row as usize..y * row as usize + 4 * w as usize]);
        }
        drop(mapped);
        buffer.unmap();
        image::RgbaImage::from_raw(w, h, pixels).ok_or(ViewerError::ImageSize("read-back"))
    }
}
