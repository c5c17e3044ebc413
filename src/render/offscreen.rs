//! Headless rendering: a device with no surface, a scene drawn at any size, read back to RGBA8
//! and written as PNG. No window or display is needed (lavapipe or any GPU adapter).

use super::{DEFAULT_SAMPLES, Renderer};
use crate::scene::{Camera, Scene};
use crate::{Error, Result};
use std::path::Path;

/// The offscreen colour format: sRGB, so PNG bytes are the sRGB values directly.
pub const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;

/// What [`probe_adapter`] found.
#[derive(Clone, Debug)]
pub struct AdapterSummary {
    /// Adapter name (e.g. `llvmpipe (LLVM 19.1.7, 256 bits)`).
    pub name: String,
    /// Backend (Vulkan, Gl, …).
    pub backend: String,
    /// Device type (Cpu for lavapipe/llvmpipe).
    pub device_type: String,
    /// Largest texture width/height the adapter allows, px.
    pub max_texture_dimension_2d: u32,
}

fn instance() -> wgpu::Instance {
    // Honours WGPU_BACKEND and friends.
    wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env())
}

fn request_adapter(instance: &wgpu::Instance) -> Result<wgpu::Adapter> {
    pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
        power_preference: wgpu::PowerPreference::HighPerformance,
        force_fallback_adapter: false,
        compatible_surface: None,
        apply_limit_buckets: false,
    }))
    .map_err(|e| Error::NoAdapter(e.to_string()))
}

fn summary(a: &wgpu::Adapter) -> AdapterSummary {
    let i = a.get_info();
    AdapterSummary {
        name: i.name,
        backend: format!("{:?}", i.backend),
        device_type: format!("{:?}", i.device_type),
        max_texture_dimension_2d: a.limits().max_texture_dimension_2d,
    }
}

/// Whether a graphics adapter exists: its summary, or [`Error::NoAdapter`] (never a panic).
pub fn probe_adapter() -> Result<AdapterSummary> {
    Ok(summary(&request_adapter(&instance())?))
}

/// A headless device with a [`Renderer`] and cached target/readback resources.
pub struct Offscreen {
    device: wgpu::Device,
    queue: wgpu::Queue,
    renderer: Renderer,
    adapter: AdapterSummary,
    max_buffer_size: u64,
    target: Option<(u32, u32, wgpu::Texture, wgpu::TextureView, wgpu::Buffer)>,
}

/// Bytes per row of the readback buffer: `width · 4` rounded up to wgpu's 256-byte alignment.
pub fn padded_bytes_per_row(width: u32) -> u32 {
    let a = wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    (width * 4).div_ceil(a) * a
}

impl Offscreen {
    /// Opens the default adapter headless with `samples`-fold MSAA (4 is what figures use).
    pub fn with_samples(samples: u32) -> Result<Self> {
        let instance = instance();
        let adapter = request_adapter(&instance)?;
        let limits = adapter.limits();
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("halfstep offscreen"),
            required_features: wgpu::Features::empty(),
            required_limits: limits.clone(),
            experimental_features: Default::default(),
            memory_hints: wgpu::MemoryHints::Performance,
            trace: Default::default(),
        }))
        .map_err(|e| Error::Gpu(e.to_string()))?;
        // Errors inside scopes come back as values; anything else is logged, not a panic.
        device.on_uncaptured_error(std::sync::Arc::new(|e: wgpu::Error| {
            eprintln!("halfstep: graphics device error: {e}");
        }));
        let renderer = Renderer::new(&device, FORMAT, samples);
        Ok(Self {
            device,
            queue,
            renderer,
            adapter: summary(&adapter),
            max_buffer_size: limits.max_buffer_size,
            target: None,
        })
    }

    /// Opens the default adapter headless with 4× MSAA.
    pub fn new() -> Result<Self> {
        Self::with_samples(DEFAULT_SAMPLES)
    }

    /// The adapter in use.
    pub fn adapter(&self) -> &AdapterSummary {
        &self.adapter
    }

    /// The largest width or height accepted, px.
    pub fn max_dimension(&self) -> u32 {
        self.adapter.max_texture_dimension_2d
    }

    /// Checks a requested size: both at least 1 and at most the adapter's limit, and the
    /// readback buffer within the device's buffer limit.
    pub fn check_size(&self, width: u32, height: u32) -> Result<()> {
        let max = self.max_dimension();
        if width == 0 || height == 0 {
            return Err(Error::input(
                "size",
                format!("{width}x{height}: width and height must be at least 1"),
            ));
        }
        if width > max || height > max {
            return Err(Error::input(
                "size",
                format!("{width}x{height} exceeds the graphics adapter's limit of {max} px"),
            ));
        }
        let bytes = u64::from(padded_bytes_per_row(width)) * u64::from(height);
        if bytes > self.max_buffer_size {
            return Err(Error::input(
                "size",
                format!(
                    "{width}x{height} needs a {bytes}-byte readback, over the device's limit of {}",
                    self.max_buffer_size
                ),
            ));
        }
        Ok(())
    }

    /// Renders `scene` seen by `camera` at `width × height` and returns tightly packed RGBA8
    /// rows (sRGB, top row first), `width · height · 4` bytes.
    pub fn render_rgba(
        &mut self,
        scene: &Scene,
        camera: &Camera,
        width: u32,
        height: u32,
    ) -> Result<Vec<u8>> {
        self.check_size(width, height)?;
        let oom = self.device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let val = self.device.push_error_scope(wgpu::ErrorFilter::Validation);
        if !matches!(&self.target, Some((w, h, ..)) if *w == width && *h == height) {
            self.target = None;
            let texture = self.device.create_texture(&wgpu::TextureDescriptor {
                label: Some("halfstep offscreen target"),
                size: wgpu::Extent3d {
                    width,
                    height,
                    depth_or_array_layers: 1,
                },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: FORMAT,
                usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
                view_formats: &[],
            });
            let view = texture.create_view(&Default::default());
            let readback = self.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("halfstep readback"),
                size: u64::from(padded_bytes_per_row(width)) * u64::from(height),
                usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
            self.target = Some((width, height, texture, view, readback));
        }
        let (_, _, texture, view, readback) = self.target.as_ref().expect("target just made");
        let mut encoder = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("halfstep offscreen"),
            });
        self.renderer.render(
            &self.device,
            &self.queue,
            &mut encoder,
            view,
            width,
            height,
            scene,
            camera,
        );
        let row = padded_bytes_per_row(width);
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: readback,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(row),
                    rows_per_image: Some(height),
                },
            },
            wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
        );
        self.queue.submit([encoder.finish()]);
        let errors = [pollster::block_on(val.pop()), pollster::block_on(oom.pop())];
        if let Some(e) = errors.into_iter().flatten().next() {
            self.target = None;
            return Err(Error::Gpu(e.to_string()));
        }

        let (tx, rx) = std::sync::mpsc::channel();
        readback.map_async(wgpu::MapMode::Read, .., move |r| {
            let _ = tx.send(r);
        });
        self.device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| Error::Gpu(e.to_string()))?;
        rx.recv()
            .map_err(|e| Error::Gpu(e.to_string()))?
            .map_err(|e| Error::Gpu(e.to_string()))?;
        let mut out = Vec::with_capacity(width as usize * height as usize * 4);
        {
            let data = readback
                .get_mapped_range(..)
                .map_err(|e| Error::Gpu(e.to_string()))?;
            for r in data.chunks(row as usize).take(height as usize) {
                out.extend_from_slice(&r[..width as usize * 4]);
            }
        }
        readback.unmap();
        Ok(out)
    }

    /// Renders and writes a PNG to `path`, atomically ([`crate::io::write_atomic`]: a
    /// temporary file renamed at the end, removed on failure), so an interrupted or failed
    /// write leaves no partial PNG; an unwritable path is [`Error::Io`].
    pub fn render_png(
        &mut self,
        scene: &Scene,
        camera: &Camera,
        width: u32,
        height: u32,
        path: &Path,
    ) -> Result<()> {
        self.check_size(width, height)?;
        let rgba = self.render_rgba(scene, camera, width, height)?;
        write_png(path, width, height, &rgba)
    }
}

fn io_err(path: &Path, source: std::io::Error) -> Error {
    Error::Io {
        path: path.display().to_string(),
        source,
    }
}

/// Encodes tightly packed RGBA8 rows (`w · h · 4` bytes) as PNG bytes (the one PNG encoder:
/// files, and the workbench's atomic saves).
pub fn encode_png(w: u32, h: u32, rgba: &[u8]) -> Result<Vec<u8>> {
    use image::ImageEncoder;
    if rgba.len() != w as usize * h as usize * 4 {
        return Err(Error::input(
            "image",
            format!("{} bytes is not {w}x{h} RGBA8", rgba.len()),
        ));
    }
    let mut out = Vec::new();
    image::codecs::png::PngEncoder::new(&mut out)
        .write_image(rgba, w, h, image::ExtendedColorType::Rgba8)
        .map_err(|e| Error::input("image", e.to_string()))?;
    Ok(out)
}

/// Writes tightly packed RGBA8 rows (`w · h · 4` bytes) as a PNG file, atomically.
pub fn write_png(path: &Path, w: u32, h: u32, rgba: &[u8]) -> Result<()> {
    let png = encode_png(w, h, rgba)?;
    crate::io::write_atomic(path, &png).map_err(|e| io_err(path, e))
}
