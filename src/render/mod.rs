//! The wgpu renderer: draws a [`Scene`] seen by a [`Camera`] into any texture view, in the
//! workbench window and offscreen alike (see [`offscreen`]).
//!
//! One file (~780 lines) on purpose: the renderer's pipelines, buffers and passes are set up
//! and used together; `offscreen` holds the headless device and the PNG path.
//!
//! It owns its pipelines, meshes and growable instance buffers; per frame it uploads the scene
//! and records one render pass: ground (painter's order), opaque solids (depth), depth-tested
//! lines and markers, ghosts (a depth-only pre-pass then one blended layer, so each pixel shows
//! only the nearest ghost surface), on-top overlays, pixel-space 2D lines. MSAA is resolved
//! into the caller's single-sampled target.

pub mod animation;
pub mod font;
pub mod offscreen;

use crate::scene::{
    Camera, FlatVertex, Line2d, LineSeg, Marker, MarkerShape, Rgba, Scene, SolidInstance, SolidKind,
};
use bytemuck::{Pod, Zeroable};
use wgpu::util::DeviceExt;

/// The MSAA sample count the renderer uses by default.
pub const DEFAULT_SAMPLES: u32 = 4;
/// The depth buffer format.
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// Output height (px) at which scene line widths and marker sizes are taken literally; taller
/// outputs scale them up proportionally (never down).
pub const REFERENCE_HEIGHT_PX: f32 = 1080.0;

const COMMON_WGSL: &str = include_str!("../../shaders/common.wgsl");
const SOLID_WGSL: &str = include_str!("../../shaders/solid.wgsl");
const LINE_WGSL: &str = include_str!("../../shaders/line.wgsl");
const MARKER_WGSL: &str = include_str!("../../shaders/marker.wgsl");
const FLAT_WGSL: &str = include_str!("../../shaders/flat.wgsl");

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct Globals {
    view_proj: [[f32; 4]; 4],
    eye: [f32; 4],
    light: [f32; 4],
    viewport: [f32; 4],
    back: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct MeshVertex {
    pos: [f32; 3],
    normal: [f32; 3],
    tip: f32,
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct GpuSolid {
    origin: [f32; 4],
    axis: [f32; 4],
    scale: [f32; 4],
    r0: [f32; 4],
    r1: [f32; 4],
    r2: [f32; 4],
    color: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct GpuLine {
    a: [f32; 4],
    b: [f32; 4],
    color: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct GpuMarker {
    pos: [f32; 4],
    color: [f32; 4],
    params: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct GpuFlat {
    pos: [f32; 4],
    color: [f32; 4],
}

/// sRGB component to linear.
fn lin(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}
fn lin4(c: Rgba) -> [f32; 4] {
    [lin(c[0]), lin(c[1]), lin(c[2]), c[3]]
}

/// A vertex/instance buffer that grows (by powers of two) and is rewritten every frame.
struct DynBuf {
    buf: Option<wgpu::Buffer>,
    cap: u64,
    len: u32,
    label: &'static str,
}

impl DynBuf {
    fn new(label: &'static str) -> Self {
        Self {
            buf: None,
            cap: 0,
            len: 0,
            label,
        }
    }
    fn upload<T: Pod>(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, data: &[T]) {
        self.len = data.len() as u32;
        if data.is_empty() {
            return;
        }
        let bytes: &[u8] = bytemuck::cast_slice(data);
        let need = bytes.len() as u64;
        if self.buf.is_none() || need > self.cap {
            let cap = need.next_power_of_two().max(1024);
            self.buf = Some(device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(self.label),
                size: cap,
                usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }));
            self.cap = cap;
        }
        if let Some(b) = &self.buf {
            queue.write_buffer(b, 0, bytes);
        }
    }
    fn slice(&self) -> Option<wgpu::BufferSlice<'_>> {
        match &self.buf {
            Some(b) if self.len > 0 => Some(b.slice(..)),
            _ => None,
        }
    }
}

struct Mesh {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    count: u32,
}

struct Targets {
    size: (u32, u32),
    msaa: Option<wgpu::TextureView>,
    depth: wgpu::TextureView,
}

/// Owns the pipelines and buffers that draw a [`Scene`] into a texture of one colour format.
pub struct Renderer {
    format: wgpu::TextureFormat,
    samples: u32,
    encode_srgb: bool,
    globals: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    flat: wgpu::RenderPipeline,
    solid: wgpu::RenderPipeline,
    ghost_depth: wgpu::RenderPipeline,
    ghost_color: wgpu::RenderPipeline,
    line_depth: wgpu::RenderPipeline,
    line_top: wgpu::RenderPipeline,
    marker_depth: wgpu::RenderPipeline,
    marker_top: wgpu::RenderPipeline,
    capsule: Mesh,
    cube: Mesh,
    buf_flat: DynBuf,
    buf_caps: DynBuf,
    buf_boxes: DynBuf,
    buf_ghost_caps: DynBuf,
    buf_ghost_boxes: DynBuf,
    buf_lines: DynBuf,
    buf_markers: DynBuf,
    buf_top_lines: DynBuf,
    buf_top_markers: DynBuf,
    buf_2d: DynBuf,
    targets: Option<Targets>,
    // CPU staging, reused every frame.
    st_flat: Vec<GpuFlat>,
    st_caps: Vec<GpuSolid>,
    st_boxes: Vec<GpuSolid>,
    st_lines: Vec<GpuLine>,
    st_markers: Vec<GpuMarker>,
}

#[derive(Clone, Copy)]
enum Depth {
    /// Test Less and write (opaque solids, ghost pre-pass).
    Write,
    /// Test LessEqual, no write.
    Test,
    /// No test, no write.
    Off,
}

impl Renderer {
    /// Builds pipelines for targets of `format` with `samples`-fold MSAA (1 or 4 are portable).
    /// Non-sRGB formats get sRGB-encoded output from the shaders, so colours match either way.
    ///
    /// Long on purpose (~210 lines): wgpu's descriptors for the bind group, the buffers and the
    /// four pipelines, written out field by field as wgpu asks for them.
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat, samples: u32) -> Self {
        let samples = samples.max(1);
        let bgl = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("halfstep globals"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: wgpu::BufferSize::new(std::mem::size_of::<Globals>() as u64),
                },
                count: None,
            }],
        });
        let globals = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("halfstep globals"),
            size: std::mem::size_of::<Globals>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("halfstep globals"),
            layout: &bgl,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: globals.as_entire_binding(),
            }],
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("halfstep"),
            bind_group_layouts: &[Some(&bgl)],
            immediate_size: 0,
        });
        let module = |label: &str, src: &str| {
            device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some(label),
                source: wgpu::ShaderSource::Wgsl(format!("{COMMON_WGSL}\n{src}").into()),
            })
        };
        let solid_sm = module("solid.wgsl", SOLID_WGSL);
        let line_sm = module("line.wgsl", LINE_WGSL);
        let marker_sm = module("marker.wgsl", MARKER_WGSL);
        let flat_sm = module("flat.wgsl", FLAT_WGSL);

        let mesh_attrs = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32];
        let solid_attrs = wgpu::vertex_attr_array![
            3 => Float32x4, 4 => Float32x4, 5 => Float32x4, 6 => Float32x4,
            7 => Float32x4, 8 => Float32x4, 9 => Float32x4
        ];
        let line_attrs = wgpu::vertex_attr_array![0 => Float32x4, 1 => Float32x4, 2 => Float32x4];
        let flat_attrs = wgpu::vertex_attr_array![0 => Float32x4, 1 => Float32x4];
        let solid_bufs = [
            Some(wgpu::VertexBufferLayout {
                array_stride: std::mem::size_of::<MeshVertex>() as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &mesh_attrs,
            }),
            Some(wgpu::VertexBufferLayout {
                array_stride: std::mem::size_of::<GpuSolid>() as u64,
                step_mode: wgpu::VertexStepMode::Instance,
                attributes: &solid_attrs,
            }),
        ];
        let line_bufs = [Some(wgpu::VertexBufferLayout {
            array_stride: std::mem::size_of::<GpuLine>() as u64,
            step_mode: wgpu::VertexStepMode::Instance,
            attributes: &line_attrs,
        })];
        let marker_bufs = [Some(wgpu::VertexBufferLayout {
            array_stride: std::mem::size_of::<GpuMarker>() as u64,
            step_mode: wgpu::VertexStepMode::Instance,
            attributes: &line_attrs,
        })];
        let flat_bufs = [Some(wgpu::VertexBufferLayout {
            array_stride: std::mem::size_of::<GpuFlat>() as u64,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &flat_attrs,
        })];

        let pipeline = |label: &str,
                        sm: &wgpu::ShaderModule,
                        bufs: &[Option<wgpu::VertexBufferLayout>],
                        depth: Depth,
                        blend: bool,
                        color: bool,
                        cull: bool| {
            let (write, compare) = match depth {
                Depth::Write => (true, wgpu::CompareFunction::Less),
                Depth::Test => (false, wgpu::CompareFunction::LessEqual),
                Depth::Off => (false, wgpu::CompareFunction::Always),
            };
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(label),
                layout: Some(&layout),
                vertex: wgpu::VertexState {
                    module: sm,
                    entry_point: Some("vs_main"),
                    compilation_options: Default::default(),
                    buffers: bufs,
                },
                primitive: wgpu::PrimitiveState {
                    topology: wgpu::PrimitiveTopology::TriangleList,
                    front_face: wgpu::FrontFace::Ccw,
                    cull_mode: cull.then_some(wgpu::Face::Back),
                    ..Default::default()
                },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: DEPTH_FORMAT,
                    depth_write_enabled: Some(write),
                    depth_compare: Some(compare),
                    stencil: Default::default(),
                    bias: Default::default(),
                }),
                multisample: wgpu::MultisampleState {
                    count: samples,
                    mask: !0,
                    alpha_to_coverage_enabled: false,
                },
                fragment: Some(wgpu::FragmentState {
                    module: sm,
                    entry_point: Some("fs_main"),
                    compilation_options: Default::default(),
                    targets: &[Some(wgpu::ColorTargetState {
                        format,
                        blend: blend.then_some(wgpu::BlendState::ALPHA_BLENDING),
                        write_mask: if color {
                            wgpu::ColorWrites::ALL
                        } else {
                            wgpu::ColorWrites::empty()
                        },
                    })],
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        use Depth::*;
        let flat = pipeline("flat", &flat_sm, &flat_bufs, Off, true, true, false);
        let solid = pipeline("solid", &solid_sm, &solid_bufs, Write, false, true, true);
        let ghost_depth = pipeline(
            "ghost depth",
            &solid_sm,
            &solid_bufs,
            Write,
            false,
            false,
            true,
        );
        let ghost_color = pipeline("ghost", &solid_sm, &solid_bufs, Test, true, true, true);
        let line_depth = pipeline("line", &line_sm, &line_bufs, Test, true, true, false);
        let line_top = pipeline("line top", &line_sm, &line_bufs, Off, true, true, false);
        let marker_depth = pipeline("marker", &marker_sm, &marker_bufs, Test, true, true, false);
        let marker_top = pipeline(
            "marker top",
            &marker_sm,
            &marker_bufs,
            Off,
            true,
            true,
            false,
        );

        let upload_mesh = |label: &str, (v, i): (Vec<MeshVertex>, Vec<u32>)| Mesh {
            vertices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents: bytemuck::cast_slice(&v),
                usage: wgpu::BufferUsages::VERTEX,
            }),
            indices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents: bytemuck::cast_slice(&i),
                usage: wgpu::BufferUsages::INDEX,
            }),
            count: i.len() as u32,
        };
        Self {
            format,
            samples,
            encode_srgb: !format.is_srgb(),
            globals,
            bind_group,
            flat,
            solid,
            ghost_depth,
            ghost_color,
            line_depth,
            line_top,
            marker_depth,
            marker_top,
            capsule: upload_mesh("capsule", capsule_mesh(24, 16)),
            cube: upload_mesh("cube", cube_mesh()),
            buf_flat: DynBuf::new("ground"),
            buf_caps: DynBuf::new("capsules"),
            buf_boxes: DynBuf::new("boxes"),
            buf_ghost_caps: DynBuf::new("ghost capsules"),
            buf_ghost_boxes: DynBuf::new("ghost boxes"),
            buf_lines: DynBuf::new("lines"),
            buf_markers: DynBuf::new("markers"),
            buf_top_lines: DynBuf::new("overlay lines"),
            buf_top_markers: DynBuf::new("overlay markers"),
            buf_2d: DynBuf::new("2d lines"),
            targets: None,
            st_flat: Vec::new(),
            st_caps: Vec::new(),
            st_boxes: Vec::new(),
            st_lines: Vec::new(),
            st_markers: Vec::new(),
        }
    }

    /// The colour format this renderer draws into.
    pub fn format(&self) -> wgpu::TextureFormat {
        self.format
    }
    /// The MSAA sample count.
    pub fn samples(&self) -> u32 {
        self.samples
    }

    /// Uploads `scene` and records its drawing, seen by `camera`, into `encoder`, writing the
    /// (resolved) picture to `target`, a single-sampled `width × height` view of [`Self::format`]
    /// with `RENDER_ATTACHMENT` usage. The target is cleared to the scene's background.
    /// Submit the encoder on `queue` afterwards (uploads go through `queue.write_buffer`).
    #[allow(clippy::too_many_arguments)]
    pub fn render(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        target: &wgpu::TextureView,
        width: u32,
        height: u32,
        scene: &Scene,
        camera: &Camera,
    ) {
        let (width, height) = (width.max(1), height.max(1));
        self.ensure_targets(device, width, height);
        let aspect = f64::from(width) / f64::from(height);
        let eye = camera.eye();
        let back = camera.back();
        let light = normalize3([0.35, -0.55, 0.85]);
        let g = Globals {
            view_proj: camera.view_projection(aspect),
            eye: [
                eye[0] as f32,
                eye[1] as f32,
                eye[2] as f32,
                if camera.orthographic { 1.0 } else { 0.0 },
            ],
            light: [light[0], light[1], light[2], 0.38],
            viewport: [
                width as f32,
                height as f32,
                (height as f32 / REFERENCE_HEIGHT_PX).max(1.0),
                if self.encode_srgb { 1.0 } else { 0.0 },
            ],
            back: [back[0] as f32, back[1] as f32, back[2] as f32, 0.0],
        };
        queue.write_buffer(&self.globals, 0, bytemuck::bytes_of(&g));
        self.upload(device, queue, scene);

        let t = self.targets.as_ref().expect("targets were just ensured");
        let (view, resolve) = match &t.msaa {
            Some(m) => (m, Some(target)),
            None => (target, None),
        };
        let bg = lin4(scene.background);
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("halfstep scene"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target: resolve,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color {
                        r: f64::from(bg[0]),
                        g: f64::from(bg[1]),
                        b: f64::from(bg[2]),
                        a: f64::from(bg[3]),
                    }),
                    store: if resolve.is_some() {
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
        pass.set_bind_group(0, &self.bind_group, &[]);

        if let Some(s) = self.buf_flat.slice() {
            pass.set_pipeline(&self.flat);
            pass.set_vertex_buffer(0, s);
            pass.draw(0..self.buf_flat.len, 0..1);
        }
        let draw_solids = |pass: &mut wgpu::RenderPass<'_>, caps: &DynBuf, boxes: &DynBuf| {
            for (mesh, buf) in [(&self.capsule, caps), (&self.cube, boxes)] {
                if let Some(s) = buf.slice() {
                    pass.set_vertex_buffer(0, mesh.vertices.slice(..));
                    pass.set_vertex_buffer(1, s);
                    pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
                    pass.draw_indexed(0..mesh.count, 0, 0..buf.len);
                }
            }
        };
        pass.set_pipeline(&self.solid);
        draw_solids(&mut pass, &self.buf_caps, &self.buf_boxes);
        let draw_instances =
            |pass: &mut wgpu::RenderPass<'_>, p: &wgpu::RenderPipeline, b: &DynBuf| {
                if let Some(s) = b.slice() {
                    pass.set_pipeline(p);
                    pass.set_vertex_buffer(0, s);
                    pass.draw(0..6, 0..b.len);
                }
            };
        draw_instances(&mut pass, &self.line_depth, &self.buf_lines);
        draw_instances(&mut pass, &self.marker_depth, &self.buf_markers);
        if self.buf_ghost_caps.len + self.buf_ghost_boxes.len > 0 {
            pass.set_pipeline(&self.ghost_depth);
            draw_solids(&mut pass, &self.buf_ghost_caps, &self.buf_ghost_boxes);
            pass.set_pipeline(&self.ghost_color);
            draw_solids(&mut pass, &self.buf_ghost_caps, &self.buf_ghost_boxes);
        }
        draw_instances(&mut pass, &self.line_top, &self.buf_top_lines);
        draw_instances(&mut pass, &self.marker_top, &self.buf_top_markers);
        draw_instances(&mut pass, &self.line_top, &self.buf_2d);
    }

    fn ensure_targets(&mut self, device: &wgpu::Device, width: u32, height: u32) {
        if self
            .targets
            .as_ref()
            .is_some_and(|t| t.size == (width, height))
        {
            return;
        }
        let size = wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        };
        let tex = |label: &str, format| {
            device
                .create_texture(&wgpu::TextureDescriptor {
                    label: Some(label),
                    size,
                    mip_level_count: 1,
                    sample_count: self.samples,
                    dimension: wgpu::TextureDimension::D2,
                    format,
                    usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                    view_formats: &[],
                })
                .create_view(&Default::default())
        };
        self.targets = Some(Targets {
            size: (width, height),
            msaa: (self.samples > 1).then(|| tex("halfstep msaa", self.format)),
            depth: tex("halfstep depth", DEPTH_FORMAT),
        });
    }

    fn upload(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, scene: &Scene) {
        self.st_flat.clear();
        self.st_flat.extend(scene.ground.iter().map(gpu_flat));
        self.buf_flat.upload(device, queue, &self.st_flat);

        for (list, caps, boxes) in [
            (&scene.solids, &mut self.buf_caps, &mut self.buf_boxes),
            (
                &scene.ghosts,
                &mut self.buf_ghost_caps,
                &mut self.buf_ghost_boxes,
            ),
        ] {
            self.st_caps.clear();
            self.st_boxes.clear();
            for s in list {
                match s.kind {
                    SolidKind::Capsule => self.st_caps.push(gpu_solid(s)),
                    SolidKind::Box => self.st_boxes.push(gpu_solid(s)),
                }
            }
            caps.upload(device, queue, &self.st_caps);
            boxes.upload(device, queue, &self.st_boxes);
        }

        for (list, buf) in [
            (&scene.lines, &mut self.buf_lines),
            (&scene.overlay_lines, &mut self.buf_top_lines),
        ] {
            self.st_lines.clear();
            self.st_lines.extend(list.iter().map(gpu_line));
            buf.upload(device, queue, &self.st_lines);
        }
        self.st_lines.clear();
        self.st_lines.extend(scene.lines_2d.iter().map(gpu_line_2d));
        self.buf_2d.upload(device, queue, &self.st_lines);

        for (list, buf) in [
            (&scene.markers, &mut self.buf_markers),
            (&scene.overlay_markers, &mut self.buf_top_markers),
        ] {
            self.st_markers.clear();
            self.st_markers.extend(list.iter().map(gpu_marker));
            buf.upload(device, queue, &self.st_markers);
        }
    }
}

fn normalize3(v: [f32; 3]) -> [f32; 3] {
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    [v[0] / n, v[1] / n, v[2] / n]
}
fn v4(v: [f32; 3], w: f32) -> [f32; 4] {
    [v[0], v[1], v[2], w]
}
fn gpu_flat(v: &FlatVertex) -> GpuFlat {
    GpuFlat {
        pos: v4(v.pos, 1.0),
        color: lin4(v.color),
    }
}
fn gpu_solid(s: &SolidInstance) -> GpuSolid {
    GpuSolid {
        origin: v4(s.origin, 0.0),
        axis: v4(s.axis, 0.0),
        scale: v4(s.scale, 0.0),
        r0: v4(s.rotation[0], 0.0),
        r1: v4(s.rotation[1], 0.0),
        r2: v4(s.rotation[2], 0.0),
        color: lin4(s.color),
    }
}
fn gpu_line(l: &LineSeg) -> GpuLine {
    GpuLine {
        a: v4(l.a, 0.0),
        b: v4(l.b, l.width_px),
        color: lin4(l.color),
    }
}
fn gpu_line_2d(l: &Line2d) -> GpuLine {
    GpuLine {
        a: [l.a_px[0], l.a_px[1], 0.0, 1.0],
        b: [l.b_px[0], l.b_px[1], 0.0, l.width_px],
        color: lin4(l.color),
    }
}
fn gpu_marker(m: &Marker) -> GpuMarker {
    GpuMarker {
        pos: v4(m.pos, m.size_px),
        color: lin4(m.color),
        params: [
            match m.shape {
                MarkerShape::Disc => 0.0,
                MarkerShape::Ring => 1.0,
            },
            0.0,
            0.0,
            0.0,
        ],
    }
}

/// Unit capsule: hemisphere of unit radius at `tip = 1` (`z ≥ 0`) and at `tip = 0` (`z ≤ 0`),
/// joined by the cylinder between the duplicated equators; outward CCW triangles.
fn capsule_mesh(segments: u32, stacks: u32) -> (Vec<MeshVertex>, Vec<u32>) {
    let half = stacks / 2;
    let mut v = Vec::new();
    let rings: Vec<(u32, f32)> = (0..=half)
        .map(|i| (i, 1.0))
        .chain((half..=stacks).map(|i| (i, 0.0)))
        .collect();
    for &(i, tip) in &rings {
        let theta = std::f32::consts::FRAC_PI_2 - std::f32::consts::PI * i as f32 / stacks as f32;
        let (sz, cz) = theta.sin_cos();
        for j in 0..=segments {
            let phi = std::f32::consts::TAU * j as f32 / segments as f32;
            let (sp, cp) = phi.sin_cos();
            let d = [cz * cp, cz * sp, sz];
            v.push(MeshVertex {
                pos: d,
                normal: d,
                tip,
            });
        }
    }
    let row = segments + 1;
    let mut idx = Vec::new();
    for k in 0..rings.len() as u32 - 1 {
        for j in 0..segments {
            let p00 = k * row + j;
            let p01 = p00 + 1;
            let p10 = p00 + row;
            let p11 = p10 + 1;
            idx.extend_from_slice(&[p00, p10, p11, p00, p11, p01]);
        }
    }
    (v, idx)
}

/// Unit cube (corners at ±1) with per-face normals; outward CCW triangles.
fn cube_mesh() -> (Vec<MeshVertex>, Vec<u32>) {
    let mut v = Vec::new();
    let mut idx = Vec::new();
    for axis in 0..3 {
        for sign in [-1.0f32, 1.0] {
            let mut n = [0.0f32; 3];
            n[axis] = sign;
            // u × w = n.
            let mut u = [0.0f32; 3];
            let mut w = [0.0f32; 3];
            u[(axis + 1) % 3] = 1.0;
            w[(axis + 2) % 3] = sign;
            let base = v.len() as u32;
            for (su, sw) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                let pos = [0, 1, 2].map(|k| n[k] + su * u[k] + sw * w[k]);
                v.push(MeshVertex {
                    pos,
                    normal: n,
                    tip: 0.0,
                });
            }
            idx.extend_from_slice(&[base, base + 1, base + 2, base, base + 2, base + 3]);
        }
    }
    (v, idx)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cross(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    }

    /// Every triangle's winding normal points the way of its vertex normals (outward).
    fn check_outward(mesh: (Vec<MeshVertex>, Vec<u32>), name: &str) {
        let (v, i) = mesh;
        for t in i.chunks(3) {
            let [a, b, c] = [t[0], t[1], t[2]].map(|k| v[k as usize]);
            let e1 = [0, 1, 2].map(|k| b.pos[k] - a.pos[k]);
            let e2 = [0, 1, 2].map(|k| c.pos[k] - a.pos[k]);
            let n = cross(e1, e2);
            let area2 = n.iter().map(|x| x * x).sum::<f32>();
            if area2 < 1e-12 {
                continue; // degenerate at the poles
            }
            let avg = [0, 1, 2].map(|k| a.normal[k] + b.normal[k] + c.normal[k]);
            let d: f32 = (0..3).map(|k| n[k] * avg[k]).sum();
            assert!(d > 0.0, "{name}: inward triangle {t:?}");
        }
    }

    #[test]
    fn meshes_wind_outward() {
        check_outward(cube_mesh(), "cube");
        // The cylinder band is degenerate in unit space (tip differs only): check the caps.
        check_outward(capsule_mesh(12, 8), "capsule");
    }
}
