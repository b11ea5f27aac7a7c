//! The 3D viewport widget. The scene is built by [`crate::scene`] from the
//! recorded motion and drawn by [`crate::render`] into the app's own texture
//! (MSAA + depth inside the renderer), shown as an egui image; mouse orbit,
//! pan and zoom; double-click resets the camera; the view switch and the
//! legend are egui widgets over it.
//!
//! The texture is sized in physical pixels (HiDPI-correct); a zero-sized
//! panel (a minimised window) renders nothing.

use super::{LINEAR_COLOR, LINEAR_RGB, NONLINEAR_COLOR, NONLINEAR_RGB};
use crate::app::history::{History, Snapshot};
use crate::app::settings::{ModelChoice, Settings, ViewKind};
use crate::physics::{ModelKind, Params, Sample};
use crate::render::{
    Color, GpuContext, HeadlessTarget, LineStyle, Orbit, Polyline, Renderer, TARGET_FORMAT,
};
use crate::scene::{self, CameraRig, PayloadTrack, SceneOptions, TrackStyle, View};
use glam::Vec3;

/// Zoom limits: factor on the distance (or the half height) per unit of the crane's size.
const MIN_DISTANCE: f32 = 0.02;
const MAX_DISTANCE: f32 = 400.0;

/// The scene's view for an app view.
pub fn scene_view(v: ViewKind) -> View {
    match v {
        ViewKind::Inertial => View::Inertial,
        ViewKind::Boom => View::Boom,
        ViewKind::Top => View::Top,
    }
}

fn view_index(v: ViewKind) -> usize {
    ViewKind::ALL.iter().position(|&x| x == v).unwrap_or(0)
}

/// Colours of a model's payload and paths in the 3D view (the plots' colours).
pub fn track_style(kind: ModelKind) -> TrackStyle {
    let [r, g, b] = match kind {
        ModelKind::Linear => LINEAR_RGB,
        ModelKind::Nonlinear => NONLINEAR_RGB,
    };
    let c = Color::srgb(r, g, b);
    TrackStyle {
        payload: c,
        absolute: c,
        relative: c.mix(Color::srgb(0x20, 0x20, 0x20), 0.35),
    }
}

/// The payload tracks shown in the 3D view, kept in step with the clock:
/// the samples of the history in the trace window, then the payload at the
/// clock's exact time (interpolated), so the trails only grow while playing.
#[derive(Debug, Clone)]
pub struct Tracks {
    /// The linear model's track (if it applies), then the exact one's: drawn
    /// in this order, the exact path lies on top where the two coincide.
    tracks: Vec<PayloadTrack>,
    run_generation: u64,
    /// First history index in the tracks.
    start: usize,
    /// Next history index to push.
    next: usize,
    /// Time of the last sample pushed (grid or interpolated).
    last_t: f64,
}

/// Track ids (they key the GPU buffers of the paths).
const LINEAR_TRACK: u32 = 1;
const NONLINEAR_TRACK: u32 = 0;

impl Tracks {
    fn new(history: &History, run_generation: u64) -> Self {
        let p = history.params();
        let mut tracks = Vec::with_capacity(2);
        if history.linear_model().is_ok() {
            tracks.push(PayloadTrack::new(
                LINEAR_TRACK,
                "linear",
                track_style(ModelKind::Linear),
                p,
            ));
        }
        tracks.push(PayloadTrack::new(
            NONLINEAR_TRACK,
            "exact",
            track_style(ModelKind::Nonlinear),
            p,
        ));
        Tracks {
            tracks,
            run_generation,
            start: 0,
            next: 0,
            last_t: f64::NEG_INFINITY,
        }
    }

    fn clear_from(&mut self, start: usize) {
        for t in &mut self.tracks {
            t.clear();
        }
        self.start = start;
        self.next = start;
        self.last_t = f64::NEG_INFINITY;
    }

    fn push(&mut self, nl: &Sample, lin: Option<&Sample>) {
        let n = self.tracks.len();
        if let (true, Some(l)) = (n == 2, lin) {
            self.tracks[0].push(l);
        }
        if let Some(t) = self.tracks.last_mut() {
            t.push(nl);
        }
        self.last_t = nl.t;
    }

    /// Brings the tracks to time `now.t`, keeping about `window` seconds of path.
    fn sync(&mut self, history: &History, now: &Snapshot, window: f64) {
        let nl = history.nonlinear_samples();
        let lin = history.linear_samples();
        let dt = history.dt();
        let i_now = crate::ui::plots::index_at(nl, now.t);
        let keep = (window / dt).ceil() as usize;
        let wanted = i_now.saturating_sub(keep);
        // Going back in time, or the window's start a quarter behind (or ahead of) where it
        // should be: start again from the window's start. Otherwise only append.
        let slack = keep / 4 + 1;
        if now.t < self.last_t || wanted > self.start + slack || wanted + slack < self.start {
            self.clear_from(wanted);
        }
        while self.next <= i_now && self.next < nl.len() {
            let i = self.next;
            if nl[i].t > self.last_t {
                self.push(&nl[i], lin.get(i));
            }
            self.next += 1;
        }
        if now.t > self.last_t {
            self.push(&now.nonlinear, now.linear.as_ref());
        }
    }

    /// The tracks of the models shown (contiguous: linear first).
    fn shown(&self, models: ModelChoice) -> &[PayloadTrack] {
        let n = self.tracks.len();
        match models {
            ModelChoice::Both => &self.tracks,
            ModelChoice::Nonlinear => &self.tracks[n.saturating_sub(1)..],
            ModelChoice::Linear => &self.tracks[..n.saturating_sub(1)],
        }
    }
}

/// The viewport's plain data: one camera per view (`None`: the fitted
/// default, computed on the next frame) and the payload tracks.
#[derive(Debug, Clone, Default)]
pub struct ViewportState {
    pub rigs: [Option<CameraRig>; 3],
    tracks: Option<Tracks>,
    /// The parameters the cameras were fitted for.
    fitted_for: Option<Params>,
}

impl ViewportState {
    /// Updates the tracks to the clock and returns those shown.
    fn prepare(
        &mut self,
        history: &History,
        settings: &Settings,
        now: &Snapshot,
        run_generation: u64,
    ) -> &[PayloadTrack] {
        if self.fitted_for != Some(*history.params()) {
            // Another crane: the cameras are fitted again.
            self.rigs = [None; 3];
            self.fitted_for = Some(*history.params());
        }
        let stale = self
            .tracks
            .as_ref()
            .is_none_or(|t| t.run_generation != run_generation);
        if stale {
            self.tracks = Some(Tracks::new(history, run_generation));
        }
        let window = if settings.traces {
            settings.trace_seconds
        } else {
            0.0
        };
        let tracks = self
            .tracks
            .get_or_insert_with(|| Tracks::new(history, run_generation));
        tracks.sync(history, now, window);
        tracks.shown(settings.models)
    }

    /// The camera of `view`, fitting the default one if needed.
    fn rig(
        &mut self,
        view: ViewKind,
        params: &Params,
        t: f64,
        size: [u32; 2],
        exaggeration: f64,
    ) -> CameraRig {
        let i = view_index(view);
        if let Some(r) = self.rigs[i] {
            return r;
        }
        let tracks = self.tracks.as_ref().map_or(&[][..], |t| &t.tracks[..]);
        let r = scene::default_rig(scene_view(view), params, t, tracks, size, exaggeration);
        self.rigs[i] = Some(r);
        r
    }

    /// Applies mouse input over the viewport (`size` in px, `ppp` px per point).
    fn interact(
        &mut self,
        view: ViewKind,
        response: &egui::Response,
        size: [u32; 2],
        ppp: f32,
        span: f32,
    ) {
        let i = view_index(view);
        if response.double_clicked() {
            self.rigs[i] = None;
            return;
        }
        let Some(rig) = self.rigs[i].as_mut() else {
            return;
        };
        let (scroll, zoom_delta, shift) = response
            .ctx
            .input(|i| (i.smooth_scroll_delta.y, i.zoom_delta(), i.modifiers.shift));
        let mut factor = if response.hovered() {
            (-scroll * 0.0025).exp()
        } else {
            1.0
        };
        if response.hovered() && zoom_delta.is_finite() && zoom_delta > 0.0 {
            factor /= zoom_delta;
        }
        let d = response.drag_delta() * ppp;
        let pan = response.dragged_by(egui::PointerButton::Secondary)
            || response.dragged_by(egui::PointerButton::Middle)
            || (response.dragged_by(egui::PointerButton::Primary) && shift);
        let orbit = response.dragged_by(egui::PointerButton::Primary) && !shift;
        let h = size[1].max(1) as f32;
        match rig {
            CameraRig::Inertial(o) | CameraRig::Boom(o) => {
                if orbit {
                    o.yaw -= d.x * 0.008 / ppp;
                    o.pitch = (o.pitch + d.y * 0.008 / ppp).clamp(-0.3, Orbit::MAX_PITCH);
                }
                if pan {
                    let m_per_px = 2.0 * o.distance * (0.5 * scene::FOV_Y).tan() / h;
                    let (sy, cy) = o.yaw.sin_cos();
                    let right = Vec3::new(-sy, cy, 0.0);
                    let up = Vec3::Z;
                    o.target += (-d.x * right + d.y * up) * m_per_px;
                }
                o.distance = (o.distance * factor).clamp(MIN_DISTANCE * span, MAX_DISTANCE * span);
            }
            CameraRig::Top {
                center,
                half_height,
            } => {
                if orbit || pan {
                    let m_per_px = 2.0 * *half_height / h;
                    center[0] -= d.x * m_per_px;
                    center[1] += d.y * m_per_px;
                }
                *half_height =
                    (*half_height * factor).clamp(MIN_DISTANCE * span, MAX_DISTANCE * span);
            }
        }
    }
}

/// In "both" mode the two payloads nearly coincide: the linear one is drawn
/// as a ring around its position (horizontal) instead of a second sphere, and
/// its paths wider, under the exact ones, so that the exact payload stays
/// visible and any gap between them shows as the ring moving off the sphere.
fn linear_as_ring(scene: &mut crate::render::Scene<'_>, models: ModelChoice, size: [u32; 2]) {
    if models != ModelChoice::Both {
        return;
    }
    // The linear paths wider, under the exact ones.
    let style = track_style(ModelKind::Linear);
    for trail in &mut scene.trails {
        if trail.style.color == style.absolute || trail.style.color == style.relative {
            trail.style.width_px *= 2.2;
        }
    }
    let lin = style.payload;
    let Some(i) = scene.spheres.iter().position(|s| s.color == lin) else {
        return;
    };
    let s = scene.spheres.remove(i);
    let r = 1.45 * s.radius;
    let n = 48;
    let points = (0..=n)
        .map(|k| {
            let a = std::f32::consts::TAU * k as f32 / n as f32;
            s.center + Vec3::new(r * a.cos(), r * a.sin(), 0.0)
        })
        .collect();
    let ui = (size[1] as f32 / 720.0).clamp(0.75, 3.0);
    scene.polylines.push(Polyline {
        points,
        style: LineStyle::solid(lin, 3.0 * ui),
    });
}

/// The scene of the current state at `size` px.
fn build<'a>(
    vp: &'a mut ViewportState,
    history: &History,
    settings: &Settings,
    now: &Snapshot,
    run_generation: u64,
    size: [u32; 2],
    labels: bool,
) -> crate::render::Scene<'a> {
    let x = f64::from(settings.exaggeration);
    vp.prepare(history, settings, now, run_generation);
    let rig = vp.rig(settings.view, history.params(), now.t, size, x);
    let (abs, rel) = settings.paths.in_view(settings.view);
    let options = SceneOptions {
        rig,
        size,
        absolute_paths: settings.traces && abs,
        relative_paths: settings.traces && rel,
        exaggeration: x,
        labels,
    };
    let tracks = vp
        .tracks
        .as_ref()
        .map_or(&[][..], |t| t.shown(settings.models));
    let mut scene = scene::build_scene(history.params(), now.t, tracks, &options);
    linear_as_ring(&mut scene, settings.models, size);
    scene
}

/// The renderer and the texture it draws into.
pub struct ViewportGpu {
    renderer: Renderer,
    target: Option<Target>,
}

struct Target {
    _texture: wgpu::Texture,
    view: wgpu::TextureView,
    size: [u32; 2],
    id: egui::TextureId,
}

impl ViewportGpu {
    /// Pipelines on eframe's device; 4× MSAA when `msaa` and the adapter allows.
    pub fn new(rs: &egui_wgpu::RenderState, msaa: bool) -> Self {
        let ok = |f| {
            rs.adapter
                .get_texture_format_features(f)
                .flags
                .sample_count_supported(4)
        };
        let samples = if msaa && ok(TARGET_FORMAT) && ok(crate::render::DEPTH_FORMAT) {
            4
        } else {
            1
        };
        ViewportGpu {
            renderer: Renderer::new(&rs.device, TARGET_FORMAT, samples),
            target: None,
        }
    }

    /// MSAA sample count (1 or 4).
    pub fn sample_count(&self) -> u32 {
        self.renderer.sample_count()
    }

    /// Size of the texture last rendered, px.
    pub fn texture_size(&self) -> Option<[u32; 2]> {
        self.target.as_ref().map(|t| t.size)
    }

    /// Renders `scene` into the texture (resized to `size` first) and returns
    /// the texture's id for egui.
    pub fn render(
        &mut self,
        rs: &egui_wgpu::RenderState,
        size: [u32; 2],
        scene: &crate::render::Scene<'_>,
    ) -> egui::TextureId {
        let size = [size[0].max(1), size[1].max(1)];
        if self.target.as_ref().is_none_or(|t| t.size != size) {
            let texture = rs.device.create_texture(&wgpu::TextureDescriptor {
                label: Some("viewport"),
                size: wgpu::Extent3d {
                    width: size[0],
                    height: size[1],
                    depth_or_array_layers: 1,
                },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: TARGET_FORMAT,
                usage: wgpu::TextureUsages::RENDER_ATTACHMENT
                    | wgpu::TextureUsages::TEXTURE_BINDING,
                view_formats: &[],
            });
            let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
            let mut egui_renderer = rs.renderer.write();
            let id = match self.target.take() {
                Some(old) => {
                    egui_renderer.update_egui_texture_from_wgpu_texture(
                        &rs.device,
                        &view,
                        wgpu::FilterMode::Linear,
                        old.id,
                    );
                    old.id
                }
                None => egui_renderer.register_native_texture(
                    &rs.device,
                    &view,
                    wgpu::FilterMode::Linear,
                ),
            };
            self.target = Some(Target {
                _texture: texture,
                view,
                size,
                id,
            });
        }
        let Some(target) = self.target.as_ref() else {
            return egui::TextureId::default();
        };
        let mut encoder = rs
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("viewport"),
            });
        self.renderer.render(
            &rs.device,
            &rs.queue,
            &mut encoder,
            &target.view,
            size,
            scene,
        );
        rs.queue.submit([encoder.finish()]);
        target.id
    }
}

/// What the viewport reads from the app.
pub struct ViewportInput<'a> {
    pub history: &'a History,
    pub settings: &'a mut Settings,
    pub now: &'a Snapshot,
    pub run_generation: u64,
    /// Why the linear model does not apply, if it does not.
    pub linear_unavailable: Option<String>,
}

/// The central panel: the view, the camera controls, the overlays.
pub fn viewport_ui(
    ui: &mut egui::Ui,
    vp: &mut ViewportState,
    input: ViewportInput<'_>,
    gpu: Option<&mut ViewportGpu>,
    rs: Option<&egui_wgpu::RenderState>,
) {
    let rect = ui.available_rect_before_wrap();
    let response = ui.allocate_rect(rect, egui::Sense::click_and_drag());
    let ppp = ui.ctx().pixels_per_point();
    let size = [
        (rect.width() * ppp).round().max(0.0) as u32,
        (rect.height() * ppp).round().max(0.0) as u32,
    ];
    if size[0] == 0 || size[1] == 0 {
        return;
    }
    let settings = &mut *input.settings;
    let p = input.history.params();
    let span = p.radius.max(p.length) as f32;
    // Fit the camera first (the first frame), then let the mouse move it.
    vp.prepare(input.history, settings, input.now, input.run_generation);
    vp.rig(
        settings.view,
        p,
        input.now.t,
        size,
        f64::from(settings.exaggeration),
    );
    vp.interact(settings.view, &response, size, ppp, span);
    if let (Some(gpu), Some(rs)) = (gpu, rs) {
        let scene = build(
            vp,
            input.history,
            settings,
            input.now,
            input.run_generation,
            size,
            false,
        );
        let id = gpu.render(rs, size, &scene);
        ui.painter().image(
            id,
            rect,
            egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0)),
            egui::Color32::WHITE,
        );
    } else {
        ui.painter()
            .rect_filled(rect, 0.0, ui.visuals().extreme_bg_color);
        ui.painter().text(
            rect.center(),
            egui::Align2::CENTER_CENTER,
            "No GPU: the 3D view is off (the plots and readouts still work).",
            egui::FontId::proportional(14.0),
            ui.visuals().weak_text_color(),
        );
    }
    overlay_ui(
        ui,
        rect,
        settings,
        input.linear_unavailable.as_deref(),
        response.hovered(),
    );
}

/// The view switch (top left) and the legend (top right), floating over the image.
fn overlay_ui(
    ui: &mut egui::Ui,
    rect: egui::Rect,
    settings: &mut Settings,
    linear_unavailable: Option<&str>,
    hovered: bool,
) {
    let frame = egui::Frame::popup(ui.style())
        .inner_margin(egui::Margin::symmetric(6, 4))
        .corner_radius(4.0);
    let inner = rect.shrink(8.0);
    let ctx = ui.ctx().clone();
    let switch = egui::Area::new(egui::Id::unique("slewsway view switch"))
        .fixed_pos(inner.left_top())
        .constrain_to(rect)
        .show(&ctx, |ui| {
            frame.show(ui, |ui| {
                ui.horizontal(|ui| {
                    for v in ViewKind::ALL {
                        ui.selectable_value(&mut settings.view, v, v.label())
                            .on_hover_text(v.description());
                    }
                });
            });
        });
    // Top right, or under the switch where the view is too narrow for both
    // side by side (the legend's width from the last frame).
    let legend_id = egui::Id::unique("slewsway legend");
    let legend_width = ctx
        .memory(|m| m.area_rect(legend_id))
        .map_or(180.0, |r| r.width());
    let (legend_pos, legend_pivot) =
        if switch.response.rect.width() + 8.0 + legend_width <= inner.width() {
            (inner.right_top(), egui::Align2::RIGHT_TOP)
        } else {
            (
                egui::pos2(inner.left(), switch.response.rect.bottom() + 6.0),
                egui::Align2::LEFT_TOP,
            )
        };
    egui::Area::new(legend_id)
        .fixed_pos(legend_pos)
        .pivot(legend_pivot)
        .constrain_to(rect)
        .interactable(false)
        .show(&ctx, |ui| {
            frame.show(ui, |ui| {
                let m = settings.models;
                let row = |ui: &mut egui::Ui, color, text: &str| {
                    ui.horizontal(|ui| {
                        let (r, _) =
                            ui.allocate_exact_size(egui::vec2(14.0, 8.0), egui::Sense::hover());
                        ui.painter().rect_filled(r, 2.0, color);
                        ui.label(text);
                    });
                };
                if m.nonlinear() {
                    row(ui, NONLINEAR_COLOR, "exact (eqs 12–13)");
                }
                if m.linear() {
                    if linear_unavailable.is_some() {
                        ui.colored_label(ui.visuals().warn_fg_color, "linear: not available here");
                    } else if m == ModelChoice::Both {
                        row(ui, LINEAR_COLOR, "linear (eqs 18–23): ring");
                    } else {
                        row(ui, LINEAR_COLOR, "linear (eqs 18–23)");
                    }
                }
                if settings.exaggeration > 1.0 {
                    ui.weak(format!("sway drawn ×{:.0}", settings.exaggeration));
                }
            });
        });
    if hovered {
        let hint = "drag: orbit · right-drag: pan · wheel: zoom · double-click: reset";
        ui.painter().text(
            rect.left_bottom() + egui::vec2(10.0, -8.0),
            egui::Align2::LEFT_BOTTOM,
            hint,
            egui::FontId::proportional(11.0),
            egui::Color32::from_gray(90),
        );
    }
}

/// Renders the current view at `settings.png_size` off-screen (the headless
/// path: [`HeadlessTarget`] and a readback, on eframe's device), with the
/// time, view and legend written on the image, and saves it as PNG.
pub fn export_png(
    vp: &ViewportState,
    input: ViewportInput<'_>,
    gpu: &ViewportGpu,
    rs: &egui_wgpu::RenderState,
) -> Result<String, String> {
    let settings = &*input.settings;
    let size = settings.png_size;
    let path = settings.png_path.trim().to_string();
    if path.is_empty() {
        return Err("enter a file name first".to_string());
    }
    let max = rs.device.limits().max_texture_dimension_2d;
    if size[0] > max || size[1] > max {
        return Err(format!(
            "{}×{} px is more than this GPU allows ({max} px a side)",
            size[0], size[1]
        ));
    }
    let ctx = GpuContext {
        instance: rs.instance.clone(),
        adapter: rs.adapter.clone(),
        device: rs.device.clone(),
        queue: rs.queue.clone(),
    };
    // A copy of the view's state, so that the live view's trails are not disturbed.
    let mut copy = vp.clone();
    let image = {
        let scene = build(
            &mut copy,
            input.history,
            settings,
            input.now,
            input.run_generation,
            size,
            true,
        );
        let target = HeadlessTarget::new(&ctx.device, size);
        let mut renderer = Renderer::new(&ctx.device, TARGET_FORMAT, gpu.sample_count());
        renderer.render_to_image(&ctx, &target, &scene)?
    };
    #[cfg(not(target_arch = "wasm32"))]
    {
        image.save_png(std::path::Path::new(&path))?;
        Ok(format!("Wrote {path} ({}×{} px).", size[0], size[1]))
    }
    #[cfg(target_arch = "wasm32")]
    {
        let _ = image;
        Err("saving files is not available in the browser".to_string())
    }
}
