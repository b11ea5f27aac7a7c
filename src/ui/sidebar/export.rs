//! The sidebar's export section.

use super::*;

pub(super) fn path_row(ui: &mut egui::Ui, label: &str, path: &mut String) {
    ui.horizontal(|ui| {
        let l = ui.label(label);
        ui.add(egui::TextEdit::singleline(path).desired_width(f32::INFINITY))
            .labelled_by(l.id);
    });
}

/// The export section.
///
/// Long: the export section's rows one after another (CSV, PNG, animation,
/// scenario save and load), each a file name and a button.
pub(super) fn export_ui(
    ui: &mut egui::Ui,
    settings: &mut Settings,
    input: &SidebarInput<'_>,
    out: &mut SidebarOutput,
) {
    path_row(ui, "CSV", &mut settings.csv_path);
    ui.horizontal(|ui| {
        if ui
            .button("Save exact CSV")
            .on_hover_text("The run so far, the columns of `slewsway simulate`")
            .clicked()
        {
            out.export = Some(Export::Csv(ModelKind::Exact));
        }
        if ui
            .add_enabled(
                input.linear_unavailable.is_none(),
                egui::Button::new("Save linear CSV"),
            )
            .clicked()
        {
            out.export = Some(Export::Csv(ModelKind::Linear));
        }
    });
    ui.separator();
    path_row(ui, "PNG", &mut settings.png_path);
    ui.horizontal(|ui| {
        for (i, name) in ["width", "height"].into_iter().enumerate() {
            ui.add(
                egui::DragValue::new(&mut settings.png_size[i])
                    .range(PNG_SIDE_RANGE)
                    .suffix(" px"),
            )
            .on_hover_text(format!("image {name}"));
        }
        if ui
            .button("Save PNG")
            .on_hover_text("The 3D view at this size, rendered off-screen")
            .clicked()
        {
            out.export = Some(Export::Png);
        }
    });
    ui.separator();
    path_row(ui, "Animation", &mut settings.anim_path);
    ui.horizontal(|ui| {
        for (i, name) in ["width", "height"].into_iter().enumerate() {
            ui.add(
                egui::DragValue::new(&mut settings.anim_size[i])
                    .range(PNG_SIDE_RANGE)
                    .suffix(" px"),
            )
            .on_hover_text(format!("frame {name}"));
        }
    });
    ui.horizontal(|ui| {
        ui.label("last");
        ui.add(
            egui::DragValue::new(&mut settings.anim_seconds)
                .range(ANIM_SECONDS)
                .suffix(" s"),
        )
        .on_hover_text("the last seconds up to now");
        ui.label("at");
        ui.add(
            egui::DragValue::new(&mut settings.anim_fps)
                .range(ANIM_FPS)
                .suffix(" fps"),
        )
        .on_hover_text("frames per second");
        let tip = if cfg!(target_arch = "wasm32") {
            "A looping GIF of the view, offered as a download"
        } else {
            "A looping GIF (or .mp4 / .webm through ffmpeg) of the view"
        };
        if ui.button("Save animation").on_hover_text(tip).clicked() {
            out.export = Some(Export::Animation);
        }
    });
    ui.separator();
    path_row(ui, "Scenario", &mut settings.scenario_path);
    ui.horizontal(|ui| {
        let (label, tip) = if input.operating.is_some() {
            (
                "Save run",
                "The parameters and the commands so far: `slewsway simulate --scenario` replays them bit for bit",
            )
        } else {
            ("Save TOML", "The parameters as a scenario file")
        };
        if ui.button(label).on_hover_text(tip).clicked() {
            out.export = Some(Export::SaveScenario);
        }
        if ui.button("Load TOML").clicked() {
            out.export = Some(Export::LoadScenario);
        }
    });
}
