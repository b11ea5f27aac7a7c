//! The GPU: instance, adapter, device and queue for headless use, an
//! off-screen target, and reading a frame back to memory.
//!
//! The device's limits start from `Limits::downlevel_webgl2_defaults()` (the
//! renderer must also run in a browser on WebGL2), raised only to the
//! adapter's texture size so that large images can be rendered.
//!
//! Which backend and adapter: wgpu's environment variables are honoured
//! (`WGPU_BACKEND=vulkan|gl|…`, `WGPU_ADAPTER_NAME`, `WGPU_POWER_PREF`); without
//! them every backend is tried. On Linux without a GPU, Mesa's lavapipe
//! (Debian: `apt-get install mesa-vulkan-drivers`) gives a Vulkan CPU adapter.

use super::image::RgbaImage;
use std::fmt;

/// The colour format the renderer draws into by default: what egui-wgpu
/// samples as-is. The shaders encode sRGB themselves.
pub const TARGET_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

/// Why no GPU could be had.
#[derive(Debug, Clone)]
pub enum GpuError {
    /// No graphics adapter at all (no driver installed, or all backends excluded).
    NoAdapter(String),
    /// The adapter request failed otherwise.
    Adapter(String),
    /// An adapter exists but refused to give a device.
    Device(String),
}

impl fmt::Display for GpuError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GpuError::NoAdapter(detail) => write!(
                f,
                "no graphics adapter found ({detail}); install a GPU driver, or for software \
                 rendering Mesa's Vulkan drivers (Debian/Ubuntu: apt-get install mesa-vulkan-drivers)"
            ),
            GpuError::Adapter(detail) => write!(f, "no graphics adapter could be opened: {detail}"),
            GpuError::Device(detail) => write!(f, "the graphics adapter gave no device: {detail}"),
        }
    }
}

impl std::error::Error for GpuError {}

/// An adapter, its device and queue: what rendering off-screen needs.
#[derive(Debug)]
pub struct GpuContext {
    pub instance: wgpu::Instance,
    pub adapter: wgpu::Adapter,
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
}

impl GpuContext {
    /// Finds an adapter (honouring wgpu's environment variables) and opens a
    /// device with WebGL2-level limits.
    pub fn headless() -> Result<Self, GpuError> {
        let desc = wgpu::InstanceDescriptor::new_without_display_handle().with_env();
        let instance = wgpu::Instance::new(desc);
        let options = wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::from_env().unwrap_or_default(),
            force_fallback_adapter: false,
            compatible_surface: None,
            apply_limit_buckets: false,
        };
        let adapter =
            pollster::block_on(instance.request_adapter(&options)).map_err(|e| match e {
                wgpu::RequestAdapterError::NotFound { .. } => GpuError::NoAdapter(e.to_string()),
                other => GpuError::Adapter(other.to_string()),
            })?;
        let limits = wgpu::Limits::downlevel_webgl2_defaults().using_resolution(adapter.limits());
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("slewsway"),
            required_limits: limits,
            ..Default::default()
        }))
        .map_err(|e| GpuError::Device(e.to_string()))?;
        Ok(GpuContext {
            instance,
            adapter,
            device,
            queue,
        })
    }

    /// One line naming the adapter, e.g. "llvmpipe (LLVM 19.1.7, 256 bits) (Vulkan, Cpu)".
    pub fn adapter_description(&self) -> String {
        let info = self.adapter.get_info();
        format!("{} ({:?}, {:?})", info.name, info.backend, info.device_type)
    }

    /// 4 when the adapter can multisample `format` and the depth buffer 4×, else 1.
    pub fn msaa_sample_count(&self, format: wgpu::TextureFormat) -> u32 {
        let ok = |f| {
            self.adapter
                .get_texture_format_features(f)
                .flags
                .sample_count_supported(4)
        };
        if ok(format) && ok(super::DEPTH_FORMAT) {
            4
        } else {
            1
        }
    }

    /// The largest image side the device takes, px.
    pub fn max_image_side(&self) -> u32 {
        self.device.limits().max_texture_dimension_2d
    }
}

/// A `size` px [`TARGET_FORMAT`] texture that the renderer can draw into
/// (and whatever else `usage` adds: a copy source, a texture to sample), with its view.
pub fn target_texture(
    device: &wgpu::Device,
    label: &str,
    size: [u32; 2],
    usage: wgpu::TextureUsages,
) -> (wgpu::Texture, wgpu::TextureView) {
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d {
            width: size[0].max(1),
            height: size[1].max(1),
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: TARGET_FORMAT,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | usage,
        view_formats: &[],
    });
    let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
    (texture, view)
}

/// An off-screen colour texture to render into, and a buffer to read it back.
#[derive(Debug)]
pub struct HeadlessTarget {
    pub texture: wgpu::Texture,
    pub view: wgpu::TextureView,
    readback: wgpu::Buffer,
    size: [u32; 2],
    padded_row: u32,
}

impl HeadlessTarget {
    /// A `width` × `height` [`TARGET_FORMAT`] texture (both at least 1).
    pub fn new(device: &wgpu::Device, size: [u32; 2]) -> Self {
        let size = [size[0].max(1), size[1].max(1)];
        let (texture, view) = target_texture(
            device,
            "headless target",
            size,
            wgpu::TextureUsages::COPY_SRC,
        );
        let align = wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let padded_row = (size[0] * 4).div_ceil(align) * align;
        let readback = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("headless readback"),
            size: u64::from(padded_row) * u64::from(size[1]),
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        HeadlessTarget {
            texture,
            view,
            readback,
            size,
            padded_row,
        }
    }

    /// Width and height, px.
    pub fn size(&self) -> [u32; 2] {
        self.size
    }

    /// Records the copy of the texture into the readback buffer; submit the
    /// encoder, then call [`HeadlessTarget::read`].
    pub fn copy_to_readback(&self, encoder: &mut wgpu::CommandEncoder) {
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: &self.texture,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &self.readback,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(self.padded_row),
                    rows_per_image: Some(self.size[1]),
                },
            },
            wgpu::Extent3d {
                width: self.size[0],
                height: self.size[1],
                depth_or_array_layers: 1,
            },
        );
    }

    /// Waits for the GPU and returns the pixels copied by
    /// [`HeadlessTarget::copy_to_readback`]: RGBA, 8 bits, sRGB-encoded, rows top to bottom.
    pub fn read(&self, device: &wgpu::Device) -> Result<RgbaImage, String> {
        let request = self.request_read();
        device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| format!("waiting for the GPU failed: {e}"))?;
        self.take_read(device, &request)
            .unwrap_or_else(|| Err("the GPU did not hand the frame back".to_string()))
    }

    /// Asks for the pixels copied by [`HeadlessTarget::copy_to_readback`]
    /// without waiting (in a browser the GPU answers between frames): poll
    /// [`HeadlessTarget::take_read`] until it has them.
    pub fn request_read(&self) -> ReadRequest {
        let request = ReadRequest::default();
        let answer = std::sync::Arc::clone(&request.0);
        self.readback.map_async(wgpu::MapMode::Read, .., move |r| {
            if let Ok(mut slot) = answer.lock() {
                *slot = Some(r.map_err(|e| e.to_string()));
            }
        });
        request
    }

    /// The pixels of `request`, once the GPU has handed them back (`None`
    /// until then); as [`HeadlessTarget::read`].
    pub fn take_read(
        &self,
        device: &wgpu::Device,
        request: &ReadRequest,
    ) -> Option<Result<RgbaImage, String>> {
        // Native: runs the callback if the copy is done; a browser runs it itself.
        let _ = device.poll(wgpu::PollType::Poll);
        let answer = request.0.lock().ok()?.take()?;
        Some(
            answer
                .map_err(|e| format!("reading the frame back failed: {e}"))
                .and_then(|()| self.mapped_pixels()),
        )
    }

    fn mapped_pixels(&self) -> Result<RgbaImage, String> {
        let [w, h] = self.size;
        let mut rgba = Vec::with_capacity(w as usize * h as usize * 4);
        {
            let mapped = self
                .readback
                .get_mapped_range(..)
                .map_err(|e| format!("reading the frame back failed: {e}"))?;
            for row in mapped.chunks(self.padded_row as usize).take(h as usize) {
                rgba.extend_from_slice(&row[..w as usize * 4]);
            }
        }
        self.readback.unmap();
        Ok(RgbaImage {
            width: w,
            height: h,
            rgba,
        })
    }
}

/// A read-back asked for ([`HeadlessTarget::request_read`]): the GPU's
/// answer, once it has come.
#[derive(Debug, Clone, Default)]
pub struct ReadRequest(std::sync::Arc<std::sync::Mutex<Option<Result<(), String>>>>);
