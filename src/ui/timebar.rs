//! The time controls: play/pause, single steps, speed, the timeline over what
//! has been simulated, the current time and slew angle, and the keyboard
//! shortcuts with their help popup.

use crate::choices::{Plot, PlotToggles};
use crate::physics::operator::Axis;
use crate::settings::{SPEED_RANGE, SPEED_ROW};

/// A single step, s.
pub const STEP: f64 = 0.05;
/// A long step (Shift + arrow), s.
pub const LONG_STEP: f64 = 1.0;

/// What the user asked the clock to do this frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TimeInput {
    pub toggle_play: bool,
    /// Jump by this many seconds (pauses).
    pub step: f64,
    /// Go to this time (scrubbing).
    pub seek: Option<f64>,
    /// The timeline's handle is held: the clock does not run meanwhile.
    pub scrubbing: bool,
    /// Restart the run from t = 0.
    pub reset: bool,
    /// Multiply the speed by this.
    pub speed_factor: Option<f64>,
    pub toggle_help: bool,
    /// Switch to view 0, 1, 2.
    pub view: Option<usize>,
}

/// One way to move an axis live: its key, the deflection it holds, and
/// what it does ("left").
#[derive(Debug, Clone, Copy)]
pub struct OperatorKey {
    pub key: egui::Key,
    pub deflection: f64,
    pub does: &'static str,
}

/// The keys that operate each axis live, in [`Axis::ALL`]'s order, each
/// axis's two in the order the help and the sidebar's buttons show them.
pub const OPERATOR_KEYS: [(Axis, [OperatorKey; 2]); 3] = [
    (
        Axis::Slew,
        [
            OperatorKey {
                key: egui::Key::A,
                deflection: 1.0,
                does: "left",
            },
            OperatorKey {
                key: egui::Key::D,
                deflection: -1.0,
                does: "right",
            },
        ],
    ),
    (
        Axis::Hoist,
        [
            OperatorKey {
                key: egui::Key::W,
                deflection: -1.0,
                does: "up",
            },
            OperatorKey {
                key: egui::Key::S,
                deflection: 1.0,
                does: "down",
            },
        ],
    ),
    (
        Axis::Trolley,
        [
            OperatorKey {
                key: egui::Key::Q,
                deflection: -1.0,
                does: "in",
            },
            OperatorKey {
                key: egui::Key::E,
                deflection: 1.0,
                does: "out",
            },
        ],
    ),
];

/// The shortcuts, as the help popup lists them (the operator's keys after
/// them, from [`OPERATOR_KEYS`]).
pub const SHORTCUTS: &[(&str, &str)] = &[
    ("Space", "play / pause"),
    ("Right / Left arrow", "step 0.05 s forward / back"),
    ("Shift + Right / Left", "step 1 s forward / back"),
    ("Up / Down arrow", "play faster / slower (×2)"),
    ("Home / End", "go to the start / the latest time"),
    ("R", "reset: restart the run from t = 0"),
    ("1 … 6", "inertial / boom / top / follow / cab / hook view"),
    ("F1 or H", "this help"),
    ("Mouse: drag", "orbit the camera"),
    ("Right or middle drag", "pan"),
    ("Wheel", "zoom"),
    ("Double-click", "reset the camera"),
];

/// Reads the keyboard shortcuts, consuming their keys so that a focused
/// button does not also react to them. Nothing is read while a text field
/// has the keyboard.
pub fn shortcuts(ctx: &egui::Context, recorded_until: f64) -> TimeInput {
    let mut input = TimeInput::default();
    if ctx.egui_wants_keyboard_input() {
        return input;
    }
    use egui::{Key, Modifiers};
    ctx.input_mut(|i| {
        if i.consume_key(Modifiers::NONE, Key::Space) {
            input.toggle_play = true;
        }
        if i.consume_key(Modifiers::SHIFT, Key::ArrowRight) {
            input.step += LONG_STEP;
        }
        if i.consume_key(Modifiers::SHIFT, Key::ArrowLeft) {
            input.step -= LONG_STEP;
        }
        if i.consume_key(Modifiers::NONE, Key::ArrowRight) {
            input.step += STEP;
        }
        if i.consume_key(Modifiers::NONE, Key::ArrowLeft) {
            input.step -= STEP;
        }
        if i.consume_key(Modifiers::NONE, Key::ArrowUp) {
            input.speed_factor = Some(2.0);
        }
        if i.consume_key(Modifiers::NONE, Key::ArrowDown) {
            input.speed_factor = Some(0.5);
        }
        if i.consume_key(Modifiers::NONE, Key::Home) {
            input.seek = Some(0.0);
        }
        if i.consume_key(Modifiers::NONE, Key::End) {
            input.seek = Some(recorded_until);
        }
        if i.consume_key(Modifiers::NONE, Key::R) {
            input.reset = true;
        }
        if i.consume_key(Modifiers::NONE, Key::F1) || i.consume_key(Modifiers::NONE, Key::H) {
            input.toggle_help = true;
        }
        for (n, key) in [
            Key::Num1,
            Key::Num2,
            Key::Num3,
            Key::Num4,
            Key::Num5,
            Key::Num6,
        ]
        .into_iter()
        .enumerate()
        {
            if i.consume_key(Modifiers::NONE, key) {
                input.view = Some(n);
            }
        }
    });
    input
}

/// The operator's deflections the keys hold (slew, hoist, trolley): A / D
/// slew left (φ grows) / right, W / S hoist up (haul in) / down (pay out),
/// Q / E trolley in / out; nothing while a text field has the keyboard.
pub fn operator_keys(ctx: &egui::Context) -> [f64; 3] {
    if ctx.egui_wants_keyboard_input() {
        return [0.0; 3];
    }
    ctx.input(|i| {
        OPERATOR_KEYS.map(|(_, keys)| {
            keys.iter()
                .filter(|k| i.key_down(k.key))
                .map(|k| k.deflection)
                .sum()
        })
    })
}

/// What the time bar shows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clock {
    pub time: f64,
    pub recorded_until: f64,
    /// Earliest time still held at full rate, s (0 until a run outgrows
    /// the history's window).
    pub recorded_from: f64,
    pub playing: bool,
    pub speed: f64,
    /// Slew angle at `time`, rad.
    pub slew_angle: f64,
}

/// The bar at the bottom of the window. `speed` is edited in place.
///
/// Long: the time bar's widgets left to right (play, step, speed, scrubber,
/// readouts, plots and help buttons).
pub fn timebar_ui(
    ui: &mut egui::Ui,
    clock: &Clock,
    speed: &mut f64,
    plots: &mut PlotToggles,
) -> TimeInput {
    let mut input = TimeInput::default();
    ui.horizontal(|ui| {
        clock_buttons_ui(ui, clock.playing, &mut input);
        ui.separator();
        ui.label(SPEED_ROW.label);
        ui.add(
            egui::Slider::new(speed, SPEED_RANGE)
                .logarithmic(true)
                .fixed_decimals(1)
                .suffix("×"),
        )
        .on_hover_text(format!("{} (Up / Down arrows)", SPEED_ROW.help));
        ui.separator();
        let help_width = 26.0 + 60.0;
        // On a narrow window, a shorter readout leaves the timeline some room.
        let compact = ui.available_width() < 190.0 + help_width + 160.0;
        let (readout, readout_width) = if compact {
            let t = format!("{:.2} s {:.1}°", clock.time, clock.slew_angle.to_degrees());
            (t, 120.0)
        } else {
            let t = format!(
                "t = {:7.2} s   φ = {:6.1}°",
                clock.time,
                clock.slew_angle.to_degrees()
            );
            (t, 190.0)
        };
        let spacing = ui.spacing().item_spacing.x;
        let slider_width =
            (ui.available_width() - readout_width - help_width - 3.0 * spacing).max(60.0);
        let mut t = clock.time;
        ui.spacing_mut().slider_width = slider_width;
        let min = clock.recorded_from;
        let max = clock.recorded_until.max(min + 1e-9);
        let tip = if min > 0.0 {
            format!(
                "Timeline: drag to go back and forth over the last {:.0} s of the {:.2} s \
                 simulated so far (earlier moments are replayed from the saved run)",
                max - min,
                clock.recorded_until
            )
        } else {
            format!(
                "Timeline: drag to go back and forth over the {:.2} s simulated so far",
                clock.recorded_until
            )
        };
        let resp = ui
            .add(
                egui::Slider::new(&mut t, min..=max)
                    .show_value(false)
                    .smart_aim(false),
            )
            .on_hover_text(tip);
        if resp.changed() {
            input.seek = Some(t);
        }
        input.scrubbing = resp.dragged();
        ui.add_sized(
            [readout_width, 22.0],
            egui::Label::new(egui::RichText::new(readout).monospace()),
        );
        ui.menu_button("Plots", |ui| plot_toggles_ui(ui, plots))
            .response
            .on_hover_text("Open or close the plots");
        if ui
            .button("?")
            .on_hover_text("Keyboard shortcuts (F1)")
            .clicked()
        {
            input.toggle_help = true;
        }
    });
    input
}

/// Play/pause, reset and the two single steps.
fn clock_buttons_ui(ui: &mut egui::Ui, playing: bool, input: &mut TimeInput) {
    let (icon, name) = if playing {
        (Icon::Pause, "Pause")
    } else {
        (Icon::Play, "Play")
    };
    if icon_button(ui, icon, name, "Play / pause (Space)").clicked() {
        input.toggle_play = true;
    }
    let reset = "Reset: restart the run from t = 0 (R)";
    if icon_button(ui, Icon::Reset, "Reset", reset).clicked() {
        input.reset = true;
    }
    let back = "Step back 0.05 s (Left arrow)";
    if icon_button(ui, Icon::StepBack, "Step back", back).clicked() {
        input.step -= STEP;
    }
    let forward = "Step forward 0.05 s (Right arrow)";
    if icon_button(ui, Icon::StepForward, "Step forward", forward).clicked() {
        input.step += STEP;
    }
}

/// A checkbox for each plot (in the sidebar and in the time bar's menu).
pub fn plot_toggles_ui(ui: &mut egui::Ui, p: &mut PlotToggles) {
    for plot in Plot::ALL {
        ui.checkbox(p.get_mut(plot), plot.label());
    }
}

/// The pictures of the clock buttons (the default fonts have no media symbols).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Icon {
    Play,
    Pause,
    Reset,
    StepBack,
    StepForward,
}

/// A button with a painted icon; `name` is its accessible label.
pub fn icon_button(ui: &mut egui::Ui, icon: Icon, name: &str, tip: &str) -> egui::Response {
    let size = egui::vec2(30.0, ui.spacing().interact_size.y.max(22.0));
    let (rect, response) = ui.allocate_exact_size(size, egui::Sense::click());
    response.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Button, true, name));
    if ui.is_rect_visible(rect) {
        let visuals = ui.style().interact(&response);
        ui.painter().rect(
            rect,
            visuals.corner_radius,
            visuals.weak_bg_fill,
            visuals.bg_stroke,
            egui::StrokeKind::Inside,
        );
        let c = rect.center();
        let color = visuals.fg_stroke.color;
        let h = 5.5_f32;
        let triangle = |tip_x: f32, back_x: f32| {
            egui::Shape::convex_polygon(
                vec![
                    egui::pos2(back_x, c.y - h),
                    egui::pos2(tip_x, c.y),
                    egui::pos2(back_x, c.y + h),
                ],
                color,
                egui::Stroke::NONE,
            )
        };
        let bar = |x: f32, w: f32| {
            egui::Shape::rect_filled(
                egui::Rect::from_min_max(egui::pos2(x, c.y - h), egui::pos2(x + w, c.y + h)),
                0.0,
                color,
            )
        };
        let shapes = match icon {
            Icon::Play => vec![triangle(c.x + 5.0, c.x - 4.0)],
            Icon::Pause => vec![bar(c.x - 4.5, 3.0), bar(c.x + 1.5, 3.0)],
            Icon::Reset => vec![
                bar(c.x - 6.0, 2.0),
                triangle(c.x - 4.0, c.x + 2.0),
                triangle(c.x + 2.0, c.x + 8.0),
            ],
            Icon::StepBack => vec![triangle(c.x - 4.0, c.x + 3.0), bar(c.x + 3.5, 2.0)],
            Icon::StepForward => vec![bar(c.x - 5.5, 2.0), triangle(c.x + 4.0, c.x - 3.0)],
        };
        ui.painter().extend(shapes);
    }
    response.on_hover_text(tip)
}

/// The help popup; `open` is cleared when it is closed.
pub fn help_ui(ctx: &egui::Context, open: &mut bool) {
    egui::Window::new("Keyboard and mouse")
        .open(open)
        .collapsible(false)
        .resizable(false)
        .anchor(egui::Align2::CENTER_CENTER, [0.0, 0.0])
        .show(ctx, |ui| {
            egui::Grid::new("shortcuts")
                .num_columns(2)
                .spacing([24.0, 4.0])
                .striped(true)
                .show(ui, |ui| {
                    for (key, what) in SHORTCUTS {
                        ui.label(egui::RichText::new(*key).strong());
                        ui.label(*what);
                        ui.end_row();
                    }
                    for (axis, [a, b]) in OPERATOR_KEYS {
                        let keys = format!("{} / {}", a.key.name(), b.key.name());
                        ui.label(egui::RichText::new(keys).strong());
                        ui.label(format!(
                            "operating: {} {} / {}",
                            axis.name(),
                            a.does,
                            b.does
                        ));
                        ui.end_row();
                    }
                });
        });
}

#[cfg(test)]
mod operator_key_tests {
    use super::*;

    /// The keys' deflections are read into arrays in `Axis::ALL`'s order,
    /// and no key serves two axes or a shortcut.
    #[test]
    fn the_operator_keys_follow_the_axes() {
        assert_eq!(OPERATOR_KEYS.map(|(a, _)| a), Axis::ALL);
        for (axis, [a, b]) in OPERATOR_KEYS {
            assert_eq!(
                a.deflection, -b.deflection,
                "{axis:?}: its keys move it both ways"
            );
        }
        let mut keys: Vec<&str> = OPERATOR_KEYS
            .iter()
            .flat_map(|(_, k)| k.map(|k| k.key.name()))
            .collect();
        keys.sort_unstable();
        keys.dedup();
        assert_eq!(keys.len(), 6);
        for (shortcut, _) in SHORTCUTS {
            assert!(!keys.contains(shortcut), "{shortcut}");
        }
    }
}
