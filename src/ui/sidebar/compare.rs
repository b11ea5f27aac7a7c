//! The sidebar's "Compare runs": pin the current run, name the pinned
//! ones, unpin them, and read every run's measures side by side (the
//! columns of `slewsway compare`).

use super::readouts::{readout, swatch};
use super::*;
use crate::report::{measure_cells, MEASURE_HEADS};
use crate::sim::pinned::{self, Pinned, MAX_PINNED};

/// What the user asked of the pinned runs.
#[derive(Debug, Clone, PartialEq)]
pub enum PinAction {
    /// Pin the current run under this name.
    Pin(String),
    Unpin(usize),
    Rename(usize, String),
    UnpinAll,
}

/// The section: a name and a pin button, the pinned runs (colour, name,
/// unpin), and the measures table.
pub(super) fn compare_ui(ui: &mut egui::Ui, input: &SidebarInput<'_>, out: &mut SidebarOutput) {
    let list = input.pinned;
    ui.add(
        egui::Label::new(
            egui::RichText::new(
                "Pin this run, then change a parameter, the shaper or the controller: \
                 pinned runs stay as named ghosts in the view and as lines in the plots.",
            )
            .weak()
            .small(),
        )
        .wrap(),
    );
    ui.horizontal(|ui| {
        let label = ui.label("Name");
        let id = ui.scope_id().with("pin name");
        let suggested = pinned::describe(&input.info.params);
        let mut name = ui
            .data_mut(|d| d.get_temp::<String>(id))
            .unwrap_or_else(|| suggested.clone());
        let edit = ui
            .add(
                egui::TextEdit::singleline(&mut name)
                    .desired_width(120.0)
                    .hint_text(&suggested),
            )
            .labelled_by(label.id);
        if edit.changed() {
            ui.data_mut(|d| d.insert_temp(id, name.clone()));
        }
        edit.on_hover_text("The name the pinned run is shown under");
        let pin = ui
            .add_enabled(!list.is_full(), egui::Button::new("Pin run"))
            .on_hover_text(format!(
                "Keep the current run beside the next ones (at most {MAX_PINNED})"
            ))
            .on_disabled_hover_text(format!("{MAX_PINNED} runs are pinned: unpin one first"));
        if pin.clicked() {
            out.pin = Some(PinAction::Pin(name));
            ui.data_mut(|d| d.remove::<String>(id));
        }
    });
    if list.is_empty() {
        return;
    }
    pinned_list_ui(ui, list, out);
    measures_table_ui(ui, input);
}

/// Each pinned run: its colour, its name (editable), an unpin button.
fn pinned_list_ui(ui: &mut egui::Ui, list: &Pinned, out: &mut SidebarOutput) {
    for (i, run) in list.runs().iter().enumerate() {
        ui.horizontal(|ui| {
            swatch(ui, crate::ui::pinned_color(run.slot));
            let id = ui.scope_id().with(("pinned name", run.slot));
            let mut text = ui
                .data_mut(|d| d.get_temp::<String>(id))
                .unwrap_or_else(|| run.name.clone());
            let label = ui.weak(format!("{}.", i + 1));
            let edit = ui
                .add(egui::TextEdit::singleline(&mut text).desired_width(140.0))
                .labelled_by(label.id);
            if edit.changed() {
                ui.data_mut(|d| d.insert_temp(id, text.clone()));
            }
            if edit.lost_focus() {
                ui.data_mut(|d| d.remove::<String>(id));
                out.pin = Some(PinAction::Rename(i, text));
            }
            if ui
                .small_button("Unpin")
                .on_hover_text("Forget this pinned run")
                .clicked()
            {
                out.pin = Some(PinAction::Unpin(i));
            }
        });
    }
    if ui.small_button("Unpin all").clicked() {
        out.pin = Some(PinAction::UnpinAll);
    }
}

/// The measures of the current run and of each pinned one, a column each.
fn measures_table_ui(ui: &mut egui::Ui, input: &SidebarInput<'_>) {
    let runs: Vec<(
        String,
        Option<egui::Color32>,
        Option<&crate::report::Measures>,
    )> = std::iter::once(("now".to_string(), None, input.info.measures.as_ref()))
        .chain(input.pinned.runs().iter().map(|r| {
            (
                r.name.clone(),
                Some(crate::ui::pinned_color(r.slot)),
                r.measures.as_ref(),
            )
        }))
        .collect();
    let cells: Vec<Option<[String; 9]>> = runs.iter().map(|r| r.2.map(measure_cells)).collect();
    egui::ScrollArea::horizontal()
        .id_salt("pinned measures")
        .show(ui, |ui| {
            egui::Grid::new("pinned measures grid")
                .num_columns(runs.len() + 1)
                .spacing([10.0, 2.0])
                .striped(true)
                .show(ui, |ui| {
                    ui.strong("measure");
                    for (name, color, _) in &runs {
                        let text = egui::RichText::new(name).strong();
                        match color {
                            Some(c) => ui.label(text.color(*c)),
                            None => ui.label(text),
                        };
                    }
                    ui.end_row();
                    for (row, head) in MEASURE_HEADS.iter().enumerate() {
                        ui.label(*head);
                        for c in &cells {
                            let v = c.as_ref().map_or("—", |c| c[row].as_str());
                            ui.label(egui::RichText::new(v).monospace());
                        }
                        ui.end_row();
                    }
                });
        });
    let (band, unit) = readout(Some(crate::report::SETTLE_BAND), "m");
    ui.add(
        egui::Label::new(
            egui::RichText::new(format!(
                "settle: s after the reference ends until the payload stays within \
                 {band} {unit} of its equilibrium; \"now\" is the planned motion"
            ))
            .weak()
            .small(),
        )
        .wrap(),
    );
}
