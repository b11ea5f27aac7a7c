//! A bare eframe app in a canvas: the size and start-up baseline of
//! `scripts/wasm-size.sh`. It reports its first painted frame to the page
//! the way slewsway does (`<html data-slewsway="running" data-first-frame-ms="…">`),
//! so that the same `web/index.html` and timing script serve both.

#[cfg(target_arch = "wasm32")]
fn main() {
    use wasm_bindgen::JsCast as _;

    fn set_page_attr(name: &str, value: &str) {
        if let Some(root) = web_sys::window()
            .and_then(|w| w.document())
            .and_then(|d| d.document_element())
        {
            let _ = root.set_attribute(name, value);
        }
    }

    struct Bare {
        frames: u64,
    }

    impl eframe::App for Bare {
        fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
            self.frames += 1;
            match self.frames {
                1 => ui.ctx().request_repaint(),
                2 => {
                    let now = web_sys::window()
                        .and_then(|w| w.performance())
                        .map_or(0.0, |p| p.now());
                    set_page_attr("data-first-frame-ms", &format!("{now:.1}"));
                    set_page_attr("data-slewsway", "running");
                }
                _ => {}
            }
            egui::CentralPanel::default().show(ui, |ui| {
                ui.heading("bare eframe");
                ui.label("The baseline of slewsway's size and start-up figures.");
            });
        }
    }

    let _ = eframe::WebLogger::init(log::LevelFilter::Info);
    wasm_bindgen_futures::spawn_local(async {
        let Some(canvas) = web_sys::window()
            .and_then(|w| w.document())
            .and_then(|d| d.get_element_by_id("slewsway-canvas"))
            .and_then(|e| e.dyn_into::<web_sys::HtmlCanvasElement>().ok())
        else {
            return;
        };
        // `?backend=webgl` / `?backend=webgpu`, as slewsway reads it.
        let query = web_sys::window()
            .and_then(|w| w.location().search().ok())
            .unwrap_or_default();
        let mut options = eframe::WebOptions::default();
        if let eframe::egui_wgpu::WgpuSetup::CreateNew(setup) = &mut options.wgpu_options.wgpu_setup
        {
            use eframe::wgpu::Backends;
            setup.instance_descriptor.backends = if query.contains("backend=webgl") {
                Backends::GL
            } else if query.contains("backend=webgpu") {
                Backends::BROWSER_WEBGPU
            } else {
                Backends::BROWSER_WEBGPU | Backends::GL
            };
        }
        let result = eframe::WebRunner::new()
            .start(
                canvas,
                options,
                Box::new(|_cc| Ok(Box::new(Bare { frames: 0 }))),
            )
            .await;
        if let Some(loading) = web_sys::window()
            .and_then(|w| w.document())
            .and_then(|d| d.get_element_by_id("slewsway-loading"))
        {
            loading.remove();
        }
        if let Err(e) = result {
            log::error!("bare eframe could not start: {e:?}");
            set_page_attr("data-slewsway", "failed");
        }
    });
}

#[cfg(not(target_arch = "wasm32"))]
fn main() {
    eprintln!("bare_web is built for wasm32-unknown-unknown only (scripts/wasm-size.sh)");
}
