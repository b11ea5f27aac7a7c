//! The eframe wiring: [`SlewswayApp`] (the state, eframe's wgpu handles,
//! the animation being saved), its frame, storage and the native window.

use super::*;

/// The eframe app.
pub struct SlewswayApp {
    pub state: AppState,
    /// eframe's wgpu handles (the renderer itself is in their callback resources).
    render_state: Option<egui_wgpu::RenderState>,
    fps: Option<fps::FpsMeter>,
    /// The benchmark's scripted operator drives live.
    fps_input: bool,
    opaque_panels: bool,
    /// An animation being saved, a frame an app frame: it holds GPU
    /// objects (its frame's texture and read-back buffer), so it lives here
    /// beside eframe's handles, not in the plain-data [`AppState`].
    animation: Option<export::AnimationJob>,
}

impl SlewswayApp {
    /// The app, from eframe's creation context.
    pub fn new(cc: &eframe::CreationContext<'_>, options: AppOptions) -> Self {
        let (stored, message) = if options.fresh {
            (Settings::default(), None)
        } else {
            let stored = cc.storage.and_then(|s| s.get_string(settings::STORAGE_KEY));
            Settings::from_stored(stored.as_deref())
        };
        let settings = options.start.settings_from(stored);
        let mut state = AppState::new(settings, message, !options.fresh);
        if state.settings.task.is_some() {
            // A task is driven: the crane at rest, waiting for the operator.
            state.set_operating(true);
        }
        state.playing = !options.start.paused;
        let render_state = cc.wgpu_render_state.clone();
        if let Some(rs) = &render_state {
            gpu_bridge::install(rs, !options.deterministic);
        } else {
            state.message = Some((
                "No wgpu render state: the 3D view is off.".to_string(),
                true,
            ));
        }
        let fps = options.fps_seconds.map(|secs| {
            state.settings.plots = PlotToggles::ALL;
            state.playing = true;
            fps::FpsMeter::new(secs)
        });
        let fps_input = options.fps_input && fps.is_some();
        if fps_input && state.operating.is_none() {
            state.set_operating(true);
        }
        if options.fps_replay && fps.is_some() {
            // The live benchmark's motion, as a prescribed track.
            let p = state.settings.params;
            let track = fps::scripted_track(600.0);
            let replay = crate::physics::Motions::operated(&p, &track)
                .map_err(|e| e.to_string())
                .and_then(|m| {
                    History::with_motions(&p, m, f64::INFINITY).map_err(|e| e.to_string())
                });
            match replay {
                Ok(h) => {
                    state.operating = None;
                    state.history = h;
                }
                Err(e) => state.message = Some((format!("No replay: {e}."), true)),
            }
        }
        SlewswayApp {
            fps_input,
            state,
            render_state,
            fps,
            opaque_panels: options.opaque_panels,
            animation: None,
        }
    }

    /// Whether an animation is being saved.
    pub fn saving_animation(&self) -> bool {
        self.animation.is_some()
    }
}

impl SlewswayApp {
    /// Size of the 3D view's texture, px (`None` before the first frame or without a GPU).
    pub fn viewport_texture_size(&self) -> Option<[u32; 2]> {
        self.render_state
            .as_ref()
            .and_then(gpu_bridge::texture_size)
    }
}

impl eframe::App for SlewswayApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        let ctx = ui.ctx().clone();
        let st = &mut self.state;
        let keys = timebar::shortcuts(&ctx, st.history.recorded_until());
        st.apply_time_input(&keys);
        if st.operating.is_some() {
            // The sidebar's buttons (held last frame), else a gamepad's
            // stick, else the keys, axis by axis.
            let keys = timebar::operator_keys(&ctx);
            let pad = st.gamepads.read();
            st.pad_connected = pad.is_some();
            let pad = pad.unwrap_or([0.0; 3]);
            let mut wanted = std::array::from_fn(|i| {
                [st.held[i], pad[i], keys[i]]
                    .into_iter()
                    .find(|&d| d != 0.0)
                    .unwrap_or(0.0)
            });
            if self.fps_input {
                wanted = fps::scripted_input(st.history.recorded_until());
            }
            st.operate(wanted);
        }
        let wall_dt = f64::from(ctx.input(|i| i.stable_dt));
        st.advance(wall_dt);

        // eframe clears the window to the panels' colour (`clear_color`), so the
        // panels need not paint their background: on a software rasteriser
        // (lavapipe) those fills were a third of the cost of a frame.
        let mut panel_frame = egui::Frame::side_top_panel(ui.style());
        if !self.opaque_panels {
            panel_frame = panel_frame.fill(egui::Color32::TRANSPARENT);
        }
        st.time_panel(ui, panel_frame);
        let export = st.sidebar_panel(ui, panel_frame);
        st.plots_panel(ui, panel_frame);
        let render_state = frame.wgpu_render_state();
        st.view_panel(ui, render_state);
        if let Some(what) = export {
            st.export(what, &mut self.animation, render_state);
        }
        st.step_animation(&mut self.animation, render_state);

        let mut open = st.help_open;
        timebar::help_ui(&ctx, &mut open);
        st.help_open = open;

        // Playing, or driving with a gamepad (its stick is read every frame;
        // keys and buttons wake the app themselves).
        if st.playing || (st.operating.is_some() && st.pad_connected) || self.animation.is_some() {
            ctx.request_repaint();
        }
        if let Some(meter) = &mut self.fps {
            if let Some(rate) = meter.frame(ctx.input(|i| i.time)) {
                let adapter = render_state
                    .map(|rs| adapter_name(&rs.adapter))
                    .unwrap_or_default();
                println!("slewsway app: {rate} (1280×720, every plot open, playing; {adapter})");
                ctx.send_viewport_cmd(egui::ViewportCommand::Close);
            }
            ctx.request_repaint();
        }
    }

    fn clear_color(&self, visuals: &egui::Visuals) -> [f32; 4] {
        visuals.panel_fill.to_normalized_gamma_f32()
    }

    fn persist_egui_memory(&self) -> bool {
        self.state.persist
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        if self.state.persist {
            storage.set_string(settings::STORAGE_KEY, self.state.settings.to_stored());
        }
    }
}

/// "llvmpipe (LLVM 15.0.6, 256 bits), Vulkan, Cpu": which adapter draws.
pub fn adapter_name(adapter: &wgpu::Adapter) -> String {
    let info = adapter.get_info();
    format!("{}, {:?}, {:?}", info.name, info.backend, info.device_type)
}

/// The window's options: 1280 × 720, wgpu, vsync (not for the benchmark),
/// and, with `fresh`, a store of its own so that nothing of earlier runs is read.
#[cfg(not(target_arch = "wasm32"))]
pub fn native_options(options: &AppOptions) -> eframe::NativeOptions {
    let mut native = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title(TITLE)
            .with_app_id("slewsway")
            .with_inner_size([1280.0, 720.0])
            .with_min_inner_size([720.0, 480.0]),
        persist_window: true,
        ..Default::default()
    };
    native.wgpu_options.surface.present_mode = if options.fps_seconds.is_some() {
        wgpu::PresentMode::AutoNoVsync
    } else {
        wgpu::PresentMode::AutoVsync
    };
    if options.fresh {
        // Neither the settings nor egui's memory (panel sizes, window) of earlier runs.
        native.persist_window = false;
        native.persistence_path =
            Some(std::env::temp_dir().join(format!("slewsway-fresh-{}", std::process::id())));
    }
    native
}

/// Opens the window and runs the app until it is closed.
#[cfg(not(target_arch = "wasm32"))]
pub fn run_native(options: AppOptions) -> Result<(), String> {
    eframe::run_native(
        "slewsway",
        native_options(&options),
        Box::new(move |cc| Ok(Box::new(SlewswayApp::new(cc, options)))),
    )
    .map_err(|e| format!("the window could not be opened: {e}"))
}
