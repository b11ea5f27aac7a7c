//! The sidebar: presets, every parameter, the slewing motion, the model, the
//! live readouts, display options, which plots are open, and export.

use super::field::{param_field_ui, Commit, FieldState};
use super::{LINEAR_COLOR, NONLINEAR_COLOR};
use crate::app::history::Snapshot;
use crate::app::settings::{
    ModelChoice, PathChoice, RateInput, Settings, ViewKind, EXAGGERATION_RANGE, PNG_SIDE_RANGE,
    TRACE_RANGE,
};
use crate::cli::Info;
use crate::physics::params::{
    Limits, GRAVITY, LENGTH, MASS, MAX_ACCEL, OMEGA, PERIOD, RADIUS, TARGET_ANGLE,
};
use crate::physics::{ModelKind, ParamError, Params, SlewMotion};
use crate::scenario;

/// The text fields of the parameters.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Fields {
    pub radius: FieldState,
    pub length: FieldState,
    pub rate: FieldState,
    pub gravity: FieldState,
    pub mass: FieldState,
    pub stop_angle: FieldState,
    pub accel: FieldState,
}

/// The stop angle as typed: degrees, the same range as [`TARGET_ANGLE`].
pub const STOP_ANGLE_DEG: Limits = Limits {
    name: TARGET_ANGLE.name,
    symbol: TARGET_ANGLE.symbol,
    unit: "°",
    min: 0.0573,
    max: 3600.0,
};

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
}

/// An export or import button.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Export {
    Csv(ModelKind),
    Png,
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
            section(ui, "Crane", true, |ui| {
                crane_ui(ui, settings, fields, &mut out)
            });
            section(ui, "Slewing motion", true, |ui| {
                motion_ui(ui, settings, fields, &mut out);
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

/// Applies a committed field value to the parameters.
fn commit(out: &mut SidebarOutput, params: &Params, c: Commit, set: impl FnOnce(&mut Params, f64)) {
    if let Commit::Value(v) = c {
        let mut p = out.params.as_ref().map_or(*params, |(p, _)| *p);
        set(&mut p, v);
        if p != *params {
            out.params = Some((p, None));
        }
    }
}

fn crane_ui(
    ui: &mut egui::Ui,
    settings: &mut Settings,
    fields: &mut Fields,
    out: &mut SidebarOutput,
) {
    let p = settings.params;
    let c = param_field_ui(ui, &mut fields.radius, "Boom radius R", &RADIUS, p.radius);
    commit(out, &p, c, |p, v| p.radius = v);
    let c = param_field_ui(ui, &mut fields.length, "Cable length l", &LENGTH, p.length);
    commit(out, &p, c, |p, v| p.length = v);
    match settings.rate_input {
        RateInput::Period => {
            let c = param_field_ui(
                ui,
                &mut fields.rate,
                "Slewing period T",
                &PERIOD,
                p.period(),
            );
            commit(out, &p, c, |p, v| p.omega = std::f64::consts::TAU / v);
        }
        RateInput::Omega => {
            let c = param_field_ui(ui, &mut fields.rate, "Slewing rate ω", &OMEGA, p.omega);
            commit(out, &p, c, |p, v| p.omega = v);
        }
    }
    ui.horizontal(|ui| {
        ui.add_space(super::field::LABEL_WIDTH + ui.spacing().item_spacing.x);
        let before = settings.rate_input;
        ui.radio_value(&mut settings.rate_input, RateInput::Period, "T")
            .on_hover_text("Type the slewing period T = 2π/ω, s");
        ui.radio_value(&mut settings.rate_input, RateInput::Omega, "ω")
            .on_hover_text("Type the slewing rate ω, rad/s");
        if before != settings.rate_input {
            fields.rate = FieldState::default();
        }
    });
    let c = param_field_ui(ui, &mut fields.gravity, "Gravity g", &GRAVITY, p.gravity);
    commit(out, &p, c, |p, v| p.gravity = v);
    let c = param_field_ui(ui, &mut fields.mass, "Payload mass m", &MASS, p.mass);
    commit(out, &p, c, |p, v| p.mass = v);
}

fn motion_ui(
    ui: &mut egui::Ui,
    settings: &mut Settings,
    fields: &mut Fields,
    out: &mut SidebarOutput,
) {
    let p = settings.params;
    ui.horizontal(|ui| {
        let uniform = matches!(p.motion, SlewMotion::Uniform);
        if ui
            .radio(uniform, "Uniform")
            .on_hover_text("The paper's motion: φ = ωt, the boom already turning at t = 0")
            .clicked()
            && !uniform
        {
            out.params = Some((
                Params {
                    motion: SlewMotion::Uniform,
                    ..p
                },
                None,
            ));
        }
        if ui
            .radio(!uniform, "Start–stop")
            .on_hover_text("From rest, accelerate to ω, cruise, brake to rest at the stop angle")
            .clicked()
            && uniform
        {
            let motion = SlewMotion::StartStop {
                target_angle: scenario::DEFAULT_STOP_DEG.to_radians(),
                max_accel: scenario::DEFAULT_ACCEL,
            };
            out.params = Some((Params { motion, ..p }, None));
        }
    });
    if let SlewMotion::StartStop {
        target_angle,
        max_accel,
    } = p.motion
    {
        let c = param_field_ui(
            ui,
            &mut fields.stop_angle,
            "Stop angle",
            &STOP_ANGLE_DEG,
            target_angle.to_degrees(),
        );
        commit(out, &p, c, |p, v| {
            if let SlewMotion::StartStop { target_angle, .. } = &mut p.motion {
                *target_angle = v.to_radians().clamp(TARGET_ANGLE.min, TARGET_ANGLE.max);
            }
        });
        let c = param_field_ui(
            ui,
            &mut fields.accel,
            "Acceleration ε",
            &MAX_ACCEL,
            max_accel,
        );
        commit(out, &p, c, |p, v| {
            if let SlewMotion::StartStop { max_accel, .. } = &mut p.motion {
                *max_accel = v;
            }
        });
    }
}

fn swatch(ui: &mut egui::Ui, color: egui::Color32) {
    let (rect, _) = ui.allocate_exact_size(egui::vec2(14.0, 8.0), egui::Sense::hover());
    ui.painter().rect_filled(rect, 2.0, color);
}

fn model_ui(ui: &mut egui::Ui, settings: &mut Settings, input: &SidebarInput<'_>) {
    ui.horizontal(|ui| {
        let text = |t: &str, c| egui::RichText::new(t).color(c).strong();
        ui.radio_value(
            &mut settings.models,
            ModelChoice::Linear,
            text("Linear", LINEAR_COLOR),
        )
        .on_hover_text("The paper's analytic solution, eqs 18–23 (orange)");
        ui.radio_value(
            &mut settings.models,
            ModelChoice::Nonlinear,
            text("Exact", NONLINEAR_COLOR),
        )
        .on_hover_text("The exact spherical pendulum, eqs 12–13 (blue)");
        ui.radio_value(&mut settings.models, ModelChoice::Both, "Both")
            .on_hover_text("Both overlaid: linear orange, exact blue");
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

/// A number with 4 significant digits (or fixed notation for very small/large ones).
pub fn sig4(v: f64) -> String {
    if !v.is_finite() {
        return "—".to_string();
    }
    let a = v.abs();
    if a != 0.0 && !(1e-3..1e5).contains(&a) {
        format!("{v:.3e}")
    } else {
        let digits = if a == 0.0 {
            0
        } else {
            a.log10().floor() as i32
        };
        let decimals = (3 - digits).max(0) as usize;
        format!("{v:.decimals$}")
    }
}

fn readouts_ui(ui: &mut egui::Ui, settings: &Settings, input: &SidebarInput<'_>) {
    let p = &input.info.params;
    let k = (p.gravity / p.length).sqrt();
    let lin = input.info.linear.as_ref().ok();
    let rows: Vec<(&str, String, &str, &str)> = vec![
        (
            "k = √(g/l)",
            sig4(k),
            "rad/s",
            "natural frequency of the pendulum, fixed pivot (eq 18)",
        ),
        (
            "ν1 = k + ω",
            lin.map_or("—".into(), |c| sig4(c.nu1)),
            "rad/s",
            "eq 18",
        ),
        (
            "ν2 = k − ω",
            lin.map_or("—".into(), |c| sig4(c.nu2)),
            "rad/s",
            "eq 18",
        ),
        (
            "y_dyn",
            lin.map_or("—".into(), |c| sig4(1e3 * c.y_dyn)),
            "mm",
            "dynamic deflection A_st A_dyn = ω²Rl/(g − ω²l)",
        ),
        (
            "α_dyn",
            lin.map_or("—".into(), |c| sig4(c.alpha_dyn)),
            "rad",
            "cable angle at the dynamic equilibrium, y_dyn/l",
        ),
        (
            "V_B = ωR",
            sig4(p.omega * p.radius),
            "m/s",
            "speed of the boom tip (eq 19)",
        ),
        (
            "x_max",
            lin.map_or("—".into(), |c| sig4(1e3 * c.x_max)),
            "mm",
            "largest sway, eq 23: ω(R + y_dyn)/k",
        ),
        (
            "2π/k",
            sig4(std::f64::consts::TAU / k),
            "s",
            "period of the pendulum, fixed pivot",
        ),
        (
            "2π/ν1, 2π/ν2",
            lin.map_or("—".into(), |c| {
                format!("{}, {}", sig4(c.t_nu1), sig4(c.t_nu2))
            }),
            "s",
            "periods of the two modes",
        ),
        (
            "π/ω",
            sig4(std::f64::consts::PI / p.omega),
            "s",
            "beat period of the two modes",
        ),
        (
            "α, y exact",
            format!(
                "{}, {}",
                sig4(input.info.exact_equilibrium.0),
                sig4(1e3 * input.info.exact_equilibrium.1)
            ),
            "rad, mm",
            "exact relative equilibrium: tan α = ω²(R + l sin α)/g",
        ),
    ];
    let now = input.now;
    let weight = p.mass * p.gravity;
    egui::Grid::new("readouts")
        .num_columns(3)
        .spacing([10.0, 2.0])
        .striped(true)
        .show(ui, |ui| {
            ui.strong(format!("At t = {:.2} s", now.t));
            ui.end_row();
            let tension_row = |ui: &mut egui::Ui, name: &str, color, ratio: f64| {
                ui.horizontal(|ui| {
                    swatch(ui, color);
                    ui.label(name);
                })
                .response
                .on_hover_text("cable tension over payload weight, and in newtons");
                ui.label(egui::RichText::new(format!("{ratio:.6}")).monospace());
                ui.weak(format!("{} N", sig4(ratio * weight)));
                ui.end_row();
            };
            if settings.models.nonlinear() {
                tension_row(
                    ui,
                    "N/mg exact",
                    NONLINEAR_COLOR,
                    now.nonlinear.tension_ratio,
                );
            }
            if let (true, Some(l)) = (settings.models.linear(), now.linear) {
                tension_row(ui, "N/mg linear", LINEAR_COLOR, l.tension_ratio);
            }
            if let Some(d) = now.difference() {
                ui.label("linear − exact").on_hover_text(
                    "distance between the two payloads now, and as a share of x_max (eq 23)",
                );
                ui.label(egui::RichText::new(format!("{} mm", sig4(1e3 * d))).monospace());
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
            ui.separator();
            ui.separator();
            ui.separator();
            ui.end_row();
            for (name, value, unit, tip) in rows {
                ui.label(name).on_hover_text(tip);
                ui.label(egui::RichText::new(value).monospace());
                ui.weak(unit);
                ui.end_row();
            }
            if let Some(t) = input.info.stop_time {
                ui.label("boom at rest")
                    .on_hover_text("start–stop: the boom stops at this time");
                ui.label(egui::RichText::new(sig4(t)).monospace());
                ui.weak("s");
                ui.end_row();
            }
        });
}

fn display_ui(ui: &mut egui::Ui, settings: &mut Settings) {
    ui.horizontal(|ui| {
        ui.label("View");
        for v in ViewKind::ALL {
            ui.selectable_value(&mut settings.view, v, v.label())
                .on_hover_text(v.description());
        }
    });
    ui.horizontal(|ui| {
        ui.label("Sway ×");
        ui.add(
            egui::Slider::new(&mut settings.exaggeration, EXAGGERATION_RANGE)
                .logarithmic(true)
                .fixed_decimals(0),
        )
        .on_hover_text(
            "Exaggerate the sway in the 3D view (1 = to scale); plots and readouts stay true",
        );
    });
    ui.horizontal(|ui| {
        ui.checkbox(&mut settings.traces, "Traces");
        ui.add_enabled(
            settings.traces,
            egui::Slider::new(&mut settings.trace_seconds, TRACE_RANGE)
                .logarithmic(true)
                .fixed_decimals(0)
                .suffix(" s"),
        )
        .on_hover_text("How much of the payload's path to draw");
    });
    ui.add_enabled_ui(settings.traces, |ui| {
        ui.horizontal(|ui| {
            let label = ui.label("Paths");
            egui::ComboBox::from_id_salt("paths")
                .selected_text(settings.paths.label())
                .show_ui(ui, |ui| {
                    for c in PathChoice::ALL {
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
            out.export = Some(Export::Csv(ModelKind::Nonlinear));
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
    path_row(ui, "Scenario", &mut settings.scenario_path);
    ui.horizontal(|ui| {
        if ui.button("Save TOML").clicked() {
            out.export = Some(Export::SaveScenario);
        }
        if ui.button("Load TOML").clicked() {
            out.export = Some(Export::LoadScenario);
        }
    });
}
