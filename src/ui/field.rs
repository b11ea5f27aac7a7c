//! A text field for one physical parameter: the user types a number, it is
//! checked against the parameter's [`Limits`] when Enter is pressed or the
//! field loses focus, and only a valid number is applied. A refused value
//! stays in the field with the reason beside it, so it can be corrected.

use crate::physics::params::Limits;

/// What a field remembers between frames.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FieldState {
    /// The text in the field.
    pub text: String,
    /// Why the text was refused, if it was.
    pub error: Option<String>,
    /// The value the text was last written from (to notice outside changes).
    shown: Option<f64>,
}

/// The outcome of a committed edit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Commit {
    /// Nothing to apply.
    None,
    /// A valid new value, in the field's unit.
    Value(f64),
}

/// A number as a field shows it: up to 6 significant digits, no float noise.
pub fn format_value(v: f64) -> String {
    if v.is_finite() {
        crate::format::sig(v, 6)
    } else {
        String::new()
    }
}

/// Parses what a user typed: surrounding blanks are ignored and a decimal
/// comma is accepted.
pub fn parse_value(text: &str) -> Result<f64, String> {
    let t = text.trim().replace(',', ".");
    if t.is_empty() {
        return Err("enter a number".to_string());
    }
    t.parse::<f64>()
        .map_err(|_| format!("“{}” is not a number", text.trim()))
}

impl FieldState {
    /// Checks the typed text against `limits`: the value, or the sentence saying why not.
    pub fn check(&self, limits: &Limits) -> Result<f64, String> {
        let v = parse_value(&self.text)?;
        limits.check(v).map_err(|e| e.to_string())
    }

    /// Shows `value` unless the user is editing or the field holds a refused entry.
    fn sync(&mut self, value: f64, editing: bool) {
        if editing {
            return;
        }
        if self.shown != Some(value) {
            self.text = format_value(value);
            self.shown = Some(value);
            self.error = None;
        }
    }
}

/// One row: label, text field, unit; and below it, in red, why the last entry
/// was refused. `value` is the current value in the field's unit. Returns a
/// valid committed value.
pub fn param_field_ui(
    ui: &mut egui::Ui,
    state: &mut FieldState,
    label: &str,
    limits: &Limits,
    value: f64,
) -> Commit {
    let id = ui.make_persistent_id(("param", label));
    let editing = ui.memory(|m| m.has_focus(id)) || state.error.is_some();
    state.sync(value, editing);
    let mut commit = Commit::None;
    ui.horizontal(|ui| {
        let label_resp = ui
            .allocate_ui_with_layout(
                egui::vec2(LABEL_WIDTH, ui.spacing().interact_size.y),
                egui::Layout::left_to_right(egui::Align::Center),
                |ui| {
                    ui.set_min_width(LABEL_WIDTH);
                    ui.add(egui::Label::new(label).truncate())
                },
            )
            .inner;
        let mut edit = egui::TextEdit::singleline(&mut state.text)
            .id(id)
            .desired_width(FIELD_WIDTH);
        if state.error.is_some() {
            edit = edit.text_color(ui.visuals().error_fg_color);
        }
        let resp = ui
            .add(edit)
            .labelled_by(label_resp.id)
            .on_hover_text(format!(
                "{} {}: from {} to {} {}; press Enter to apply",
                limits.name,
                limits.symbol,
                format_value(limits.min),
                format_value(limits.max),
                limits.unit
            ));
        ui.label(limits.unit);
        let escaped = resp.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Escape));
        if escaped {
            // Escape gives the field its current value back.
            state.error = None;
            state.shown = None;
            state.sync(value, false);
        } else if resp.lost_focus() {
            if state.error.is_none() && state.text == format_value(value) {
                // Untouched: keep the exact value rather than its rounded form.
            } else {
                match state.check(limits) {
                    Ok(v) => {
                        state.error = None;
                        state.shown = Some(v);
                        commit = Commit::Value(v);
                    }
                    Err(e) => state.error = Some(e),
                }
            }
        }
    });
    if let Some(e) = &state.error {
        ui.add(
            egui::Label::new(
                egui::RichText::new(e)
                    .color(ui.visuals().error_fg_color)
                    .small(),
            )
            .wrap(),
        );
    }
    commit
}

/// Width of the label column, points.
pub const LABEL_WIDTH: f32 = 118.0;
/// Width of a number field, points.
pub const FIELD_WIDTH: f32 = 76.0;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::params::LENGTH;

    #[test]
    fn formats_without_noise() {
        assert_eq!(format_value(0.825), "0.825");
        assert_eq!(format_value(std::f64::consts::TAU / 30.0), "0.20944");
        assert_eq!(format_value(30.0), "30");
        assert_eq!(format_value(9.81), "9.81");
        assert_eq!(format_value(1e-4), "0.0001");
        assert_eq!(format_value(62831.86), "62831.9");
        assert_eq!(format_value(1e6), "1e6");
    }

    #[test]
    fn checks_against_limits() {
        let mut f = FieldState {
            text: " 1,5 ".to_string(),
            ..FieldState::default()
        };
        assert_eq!(f.check(&LENGTH), Ok(1.5));
        f.text = "abc".to_string();
        assert_eq!(f.check(&LENGTH), Err("“abc” is not a number".to_string()));
        f.text = "-2".to_string();
        assert_eq!(
            f.check(&LENGTH),
            Err(
                "cable length l = -2 m is out of range: it must be between 0.01 and 100 m"
                    .to_string()
            )
        );
        f.text = "inf".to_string();
        assert!(f
            .check(&LENGTH)
            .unwrap_err()
            .contains("not a finite number"));
    }
}
