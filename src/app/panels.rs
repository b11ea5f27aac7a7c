//! The window's panel layout: the time bar, the sidebar, the plots and the
//! 3D view, each reading the [`AppState`] and applying what the user asked.

use super::*;

/// The window's panels, each reading the state and applying what the user asked.
impl AppState {
    /// The time bar (bottom).
    pub(super) fn time_panel(&mut self, ui: &mut egui::Ui, frame: egui::Frame) {
        egui::Panel::bottom("time")
            .frame(frame.inner_margin(egui::Margin::symmetric(8, 6)))
            .show(ui, |ui| {
                let mut speed = self.settings.speed;
                let input =
                    timebar::timebar_ui(ui, &self.clock(), &mut speed, &mut self.settings.plots);
                self.settings.speed = speed;
                self.apply_time_input(&input);
                self.scrubbing = input.scrubbing;
            });
    }

    /// The sidebar (left); returns the export the user asked for, if any.
    pub(super) fn sidebar_panel(
        &mut self,
        ui: &mut egui::Ui,
        frame: egui::Frame,
    ) -> Option<Export> {
        let now = self.history.snapshot(self.time);
        let out = egui::Panel::left("sidebar")
            .frame(frame)
            .resizable(true)
            .default_size(290.0)
            .min_size(240.0)
            .show(ui, |ui| {
                let input = SidebarInput {
                    info: &self.info,
                    linear_unavailable: self.history.linear_model().as_ref().err(),
                    now: &now,
                    message: self.message.as_ref(),
                    operating: self.operating,
                    task: self
                        .task
                        .as_ref()
                        .map(|r| (r.status(), self.task_key.clone())),
                    pinned: &self.pinned,
                };
                sidebar::sidebar_ui(ui, &mut self.settings, &mut self.fields, &input)
            })
            .inner;
        if let Some(on) = out.operating {
            self.set_operating(on);
        }
        self.held = out.held;
        if let Some(task) = out.task {
            self.set_task(task, "custom");
        }
        if let Some(action) = out.pin {
            self.pin(action);
        }
        if let Some(key) = out.forget_best {
            self.settings.task_best.remove(&key);
        }
        if let Some((p, preset)) = out.params {
            if let Some(name) = &preset {
                self.fields = Fields::default();
                // A preset brings its task and its load's size (or none).
                let scenario = crate::scenario::preset(name).ok();
                self.settings.payload_size = scenario.as_ref().and_then(|s| s.payload_size);
                self.set_task(scenario.and_then(|s| s.task), name);
            }
            if let Err(e) = self.set_params(p, preset) {
                self.message = Some((e.to_string(), true));
            }
        }
        if out.reset {
            self.reset();
        }
        if out.dismiss_message {
            self.message = None;
        }
        out.export
    }

    /// The plots (right), when any is open.
    pub(super) fn plots_panel(&mut self, ui: &mut egui::Ui, frame: egui::Frame) {
        if !self.settings.plots.any() {
            return;
        }
        let amplitude = if self.settings.plots.amplitude {
            let (c, computing) = self.amplitude.get(&self.settings.params, ui.ctx());
            (c.cloned(), computing)
        } else {
            (None, false)
        };
        let sensitivity = if self.settings.plots.anti_sway {
            let params = *self.history.params();
            let (c, computing) = self
                .sensitivity
                .get(&(params, self.sensitivity_axis), ui.ctx());
            // A stale curve along another axis would be drawn against the
            // wrong ratio.
            let axis = self.sensitivity_axis.on(&params);
            let c = c.filter(|c| c.key.axis == axis);
            (c.map(|c| c.points.clone()), computing)
        } else {
            (None, false)
        };
        // The plots take at most half of what the sidebar leaves, so that on
        // a narrow window they give way to the 3D view (down to 200 px).
        let plots_max = (ui.available_width() / 2.0).max(200.0);
        egui::Panel::right("plots")
            .frame(frame)
            .resizable(true)
            .default_size(380.0)
            .size_range(200.0..=plots_max)
            .show(ui, |ui| {
                let picked = plots::plots_ui(
                    ui,
                    &plots::PlotInput {
                        history: &self.history,
                        pinned: &self.pinned,
                        models: self.settings.models,
                        toggles: self.settings.plots,
                        time: self.time,
                        amplitude: (amplitude.0.as_ref(), amplitude.1),
                        sensitivity: (sensitivity.0.as_ref(), sensitivity.1),
                        sensitivity_axis: self.sensitivity_axis,
                    },
                );
                if let Some(axis) = picked.sensitivity_axis {
                    self.sensitivity_axis = axis;
                }
            });
    }

    /// The 3D view (centre).
    pub(super) fn view_panel(
        &mut self,
        ui: &mut egui::Ui,
        render_state: Option<&egui_wgpu::RenderState>,
    ) {
        let now = self.history.snapshot(self.time);
        let linear_unavailable = self.linear_unavailable().map(ToString::to_string);
        let zone = self.zone();
        egui::CentralPanel::no_frame().show(ui, |ui| {
            let input = ViewportInput {
                history: &self.history,
                pinned: &self.pinned,
                settings: &mut self.settings,
                now: &now,
                run_generation: self.run_generation,
                linear_unavailable,
                zone,
            };
            viewport::viewport_ui(ui, &mut self.viewport, input, render_state);
        });
    }
}
