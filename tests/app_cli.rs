//! `slewsway app` and `slewsway` with no subcommand, without opening a window:
//! bad flags are refused before any window is made, and without a display
//! the app says in one sentence what is missing and exits with code 4.

use assert_cmd::Command;
use std::time::Duration;

fn slewsway() -> Command {
    let mut c = Command::cargo_bin("slewsway").expect("the slewsway binary is built");
    // No display: a window can never open (and never hangs the test).
    c.env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .env("XDG_RUNTIME_DIR", std::env::temp_dir())
        .timeout(Duration::from_secs(60));
    c
}

fn refused(args: &[&str], needle: &str) {
    let out = slewsway().args(args).output().expect("runs");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert!(err.contains(needle), "{args:?}: {err:?} lacks {needle:?}");
}

#[test]
fn bad_app_flags_are_refused_before_a_window_opens() {
    refused(
        &["app", "--length", "-1"],
        "cable length l = -1 m is out of range: it must be between 0.01 and 100 m",
    );
    refused(&["app", "--preset", "nope"], "unknown preset 'nope'");
    refused(&["app", "--plots", "tension,foo"], "unknown plot 'foo'");
    refused(&["app", "--view", "side"], "invalid value 'side'");
}

#[test]
fn without_a_display_the_app_says_what_is_missing_in_one_sentence() {
    for args in [
        &[][..],
        &["app"][..],
        &["app", "--preset", "stop-at-180"][..],
    ] {
        let out = slewsway().args(args).output().expect("runs");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(4), "{args:?}: {err}");
        assert!(out.stdout.is_empty(), "{args:?}");
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(
            err.contains("no display: neither DISPLAY nor WAYLAND_DISPLAY is set"),
            "{err}"
        );
        assert!(
            !err.contains(".cargo") && !err.contains("registry"),
            "{err}"
        );
    }
}
