//! The sidebar: presets, every parameter, the slewing motion, the model, the
//! live readouts, display options, which plots are open, and export.

use super::field::{param_field_ui, Commit, FieldState};
use super::model_color;
use crate::choices::{CraneModel, Paths, View, EXAGGERATION};
use crate::format;
use crate::physics::task::{self, Task, TaskStatus};
use crate::physics::{Drive, DriveKind, ModelKind, Models, MotionKind, ParamError, Params};
use crate::physics::{ShaperKind, Shaping};
use crate::report::{Info, InfoGroup};
use crate::scenario::{
    self,
    table::{self, ParamRow, Section},
};
use crate::settings::{RateInput, Settings, ANIM_FPS, ANIM_SECONDS, PNG_SIDE_RANGE, TRAIL_RANGE};
use crate::sim::history::Snapshot;
use std::collections::HashMap;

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

/// Live driving: the switch, the keys, hold-to-move buttons, the deflections.
/// The task mode: on or off, the zone's numbers, where the task stands,
/// the best result.
fn task_ui(
    ui: &mut egui::Ui,
    settings: &Settings,
    input: &SidebarInput<'_>,
    out: &mut SidebarOutput,
) {
    let mut on = settings.task.is_some();
    if ui
        .checkbox(&mut on, "Bring the payload into the zone, hold it still")
        .on_hover_text(
            "The green cylinder is the target zone: the task is done once the payload has \
             stayed inside it, its sway under the threshold, for the hold time",
        )
        .changed()
    {
        let p = &settings.params;
        out.task = Some(on.then(|| Task::for_crane(p.radius, p.length)));
    }
    let Some(task) = settings.task else {
        ui.weak("The task presets (task-paper, task-tower, task-long-cable) come with a zone.");
        return;
    };
    egui::Grid::new("task fields")
        .num_columns(2)
        .spacing([6.0, 3.0])
        .show(ui, |ui| {
            for f in &task::FIELDS {
                ui.label(f.label);
                let mut v = (f.get)(&task);
                let speed = ((f.max - f.min) * 1e-4).min(0.01 * v.abs().max(f.min.abs()).max(1e-3));
                let r = ui.add(
                    egui::DragValue::new(&mut v)
                        .range(f.min..=f.max)
                        .speed(speed)
                        .max_decimals(4)
                        .suffix(format!(" {}", f.unit)),
                );
                if r.changed() {
                    let mut t = task;
                    (f.set)(&mut t, v);
                    if t.validate().is_ok() {
                        out.task = Some(Some(t));
                    }
                }
                ui.end_row();
            }
        });
    if let Some((status, key)) = &input.task {
        for (label, value) in crate::report::task_rows(status) {
            ui.horizontal(|ui| {
                ui.label(format!("{label}:"));
                ui.strong(value);
            });
        }
        match settings.task_best.get(key) {
            Some(best) => {
                ui.label(format!(
                    "best ({key}): {:.2} s, residual {:.1} mm",
                    best.time,
                    1e3 * best.arrival_sway
                ));
                if ui
                    .small_button("Forget the best result")
                    .on_hover_text("Forget this task's best result (kept between sessions)")
                    .clicked()
                {
                    out.forget_best = Some(key.clone());
                }
            }
            None => {
                ui.weak(format!("no best result yet ({key})"));
            }
        }
    }
}

fn operator_ui(
    ui: &mut egui::Ui,
    settings: &Settings,
    input: &SidebarInput<'_>,
    out: &mut SidebarOutput,
) {
    let mut on = input.operating.is_some();
    if ui
        .checkbox(&mut on, "Drive the crane live")
        .on_hover_text(
            "Restart at rest and drive with the keys or the buttons below; every command is \
             recorded at a step boundary, and \"Save run\" (Export) writes the run as a scenario",
        )
        .changed()
    {
        out.operating = Some(on);
    }
    let Some(now) = input.operating else {
        ui.weak(
            "Keys once on: A / D slew left / right, W / S hoist up / down, Q / E trolley in / out.",
        );
        return;
    };
    let p = &settings.params;
    // (label, axis, direction, available)
    let buttons = [
        ("slew left (A)", 0, 1.0, true),
        ("slew right (D)", 0, -1.0, true),
        ("hoist up (W)", 1, -1.0, p.hoist.is_some()),
        ("hoist down (S)", 1, 1.0, p.hoist.is_some()),
        ("trolley in (Q)", 2, -1.0, p.trolley.is_some()),
        ("trolley out (E)", 2, 1.0, p.trolley.is_some()),
    ];
    for pair in buttons.chunks(2) {
        ui.horizontal(|ui| {
            for &(label, axis, dir, available) in pair {
                let r = ui.add_enabled(available, egui::Button::new(label));
                if r.is_pointer_button_down_on() {
                    out.held[axis] = dir;
                }
            }
        });
    }
    if p.hoist.is_none() || p.trolley.is_none() {
        ui.weak("Switch Hoist or Trolley on to drive them (their speed and acceleration are the limits).");
    }
    ui.label(format!(
        "deflections: slew {:+.0}, hoist {:+.0}, trolley {:+.0}",
        now[0], now[1], now[2]
    ));
}

/// Whether the sidebar shows `row` for these settings: rows that apply to
/// the parameters, and of ω and T the one the rate is typed as.
fn shown(row: &ParamRow, settings: &Settings) -> bool {
    let rate_row = RateInput::for_key(row.key);
    let p = &settings.params;
    // The shaper's design length shows whenever a shaper is on (unset, it
    // is the actual cable length).
    let applies = (row.get)(p).is_some() || (row.section == Section::Shaper && p.shaper.is_on());
    applies && rate_row.is_none_or(|r| r == settings.rate_input)
}

/// The rows of one section of the parameter table, each a checked field;
/// the motion's kind heads the motion section, the ω/T switch follows the rate.
///
/// Long: a section's head (the motion's kind or the drive's, each choice
/// with its tooltip), then its rows of the parameter table and the ω/T switch.
fn params_ui(
    ui: &mut egui::Ui,
    sec: Section,
    settings: &mut Settings,
    fields: &mut Fields,
    out: &mut SidebarOutput,
) {
    let p = out.params.as_ref().map_or(settings.params, |(p, _)| *p);
    if sec == Section::Motion {
        motion_kind_ui(ui, &p, out);
    }
    if let (Section::Drive, Some(d)) = (sec, p.drive) {
        ui.horizontal(|ui| {
            for kind in DriveKind::ALL {
                let tip = match kind {
                    DriveKind::Motor => "M = M_stall (1 − φ̇/ω0): a motor on its characteristic",
                    DriveKind::Speed => {
                        "A PI loop on φ̇ tracking the start–stop profile, torque-limited"
                    }
                };
                if ui
                    .radio(d.kind == kind, kind.name())
                    .on_hover_text(tip)
                    .clicked()
                {
                    let mut next = p;
                    next.drive = Some(Drive { kind, ..d });
                    out.params = Some((next, None));
                }
            }
        });
    }
    if sec == Section::Shaper && p.shaper.is_on() {
        let sh = p.shaper;
        ui.horizontal_wrapped(|ui| {
            for kind in ShaperKind::SHAPERS {
                let tip = match kind {
                    ShaperKind::None => "No shaping",
                    ShaperKind::Zv => "Zero vibration: 2 impulses over half a sway period",
                    ShaperKind::Zvd => "Zero vibration and derivative: 3 impulses over one period",
                    ShaperKind::Zvdd => "Two derivatives: 4 impulses over 1.5 periods",
                    ShaperKind::Ei => "Extra insensitive (5 %): 3 impulses over one period",
                    ShaperKind::Exact => {
                        "ZVD refined on the exact model until the payload arrives at rest"
                    }
                };
                if ui
                    .radio(sh.kind == kind, kind.label())
                    .on_hover_text(tip)
                    .clicked()
                {
                    let mut next = p;
                    next.shaper = Shaping { kind, ..sh };
                    out.params = Some((next, None));
                }
            }
        });
        if !p.can_shape() {
            ui.colored_label(
                ui.visuals().warn_fg_color,
                ParamError::ShaperNeedsStartStop.to_string(),
            );
        }
    }
    if sec.optional() {
        let mut on = sec.is_on(&p);
        let label = format!("{} on", sec.title());
        if ui
            .checkbox(&mut on, label)
            .on_hover_text("Off: the quantity stays at its value above")
            .changed()
        {
            let mut next = p;
            sec.switch(&mut next, on);
            out.params = Some((next, None));
        }
    }
    for row in table::section(sec) {
        if !shown(row, settings) {
            continue;
        }
        let fallback = if row.section == Section::Shaper {
            p.length
        } else {
            row.limits.min
        };
        let value = (row.get)(&p).unwrap_or(fallback);
        if let Commit::Value(v) = param_field_ui(ui, fields.of(row), row.label, &row.limits, value)
        {
            let mut next = out.params.as_ref().map_or(settings.params, |(p, _)| *p);
            (row.set)(&mut next, v);
            if next != settings.params {
                out.params = Some((next, None));
            }
        }
        if RateInput::for_key(row.key).is_some() {
            rate_switch_ui(ui, settings, fields);
        }
    }
}

/// T or ω: how the slewing rate is typed.
fn rate_switch_ui(ui: &mut egui::Ui, settings: &mut Settings, fields: &mut Fields) {
    ui.horizontal(|ui| {
        ui.add_space(super::field::LABEL_WIDTH + ui.spacing().item_spacing.x);
        let before = settings.rate_input;
        ui.radio_value(&mut settings.rate_input, RateInput::Period, "T")
            .on_hover_text("Type the slewing period T = 2π/ω, s");
        ui.radio_value(&mut settings.rate_input, RateInput::Omega, "ω")
            .on_hover_text("Type the slewing rate ω, rad/s");
        if before != settings.rate_input {
            for r in RateInput::ALL {
                if let Some(row) = table::row(r.key()) {
                    *fields.of(row) = FieldState::default();
                }
            }
        }
    });
}

/// Uniform or start–stop.
fn motion_kind_ui(ui: &mut egui::Ui, p: &Params, out: &mut SidebarOutput) {
    ui.horizontal(|ui| {
        let now = p.motion.kind();
        for kind in MotionKind::ALL {
            let (label, tip) = match kind {
                MotionKind::Uniform => (
                    "Uniform",
                    "The paper's motion: φ = ωt, the boom already turning at t = 0",
                ),
                MotionKind::StartStop => (
                    "Start–stop",
                    "From rest, accelerate to ω, cruise, brake to rest at the stop angle",
                ),
            };
            if ui.radio(now == kind, label).on_hover_text(tip).clicked() && now != kind {
                let motion = kind.default_motion();
                out.params = Some((Params { motion, ..*p }, None));
            }
        }
    });
}

fn swatch(ui: &mut egui::Ui, color: egui::Color32) {
    let (rect, _) = ui.allocate_exact_size(egui::vec2(14.0, 8.0), egui::Sense::hover());
    ui.painter().rect_filled(rect, 2.0, color);
}

fn model_ui(ui: &mut egui::Ui, settings: &mut Settings, input: &SidebarInput<'_>) {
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
fn readout(value: Option<f64>, unit: &'static str) -> (String, &'static str) {
    match value {
        Some(v) if unit == "m" && v.abs() < 0.1 => (format::sig(1e3 * v, 4), "mm"),
        Some(v) => (format::sig(v, 4), unit),
        None => ("—".to_string(), unit),
    }
}

fn readouts_ui(ui: &mut egui::Ui, settings: &Settings, input: &SidebarInput<'_>) {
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

fn display_ui(ui: &mut egui::Ui, settings: &mut Settings) {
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

fn plots_toggles_ui(ui: &mut egui::Ui, settings: &mut Settings) {
    super::timebar::plot_toggles_ui(ui, &mut settings.plots);
}

fn path_row(ui: &mut egui::Ui, label: &str, path: &mut String) {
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
fn export_ui(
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
