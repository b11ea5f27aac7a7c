//! The plots, each on demand: N/mg against t (Fig. 2), x1 and y1 against t,
//! the relative path x1–y1 (Fig. 3), the absolute path x2–y2 (Fig. 5) and the
//! amplitude–frequency characteristic x_max(ω). Linear and exact overlaid
//! where both are shown; a cursor at the current time.

use super::{pinned_color, EXACT_COLOR, LINEAR_COLOR};
use crate::choices::PlotToggles;
use crate::physics::antisway::{SensitivityAxis, SensitivityPoint};
use crate::physics::{Models, Sample};
use crate::sim::amplitude::Curve;
use crate::sim::history::{index_at, History};
use crate::sim::pinned::Pinned;
use egui::Color32;
use egui_plot::{AxisHints, Legend, Line, LineStyle, Plot, PlotPoints, Points, VLine};

/// Most points drawn per line (longer series are thinned evenly).
pub const MAX_POINTS: usize = 3000;

/// Everything the plots read.
pub struct PlotInput<'a> {
    pub history: &'a History,
    /// The runs pinned beside it: extra lines in every plot of the run.
    pub pinned: &'a Pinned,
    pub models: Models,
    pub toggles: PlotToggles,
    /// Current time, s.
    pub time: f64,
    /// The amplitude–frequency curve (maybe stale) and whether a fresh one is being computed.
    pub amplitude: (Option<&'a Curve>, bool),
    /// The shaper's sensitivity curve (maybe stale) or why there is none,
    /// and whether a fresh one is being computed.
    pub sensitivity: (Option<&'a Result<Vec<SensitivityPoint>, String>>, bool),
    /// What the sensitivity curve varies.
    pub sensitivity_axis: SensitivityAxis,
}

/// What the user picked in the plots this frame.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PlotsPicked {
    /// Another axis for the sensitivity curve.
    pub sensitivity_axis: Option<SensitivityAxis>,
}

/// Every `stride`-th sample of `samples` up to `until`, always ending on the last one.
fn thin(samples: &[Sample], until: f64, max: usize) -> impl Iterator<Item = &Sample> {
    let n = samples.partition_point(|s| s.t <= until + 1e-9);
    let stride = n.div_ceil(max.max(1)).max(1);
    let last = n.saturating_sub(1);
    samples[..n]
        .iter()
        .enumerate()
        .filter(move |(i, _)| i % stride == 0 || *i == last)
        .map(|(_, s)| s)
}

fn series(samples: &[Sample], until: f64, f: impl Fn(&Sample) -> [f64; 2]) -> PlotPoints<'static> {
    thin(samples, until, MAX_POINTS)
        .map(f)
        .filter(|p| p[0].is_finite() && p[1].is_finite())
        .collect()
}

/// A plot's title, cut short with … where the panel is narrower (the whole
/// title and `tip` on hover).
fn title_ui(ui: &mut egui::Ui, title: &str, tip: &str) {
    ui.add(egui::Label::new(egui::RichText::new(title).strong()).truncate())
        .on_hover_ui(|ui| {
            ui.label(egui::RichText::new(title).strong());
            ui.label(tip);
        });
}

fn cursor(time: f64) -> VLine {
    VLine::new("", time)
        .color(Color32::from_gray(150))
        .width(1.0)
        .allow_hover(false)
}

/// The pinned runs' lines: name, colour, exact samples.
fn pinned_shown<'a>(
    input: &'a PlotInput<'_>,
) -> impl Iterator<Item = (String, Color32, &'a [Sample])> {
    input.pinned.runs().iter().map(|r| {
        (
            r.name.clone(),
            pinned_color(r.slot),
            r.history().exact_samples(),
        )
    })
}

/// The lines to draw, bottom first: the pinned runs, then the linear model
/// as a wide orange line under the exact one's narrow blue line, so that
/// both stay visible where they coincide (as the ring around the payload in
/// the 3D view).
fn models_shown<'a>(input: &'a PlotInput<'_>) -> Vec<(String, Color32, f32, &'a [Sample])> {
    let mut v: Vec<(String, Color32, f32, &[Sample])> = pinned_shown(input)
        .map(|(name, color, samples)| (name, color, 1.5, samples))
        .collect();
    if input.models.linear() && !input.history.linear_samples().is_empty() {
        let width = if input.models.exact() { 3.5 } else { 1.5 };
        v.push((
            "linear".to_string(),
            LINEAR_COLOR,
            width,
            input.history.linear_samples(),
        ));
    }
    if input.models.exact() {
        v.push((
            "exact".to_string(),
            EXACT_COLOR,
            1.5,
            input.history.exact_samples(),
        ));
    }
    v
}

/// The plots panel: the open plots, stacked, sharing the height.
pub fn plots_ui(ui: &mut egui::Ui, input: &PlotInput<'_>) -> PlotsPicked {
    let mut picked = PlotsPicked::default();
    let t = input.toggles;
    let paths = t.relative_path || t.absolute_path;
    let rows = [
        t.tension,
        t.sway,
        paths,
        t.amplitude,
        t.slew,
        t.lengths,
        t.energy,
        t.wind,
        t.anti_sway,
    ]
    .iter()
    .filter(|&&b| b)
    .count();
    if rows == 0 {
        ui.label("No plot open: tick one under Plots in the sidebar.");
        return picked;
    }
    legend_row_ui(ui, input);
    let title_h = ui.text_style_height(&egui::TextStyle::Body) + ui.spacing().item_spacing.y;
    let gap = 2.0 * ui.spacing().item_spacing.y;
    let per_row =
        ((ui.available_height() - 4.0) / rows as f32 - title_h - gap).max(MIN_PLOT_HEIGHT);
    let time_group = egui::Id::unique("slewsway time axis");
    egui::ScrollArea::vertical()
        .auto_shrink([false, false])
        .show(ui, |ui| {
            if t.tension {
                tension_ui(ui, input, per_row, time_group);
            }
            if t.sway {
                sway_ui(ui, input, per_row, time_group);
            }
            if paths {
                if t.relative_path && t.absolute_path {
                    ui.columns(2, |cols| {
                        relative_path_ui(&mut cols[0], input, per_row);
                        absolute_path_ui(&mut cols[1], input, per_row);
                    });
                } else if t.relative_path {
                    relative_path_ui(ui, input, per_row);
                } else {
                    absolute_path_ui(ui, input, per_row);
                }
            }
            if t.amplitude {
                amplitude_ui(ui, input, per_row);
            }
            for (open, what) in [(t.slew, Machine::Slew), (t.lengths, Machine::Lengths)] {
                if open {
                    machine_ui(ui, input, per_row, time_group, what);
                }
            }
            if t.energy {
                energy_ui(ui, input, per_row, time_group);
            }
            if t.wind {
                wind_ui(ui, input, per_row, time_group);
            }
            if t.anti_sway {
                picked.sensitivity_axis = anti_sway_ui(ui, input, per_row, time_group);
            }
        });
    picked
}

/// The plots of the crane as a machine (the exact model's columns).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Machine {
    Slew,
    Lengths,
}

/// φ̇ with the drive torque (scaled onto the rate's axis), or l with R: two
/// series of the exact model against t.
fn machine_ui(
    ui: &mut egui::Ui,
    input: &PlotInput<'_>,
    height: f32,
    group: egui::Id,
    what: Machine,
) {
    let samples = input.history.exact_samples();
    let until = input.history.recorded_until();
    let torque_scale = {
        let (w, m) = samples.iter().fold((0.0_f64, 0.0_f64), |(w, m), s| {
            (w.max(s.slew_rate.abs()), m.max(s.drive_torque.abs()))
        });
        if m > 0.0 && w > 0.0 {
            w / m
        } else {
            1.0
        }
    };
    let (title, tip, id): (String, &str, &str) = match what {
        Machine::Slew => (
            format!("Slew rate φ̇, rad/s, and drive torque (×{})", crate::format::sig(torque_scale, 3)),
            "A driven boom's rate and its drive's torque; for a prescribed slew, the torque it needs against the cable",
            "slew rate",
        ),
        Machine::Lengths => (
            "Cable length l and boom radius R, m".to_string(),
            "Hoisting changes l, trolley travel changes R",
            "lengths",
        ),
    };
    title_ui(ui, &title, tip);
    let color2 = Color32::from_rgb(0x2e, 0x9e, 0x4f);
    time_plot(id, height, group).show(ui, |plot| {
        let (a, b): (&str, &str) = match what {
            Machine::Slew => ("φ̇", "torque"),
            Machine::Lengths => ("l", "R"),
        };
        let f = |s: &Sample| -> [f64; 2] {
            match what {
                Machine::Slew => [s.slew_rate, s.drive_torque * torque_scale],
                Machine::Lengths => [s.length, s.radius],
            }
        };
        for (name, color, pinned) in pinned_shown(input) {
            plot.line(
                Line::new(
                    format!("{a} {name}"),
                    series(pinned, until, |s| [s.t, f(s)[0]]),
                )
                .color(color)
                .width(1.5),
            );
            plot.line(
                Line::new(
                    format!("{b} {name}"),
                    series(pinned, until, |s| [s.t, f(s)[1]]),
                )
                .color(color)
                .width(1.5)
                .style(LineStyle::dashed_loose()),
            );
        }
        plot.line(
            Line::new(a, series(samples, until, |s| [s.t, f(s)[0]]))
                .color(EXACT_COLOR)
                .width(1.5),
        );
        plot.line(
            Line::new(b, series(samples, until, |s| [s.t, f(s)[1]]))
                .color(color2)
                .width(1.5)
                .style(LineStyle::dashed_loose()),
        );
        plot.vline(cursor(input.time));
    });
}

/// The wind speed V(t) at the payload (the exact model's record): the mean
/// wind, the 1 − cos gust and the turbulence over it.
fn wind_ui(ui: &mut egui::Ui, input: &PlotInput<'_>, height: f32, group: egui::Id) {
    title_ui(
        ui,
        "Wind speed V at the payload, m/s",
        "V(t) = V0 + the gust ½G(1 − cos) + the seeded Kaimal turbulence; 0 in still air. \
         The wind blows from the sidebar's direction θ.",
    );
    let samples = input.history.exact_samples();
    let until = input.history.recorded_until();
    time_plot("wind", height, group).show(ui, |plot| {
        for (name, color, pinned) in pinned_shown(input) {
            plot.line(
                Line::new(
                    format!("V {name}"),
                    series(pinned, until, |s| [s.t, s.wind_speed]),
                )
                .color(color)
                .width(1.5),
            );
        }
        plot.line(
            Line::new("V", series(samples, until, |s| [s.t, s.wind_speed]))
                .color(EXACT_COLOR)
                .width(1.5),
        );
        plot.vline(cursor(input.time));
    });
}

/// The energy panel: the changes of kinetic and potential energy and every
/// entry of the work ledger that is not zero (losses drawn negative, so the
/// lines other than ΔT and ΔV add up to ΔT + ΔV), and under them the
/// balance's residual on its own axis (it should sit at round-off).
///
/// Long: the energy panel's two plots (the ledger's entries and its residual)
/// and their legend in one place, so the entries and their colours are listed
/// once.
fn energy_ui(ui: &mut egui::Ui, input: &PlotInput<'_>, height: f32, group: egui::Id) {
    let samples = input.history.exact_samples();
    let until = input.history.recorded_until();
    let Some(first) = samples.first() else {
        title_ui(ui, "Energy, J", "The exact model's energy balance");
        ui.weak("Only the exact model keeps an energy ledger.");
        return;
    };
    let (t0, v0) = (first.kinetic, first.energy - first.kinetic);
    let now = samples.get(index_at(samples, input.time));
    let residual = now.and_then(|s| s.energy_residual).unwrap_or(0.0);
    title_ui(
        ui,
        &format!(
            "Energy: changes and work, J (balance residual {} J)",
            crate::format::sig(residual, 2)
        ),
        "ΔT and ΔV: the kinetic and potential energy of payload (and driven boom) since t = 0. \
         The work of the prescribed slew, the drive, the hoist, the trolley and the wind, and the \
         friction and drag losses (negative), each integrated by the model's own steps: they add up to \
         ΔT + ΔV, and what is left over is the residual below.",
    );
    // (label, sign, entry of `Work::as_array`)
    const LEDGER: [(&str, f64, usize); 7] = [
        ("slew work", 1.0, 0),
        ("drive work", 1.0, 1),
        ("− friction loss", -1.0, 2),
        ("− drag loss", -1.0, 3),
        ("hoist work", 1.0, 4),
        ("trolley work", 1.0, 5),
        ("wind work", 1.0, 6),
    ];
    let colors = [
        Color32::from_rgb(0x2e, 0x9e, 0x4f),
        Color32::from_rgb(0x8e, 0x44, 0xad),
        Color32::from_rgb(0xc0, 0x39, 0x2b),
        Color32::from_rgb(0x7f, 0x8c, 0x8d),
        Color32::from_rgb(0x16, 0xa0, 0x85),
        Color32::from_rgb(0xd3, 0x54, 0x00),
        Color32::from_rgb(0xb7, 0x95, 0x0b),
    ];
    // The ledger is cumulative: an entry the run books is not 0 at its end.
    let last = samples.last().and_then(|s| s.work).map(|w| w.as_array());
    let booked = |i: usize| last.is_some_and(|w| w[i] != 0.0);
    let main = (height * 0.72).max(MIN_PLOT_HEIGHT);
    time_plot("energy", main, group)
        .legend(legend())
        .show(ui, |plot| {
            plot.line(
                Line::new("ΔT", series(samples, until, |s| [s.t, s.kinetic - t0]))
                    .color(EXACT_COLOR)
                    .width(1.5),
            );
            plot.line(
                Line::new(
                    "ΔV",
                    series(samples, until, |s| [s.t, s.energy - s.kinetic - v0]),
                )
                .color(Color32::from_rgb(0x1b, 0x3a, 0x6b))
                .width(1.5),
            );
            for ((name, sign, i), color) in LEDGER.into_iter().zip(colors) {
                if booked(i) {
                    let f = |s: &Sample| [s.t, sign * s.work.map_or(0.0, |w| w.as_array()[i])];
                    plot.line(
                        Line::new(name, series(samples, until, f))
                            .color(color)
                            .width(1.5)
                            .style(LineStyle::dashed_loose()),
                    );
                }
            }
            plot.vline(cursor(input.time));
        });
    time_plot(
        "energy residual",
        (height - main).max(MIN_PLOT_HEIGHT * 0.6),
        group,
    )
    .legend(legend())
    .show(ui, |plot| {
        plot.line(
            Line::new(
                "residual",
                series(samples, until, |s| [s.t, s.energy_residual.unwrap_or(0.0)]),
            )
            .color(Color32::from_gray(110))
            .width(1.0),
        );
        plot.vline(cursor(input.time));
    });
}

/// The ghost's colour in the plots (the unshaped run).
const GHOST_COLOR: Color32 = Color32::from_rgb(
    crate::palette::GHOST[0],
    crate::palette::GHOST[1],
    crate::palette::GHOST[2],
);

/// Anti-sway: the slew's rate command shaped and unshaped, the residual sway
/// (the payload's horizontal offset from the tip's vertical) of the shaped
/// run and its unshaped ghost, and the shaper's sensitivity curve with the
/// current frequency ratio marked; the axis the user picked for it.
fn anti_sway_ui(
    ui: &mut egui::Ui,
    input: &PlotInput<'_>,
    height: f32,
    group: egui::Id,
) -> Option<SensitivityAxis> {
    let (shaped, Some(unshaped)) = (input.history.motions(), input.history.ghost_motions()) else {
        title_ui(ui, "Anti-sway", "Input shaping of the start–stop slew");
        ui.weak(
            "No input shaper: switch one on under Anti-sway in the sidebar (on a start–stop slew).",
        );
        return None;
    };
    let part = (height / 3.0).max(MIN_PLOT_HEIGHT);
    // The command: the prescribed profile, or a speed drive's reference
    // (sampled by the run, not here).
    let command = input.history.command_profile()?;
    command_ui(ui, input, &command, part, group);
    residual_sway_ui(ui, input, (shaped, unshaped), part, group);
    sensitivity_ui(ui, input, part)
}

/// The slew's rate command, shaped and unshaped (sampled by the run).
fn command_ui(
    ui: &mut egui::Ui,
    input: &PlotInput<'_>,
    command: &crate::sim::history::CommandProfile,
    part: f32,
    group: egui::Id,
) {
    let shaper = input.history.params().shaper;
    title_ui(
        ui,
        &format!(
            "Slew rate command φ̇_c, rad/s: {} and unshaped",
            shaper.kind.label()
        ),
        "The rate command convolved with the shaper's impulses: the same stop angle, reached later",
    );
    time_plot("rate command", part, group)
        .legend(legend())
        .show(ui, |plot| {
            plot.line(
                Line::new("unshaped", PlotPoints::from(command.unshaped.clone()))
                    .color(GHOST_COLOR)
                    .width(2.5),
            );
            plot.line(
                Line::new(
                    shaper.kind.label(),
                    PlotPoints::from(command.shaped.clone()),
                )
                .color(EXACT_COLOR)
                .width(1.5),
            );
            plot.vline(cursor(input.time));
        });
}

/// The payload's sway from the tip's vertical, shaped and unshaped, with
/// the rest times marked.
fn residual_sway_ui(
    ui: &mut egui::Ui,
    input: &PlotInput<'_>,
    (shaped, unshaped): (&crate::physics::Motions, &crate::physics::Motions),
    part: f32,
    group: egui::Id,
) {
    let shaper = input.history.params().shaper;
    title_ui(
        ui,
        "Sway from the tip's vertical, mm: shaped and unshaped (ghost)",
        "√(x1² + y1²), the horizontal distance of the payload from the vertical through the tip; \
         after the stop its largest value over the window is the residual sway",
    );
    let until = input.history.recorded_until();
    time_plot("residual sway", part, group)
        .legend(legend())
        .show(ui, |plot| {
            let offset = |s: &Sample| [s.t, 1e3 * s.payload_in_boom.x.hypot(s.payload_in_boom.y)];
            for (name, color, pinned) in pinned_shown(input) {
                plot.line(
                    Line::new(name, series(pinned, until, offset))
                        .color(color)
                        .width(1.5),
                );
            }
            plot.line(
                Line::new(
                    "unshaped",
                    series(input.history.ghost_samples(), until, offset),
                )
                .color(GHOST_COLOR)
                .width(2.5),
            );
            plot.line(
                Line::new(
                    shaper.kind.label(),
                    series(input.history.exact_samples(), until, offset),
                )
                .color(EXACT_COLOR)
                .width(1.5),
            );
            for q in [unshaped, shaped] {
                if let Some(t) = q.rest_time() {
                    plot.vline(
                        VLine::new("", t)
                            .color(Color32::from_gray(190))
                            .style(LineStyle::dashed_loose())
                            .allow_hover(false),
                    );
                }
            }
            plot.vline(cursor(input.time));
        });
}

/// The shaper's sensitivity curve (computed in the background), the
/// current ratio marked; with a hook block, a choice of what it varies
/// (the one picked, if another).
fn sensitivity_ui(ui: &mut egui::Ui, input: &PlotInput<'_>, part: f32) -> Option<SensitivityAxis> {
    let p = *input.history.params();
    let axes = SensitivityAxis::of(&p);
    let axis = input.sensitivity_axis.on(&p);
    // The crane is its own design point along the hook block's axes.
    let ratio_now = match axis {
        SensitivityAxis::Length => (p.shaper.length(p.length) / p.length).sqrt(),
        _ => 1.0,
    };
    let symbol = axis.ratio_symbol();
    let (title, tip) = match axis {
        SensitivityAxis::Length => (
            format!(
                "Sensitivity: residual sway / unshaped against ω/ω_d (now {})",
                crate::format::sig(ratio_now, 3)
            ),
            "Each point: the shaper designed at l_d on the same crane with the cable l = l_d/ratio², \
             residual sways by the exact model; dashed: the linear theory's V(ω)"
                .to_string(),
        ),
        _ => (
            format!("Sensitivity: residual sway / unshaped against {symbol}"),
            format!(
                "Each point: the shaper designed for this crane, applied to the same crane with the {} \
                 at ratio × its own, residual sways by the exact model; dashed: the linear theory's V \
                 at the point's first mode",
                axis.label()
            ),
        ),
    };
    title_ui(ui, &title, &tip);
    let mut picked = None;
    if axes.len() > 1 {
        ui.horizontal_wrapped(|ui| {
            ui.label("Vary:");
            for &a in axes {
                if ui.selectable_label(a == axis, a.label()).clicked() && a != axis {
                    picked = Some(a);
                }
            }
        });
    }
    let (curve, computing) = input.sensitivity;
    if computing {
        ui.weak("Computing the sensitivity curve…");
    }
    match curve {
        Some(Ok(curve)) => {
            Plot::new("sensitivity")
                .show_background(false)
                .height(part)
                .legend(legend())
                .custom_x_axes(vec![x_axis(symbol)])
                .x_grid_spacer(nice_spacer())
                .custom_y_axes(vec![y_axis("")])
                .y_grid_spacer(nice_spacer())
                .include_y(0.0)
                .show(ui, |plot| {
                    let exact: PlotPoints<'static> =
                        curve.iter().map(|c| [c.ratio, c.residual_ratio]).collect();
                    let linear: PlotPoints<'static> =
                        curve.iter().map(|c| [c.ratio, c.linear_v]).collect();
                    plot.line(
                        Line::new("linear V(ω)", linear)
                            .color(LINEAR_COLOR)
                            .width(1.5)
                            .style(LineStyle::dashed_loose()),
                    );
                    plot.line(
                        Line::new("exact model", exact)
                            .color(EXACT_COLOR)
                            .width(1.5),
                    );
                    plot.vline(
                        VLine::new("now", ratio_now)
                            .color(Color32::from_gray(150))
                            .allow_hover(false),
                    );
                });
        }
        Some(Err(e)) => {
            ui.weak(format!("No sensitivity curve: {e}"));
        }
        None if computing => {}
        None => {
            ui.weak("The sensitivity curve is computed when this plot is open.");
        }
    }
    picked
}

/// The colours of the models, once for every plot.
fn legend_row_ui(ui: &mut egui::Ui, input: &PlotInput<'_>) {
    ui.horizontal_wrapped(|ui| {
        let entry = |ui: &mut egui::Ui, color, text: &str| {
            let (r, _) = ui.allocate_exact_size(egui::vec2(18.0, 10.0), egui::Sense::hover());
            ui.painter().line_segment(
                [r.left_center(), r.right_center()],
                egui::Stroke::new(3.0, color),
            );
            ui.label(text);
        };
        if input.models.exact() {
            entry(ui, EXACT_COLOR, "exact");
        }
        if input.models.linear() {
            if input.history.linear_samples().is_empty() {
                ui.weak("linear: not available for these parameters");
            } else if input.models.exact() {
                entry(ui, LINEAR_COLOR, "linear (wide, under)");
            } else {
                entry(ui, LINEAR_COLOR, "linear");
            }
        }
        for r in input.pinned.runs() {
            entry(ui, pinned_color(r.slot), &format!("pinned: {}", r.name));
        }
        ui.weak("· grey: now");
    });
}

/// Smallest plot height, points.
pub const MIN_PLOT_HEIGHT: f32 = 110.0;

/// An x axis whose tick labels may stand closer than egui_plot's default.
fn x_axis(label: &str) -> AxisHints<'static> {
    AxisHints::new_x()
        .label(label.to_string())
        .label_spacing(32.0..=48.0)
        .formatter(|mark, _range| tick_label(mark.step_size, mark.value))
}

/// A tick's label: exact decimals for the step, or for tiny values on a
/// step below 1e-4 (an energy residual at round-off) the value in
/// scientific form.
fn tick_label(step: f64, value: f64) -> String {
    if step.abs() < 1e-4 && step != 0.0 && value.abs() < 100.0 * step.abs() {
        if value.abs() < 1e-3 * step.abs() {
            "0".to_string()
        } else {
            format!("{value:.1e}")
        }
    } else {
        format!("{:.*}", decimals_for(step), value)
    }
}

/// A y axis whose tick labels may stand closer than egui_plot's default
/// (the plots are short): at least 14 points apart.
fn y_axis(label: &str) -> AxisHints<'static> {
    AxisHints::new_y()
        .label(label.to_string())
        .label_spacing(14.0..=22.0)
        .min_thickness(44.0)
        .formatter(|mark, _range| tick_label(mark.step_size, mark.value))
}

/// The decimals that write multiples of `step` exactly (N/mg steps by 0.0001).
fn decimals_for(step: f64) -> usize {
    let step = step.abs();
    if !(step.is_finite() && step > 0.0) {
        return 0;
    }
    (0..=8)
        .find(|&d| {
            let scaled = step * 10f64.powi(d);
            (scaled - scaled.round()).abs() < 1e-6 * scaled.max(1.0)
        })
        .unwrap_or(8) as usize
}

/// The smallest 1, 2 or 5 × 10ⁿ at or above `x` (x > 0; 0 otherwise).
fn nice_up(x: f64) -> f64 {
    if !(x.is_finite() && x > 0.0) {
        return 0.0;
    }
    let p = 10f64.powf(x.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|k| k * p)
        .find(|&v| v >= x * (1.0 - 1e-12))
        .unwrap_or(10.0 * p)
}

/// Grid lines at 1–2–5 steps, three to six labelled ones over the visible
/// range (egui_plot's default only steps by powers of ten, which leaves a
/// short plot with one or two labels).
fn nice_spacer() -> impl Fn(egui_plot::GridInput) -> Vec<egui_plot::GridMark> {
    egui_plot::uniform_grid_spacer(|input| {
        let span = (input.bounds.1 - input.bounds.0).abs();
        let major = if span.is_finite() && span > 0.0 {
            // About three per range, but never closer than ~40 px (a narrow plot).
            crate::scene::nice_step(span / 3.0).max(nice_up(5.0 * input.base_step_size))
        } else {
            1.0
        };
        [major / 10.0, major / 5.0, major]
    })
}

fn legend() -> Legend {
    Legend::default().position(egui_plot::Corner::RightTop)
}

/// A plot against time t, s, sharing its time axis and cursor with `group`.
/// It shows at least the first second (at t = 0 there is one sample: an axis
/// of zero length would label every tick 0).
fn time_plot(id: &str, height: f32, group: egui::Id) -> Plot<'static> {
    Plot::new(id)
        .show_background(false)
        .height(height)
        .include_x(0.0)
        .include_x(1.0)
        .custom_x_axes(vec![x_axis("t, s")])
        .x_grid_spacer(nice_spacer())
        .link_axis(group, [true, false])
        .link_cursor(group, [true, false])
        .custom_y_axes(vec![y_axis("")])
        .y_grid_spacer(nice_spacer())
}

fn tension_ui(ui: &mut egui::Ui, input: &PlotInput<'_>, height: f32, group: egui::Id) {
    title_ui(
        ui,
        "Cable tension N/mg against t (Fig. 2)",
        "N/mg = 1 for a payload hanging at rest; the exact model uses eq 13 with the exact motion. \
         With a hook block: the hoist cable's N/((m + m_h) g) (solid) and the rigging's N/(m g) \
         (dashed)",
    );
    let until = input.history.recorded_until();
    time_plot("tension", height, group).show(ui, |plot| {
        for (name, color, width, samples) in models_shown(input) {
            plot.line(
                Line::new(
                    name.as_str(),
                    series(samples, until, |s| [s.t, s.tension_ratio]),
                )
                .color(color)
                .width(width),
            );
            if samples
                .last()
                .is_some_and(|s| s.rigging_tension_ratio.is_some())
            {
                let rigging = |s: &Sample| [s.t, s.rigging_tension_ratio.unwrap_or(f64::NAN)];
                plot.line(
                    Line::new(format!("rigging {name}"), series(samples, until, rigging))
                        .color(color)
                        .width(width)
                        .style(LineStyle::dashed_loose()),
                );
            }
        }
        plot.vline(cursor(input.time));
    });
}

fn sway_ui(ui: &mut egui::Ui, input: &PlotInput<'_>, height: f32, group: egui::Id) {
    title_ui(
        ui,
        "Sway x1 (solid) and y1 (dashed) against t, mm",
        "x1: tangential, positive on the trailing side; y1: radial, outward along the boom (boom frame, origin A_st)",
    );
    let until = input.history.recorded_until();
    time_plot("sway", height, group).show(ui, |plot| {
        for (name, color, width, samples) in models_shown(input) {
            plot.line(
                Line::new(
                    format!("x1 {name}"),
                    series(samples, until, |s| [s.t, 1e3 * s.payload_in_boom.x]),
                )
                .color(color)
                .width(width),
            );
            plot.line(
                Line::new(
                    format!("y1 {name}"),
                    series(samples, until, |s| [s.t, 1e3 * s.payload_in_boom.y]),
                )
                .color(color)
                .width(width)
                .style(LineStyle::dashed_dense()),
            );
        }
        plot.vline(cursor(input.time));
    });
}

fn relative_path_ui(ui: &mut egui::Ui, input: &PlotInput<'_>, height: f32) {
    title_ui(
        ui,
        "Relative x1–y1, mm (Fig. 3)",
        "The payload seen from the boom, up to the current time",
    );
    Plot::new("relative path")
        .show_background(false)
        .height(height)
        .data_aspect(1.0)
        .custom_x_axes(vec![x_axis("x1")])
        .x_grid_spacer(nice_spacer())
        .custom_y_axes(vec![y_axis("y1")])
        .y_grid_spacer(nice_spacer())
        .show(ui, |plot| {
            paths(plot, input, |s| {
                [1e3 * s.payload_in_boom.x, 1e3 * s.payload_in_boom.y]
            });
        });
}

/// Each model's path `f(sample)` up to the current time, and a dot where it is now.
fn paths(plot: &mut egui_plot::PlotUi<'_>, input: &PlotInput<'_>, f: impl Fn(&Sample) -> [f64; 2]) {
    for (name, color, width, samples) in models_shown(input) {
        plot.line(
            Line::new(name.as_str(), series(samples, input.time, &f))
                .color(color)
                .width(width),
        );
        if let Some(now) = samples.get(index_at(samples, input.time)) {
            plot.points(
                Points::new(name.as_str(), vec![f(now)])
                    .color(color)
                    .radius(3.5),
            );
        }
    }
}

fn absolute_path_ui(ui: &mut egui::Ui, input: &PlotInput<'_>, height: f32) {
    title_ui(
        ui,
        "Absolute x2–y2, m (Fig. 5)",
        "The payload seen from the ground, up to the current time; dotted: the path of the boom tip",
    );
    let r = input.history.params().radius;
    Plot::new("absolute path")
        .show_background(false)
        .height(height)
        .data_aspect(1.0)
        .custom_x_axes(vec![x_axis("x2")])
        .x_grid_spacer(nice_spacer())
        .custom_y_axes(vec![y_axis("y2")])
        .y_grid_spacer(nice_spacer())
        .show(ui, |plot| {
            let tip: PlotPoints<'_> = (0..=128)
                .map(|i| {
                    let a = f64::from(i) / 128.0 * std::f64::consts::TAU;
                    [r * a.cos(), r * a.sin()]
                })
                .collect();
            plot.line(
                Line::new("boom tip", tip)
                    .color(Color32::from_gray(120))
                    .style(LineStyle::dotted_dense()),
            );
            paths(plot, input, |s| {
                [s.payload_in_world.x, s.payload_in_world.y]
            });
        });
}

fn amplitude_ui(ui: &mut egui::Ui, input: &PlotInput<'_>, height: f32) {
    let (curve, computing) = input.amplitude;
    ui.horizontal(|ui| {
        title_ui(
            ui,
            "Amplitude–frequency: largest sway x_max against ω, mm",
            &format!(
                "Largest |x1| over the first {} s at each slewing rate ω, for this crane; linear: eq 23. \
                 A short window can miss where two free oscillations come into phase: a dip that a \
                 longer `slewsway sweep --duration` removes is such a window effect.",
                crate::sim::amplitude::WINDOW
            ),
        );
        if computing {
            ui.spinner();
            ui.weak("computing…");
        }
    });
    let omega = input.history.params().omega;
    let k = (input.history.params().gravity / input.history.params().length).sqrt();
    Plot::new("amplitude")
        .show_background(false)
        .height(height)
        .legend(legend())
        .custom_x_axes(vec![x_axis("ω, rad/s")])
        .x_grid_spacer(nice_spacer())
        .custom_y_axes(vec![y_axis("")])
        .y_grid_spacer(nice_spacer())
        .include_y(0.0)
        .show(ui, |plot| {
            if let Some(Curve {
                points: Ok(points), ..
            }) = curve
            {
                let lin: PlotPoints<'_> = points
                    .iter()
                    .filter_map(|p| p.x_max_eq23.map(|x| [p.omega, 1e3 * x]))
                    .filter(|p| p[1].is_finite())
                    .collect();
                let nl: PlotPoints<'_> = points
                    .iter()
                    .filter_map(|p| p.exact.map(|n| [p.omega, 1e3 * n.x_max]))
                    .filter(|p| p[1].is_finite())
                    .collect();
                if input.models.linear() {
                    let width = if input.models.exact() { 3.5 } else { 1.5 };
                    plot.line(
                        Line::new("linear, eq 23", lin)
                            .color(LINEAR_COLOR)
                            .width(width),
                    );
                }
                if input.models.exact() {
                    plot.line(Line::new("exact", nl).color(EXACT_COLOR).width(1.5));
                }
                let last = points.last().map_or(0.0, |p| p.omega);
                if k <= last {
                    plot.vline(
                        VLine::new("k = √(g/l)", k)
                            .color(Color32::from_gray(120))
                            .style(LineStyle::dashed_loose()),
                    );
                }
            }
            plot.vline(
                VLine::new("current ω", omega)
                    .color(Color32::from_gray(200))
                    .width(1.5),
            );
        });
    if let Some(Curve { points: Err(e), .. }) = curve {
        ui.colored_label(ui.visuals().error_fg_color, e);
    }
}
