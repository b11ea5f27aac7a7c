//! The 3D viewport widget. The scene is built by [`crate::scene`] from the
//! recorded motion and drawn through the GPU bridge ([`super::gpu_bridge`])
//! into the view's texture (MSAA + depth inside the renderer), shown as an
//! egui image; mouse orbit, pan and zoom; double-click resets the camera;
//! the view switch and the legend are egui widgets over it.
//!
//! The texture is sized in physical pixels (HiDPI-correct); a zero-sized
//! panel (a minimised window) renders nothing.

use super::gpu_bridge;
use super::{EXACT_COLOR, LINEAR_COLOR};
use crate::choices::View;
use crate::physics::{Models, Params};
use crate::render::{Orbit, Scene};
use crate::scene::{self, CameraRig, PayloadTrail, SceneOptions, Trails};
use crate::settings::Settings;
use crate::sim::history::{History, Snapshot};
use crate::sim::pinned::Pinned;
use glam::Vec3;

/// Zoom limits: factor on the distance (or the half height) per unit of the crane's size.
const MIN_DISTANCE: f32 = 0.02;
const MAX_DISTANCE: f32 = 400.0;

/// The viewport's plain data: one camera per view (`None`: the fitted
/// default, computed on the next frame) and the payload trails.
#[derive(Debug, Clone, Default)]
pub struct ViewportState {
    pub rigs: [Option<CameraRig>; View::ALL.len()],
    trails: Option<Trails>,
    /// The parameters the cameras were fitted for.
    fitted_for: Option<Params>,
    /// The view shown on the last frame and its camera, and a transition
    /// under way from another view's camera (its camera, its start time, s).
    shown: Option<(View, crate::render::Camera)>,
    transition: Option<(crate::render::Camera, f64)>,
}

/// How long a switch between views takes on screen, s.
const TRANSITION: f64 = 0.45;

impl ViewportState {
    /// The camera to draw `view` with at time `now` (egui's clock, s): its
    /// own camera `target`, blended from the last view's over
    /// [`TRANSITION`] after a switch (smoothstep on eye, target and up;
    /// not to or from the orthographic top view, which cuts).
    fn transitioned(
        &mut self,
        view: View,
        target: crate::render::Camera,
        now: f64,
    ) -> crate::render::Camera {
        use crate::render::Projection;
        if let Some((v, from)) = self.shown {
            if v != view {
                let perspective = |c: &crate::render::Camera| {
                    matches!(c.projection, Projection::Perspective { .. })
                };
                self.transition =
                    (perspective(&from) && perspective(&target)).then_some((from, now));
            }
        }
        self.shown = Some((view, target));
        let Some((from, start)) = self.transition else {
            return target;
        };
        let s = ((now - start) / TRANSITION).clamp(0.0, 1.0) as f32;
        if s >= 1.0 {
            self.transition = None;
            return target;
        }
        let k = s * s * (3.0 - 2.0 * s);
        let mut c = target;
        c.eye = from.eye.lerp(target.eye, k);
        c.target = from.target.lerp(target.target, k);
        c.up = from.up.lerp(target.up, k).normalize_or(glam::Vec3::Z);
        if let (
            Projection::Perspective {
                fov_y: a, near: n0, ..
            },
            Projection::Perspective {
                fov_y: b, near: n1, ..
            },
        ) = (from.projection, &mut c.projection)
        {
            *b = a + (*b - a) * k;
            *n1 = n0.min(*n1);
        }
        c
    }

    /// Whether a view transition is under way (the view keeps repainting).
    pub fn in_transition(&self) -> bool {
        self.transition.is_some()
    }
}

impl ViewportState {
    /// Updates the trails to the clock and returns those shown.
    fn prepare(
        &mut self,
        history: &History,
        pinned: &Pinned,
        settings: &Settings,
        now: &Snapshot,
        run_generation: u64,
    ) -> Vec<PayloadTrail> {
        if self.fitted_for != Some(*history.params()) {
            // Another crane: the cameras are fitted again.
            self.rigs = [None; View::ALL.len()];
            self.fitted_for = Some(*history.params());
        }
        let window = if settings.trails {
            settings.trail_seconds
        } else {
            0.0
        };
        let generations = (run_generation, pinned.generation());
        let trails = match &mut self.trails {
            Some(t) if (t.run_generation(), t.pinned_generation()) == generations => t,
            _ => self
                .trails
                .insert(Trails::with_pinned(history, pinned.runs(), generations)),
        };
        trails.sync(history, pinned.runs(), now, window);
        trails.shown(settings.models)
    }

    /// The camera of `view`, fitting the default one if needed.
    fn rig(
        &mut self,
        view: View,
        params: &Params,
        t: f64,
        size: [u32; 2],
        exaggeration: f64,
    ) -> CameraRig {
        let i = view.index();
        if let Some(r) = self.rigs[i] {
            return r;
        }
        let trails = self.trails.as_ref().map_or(&[][..], Trails::all);
        let r = scene::default_rig(view, params, t, trails, size, exaggeration);
        self.rigs[i] = Some(r);
        r
    }

    /// Applies mouse input over the viewport (`size` in px, `ppp` px per point).
    fn interact(
        &mut self,
        view: View,
        response: &egui::Response,
        size: [u32; 2],
        ppp: f32,
        span: f32,
    ) {
        let i = view.index();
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
            CameraRig::Follow(o) => {
                if orbit {
                    o.yaw -= d.x * 0.008 / ppp;
                    o.pitch = (o.pitch + d.y * 0.008 / ppp).clamp(-0.3, Orbit::MAX_PITCH);
                }
                o.distance = (o.distance * factor).clamp(MIN_DISTANCE * span, MAX_DISTANCE * span);
            }
            CameraRig::Cab { yaw, pitch, fov } => {
                if orbit || pan {
                    *yaw -= d.x * 0.004 / ppp;
                    *pitch = (*pitch - d.y * 0.004 / ppp).clamp(-0.5, 1.5);
                }
                *fov = (*fov * factor).clamp(0.1, 2.0);
            }
            CameraRig::Hook { fov } => {
                *fov = (*fov * factor).clamp(0.05, 2.0);
            }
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

/// The scene of the current state at `size` px, `labels` on the image or not
/// (the view in the window has egui's legend instead; an exported PNG has them).
pub fn scene_now(
    vp: &mut ViewportState,
    input: &ViewportInput<'_>,
    size: [u32; 2],
    labels: bool,
) -> Scene {
    let trails = vp.prepare(
        input.history,
        input.pinned,
        input.settings,
        input.now,
        input.run_generation,
    );
    scene_of(vp, input, size, labels, &trails)
}

/// The scene from trails already brought to the clock.
fn scene_of(
    vp: &mut ViewportState,
    input: &ViewportInput<'_>,
    size: [u32; 2],
    labels: bool,
    trails: &[PayloadTrail],
) -> Scene {
    let settings = &*input.settings;
    let x = f64::from(settings.exaggeration);
    let rig = vp.rig(settings.view, input.history.params(), input.now.t, size, x);
    let (abs, rel) = settings.paths.in_view(settings.view);
    let options = SceneOptions {
        rig,
        size,
        absolute_paths: settings.trails && abs,
        relative_paths: settings.trails && rel,
        exaggeration: x,
        labels,
        zone: input.zone,
        crane: settings.crane,
        payload_size: settings.payload_size,
        annotate: settings.annotate,
    };
    scene::build_scene(input.history.params(), input.now.t, trails, &options)
}

/// What the viewport reads from the app.
pub struct ViewportInput<'a> {
    pub history: &'a History,
    /// The runs pinned beside it, drawn as named ghosts.
    pub pinned: &'a Pinned,
    pub settings: &'a mut Settings,
    pub now: &'a Snapshot,
    pub run_generation: u64,
    /// Why the linear model does not apply, if it does not.
    pub linear_unavailable: Option<String>,
    /// The task's target zone, if a task is on.
    pub zone: Option<crate::scene::Zone>,
}

/// The central panel: the view, the camera controls, the overlays. Without
/// a render state (or its renderer) the view says so and the rest works.
pub fn viewport_ui(
    ui: &mut egui::Ui,
    vp: &mut ViewportState,
    input: ViewportInput<'_>,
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
    let p = input.history.params();
    let span = p.radius.max(p.length) as f32;
    // Fit the camera first (the first frame), then let the mouse move it.
    let view = input.settings.view;
    let x = f64::from(input.settings.exaggeration);
    let trails = vp.prepare(
        input.history,
        input.pinned,
        input.settings,
        input.now,
        input.run_generation,
    );
    vp.rig(view, p, input.now.t, size, x);
    vp.interact(view, &response, size, ppp, span);
    let texture = rs.and_then(|rs| gpu_bridge::view_texture(rs, size));
    if let Some(id) = texture {
        let mut scene = scene_of(vp, &input, size, false, &trails);
        let now = ui.ctx().input(|i| i.time);
        scene.camera = vp.transitioned(view, scene.camera, now);
        if vp.in_transition() {
            ui.ctx().request_repaint();
        }
        ui.painter().add(gpu_bridge::paint_callback(rect, scene));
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
        input.settings,
        (input.linear_unavailable.as_deref(), input.pinned),
        response.hovered(),
    );
}

/// The legend: which colour is which model, and the exaggeration.
fn legend_ui(
    ui: &mut egui::Ui,
    settings: &Settings,
    linear_unavailable: Option<&str>,
    pinned: &Pinned,
) {
    let m = settings.models;
    let row = |ui: &mut egui::Ui, color, text: &str| {
        ui.horizontal(|ui| {
            let (r, _) = ui.allocate_exact_size(egui::vec2(14.0, 8.0), egui::Sense::hover());
            ui.painter().rect_filled(r, 2.0, color);
            ui.label(text);
        });
    };
    if m.exact() {
        row(ui, EXACT_COLOR, "exact (eqs 12–13)");
        let s = settings.params.shaper;
        if s.is_on() {
            let [r, g, b] = crate::palette::GHOST;
            row(
                ui,
                egui::Color32::from_rgb(r, g, b),
                &format!("unshaped ghost (exact, no {})", s.kind.label()),
            );
        }
    }
    if m.linear() {
        if linear_unavailable.is_some() {
            ui.colored_label(ui.visuals().warn_fg_color, "linear: not available here");
        } else if m == Models::Both {
            row(ui, LINEAR_COLOR, "linear (eqs 18–23): ring");
        } else {
            row(ui, LINEAR_COLOR, "linear (eqs 18–23)");
        }
    }
    for r in pinned.runs() {
        row(
            ui,
            crate::ui::pinned_color(r.slot),
            &format!("pinned: {}", r.name),
        );
    }
    if settings.exaggeration > 1.0 {
        ui.weak(format!("sway drawn ×{:.0}", settings.exaggeration));
    }
}

/// The view switch (top left) and the legend (top right), floating over the image.
fn overlay_ui(
    ui: &mut egui::Ui,
    rect: egui::Rect,
    settings: &mut Settings,
    (linear_unavailable, pinned): (Option<&str>, &Pinned),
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
                    for v in View::ALL {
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
            frame.show(ui, |ui| legend_ui(ui, settings, linear_unavailable, pinned))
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
