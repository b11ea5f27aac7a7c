//! The display flags of `render` and `app` (`--view`, `--model`,
//! `--exaggerate`, `--trails`, …), read from the display table
//! ([`crate::settings::DISPLAY_ROWS`]): a row whose `flag_in` names the
//! subcommand is a flag of it, with the row's help, value name and older
//! spellings (hidden aliases), so that a new row is a new flag.
//!
//! Choices and switches are checked by clap with the row's own reader (the
//! sentence links give); numbers are parsed by clap and checked against the
//! row's range when applied, with the sentence the parameter flags give.

use super::CliError;
use crate::settings::{DisplayRow, DisplayValue, Settings, DISPLAY_ROWS};
use std::marker::PhantomData;

/// The subcommand a set of display flags belongs to.
pub trait FlagsOf {
    /// Its name, as in [`DisplayRow::flag_in`].
    const SUBCOMMAND: &'static str;
    /// What it draws when a flag is not given (for `--help`), where that is
    /// fixed; `None`: the stored settings or the scenario decide.
    fn defaults() -> Option<Settings>;
}

/// One value given on the command line.
#[derive(Debug, Clone, PartialEq)]
enum Given {
    Number(f64),
    /// A choice, a switch or a list, already read by its row.
    Text(String),
}

impl Given {
    /// As its row reads it (a number's text reads back exactly).
    fn text(&self) -> String {
        match self {
            Given::Number(x) => crate::format::round_trip(*x),
            Given::Text(t) => t.clone(),
        }
    }
}

/// The display flags given to the subcommand `F`, in the table's order.
pub struct DisplayFlags<F> {
    given: Vec<(&'static DisplayRow, Given)>,
    of: PhantomData<fn() -> F>,
}

impl<F> Default for DisplayFlags<F> {
    fn default() -> Self {
        DisplayFlags {
            given: Vec::new(),
            of: PhantomData,
        }
    }
}

impl<F> Clone for DisplayFlags<F> {
    fn clone(&self) -> Self {
        DisplayFlags {
            given: self.given.clone(),
            of: PhantomData,
        }
    }
}

impl<F> std::fmt::Debug for DisplayFlags<F> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_list()
            .entries(self.given.iter().map(|(row, v)| (row.key, v)))
            .finish()
    }
}

/// The rows that are flags of `subcommand`.
fn rows_of(subcommand: &str) -> impl Iterator<Item = &'static DisplayRow> + '_ {
    DISPLAY_ROWS
        .iter()
        .filter(move |r| r.flag_in.contains(&subcommand))
}

impl<F: FlagsOf> DisplayFlags<F> {
    /// Whether the flag of the row `key` was given.
    pub fn has(&self, key: &str) -> bool {
        self.given.iter().any(|(r, _)| r.key == key)
    }

    /// Sets what was given on `s`; a number out of its row's range is
    /// refused with a sentence naming the flag.
    pub fn apply(&self, s: &mut Settings) -> Result<(), CliError> {
        for (row, v) in &self.given {
            row.set_from(&v.text(), s).map_err(CliError::input)?;
        }
        Ok(())
    }

    /// What was given, as the app's start-up takes it: each row's key and
    /// text, checked.
    pub fn checked(&self) -> Result<Vec<(&'static str, String)>, CliError> {
        let mut scratch = Settings::default();
        self.apply(&mut scratch)?;
        Ok(self
            .given
            .iter()
            .map(|(row, v)| (row.key, v.text()))
            .collect())
    }
}

impl<F: FlagsOf> clap::Args for DisplayFlags<F> {
    fn augment_args(cmd: clap::Command) -> clap::Command {
        let defaults = F::defaults();
        rows_of(F::SUBCOMMAND).fold(cmd, |cmd, row| {
            let mut help = row.help_line();
            if matches!(row.value, DisplayValue::Switch { .. }) {
                help.push_str(&format!("; --{} alone: on", row.key));
            }
            if let Some(d) = &defaults {
                help.push_str(&format!(" [default: {}]", row.text(d)));
            }
            let arg = clap::Arg::new(row.key)
                .long(row.key)
                .aliases(row.aliases)
                .value_name(row.value_name)
                .help(help);
            let arg = match row.value {
                DisplayValue::Number { .. } => arg
                    .value_parser(clap::value_parser!(f64))
                    .allow_negative_numbers(true),
                DisplayValue::Switch { .. } => arg
                    .num_args(0..=1)
                    .default_missing_value("on")
                    .value_parser(reader(row)),
                DisplayValue::Choice { .. } | DisplayValue::Plots | DisplayValue::Sides { .. } => {
                    arg.value_parser(reader(row))
                }
            };
            cmd.arg(arg)
        })
    }

    fn augment_args_for_update(cmd: clap::Command) -> clap::Command {
        Self::augment_args(cmd)
    }
}

/// A clap parser that checks a value with its row's reader: clap's error
/// then says what the row allows.
fn reader(row: &'static DisplayRow) -> clap::builder::ValueParser {
    clap::builder::ValueParser::new(move |text: &str| -> Result<String, String> {
        row.read(text, &mut Settings::default())?;
        Ok(text.to_string())
    })
}

impl<F: FlagsOf> clap::FromArgMatches for DisplayFlags<F> {
    fn from_arg_matches(matches: &clap::ArgMatches) -> Result<Self, clap::Error> {
        let mut flags = DisplayFlags::default();
        flags.update_from_arg_matches(matches)?;
        Ok(flags)
    }

    fn update_from_arg_matches(&mut self, matches: &clap::ArgMatches) -> Result<(), clap::Error> {
        for row in rows_of(F::SUBCOMMAND) {
            let v = match row.value {
                DisplayValue::Number { .. } => {
                    matches.get_one::<f64>(row.key).map(|x| Given::Number(*x))
                }
                _ => matches
                    .get_one::<String>(row.key)
                    .map(|t| Given::Text(t.clone())),
            };
            if let Some(v) = v {
                self.given.retain(|(r, _)| r.key != row.key);
                self.given.push((row, v));
            }
        }
        Ok(())
    }
}
