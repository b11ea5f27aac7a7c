//! The browser entry point (wasm32 only): starts the desktop app's
//! [`SlewswayApp`] in `web/index.html`'s canvas with [`eframe::WebRunner`].
//!
//! What the web build adds around the same app:
//! * the URL query sets the scenario ([`crate::share`]); the address bar
//!   follows the state, and a "Copy link" button in a slim top bar puts it on
//!   the clipboard; ignored link values are shown in the sidebar's message;
//! * `backend=webgl` / `backend=webgpu` in the query restricts wgpu to one
//!   backend (the default tries WebGPU, then WebGL2);
//! * a start-up failure (no WebGPU and no WebGL2, a panic) is written into
//!   the page's `#slewsway-error` element;
//! * the page can read what runs: `<html data-slewsway="loading|running|failed">`,
//!   `data-first-frame-ms` (time from navigation to the first painted frame)
//!   and the exported functions [`state_json`], [`widgets_json`] (the browser
//!   test reads them).

use crate::app::{AppOptions, SlewswayApp};
use crate::share::{self, Backend};
use std::cell::RefCell;
use wasm_bindgen::prelude::*;

/// The id of the canvas in `web/index.html`.
pub const CANVAS_ID: &str = "slewsway-canvas";
/// The id of the element that shows a start-up failure.
pub const ERROR_ID: &str = "slewsway-error";
/// The id of the loading message, removed once the app runs.
pub const LOADING_ID: &str = "slewsway-loading";

thread_local! {
    /// The state as JSON, rewritten after each frame (read by [`state_json`]).
    static STATE: RefCell<String> = const { RefCell::new(String::new()) };
    /// The widgets of the last frame as JSON (read by [`widgets_json`]).
    static WIDGETS: RefCell<String> = const { RefCell::new(String::new()) };
    /// Set by [`enable_probe`]: build the accessibility tree from now on.
    static PROBE_WANTED: RefCell<bool> = const { RefCell::new(false) };
    /// The app's egui context, for the exported functions to ask for a frame.
    static CONTEXT: RefCell<Option<egui::Context>> = const { RefCell::new(None) };
}

/// The current state as JSON: the link query, the settings, the clock, the
/// backend, the message shown; `""` before the first frame.
#[wasm_bindgen]
pub fn state_json() -> String {
    STATE.with(|s| s.borrow().clone())
}

/// Asks for the widget list of [`widgets_json`] (egui's accessibility tree,
/// off by default because it costs a little every frame).
#[wasm_bindgen]
pub fn enable_probe() {
    PROBE_WANTED.with(|p| *p.borrow_mut() = true);
    CONTEXT.with(|c| {
        if let Some(ctx) = c.borrow().as_ref() {
            ctx.request_repaint();
        }
    });
}

/// The widgets of the last frame as a JSON array of
/// `{role, name, value, x, y, w, h}` (canvas CSS pixels); `"[]"` until
/// [`enable_probe`] has been called and a frame has run.
#[wasm_bindgen]
pub fn widgets_json() -> String {
    WIDGETS.with(|w| {
        let w = w.borrow();
        if w.is_empty() {
            "[]".to_string()
        } else {
            w.clone()
        }
    })
}

fn document() -> Option<web_sys::Document> {
    web_sys::window().and_then(|w| w.document())
}

/// Sets `<html data-NAME="value">`.
fn set_page_attr(name: &str, value: &str) {
    if let Some(root) = document().and_then(|d| d.document_element()) {
        let _ = root.set_attribute(name, value);
    }
}

fn remove_loading() {
    if let Some(el) = document().and_then(|d| d.get_element_by_id(LOADING_ID)) {
        el.remove();
    }
}

/// Shows `message` in the page's error element (once: the first failure is the cause).
fn show_error(message: &str) {
    let Some(doc) = document() else { return };
    if let Some(root) = doc.document_element() {
        if root.get_attribute("data-slewsway").as_deref() == Some("failed") {
            return;
        }
        let _ = root.set_attribute("data-slewsway", "failed");
    }
    remove_loading();
    if let Some(el) = doc.get_element_by_id(ERROR_ID) {
        el.set_text_content(Some(message));
        let _ = el.remove_attribute("hidden");
    }
}

/// Time since the page's navigation started (`performance.now()`), ms: what
/// the page reports as `data-first-frame-ms`. Durations use `web_time`.
fn since_navigation_ms() -> f64 {
    web_sys::window()
        .and_then(|w| w.performance())
        .map_or(0.0, |p| p.now())
}

/// Starts the app when the module is loaded (`init()` in `web/index.html`).
#[wasm_bindgen(start)]
pub fn start() {
    // Called after eframe's own hook (which logs the panic to the console).
    std::panic::set_hook(Box::new(|info| {
        show_error(&format!(
            "slewsway stopped: {info}. Reload the page to start again; the browser console has the details."
        ));
    }));
    let _ = eframe::WebLogger::init(log::LevelFilter::Info);
    set_page_attr("data-slewsway", "loading");
    wasm_bindgen_futures::spawn_local(run());
}

async fn run() {
    let Some(canvas) = document()
        .and_then(|d| d.get_element_by_id(CANVAS_ID))
        .and_then(|e| e.dyn_into::<web_sys::HtmlCanvasElement>().ok())
    else {
        show_error(&format!(
            "slewsway: the page has no <canvas id=\"{CANVAS_ID}\">."
        ));
        return;
    };
    let query = web_sys::window()
        .and_then(|w| w.location().search().ok())
        .unwrap_or_default();
    let (link, errors) = share::params_from_query(&query);
    for e in &errors {
        log::warn!("{e}");
    }

    let mut options = eframe::WebOptions::default();
    if let egui_wgpu::WgpuSetup::CreateNew(setup) = &mut options.wgpu_options.wgpu_setup {
        setup.instance_descriptor.backends = match link.backend {
            Backend::Auto => wgpu::Backends::BROWSER_WEBGPU | wgpu::Backends::GL,
            Backend::WebGpu => wgpu::Backends::BROWSER_WEBGPU,
            Backend::WebGl => wgpu::Backends::GL,
        };
    }

    let backend = link.backend;
    let runner = eframe::WebRunner::new();
    let result = runner
        .start(
            canvas,
            options,
            Box::new(move |cc| Ok(Box::new(WebApp::new(cc, link, errors)))),
        )
        .await;
    match result {
        Ok(()) => {
            remove_loading();
            if let Some(root) = document().and_then(|d| d.document_element()) {
                if root.get_attribute("data-slewsway").as_deref() == Some("loading") {
                    let _ = root.set_attribute("data-slewsway", "starting");
                }
            }
        }
        Err(e) => {
            let why = e
                .as_string()
                .or_else(|| {
                    e.dyn_ref::<js_sys::Error>()
                        .map(|e| String::from(e.message()))
                })
                .unwrap_or_else(|| format!("{e:?}"));
            log::error!("slewsway could not start: {why}");
            let needs = match backend {
                Backend::Auto => "It needs a browser with WebGPU or WebGL2".to_string(),
                forced => format!(
                    "The address asks for backend={} only: without it the browser may offer another",
                    forced.name()
                ),
            };
            show_error(&format!(
                "slewsway could not start: {why}. {needs} (and hardware acceleration switched on)."
            ));
        }
    }
}

/// Collects egui's accessibility tree into [`WIDGETS`] once it is wanted.
struct Probe;

impl egui::Plugin for Probe {
    fn debug_name(&self) -> &'static str {
        "slewsway web probe"
    }

    fn output_hook(&mut self, _ctx: &egui::Context, output: &mut egui::FullOutput) {
        let Some(update) = &output.platform_output.accesskit_update else {
            return;
        };
        let by_id: std::collections::HashMap<_, _> =
            update.nodes.iter().map(|(id, n)| (*id, n)).collect();
        let text = |n: &egui::accesskit::Node| -> Option<String> {
            n.label()
                .or_else(|| n.value())
                .map(str::to_string)
                .or_else(|| {
                    let names: Vec<&str> = n
                        .labelled_by()
                        .iter()
                        .filter_map(|id| by_id.get(id))
                        .filter_map(|l| l.label().or_else(|| l.value()))
                        .collect();
                    (!names.is_empty()).then(|| names.join(" "))
                })
        };
        let widgets: Vec<serde_json::Value> = update
            .nodes
            .iter()
            .filter_map(|(_, n)| {
                let b = n.bounds()?;
                Some(serde_json::json!({
                    "role": format!("{:?}", n.role()),
                    "name": text(n),
                    "value": n.value().map(str::to_string).or_else(|| n.numeric_value().map(|v| v.to_string())),
                    "x": b.x0, "y": b.y0, "w": b.x1 - b.x0, "h": b.y1 - b.y0,
                }))
            })
            .collect();
        let json = serde_json::Value::Array(widgets).to_string();
        WIDGETS.with(|w| *w.borrow_mut() = json);
    }
}

/// The desktop app, with the web's top bar, link handling and page reports around it.
struct WebApp {
    app: SlewswayApp,
    backend: Backend,
    /// The query last written to the address bar.
    shown_query: String,
    /// Frames run so far.
    frames: u64,
    /// The longest time the app's `ui` took in one frame after the first two, ms.
    longest_update_ms: f64,
    /// The link last copied, and when (egui time, s).
    copied: Option<(String, f64)>,
    /// Ignored link values, as reported.
    link_errors: Vec<String>,
    /// The user closed the link's error message.
    errors_dismissed: bool,
    probing: bool,
}

impl WebApp {
    fn new(
        cc: &eframe::CreationContext<'_>,
        link: share::LinkState,
        link_errors: Vec<String>,
    ) -> Self {
        cc.egui_ctx.add_plugin(Probe);
        CONTEXT.with(|c| *c.borrow_mut() = Some(cc.egui_ctx.clone()));
        let options = AppOptions {
            start: link.start,
            ..AppOptions::default()
        };
        let mut app = SlewswayApp::new(cc, options);
        let st = &mut app.state;
        if !link_errors.is_empty() {
            st.message = Some((format!("From the link: {}.", link_errors.join("; ")), true));
        }
        WebApp {
            app,
            backend: link.backend,
            shown_query: String::new(),
            frames: 0,
            longest_update_ms: 0.0,
            copied: None,
            link_errors,
            errors_dismissed: false,
            probing: false,
        }
    }

    /// The query of the current state (without `?`).
    fn query(&self) -> String {
        share::with_backend(
            share::query_from_state(&self.app.state.settings),
            self.backend,
        )
    }

    /// The page's address with `query`.
    fn link(query: &str) -> String {
        let location = web_sys::window().map(|w| w.location());
        let base = location
            .and_then(|l| Some(format!("{}{}", l.origin().ok()?, l.pathname().ok()?)))
            .unwrap_or_default();
        format!("{base}?{query}")
    }

    fn top_bar_ui(&mut self, ui: &mut egui::Ui, query: &str) {
        egui::Panel::top("web-bar")
            .frame(
                egui::Frame::side_top_panel(ui.style()).inner_margin(egui::Margin::symmetric(8, 4)),
            )
            .show(ui, |ui| {
                ui.horizontal(|ui| {
                    ui.strong("slewsway");
                    let show_errors = !self.link_errors.is_empty() && !self.errors_dismissed;
                    if !show_errors {
                        ui.weak("payload sway under a slewing crane boom");
                    }
                    ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
                        let now = ui.input(|i| i.time);
                        if ui
                            .button("Copy link")
                            .on_hover_text(
                                "Put the address of this scenario and view on the clipboard",
                            )
                            .clicked()
                        {
                            let url = Self::link(query);
                            ui.ctx().copy_text(url.clone());
                            self.copied = Some((url, now));
                        }
                        if show_errors {
                            if ui
                                .small_button("×")
                                .on_hover_text("Dismiss the message")
                                .clicked()
                            {
                                self.errors_dismissed = true;
                            }
                            let all = self.link_errors.join("\n");
                            let text = format!("From the link: {}", self.link_errors.join("; "));
                            ui.add(
                                egui::Label::new(
                                    egui::RichText::new(text).color(ui.visuals().error_fg_color),
                                )
                                .truncate(),
                            )
                            .on_hover_text(all);
                        }
                        if let Some((_, at)) = &self.copied {
                            let left = 3.0 - (now - at);
                            if left > 0.0 {
                                ui.weak("link copied");
                                ui.ctx()
                                    .request_repaint_after(std::time::Duration::from_secs_f64(
                                        left,
                                    ));
                            }
                        }
                    });
                });
            });
    }

    /// Writes the state for [`state_json`], and the query into the address bar.
    fn publish(&mut self, query: String, frame: &eframe::Frame) {
        if query != self.shown_query {
            if let Some(history) = web_sys::window().and_then(|w| w.history().ok()) {
                let _ =
                    history.replace_state_with_url(&JsValue::NULL, "", Some(&format!("?{query}")));
            }
            self.shown_query = query;
        }
        let st = &self.app.state;
        let backend = frame.wgpu_render_state().map(|rs| {
            let info = rs.adapter.get_info();
            let name = match info.backend {
                wgpu::Backend::BrowserWebGpu => "webgpu".to_string(),
                wgpu::Backend::Gl => "webgl2".to_string(),
                other => format!("{other:?}").to_lowercase(),
            };
            (name, info.name)
        });
        let json = serde_json::json!({
            "query": self.shown_query,
            "settings": st.settings,
            "time": st.time,
            "playing": st.playing,
            "run_generation": st.run_generation,
            "message": st.message.as_ref().map(|(m, _)| m),
            "link_errors": self.link_errors,
            "copied_link": self.copied.as_ref().map(|(u, _)| u),
            "backend": backend.as_ref().map(|b| &b.0),
            "adapter": backend.as_ref().map(|b| &b.1),
            "frames": self.frames,
            "longest_update_ms": self.longest_update_ms,
            "amplitude": if !st.settings.plots.amplitude {
                "off"
            } else if st.amplitude.is_ready(&st.settings.params) {
                "ready"
            } else {
                "computing"
            },
        });
        STATE.with(|s| *s.borrow_mut() = json.to_string());
    }
}

impl eframe::App for WebApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        self.frames += 1;
        match self.frames {
            // The first frame is painted after this call: ask for a second one to report it.
            1 => ui.ctx().request_repaint(),
            2 => {
                set_page_attr(
                    "data-first-frame-ms",
                    &format!("{:.1}", since_navigation_ms()),
                );
                set_page_attr("data-slewsway", "running");
            }
            _ => {}
        }
        if !self.probing && PROBE_WANTED.with(|p| *p.borrow()) {
            self.probing = true;
            ui.ctx().enable_accesskit();
            ui.ctx().request_repaint();
        }
        let query = self.query();
        self.top_bar_ui(ui, &query);
        let start = web_time::Instant::now();
        self.app.ui(ui, frame);
        if self.frames > 2 {
            let ms = start.elapsed().as_secs_f64() * 1e3;
            self.longest_update_ms = self.longest_update_ms.max(ms);
        }
        let query = self.query();
        self.publish(query, frame);
    }

    // The rest is the desktop app's, unchanged.

    fn logic(&mut self, ctx: &egui::Context, frame: &mut eframe::Frame) {
        self.app.logic(ctx, frame);
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        self.app.save(storage);
    }

    fn auto_save_interval(&self) -> std::time::Duration {
        self.app.auto_save_interval()
    }

    fn clear_color(&self, visuals: &egui::Visuals) -> [f32; 4] {
        self.app.clear_color(visuals)
    }

    fn persist_egui_memory(&self) -> bool {
        self.app.persist_egui_memory()
    }

    fn raw_input_hook(&mut self, ctx: &egui::Context, raw_input: &mut egui::RawInput) {
        self.app.raw_input_hook(ctx, raw_input);
    }
}
