//! The sidebar's model choice and readouts (the report's rows).

use super::*;

pub(super) fn swatch(ui: &mut egui::Ui, color: egui::Color32) {
    let (rect, _) = ui.allocate_exact_size(egui::vec2(14.0, 8.0), egui::Sense::hover());
    ui.painter().rect_filled(rect, 2.0, color);
}

pub(super) fn model_ui(ui: &mut egui::Ui, settings: &mut Settings, input: &SidebarInput<'_>) {
    ui.horizontal(|ui| {
        for m in Models::ALL {
            let (text, tip) = match m {
                Models::Linear => (
                    egui::RichText::new("Linear")
                        .color(model_color(ModelKind::Linear))
                        .strong(),
                    "The paper's analytic solution, eqs 18–23 (orange)",
                ),
                Models::Exact => (
                    egui::RichText::new("Exact")
                        .color(model_color(ModelKind::Exact))
                        .strong(),
                    "The exact spherical pendulum, eqs 12–13 (blue)",
                ),
                Models::Both => (
                    egui::RichText::new("Both"),
                    "Both overlaid: linear orange, exact blue",
                ),
            };
            ui.radio_value(&mut settings.models, m, text)
                .on_hover_text(tip);
        }
    });
    if settings.models.linear() {
        if let Some(e) = input.linear_unavailable {
            ui.add(
                egui::Label::new(
                    egui::RichText::new(format!("Linear model unavailable: {e}."))
                        .color(ui.visuals().warn_fg_color)
                        .small(),
                )
                .wrap(),
            );
        }
    }
}

/// A derived constant for the readouts: 4 significant digits, lengths under
/// 10 cm in millimetres.
pub(super) fn readout(value: Option<f64>, unit: &'static str) -> (String, &'static str) {
    match value {
        Some(v) if unit == "m" && v.abs() < 0.1 => (format::sig(1e3 * v, 4), "mm"),
        Some(v) => (format::sig(v, 4), unit),
        None => ("—".to_string(), unit),
    }
}

pub(super) fn readouts_ui(ui: &mut egui::Ui, settings: &Settings, input: &SidebarInput<'_>) {
    let p = &input.info.params;
    let lin = input.info.linear.as_ref().ok();
    let now = input.now;
    let weight = p.mass * p.gravity;
    egui::Grid::new("readouts")
        .num_columns(3)
        .spacing([10.0, 2.0])
        .striped(true)
        .show(ui, |ui| {
            ui.strong(format!("At t = {:.2} s", now.t));
            ui.end_row();
            let tension_row = |ui: &mut egui::Ui, kind: ModelKind, ratio: f64| {
                ui.horizontal(|ui| {
                    swatch(ui, model_color(kind));
                    ui.label(format!("N/mg {}", kind.label()));
                })
                .response
                .on_hover_text("cable tension over payload weight, and in newtons");
                ui.label(egui::RichText::new(format!("{ratio:.6}")).monospace());
                ui.weak(format!("{} N", format::sig(ratio * weight, 4)));
                ui.end_row();
            };
            if settings.models.exact() {
                tension_row(ui, ModelKind::Exact, now.exact.tension_ratio);
            }
            if let (true, Some(l)) = (settings.models.linear(), now.linear) {
                tension_row(ui, ModelKind::Linear, l.tension_ratio);
            }
            if let Some(d) = now.difference() {
                ui.label("linear − exact").on_hover_text(
                    "distance between the two payloads now, and as a share of x_max (eq 23)",
                );
                let (v, unit) = readout(Some(d), "m");
                ui.label(egui::RichText::new(format!("{v} {unit}")).monospace());
                match lin {
                    Some(c) if c.x_max > 0.0 => {
                        ui.weak(format!("{:.2}% of x_max", 100.0 * d / c.x_max));
                    }
                    _ => {
                        ui.label("");
                    }
                }
                ui.end_row();
            }
            for group in [InfoGroup::Linear, InfoGroup::Exact] {
                ui.separator();
                ui.separator();
                ui.separator();
                ui.end_row();
                for row in input.info.rows().into_iter().filter(|r| r.group == group) {
                    if row.key == "stop_time" && row.value.is_none() {
                        continue;
                    }
                    let (value, unit) = readout(row.value, row.unit);
                    ui.label(row.label).on_hover_text(row.note);
                    ui.label(egui::RichText::new(value).monospace());
                    ui.weak(unit);
                    ui.end_row();
                }
            }
        });
}
