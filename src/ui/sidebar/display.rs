//! The sidebar's display and plot toggles: labels and tooltips from the
//! display table's rows ([`crate::settings::DISPLAY_ROWS`]).

use super::*;
use crate::settings::{
    ANNOTATE_ROW, CRANE_ROW, EXAGGERATE_ROW, PATHS_ROW, TRAILS_ROW, TRAIL_ROW, VIEW_ROW,
};

pub(super) fn display_ui(ui: &mut egui::Ui, settings: &mut Settings) {
    ui.horizontal_wrapped(|ui| {
        ui.label(VIEW_ROW.label);
        for v in View::ALL {
            ui.selectable_value(&mut settings.view, v, v.label())
                .on_hover_text(v.description());
        }
    });
    ui.horizontal(|ui| {
        ui.label(CRANE_ROW.label);
        for m in CraneModel::ALL {
            ui.selectable_value(&mut settings.crane, m, m.name())
                .on_hover_text(m.description());
        }
    });
    ui.checkbox(&mut settings.annotate, ANNOTATE_ROW.label)
        .on_hover_text(ANNOTATE_ROW.help);
    ui.horizontal(|ui| {
        ui.label(EXAGGERATE_ROW.label);
        ui.add(
            egui::Slider::new(
                &mut settings.exaggeration,
                EXAGGERATION.min as f32..=EXAGGERATION.max as f32,
            )
            .logarithmic(true)
            .fixed_decimals(0),
        )
        .on_hover_text(EXAGGERATE_ROW.help);
    });
    ui.horizontal(|ui| {
        ui.checkbox(&mut settings.trails, TRAILS_ROW.label);
        ui.add_enabled(
            settings.trails,
            egui::Slider::new(&mut settings.trail_seconds, TRAIL_RANGE)
                .logarithmic(true)
                .fixed_decimals(0)
                .suffix(" s"),
        )
        .on_hover_text(TRAIL_ROW.help);
    });
    ui.add_enabled_ui(settings.trails, |ui| {
        ui.horizontal(|ui| {
            let label = ui.label(PATHS_ROW.label);
            egui::ComboBox::from_id_salt("paths")
                .selected_text(settings.paths.label())
                .show_ui(ui, |ui| {
                    for c in Paths::ALL {
                        ui.selectable_value(&mut settings.paths, c, c.label());
                    }
                })
                .response
                .labelled_by(label.id)
                .on_hover_text(PATHS_ROW.help);
        });
    });
}

pub(super) fn plots_toggles_ui(ui: &mut egui::Ui, settings: &mut Settings) {
    crate::ui::timebar::plot_toggles_ui(ui, &mut settings.plots);
}
