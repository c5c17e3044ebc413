//! The workbench window: winit + egui-winit + egui-wgpu, the 3D view rendered with
//! [`crate::render::Renderer`] into a texture shown by egui. Renders on demand only.

use super::options::Options;
use super::smoke::{Smoke, Step};
use super::ui::{self, View3d};
use super::{App, Error, Status, Tab};
use crate::dynamics::Data;
use crate::render::Renderer;
use crate::scenario::Scenario;
use crate::scene::{Scene, SceneInput, build_scene_into};
use std::sync::Arc;
use std::time::{Duration, Instant};
use winit::application::ApplicationHandler;
use winit::event::{StartCause, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::window::{Window, WindowId};

const VIEW_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

struct ViewTex {
    _texture: wgpu::Texture,
    view: wgpu::TextureView,
    id: egui::TextureId,
    size: [u32; 2],
}

struct Gpu {
    surface: wgpu::Surface<'static>,
    device: wgpu::Device,
    queue: wgpu::Queue,
    config: wgpu::SurfaceConfiguration,
    egui: egui_wgpu::Renderer,
    scene: Renderer,
    tex: Option<ViewTex>,
}

/// Frame statistics (for the smoke mode and the report).
#[derive(Default)]
struct Stats {
    frames: Vec<f64>,
}

struct Shell {
    app: App,
    instance: wgpu::Instance,
    window: Option<Arc<Window>>,
    gpu: Option<Gpu>,
    state: Option<egui_winit::State>,
    ctx: egui::Context,
    view: View3d,
    error: Option<Error>,
    /// The environment's options, read once at start-up.
    opts: Options,
    last: Instant,
    input: SceneInput,
    scene: Scene,
    data: Option<Data>,
    smoke: Smoke,
    stats: Stats,
    /// Frames painted so far.
    paints: usize,
    /// When egui asked for its next repaint (None: only on input).
    wake_at: Option<Instant>,
    /// The frame's clear colour.
    clear: egui::Color32,
}

/// Opens the workbench window on the paper scenario (or the last one) and runs until closed.
/// Errors (no display, no adapter) come back as one line, never a panic.
pub fn run() -> Result<(), Error> {
    if std::env::var_os("DISPLAY").is_none() && std::env::var_os("WAYLAND_DISPLAY").is_none() {
        return Err(Error::NoDisplay(
            "neither DISPLAY nor WAYLAND_DISPLAY is set".into(),
        ));
    }
    let opts = Options::from_env();
    let event_loop = std::panic::catch_unwind(EventLoop::<()>::new)
        .map_err(|_| Error::NoDisplay("the windowing system could not be opened".into()))?
        .map_err(|e| Error::NoDisplay(e.to_string()))?;
    let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_with_display_handle_from_env(
        Box::new(event_loop.owned_display_handle()),
    ));
    let mut app = App::paper();
    app.no_dialog = opts.no_dialog;
    if let Some(d) = &opts.config_dir {
        let (s, mut warnings) = super::files::load_settings(d);
        app.config_dir = Some(d.clone());
        app.apply_settings(&s);
        if let Status::Warning(w) = &app.status {
            warnings.push(w.clone());
        }
        if let Some(p) = &s.last_scenario
            && p.exists()
            && let Ok(sc) = Scenario::load(p)
        {
            app.replace_scenario(sc, Some(p.clone()));
        }
        if !warnings.is_empty() {
            app.status = Status::Warning(warnings.join("; "));
        }
        let rec = d.join("recovery.toml");
        if rec.exists() {
            app.recovery_found = Some(rec);
        }
    }
    // Smoke mode may scrub another tab (HALFSTEP_SMOKE_TAB) or drag (HALFSTEP_SMOKE_DRAG).
    let smoke = Smoke::new(&opts, &mut app);
    // Edits re-simulate on a background thread; a finished one wakes the loop to show it.
    let proxy = std::sync::Mutex::new(event_loop.create_proxy());
    app.go_live(Some(Arc::new(move || {
        if let Ok(p) = proxy.lock() {
            let _ = p.send_event(());
        }
    })));
    let mut shell = Shell {
        app,
        instance,
        window: None,
        gpu: None,
        state: None,
        ctx: egui::Context::default(),
        view: View3d::default(),
        error: None,
        last: Instant::now(),
        input: SceneInput::default(),
        scene: Scene::default(),
        data: None,
        smoke,
        stats: Stats::default(),
        opts,
        paints: 0,
        wake_at: None,
        clear: egui::Color32::BLACK,
    };
    event_loop.set_control_flow(ControlFlow::Wait);
    event_loop
        .run_app(&mut shell)
        .map_err(|e| Error::EventLoop(e.to_string()))?;
    if let Some(e) = shell.error {
        return Err(e);
    }
    shell.app.save_settings();
    if !shell.stats.frames.is_empty() {
        let mut f = shell.stats.frames.clone();
        f.sort_by(f64::total_cmp);
        // The first frames build the pipelines (startup, before anyone can scrub).
        let warm: Vec<f64> = shell.stats.frames.iter().skip(3).copied().collect();
        let warm_max = warm.iter().copied().fold(0.0, f64::max);
        let p95 = f[(f.len() * 95 / 100).min(f.len() - 1)];
        eprintln!(
            "halfstep: {} frames, median {:.1} ms, p95 {p95:.1} ms, max {:.1} ms (after the first 3: max {warm_max:.1} ms); re-simulation {:.0} ms",
            f.len(),
            f[f.len() / 2],
            f[f.len() - 1],
            shell.app.last_sim_ms
        );
    }
    Ok(())
}

impl Shell {
    fn init(&mut self, el: &ActiveEventLoop) -> Result<(), Error> {
        let attrs = Window::default_attributes()
            .with_title("halfstep workbench")
            .with_inner_size({
                let (w, h) = self.app.layout.window.unwrap_or((1280.0, 800.0));
                winit::dpi::LogicalSize::new(w, h)
            });
        let window = Arc::new(
            el.create_window(attrs)
                .map_err(|e| Error::NoWindow(e.to_string()))?,
        );
        let surface =
            self.instance
                .create_surface(window.clone())
                .map_err(|e| Error::NoGraphics {
                    what: "surface",
                    msg: e.to_string(),
                })?;
        let adapter =
            pollster::block_on(self.instance.request_adapter(&wgpu::RequestAdapterOptions {
                power_preference: wgpu::PowerPreference::HighPerformance,
                force_fallback_adapter: false,
                compatible_surface: Some(&surface),
                apply_limit_buckets: false,
            }))
            .map_err(|e| Error::NoGraphics {
                what: "adapter",
                msg: e.to_string(),
            })?;
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("halfstep workbench"),
            required_features: wgpu::Features::empty(),
            required_limits: adapter.limits(),
            experimental_features: Default::default(),
            memory_hints: wgpu::MemoryHints::Performance,
            trace: Default::default(),
        }))
        .map_err(|e| Error::NoGraphics {
            what: "device",
            msg: e.to_string(),
        })?;
        device.on_uncaptured_error(Arc::new(|e: wgpu::Error| {
            eprintln!("halfstep: graphics device error: {e}");
        }));
        let size = window.inner_size();
        let caps = surface.get_capabilities(&adapter);
        let format = caps
            .formats
            .iter()
            .copied()
            .find(|f| !f.is_srgb())
            .or_else(|| caps.formats.first().copied())
            .ok_or(Error::Surface("the graphics surface offers no format"))?;
        let mut config = surface
            .get_default_config(&adapter, size.width.max(1), size.height.max(1))
            .ok_or(Error::Surface(
                "the graphics surface is not supported by the adapter",
            ))?;
        config.format = format;
        config.present_mode = if self.opts.no_vsync {
            wgpu::PresentMode::AutoNoVsync
        } else {
            wgpu::PresentMode::AutoVsync
        };
        surface.configure(&device, &config);
        let egui_r =
            egui_wgpu::Renderer::new(&device, format, egui_wgpu::RendererOptions::default());
        // MSAA costs much on a CPU adapter: 4x on GPUs, 1x on lavapipe/llvmpipe unless asked.
        let cpu = adapter.get_info().device_type == wgpu::DeviceType::Cpu;
        let samples = self.opts.msaa.unwrap_or(if cpu { 1 } else { 4 });
        let scene_r = Renderer::new(&device, VIEW_FORMAT, samples);
        // egui's anti-aliasing feathers every edge with extra thin triangles (3x the triangles
        // of the plots), which a CPU rasteriser pays for: off there unless HALFSTEP_FEATHER=1.
        if cpu && !self.opts.feather {
            self.ctx.tessellation_options_mut(|o| o.feathering = false);
        }
        // The panels' background comes from the frame's clear instead of a window-sized
        // blended fill (same picture; on lavapipe the egui pass goes from ~10 to ~6 ms).
        self.clear = self.ctx.global_style().visuals.panel_fill;
        self.ctx
            .all_styles_mut(|s| s.visuals.panel_fill = egui::Color32::TRANSPARENT);
        let max_side = device.limits().max_texture_dimension_2d as usize;
        self.state = Some(egui_winit::State::new(
            self.ctx.clone(),
            egui::ViewportId::ROOT,
            &window,
            Some(window.scale_factor() as f32),
            None,
            Some(max_side),
        ));
        self.gpu = Some(Gpu {
            surface,
            device,
            queue,
            config,
            egui: egui_r,
            scene: scene_r,
            tex: None,
        });
        window.request_redraw();
        self.window = Some(window);
        Ok(())
    }

    // ~125 lines: one frame's stages in the order they run (input, UI, 3D, egui pass, present,
    // stats); the stages that stand alone are the functions at the end of this file.
    fn paint(&mut self, el: &ActiveEventLoop) {
        let t0 = Instant::now();
        self.paints += 1;
        self.wake_at = None;
        if self.window.is_none() || self.state.is_none() || self.gpu.is_none() {
            return;
        }
        let now = Instant::now();
        let elapsed = now.duration_since(self.last).as_secs_f64().min(0.25);
        self.last = now;
        self.app.tick(elapsed);
        let polled = self.app.poll();
        match self.smoke.before_frame(&mut self.app, polled) {
            Step::Paint => {}
            Step::Skip => return,
            Step::Exit => {
                el.exit();
                return;
            }
        }
        let (Some(window), Some(state), Some(gpu)) = (&self.window, &mut self.state, &mut self.gpu)
        else {
            return;
        };
        let raw = state.take_egui_input(window);
        let app = &mut self.app;
        let view = &mut self.view;
        view.texture = gpu.tex.as_ref().map(|t| (t.id, t.size));
        let out = self.ctx.run_ui(raw, |ui| ui::workbench(ui, app, view));
        let t_ui = t0.elapsed().as_secs_f64() * 1e3;
        state.handle_platform_output(window, out.platform_output);
        if self.app.quit {
            self.app.clear_recovery();
            el.exit();
            return;
        }
        let mut textures = out.textures_delta;
        for (id, deltas) in textures.set.drain() {
            for d in deltas {
                gpu.egui.update_texture(&gpu.device, &gpu.queue, id, &d);
            }
        }
        // HALFSTEP_FRAME_PROF: wait for the device after each pass to attribute its time (slower).
        let prof = self.opts.frame_prof;
        let t_tess = Instant::now();
        let jobs = self.ctx.tessellate(out.shapes, out.pixels_per_point);
        let tess_ms = t_tess.elapsed().as_secs_f64() * 1e3;
        let mut encoder = gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("frame"),
            });
        // The 3D view, when something it shows changed.
        let want = self.view.want_px;
        // Only while the 3D tab is shown: a hidden view waits (dirty) until it is.
        let shown = self.app.tab == Tab::View3d;
        if want[0] > 0
            && shown
            && (self.app.scene_dirty || gpu.tex.as_ref().is_none_or(|t| t.size != want))
        {
            let t3 = Instant::now();
            if ensure_view_texture(gpu, want) {
                window.request_redraw();
            }
            let parts = (&mut self.data, &mut self.input, &mut self.scene);
            render_view(gpu, &mut encoder, &mut self.app, parts, prof);
            self.view.render_ms = t3.elapsed().as_secs_f64() * 1e3;
        }
        if let Some((w, h, path)) = self.app.screenshot_request.take() {
            self.app.screenshot(w, h, &path);
        }
        let t_acq = Instant::now();
        let frame = match gpu.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(f)
            | wgpu::CurrentSurfaceTexture::Suboptimal(f) => f,
            wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                gpu.surface.configure(&gpu.device, &gpu.config);
                window.request_redraw();
                gpu.queue.submit([encoder.finish()]);
                return;
            }
            _ => {
                gpu.queue.submit([encoder.finish()]);
                window.request_redraw();
                return;
            }
        };
        let target = frame
            .texture
            .create_view(&wgpu::TextureViewDescriptor::default());
        let sd = egui_wgpu::ScreenDescriptor {
            size_in_pixels: [gpu.config.width, gpu.config.height],
            pixels_per_point: out.pixels_per_point,
        };
        let mut cmds = gpu
            .egui
            .update_buffers(&gpu.device, &gpu.queue, &mut encoder, &jobs, &sd);
        egui_pass(gpu, &mut encoder, &target, self.clear, &jobs, &sd);
        cmds.push(encoder.finish());
        let t_sub = Instant::now();
        gpu.queue.submit(cmds);
        if prof {
            let _ = gpu.device.poll(wgpu::PollType::wait_indefinitely());
        }
        let egui_ms = t_sub.elapsed().as_secs_f64() * 1e3;
        let t_pres = Instant::now();
        window.pre_present_notify();
        gpu.queue.present(frame);
        if prof {
            let parts = [t_ui, tess_ms, self.view.render_ms, egui_ms];
            print_parts(&jobs, parts, t_pres.elapsed().as_secs_f64() * 1e3);
        }
        for id in textures.free.drain() {
            gpu.egui.free_texture(&id);
        }
        let ms = t0.elapsed().as_secs_f64() * 1e3;
        self.view.frame_ms = ms;
        if self.opts.frame_log {
            eprintln!(
                "frame {ms:.1} ms: ui {t_ui:.1}, acquire+egui+present {:.1}",
                t_acq.elapsed().as_secs_f64() * 1e3
            );
        }
        if self.smoke.active() || self.opts.frame_stats {
            self.stats.frames.push(ms);
        }
        if self.smoke.after_frame(&self.app) == Step::Exit {
            el.exit();
            return;
        }
        // On demand: the next frame only when egui or playback asks for one.
        let delay = out
            .viewport_output
            .get(&egui::ViewportId::ROOT)
            .map_or(Duration::MAX, |v| v.repaint_delay);
        let dirty_view = self.app.scene_dirty && self.app.tab == Tab::View3d;
        if self.app.play.playing || self.smoke.active() || delay.is_zero() || dirty_view {
            window.request_redraw();
        } else if delay < Duration::from_secs(3600) {
            self.wake_at = Some(Instant::now() + delay);
        }
    }
}

impl ApplicationHandler for Shell {
    fn resumed(&mut self, el: &ActiveEventLoop) {
        if self.window.is_some() {
            return;
        }
        if let Err(e) = self.init(el) {
            self.error = Some(e);
            el.exit();
        }
    }

    fn user_event(&mut self, _el: &ActiveEventLoop, (): ()) {
        // The background re-simulation finished: show it.
        if let Some(w) = &self.window {
            w.request_redraw();
        }
    }

    fn new_events(&mut self, _el: &ActiveEventLoop, cause: StartCause) {
        if let StartCause::ResumeTimeReached { .. } = cause
            && self.wake_at.is_some_and(|t| Instant::now() >= t)
            && let Some(w) = &self.window
        {
            self.wake_at = None;
            w.request_redraw();
        }
    }

    fn about_to_wait(&mut self, el: &ActiveEventLoop) {
        // Sleep until egui's next requested repaint or the idle probe's deadline, else until
        // input arrives: nothing runs while the workbench is idle.
        let (probe, step) = self.smoke.probe(self.paints);
        if step == Step::Exit {
            el.exit();
        }
        let next = match (self.wake_at, probe) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        };
        el.set_control_flow(match next {
            Some(t) => ControlFlow::WaitUntil(t),
            None => ControlFlow::Wait,
        });
    }

    fn window_event(&mut self, el: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let (Some(window), Some(state)) = (&self.window, &mut self.state) else {
            return;
        };
        let resp = state.on_window_event(window, &event);
        match event {
            WindowEvent::CloseRequested => {
                self.app.request_quit();
                if self.app.quit {
                    el.exit();
                } else {
                    window.request_redraw();
                }
            }
            WindowEvent::Resized(s) => {
                if let Some(gpu) = &mut self.gpu
                    && s.width > 0
                    && s.height > 0
                {
                    gpu.config.width = s.width;
                    gpu.config.height = s.height;
                    gpu.surface.configure(&gpu.device, &gpu.config);
                    let l = s.to_logical::<f64>(window.scale_factor());
                    self.app.layout.window = Some((l.width, l.height));
                }
                window.request_redraw();
            }
            WindowEvent::RedrawRequested => self.paint(el),
            _ => {
                if resp.repaint {
                    window.request_redraw();
                }
            }
        }
    }
}

/// Makes the 3D view's texture `want` px large (re-registered under the same egui id when it
/// exists); true when it was (re)created.
fn ensure_view_texture(gpu: &mut Gpu, want: [u32; 2]) -> bool {
    if gpu.tex.as_ref().is_some_and(|t| t.size == want) {
        return false;
    }
    let texture = gpu.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("3d view"),
        size: wgpu::Extent3d {
            width: want[0],
            height: want[1],
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: VIEW_FORMAT,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
        view_formats: &[],
    });
    let tv = texture.create_view(&wgpu::TextureViewDescriptor::default());
    let id = match &gpu.tex {
        Some(old) => {
            gpu.egui.update_egui_texture_from_wgpu_texture(
                &gpu.device,
                &tv,
                wgpu::FilterMode::Linear,
                old.id,
            );
            old.id
        }
        None => gpu
            .egui
            .register_native_texture(&gpu.device, &tv, wgpu::FilterMode::Linear),
    };
    gpu.tex = Some(ViewTex {
        _texture: texture,
        view: tv,
        id,
        size: want,
    });
    true
}

/// egui's pass onto the frame's `target`, cleared to `clear` first.
fn egui_pass(
    gpu: &mut Gpu,
    encoder: &mut wgpu::CommandEncoder,
    target: &wgpu::TextureView,
    clear: egui::Color32,
    jobs: &[egui::ClippedPrimitive],
    sd: &egui_wgpu::ScreenDescriptor,
) {
    let mut pass = encoder
        .begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("egui"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: target,
                resolve_target: None,
                depth_slice: None,
                ops: wgpu::Operations {
                    // The surface is not sRGB: egui writes gamma-encoded values.
                    load: wgpu::LoadOp::Clear({
                        let c = clear;
                        wgpu::Color {
                            r: f64::from(c.r()) / 255.0,
                            g: f64::from(c.g()) / 255.0,
                            b: f64::from(c.b()) / 255.0,
                            a: 1.0,
                        }
                    }),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        })
        .forget_lifetime();
    gpu.egui.render(&mut pass, jobs, sd);
}

/// Renders the 3D view of `app` at its cursor into the view texture (with `prof`, waits for the
/// device to finish it) and marks the scene clean.
fn render_view(
    gpu: &mut Gpu,
    encoder: &mut wgpu::CommandEncoder,
    app: &mut App,
    (data, input, scene): (&mut Option<Data>, &mut SceneInput, &mut Scene),
    prof: bool,
) {
    if let Some(model) = app.model() {
        let data = data.get_or_insert_with(|| Data::new(model));
        if app.scene_input_into(data, input) {
            build_scene_into(input, scene);
            if let Some(tex) = &gpu.tex {
                gpu.scene.render(
                    &gpu.device,
                    &gpu.queue,
                    encoder,
                    &tex.view,
                    tex.size[0],
                    tex.size[1],
                    scene,
                    &app.camera,
                );
            }
        }
    }
    app.scene_dirty = false;
    if prof {
        let done = std::mem::replace(
            encoder,
            gpu.device
                .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                    label: Some("frame"),
                }),
        );
        gpu.queue.submit([done.finish()]);
        let _ = gpu.device.poll(wgpu::PollType::wait_indefinitely());
    }
}

/// HALFSTEP_FRAME_PROF's line: the frame's parts (ui, tessellation, 3D, egui pass; present),
/// ms, and the triangles egui drew.
fn print_parts(jobs: &[egui::ClippedPrimitive], parts: [f64; 4], present_ms: f64) {
    let [t_ui, tess_ms, render_ms, egui_ms] = parts;
    let ntri: usize = jobs
        .iter()
        .map(|j| match &j.primitive {
            egui::epaint::Primitive::Mesh(m) => m.indices.len() / 3,
            _ => 0,
        })
        .sum();
    eprintln!(
        "frame parts: ui {t_ui:.1} ms, tessellate {tess_ms:.1} ({ntri} triangles), 3D {render_ms:.1}, egui pass {egui_ms:.1}, present {present_ms:.1}"
    );
}
