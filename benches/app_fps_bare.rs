//! The baseline of the app's frame-rate benchmark: a bare eframe window with
//! the app's window options (1280 × 720, wgpu, no vsync) and nothing in it but
//! an empty central panel, repainting continuously. It prints its frame rate
//! over a window of egui's clock, measured as the app measures its own.
//!
//! Run by `scripts/app-fps.sh` (under xvfb): `target/release/deps/app_fps_bare-* SECONDS`.

use slewsway::app::fps::FpsMeter;
use slewsway::app::{native_options, AppOptions};

struct Bare {
    meter: FpsMeter,
}

impl eframe::App for Bare {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        egui::CentralPanel::default().show(ui, |ui| {
            ui.label("bare eframe window");
        });
        if let Some(rate) = self.meter.frame(ui.ctx().input(|i| i.time)) {
            let adapter = frame
                .wgpu_render_state()
                .map(|rs| slewsway::app::adapter_name(&rs.adapter))
                .unwrap_or_default();
            println!("bare eframe window: {rate} (1280×720; {adapter})");
            ui.ctx().send_viewport_cmd(egui::ViewportCommand::Close);
        }
        ui.ctx().request_repaint();
    }
}

fn main() {
    // `cargo bench` passes `--bench`; the first number is the window, s.
    let seconds = std::env::args()
        .skip(1)
        .find_map(|a| a.parse::<f64>().ok())
        .unwrap_or(10.0);
    let options = AppOptions {
        fresh: true,
        fps_seconds: Some(seconds),
        ..AppOptions::default()
    };
    let result = eframe::run_native(
        "slewsway-bare",
        native_options(&options),
        Box::new(move |_cc| {
            Ok(Box::new(Bare {
                meter: FpsMeter::new(seconds),
            }))
        }),
    );
    if let Err(e) = result {
        eprintln!("error: the window could not be opened: {e}");
        std::process::exit(1);
    }
}
