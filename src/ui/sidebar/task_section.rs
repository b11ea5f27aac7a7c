//! The sidebar's task and live-operating sections.

use super::*;
use crate::physics::operator::Axis;
use crate::ui::timebar::OPERATOR_KEYS;

/// Live driving: the switch, the keys, hold-to-move buttons, the deflections.
/// The task mode: on or off, the zone's numbers, where the task stands,
/// the best result.
pub(super) fn task_ui(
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
            for row in table::TASK_ROWS {
                let l = &row.limits;
                ui.label(row.label).on_hover_text(row.help_line());
                let Some(mut v) = (row.get)(&task) else {
                    continue;
                };
                let speed = ((l.max - l.min) * 1e-4).min(0.01 * v.abs().max(l.min.abs()).max(1e-3));
                let r = ui.add(
                    egui::DragValue::new(&mut v)
                        .range(l.min..=l.max)
                        .speed(speed)
                        .max_decimals(4)
                        .suffix(format!(" {}", l.unit)),
                );
                if r.changed() {
                    let mut t = task;
                    (row.set)(&mut t, v);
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

pub(super) fn operator_ui(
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
        let keys: Vec<String> = OPERATOR_KEYS
            .iter()
            .map(|(axis, [a, b])| {
                let (ka, kb) = (a.key.name(), b.key.name());
                format!("{ka} / {kb} {} {} / {}", axis.name(), a.does, b.does)
            })
            .collect();
        ui.weak(format!("Keys once on: {}.", keys.join(", ")));
        return;
    };
    let p = &settings.params;
    for (axis, keys) in OPERATOR_KEYS {
        let available = match axis {
            Axis::Slew => true,
            Axis::Hoist => p.hoist.is_some(),
            Axis::Trolley => p.trolley.is_some(),
        };
        ui.horizontal(|ui| {
            for k in keys {
                let label = format!("{} {} ({})", axis.name(), k.does, k.key.name());
                let r = ui.add_enabled(available, egui::Button::new(label));
                if r.is_pointer_button_down_on() {
                    out.held[axis.index()] = k.deflection;
                }
            }
        });
    }
    if p.hoist.is_none() || p.trolley.is_none() {
        ui.weak("Switch Hoist or Trolley on to drive them (their speed and acceleration are the limits).");
    }
    let each: Vec<String> = Axis::ALL
        .iter()
        .map(|a| format!("{} {:+.0}", a.name(), now[a.index()]))
        .collect();
    ui.label(format!("deflections: {}", each.join(", ")));
}
