//! The sidebar's display and plot toggles.

use super::*;

pub(super) fn display_ui(ui: &mut egui::Ui, settings: &mut Settings) {
    ui.horizontal_wrapped(|ui| {
        ui.label("View");
        for v in View::ALL {
            ui.selectable_value(&mut settings.view, v, v.label())
                .on_hover_text(v.description());
        }
    });
    ui.horizontal(|ui| {
        ui.label("Crane");
        for m in CraneModel::ALL {
            ui.selectable_value(&mut settings.crane, m, m.name())
                .on_hover_text(match m {
                    CraneModel::Auto => "the lab crane below 5 m, the tower crane above",
                    CraneModel::Lab => "the paper's experimental crane: a slewing beam on a post",
                    CraneModel::Tower => "a tower crane: lattice mast and jib, counter-jib, cab, trolley, hook block, a container",
                });
        }
    });
    ui.checkbox(&mut settings.annotate, "Fig. 1 on the view")
        .on_hover_text(
            "The paper's Fig. 1, live: R, l, φe, the cable angle α, the frames x1 y1 z1 and \
             x2 y2 z2, A_st and A_dyn, tracking the motion",
        );
    ui.horizontal(|ui| {
        ui.label("Sway ×");
        ui.add(
            egui::Slider::new(
                &mut settings.exaggeration,
                EXAGGERATION.min as f32..=EXAGGERATION.max as f32,
            )
            .logarithmic(true)
            .fixed_decimals(0),
        )
        .on_hover_text(
            "Exaggerate the sway in the 3D view (1 = to scale); plots and readouts stay true",
        );
    });
    ui.horizontal(|ui| {
        ui.checkbox(&mut settings.trails, "Trails");
        ui.add_enabled(
            settings.trails,
            egui::Slider::new(&mut settings.trail_seconds, TRAIL_RANGE)
                .logarithmic(true)
                .fixed_decimals(0)
                .suffix(" s"),
        )
        .on_hover_text("How much of the payload's path to draw");
    });
    ui.add_enabled_ui(settings.trails, |ui| {
        ui.horizontal(|ui| {
            let label = ui.label("Paths");
            egui::ComboBox::from_id_salt("paths")
                .selected_text(settings.paths.label())
                .show_ui(ui, |ui| {
                    for c in Paths::ALL {
                        ui.selectable_value(&mut settings.paths, c, c.label());
                    }
                })
                .response
                .labelled_by(label.id)
                .on_hover_text(
                    "Absolute: the path over the ground (Fig. 5); relative: the path seen \
                     from the boom (Fig. 3), turning with it",
                );
        });
    });
}

pub(super) fn plots_toggles_ui(ui: &mut egui::Ui, settings: &mut Settings) {
    crate::ui::timebar::plot_toggles_ui(ui, &mut settings.plots);
}
