//! The sidebar: presets, every parameter, the slewing motion, the model, the
//! live readouts, display options, which plots are open, and export.

use super::field::{param_field_ui, Commit, FieldState};
use super::model_color;
use crate::choices::{CraneModel, Paths, View, EXAGGERATION};
use crate::format;
use crate::physics::task::{Task, TaskStatus};
use crate::physics::{Control, ControllerKind, ShaperKind, Shaping};
use crate::physics::{Drive, DriveKind, ModelKind, Models, MotionKind, ParamError, Params};
use crate::report::{Info, InfoGroup};
use crate::scenario::{
    self,
    table::{self, ParamRow, Section},
};
use crate::settings::{RateInput, Settings, ANIM_FPS, ANIM_SECONDS, PNG_SIDE_RANGE, TRAIL_RANGE};
use crate::sim::history::Snapshot;
use std::collections::HashMap;

mod compare;
mod crane;
mod display;
mod export;
mod readouts;
mod task_section;
use compare::compare_ui;
pub use compare::PinAction;
use crane::params_ui;
use display::{display_ui, plots_toggles_ui};
use export::export_ui;
use readouts::{model_ui, readouts_ui};
use task_section::{operator_ui, task_ui};

/// The text fields of the parameters, by row key.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Fields(HashMap<&'static str, FieldState>);

impl Fields {
    /// The field of `row`.
    pub fn of(&mut self, row: &ParamRow) -> &mut FieldState {
        self.0.entry(row.key).or_default()
    }
}

/// What the user asked for in the sidebar.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SidebarOutput {
    /// New parameters (restart the run), and the preset they came from.
    pub params: Option<(Params, Option<String>)>,
    /// Restart the run with the same parameters.
    pub reset: bool,
    pub export: Option<Export>,
    /// Clear the message.
    pub dismiss_message: bool,
    /// Drive the crane live (on) or go back to the prescribed motion (off).
    pub operating: Option<bool>,
    /// The deflections the on-screen buttons hold (slew, hoist, trolley).
    pub held: [f64; 3],
    /// A new task (`Some(None)`: the task switched off).
    pub task: Option<Option<Task>>,
    /// Forget the best result of the task under this name.
    pub forget_best: Option<String>,
    /// Pin the current run, or unpin or rename a pinned one.
    pub pin: Option<PinAction>,
}

/// An export or import button.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Export {
    Csv(ModelKind),
    Png,
    /// The last seconds of the run as an animation.
    Animation,
    SaveScenario,
    LoadScenario,
}

/// What the sidebar reads besides the settings.
pub struct SidebarInput<'a> {
    pub info: &'a Info,
    /// Why the linear model cannot run these parameters, if it cannot.
    pub linear_unavailable: Option<&'a ParamError>,
    pub now: &'a Snapshot,
    /// A message for the user (the last export, a refused stored state…): text, is-error.
    pub message: Option<&'a (String, bool)>,
    /// The crane is driven live, with these deflections now (slew, hoist, trolley).
    pub operating: Option<[f64; 3]>,
    /// The task's standing (with a task on), and the name its best result is kept under.
    pub task: Option<(TaskStatus, String)>,
    /// The runs pinned for comparison.
    pub pinned: &'a crate::sim::pinned::Pinned,
}

fn section(ui: &mut egui::Ui, title: &str, open: bool, add: impl FnOnce(&mut egui::Ui)) {
    egui::CollapsingHeader::new(egui::RichText::new(title).strong())
        .id_salt(title)
        .default_open(open)
        .show(ui, add);
}

/// The whole sidebar.
pub fn sidebar_ui(
    ui: &mut egui::Ui,
    settings: &mut Settings,
    fields: &mut Fields,
    input: &SidebarInput<'_>,
) -> SidebarOutput {
    let mut out = SidebarOutput::default();
    egui::ScrollArea::vertical()
        .auto_shrink([false, false])
        .show(ui, |ui| {
            ui.spacing_mut().item_spacing.y = 4.0;
            if let Some((msg, is_error)) = input.message {
                let color = if *is_error {
                    ui.visuals().error_fg_color
                } else {
                    ui.visuals().weak_text_color()
                };
                ui.add(egui::Label::new(egui::RichText::new(msg).color(color)).wrap());
                if ui.small_button("Dismiss").clicked() {
                    out.dismiss_message = true;
                }
                ui.separator();
            }
            section(ui, "Scenario", true, |ui| {
                scenario_ui(ui, settings, &mut out)
            });
            section(ui, "Drive it yourself", input.operating.is_some(), |ui| {
                operator_ui(ui, settings, input, &mut out)
            });
            section(ui, "Task", settings.task.is_some(), |ui| {
                task_ui(ui, settings, input, &mut out)
            });
            for sec in Section::ALL {
                // Optional sections start closed unless they are on.
                let open = !sec.optional() || sec.is_on(&settings.params);
                section(ui, sec.title(), open, |ui| {
                    params_ui(ui, sec, settings, fields, &mut out);
                });
            }
            section(ui, "Compare runs", !input.pinned.is_empty(), |ui| {
                compare_ui(ui, input, &mut out)
            });
            section(ui, "Model", true, |ui| model_ui(ui, settings, input));
            section(ui, "Readouts", true, |ui| readouts_ui(ui, settings, input));
            section(ui, "Display", true, |ui| display_ui(ui, settings));
            section(ui, "Plots", true, |ui| plots_toggles_ui(ui, settings));
            section(ui, "Export", false, |ui| {
                export_ui(ui, settings, input, &mut out)
            });
        });
    out
}

fn scenario_ui(ui: &mut egui::Ui, settings: &mut Settings, out: &mut SidebarOutput) {
    ui.horizontal(|ui| {
        let label = ui.label("Preset");
        let shown = settings
            .preset
            .clone()
            .unwrap_or_else(|| "custom".to_string());
        let combo = egui::ComboBox::from_id_salt("preset")
            .selected_text(shown)
            .width(150.0)
            .show_ui(ui, |ui| {
                for name in scenario::preset_names() {
                    let selected = settings.preset.as_deref() == Some(name);
                    let s = scenario::preset(name);
                    let tip = s
                        .as_ref()
                        .ok()
                        .and_then(|s| s.description.clone())
                        .unwrap_or_default();
                    if ui
                        .selectable_label(selected, name)
                        .on_hover_text(tip)
                        .clicked()
                    {
                        if let Ok(p) = s.and_then(|s| s.params(name)) {
                            out.params = Some((p, Some(name.to_string())));
                        }
                    }
                }
            });
        combo.response.labelled_by(label.id).on_hover_text(
            "Load a preset: the paper's experiment, its Fig. 2 cable lengths, the stop at 180°",
        );
        if ui
            .button("Reset")
            .on_hover_text("Restart the run from t = 0 (R)")
            .clicked()
        {
            out.reset = true;
        }
    });
    if let Some(desc) = settings
        .preset
        .as_deref()
        .and_then(|n| scenario::preset(n).ok())
        .and_then(|s| s.description)
    {
        ui.add(egui::Label::new(egui::RichText::new(desc).weak().small()).wrap());
    }
}
