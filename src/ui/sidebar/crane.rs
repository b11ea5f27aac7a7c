//! The sidebar's crane sections: each section's rows of the parameter table,
//! the motion's and the drive's kinds, the ω/T switch.

use super::*;

/// Whether the sidebar shows `row` for these settings: rows that apply to
/// the parameters, and of ω and T the one the rate is typed as.
pub(super) fn shown(row: &ParamRow, settings: &Settings) -> bool {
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
pub(super) fn params_ui(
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
    if sec == Section::Control && p.control.is_on() {
        let c = p.control;
        ui.horizontal_wrapped(|ui| {
            for kind in [ControllerKind::Pd, ControllerKind::Lqr] {
                let tip = match kind {
                    ControllerKind::None => "Open loop",
                    ControllerKind::Pd => {
                        "The tip follows the sway: v = −g_p λ − g_d λ̇, on the slew and the trolley"
                    }
                    ControllerKind::Lqr => {
                        "Optimal feedback designed on the paper's linear model (eq 15) at the current l, R and φ̇"
                    }
                };
                if ui
                    .radio(c.kind == kind, kind.label())
                    .on_hover_text(tip)
                    .clicked()
                {
                    let mut next = p;
                    next.control = Control {
                        kind,
                        // Gains are the PD's own.
                        gain_p: None,
                        gain_d: None,
                        ..c
                    };
                    out.params = Some((next, None));
                }
            }
        });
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
pub(super) fn rate_switch_ui(ui: &mut egui::Ui, settings: &mut Settings, fields: &mut Fields) {
    ui.horizontal(|ui| {
        ui.add_space(crate::ui::field::LABEL_WIDTH + ui.spacing().item_spacing.x);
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
pub(super) fn motion_kind_ui(ui: &mut egui::Ui, p: &Params, out: &mut SidebarOutput) {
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
