//! The app under egui_kittest with the wgpu renderer on the software adapter
//! (lavapipe): snapshots of the whole window, of each view, of the plots panel
//! and of a narrow window, and tests that drive the sidebar, the clock and the
//! keyboard.
//!
//! The clock is kittest's mocked one (a quarter second per step), and the 3D
//! view renders without MSAA, so every frame is reproducible. Snapshots are in
//! `tests/snapshots/app_*.png`, compared with kittest's default per-pixel
//! threshold and at most `EDGE_PIXELS` pixels apart; `UPDATE_SNAPSHOTS=1
//! cargo test --test app_ui` rewrites them.

use egui::{Key, Modifiers};
use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;
use slewsway::app::{AppOptions, SlewswayApp};
use slewsway::choices::{PlotToggles, View};
use slewsway::physics::antisway::{SensitivityAxis, SensitivityPoint};
use slewsway::settings::StartUp;

/// The window at 1280 × 720 on the paper preset, fresh settings, no MSAA.
fn harness(options: AppOptions) -> Harness<'static, SlewswayApp> {
    harness_sized(options, [1280.0, 720.0])
}

fn harness_sized(options: AppOptions, size: [f32; 2]) -> Harness<'static, SlewswayApp> {
    built(Harness::<SlewswayApp>::builder().with_size(size), options)
}

/// The app from `builder`, fresh, without MSAA, its panels painted.
fn built(
    builder: egui_kittest::HarnessBuilder<SlewswayApp>,
    options: AppOptions,
) -> Harness<'static, SlewswayApp> {
    builder.wgpu().build_eframe(move |cc| {
        SlewswayApp::new(
            cc,
            AppOptions {
                fresh: true,
                deterministic: true,
                // kittest does not clear to the app's clear colour.
                opaque_panels: true,
                ..options
            },
        )
    })
}

fn paused() -> AppOptions {
    AppOptions {
        start: StartUp {
            paused: true,
            ..StartUp::default()
        },
        ..AppOptions::default()
    }
}

/// Pixels of a 1280 × 720 snapshot that may differ: lavapipe rasterises a
/// few edge pixels of the 3D view differently from run to run as the
/// tests share the machine (measured: at most 2), while any change of what
/// is drawn moves hundreds.
const EDGE_PIXELS: usize = 8;

/// Compares the window with `tests/snapshots/{name}.png`.
fn snapshot(h: &mut Harness<'_, SlewswayApp>, name: &str) {
    h.snapshot_options(
        name,
        &egui_kittest::SnapshotOptions::new().max_failed_pixels(EDGE_PIXELS),
    );
}

/// Types `text` into the field labelled `label` and presses Enter.
fn type_into(h: &mut Harness<'_, SlewswayApp>, label: &str, text: &str) {
    h.get_by_label(label).scroll_to_me();
    h.run_steps(4);
    h.get_by_label(label).hover();
    h.run_steps(1);
    h.get_by_label(label).click();
    h.run_steps(1);
    h.key_press_modifiers(Modifiers::COMMAND, Key::A);
    h.get_by_label(label).type_text(text);
    h.run_steps(1);
    h.key_press(Key::Enter);
    h.run_steps(2);
}

#[test]
fn whole_window_on_the_paper_preset() {
    let mut h = harness(AppOptions::default());
    // Playing: the clock follows the frames' time (a quarter second each).
    let t0 = h.state().state.time;
    h.run_steps(8);
    let t = h.state().state.time;
    assert!((t - t0 - 2.0).abs() < 1e-6, "{t0} → {t}");
    snapshot(&mut h, "app_paper");
}

#[test]
fn each_view() {
    let mut h = harness(AppOptions::default());
    h.run_steps(6);
    for (key, view, name) in [
        (Key::Num2, View::Boom, "app_view_boom"),
        (Key::Num3, View::Top, "app_view_top"),
        (Key::Num1, View::Inertial, "app_view_inertial"),
    ] {
        h.key_press(key);
        h.run_steps(2);
        assert_eq!(h.state().state.settings.view, view);
        snapshot(&mut h, name);
    }
}

#[test]
fn plots_panel_with_every_plot() {
    let mut h = harness(paused());
    h.state_mut().state.settings.plots = PlotToggles::ALL;
    // Record 12 s, and wait for the amplitude–frequency curve.
    for _ in 0..4 {
        h.key_press_modifiers(Modifiers::SHIFT, Key::ArrowRight);
        h.run_steps(1);
    }
    h.key_press_modifiers(Modifiers::SHIFT, Key::ArrowRight);
    h.run_steps(1);
    let params = h.state().state.settings.params;
    assert!(h.state_mut().state.amplitude.wait(&params).is_some());
    h.run_steps(2);
    assert!((h.state().state.time - 5.0).abs() < 1e-9);
    snapshot(&mut h, "app_plots");
}

#[test]
fn typing_a_cable_length_restarts_the_run() {
    let mut h = harness(AppOptions::default());
    h.run_steps(6);
    assert!(h.state().state.time > 1.0);
    let generation = h.state().state.run_generation;
    h.get_by_label("3.448");
    type_into(&mut h, "Cable length l", "0.5");
    let st = &h.state().state;
    assert_eq!(st.settings.params.length, 0.5);
    assert!(st.run_generation > generation, "a new run");
    assert!(st.time < 0.8, "restarted from t = 0: {}", st.time);
    assert!(st.history.params().length == 0.5);
    // k = √(9.81/0.5) = 4.429 rad/s in the readout.
    h.get_by_label("4.429");
    assert!(h.query_by_label("3.448").is_none());
}

#[test]
fn an_invalid_value_is_refused_with_its_message() {
    let mut h = harness(paused());
    type_into(&mut h, "Cable length l", "-1");
    h.get_by_label("cable length l = -1 m is out of range: it must be between 0.01 and 100 m");
    assert_eq!(h.state().state.settings.params.length, 0.825);
    assert_eq!(h.state().state.run_generation, 0);
    type_into(&mut h, "Cable length l", "abc");
    h.get_by_label("“abc” is not a number");
    assert_eq!(h.state().state.settings.params.length, 0.825);
    // A valid entry clears the message.
    type_into(&mut h, "Cable length l", "1.2");
    assert_eq!(h.state().state.settings.params.length, 1.2);
    assert!(h.query_by_label_contains("is out of range").is_none());
}

#[test]
fn linear_model_at_omega_above_k_says_why() {
    let mut h = harness(paused());
    // T = 1 s: ω = 6.28 rad/s > k = 3.45 rad/s.
    type_into(&mut h, "Slewing period T", "1");
    let st = &h.state().state;
    assert!((st.settings.params.omega - std::f64::consts::TAU).abs() < 1e-12);
    assert!(st.history.linear_model().is_err());
    h.get_by_label_contains(
        "Linear model unavailable: the linear model needs a slewing rate ω below",
    );
    snapshot(&mut h, "app_linear_unavailable");
}

#[test]
fn keyboard_drives_the_clock() {
    let mut h = harness(paused());
    h.run_steps(2);
    assert_eq!(h.state().state.time, 0.0, "paused");
    h.key_press(Key::ArrowRight);
    h.run_steps(1);
    assert!((h.state().state.time - 0.05).abs() < 1e-12);
    h.key_press_modifiers(Modifiers::SHIFT, Key::ArrowRight);
    h.run_steps(1);
    assert!((h.state().state.time - 1.05).abs() < 1e-12);
    h.key_press(Key::ArrowLeft);
    h.run_steps(1);
    assert!((h.state().state.time - 1.0).abs() < 1e-12);
    h.key_press(Key::Space);
    h.run_steps(4);
    assert!(h.state().state.playing);
    assert!((h.state().state.time - 2.0).abs() < 0.3);
    h.key_press(Key::ArrowUp);
    h.run_steps(1);
    assert_eq!(h.state().state.settings.speed, 2.0);
    h.key_press(Key::R);
    h.run_steps(1);
    let t = h.state().state.time;
    // The key down and up are a frame each, at 2× speed.
    assert!(t <= 1.0 + 1e-9, "reset to t = 0: {t}");
    h.key_press(Key::F1);
    h.run_steps(1);
    h.get_by_label("Keyboard and mouse");
}

#[test]
fn paused_and_untouched_it_stops_repainting() {
    let mut h = harness(paused());
    // `run` returns once no repaint is requested; it panics if the app keeps repainting.
    let steps = h.run();
    assert!(steps < 4, "{steps} steps");
    // Playing, it does repaint.
    h.key_press(Key::Space);
    assert!(h.try_run().is_err(), "a playing app keeps repainting");
}

/// Clicks a button or header by its label.
fn click(h: &mut Harness<'_, SlewswayApp>, label: &str) {
    h.get_by_label(label).scroll_to_me();
    h.run_steps(2);
    // The pointer there first, a frame before the press (as a mouse does).
    h.get_by_label(label).hover();
    h.run_steps(1);
    h.get_by_label(label).click();
    h.run_steps(2);
}

#[test]
fn export_csv_png_and_scenario() {
    let dir = tempfile::tempdir().unwrap();
    let path = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    // Tall enough for the whole sidebar with the Export section open.
    let mut h = harness_sized(paused(), [1280.0, 2000.0]);
    for _ in 0..2 {
        h.key_press_modifiers(Modifiers::SHIFT, Key::ArrowRight);
        h.run_steps(1);
    }
    {
        let s = &mut h.state_mut().state.settings;
        s.csv_path = path("run.csv");
        s.png_path = path("view.png");
        s.png_size = [320, 200];
        s.scenario_path = path("mine.toml");
    }
    click(&mut h, "Export");

    // CSV: the run so far (t = 0 … 2 s), the columns of `slewsway simulate`.
    click(&mut h, "Save exact CSV");
    let text = std::fs::read_to_string(path("run.csv"))
        .unwrap_or_else(|e| panic!("{e}: {:?}", h.state().state.message));
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some(slewsway::report::SIMULATE_HEADER));
    assert_eq!(lines.count(), 201);
    assert!(h
        .state()
        .state
        .message
        .as_ref()
        .is_some_and(|m| m.0.starts_with("Wrote")));
    // The linear CSV holds the linear model's numbers, row by row.
    click(&mut h, "Save linear CSV");
    let text = std::fs::read_to_string(path("run.csv")).unwrap();
    let header: Vec<&str> = slewsway::report::SIMULATE_HEADER.split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let linear = slewsway::physics::LinearModel::new(&slewsway::physics::Params::paper()).unwrap();
    let mut rows = 0;
    for line in text.lines().skip(1) {
        let cells: Vec<&str> = line.split(',').collect();
        let v = |name: &str| -> f64 { cells[col(name)].parse().unwrap() };
        let s = linear.sample(v("t"));
        assert_eq!(v("x1"), s.payload_in_boom.x, "{line}");
        assert_eq!(v("y2"), s.payload_in_world.y, "{line}");
        assert_eq!(v("tension_ratio"), s.tension_ratio, "{line}");
        assert_eq!(
            cells[col("energy_residual")],
            "",
            "the linear model keeps no work record"
        );
        rows += 1;
    }
    assert_eq!(rows, 201);

    // PNG: any size, through the off-screen path.
    click(&mut h, "Save PNG");
    let image =
        slewsway::render::RgbaImage::load_png(std::path::Path::new(&path("view.png"))).unwrap();
    assert_eq!((image.width, image.height), (320, 200));

    // Scenario: save, change a parameter, load it back.
    click(&mut h, "Save TOML");
    let saved = std::fs::read_to_string(path("mine.toml")).unwrap();
    assert!(saved.contains("length = 0.825"), "{saved}");
    type_into(&mut h, "Cable length l", "2");
    assert_eq!(h.state().state.settings.params.length, 2.0);
    click(&mut h, "Load TOML");
    assert_eq!(h.state().state.settings.params.length, 0.825);

    // A file that cannot be written is reported, not fatal.
    h.state_mut().state.settings.csv_path = path("no/such/dir/run.csv");
    click(&mut h, "Save exact CSV");
    h.get_by_label_contains("Export failed: cannot write");
}

/// An in-memory eframe store holding a corrupt settings entry.
struct CorruptStore;

impl eframe::Storage for CorruptStore {
    fn get_string(&self, key: &str) -> Option<String> {
        (key == slewsway::settings::STORAGE_KEY).then(|| "{\"speed\": [oops".to_string())
    }
    fn set_string(&mut self, _key: &str, _value: String) {}
    fn remove_string(&mut self, _key: &str) {}
    fn flush(&mut self) {}
}

#[test]
fn corrupt_stored_settings_fall_back_to_defaults_with_a_message() {
    let store: &'static CorruptStore = Box::leak(Box::new(CorruptStore));
    let mut h = Harness::builder()
        .with_size([1280.0, 720.0])
        .wgpu()
        .build_eframe(move |cc| {
            cc.storage = Some(store);
            SlewswayApp::new(
                cc,
                AppOptions {
                    deterministic: true,
                    opaque_panels: true,
                    ..paused()
                },
            )
        });
    h.run_steps(1);
    h.get_by_label_contains("The stored settings could not be read");
    assert_eq!(
        h.state().state.settings.params,
        slewsway::physics::Params::paper()
    );
}

#[test]
fn hidpi_resize_and_a_zero_sized_view_never_crash() {
    let builder = Harness::<SlewswayApp>::builder()
        .with_size([1280.0, 720.0])
        .with_pixels_per_point(2.0);
    let mut h = built(builder, AppOptions::default());
    h.run_steps(2);
    let [w, hgt] = h.state().viewport_texture_size().unwrap();
    // The texture is in physical pixels: twice the view's size in points.
    assert!(hgt > 2 * 600 && hgt <= 2 * 720, "{w} × {hgt}");
    h.set_size(egui::vec2(1000.0, 600.0));
    h.run_steps(2);
    let [_, h2] = h.state().viewport_texture_size().unwrap();
    assert!(h2 < hgt, "resized: {h2}");
    // Panels wider than the window leave the view no room at all.
    h.set_size(egui::vec2(420.0, 300.0));
    h.run_steps(3);
    h.set_size(egui::vec2(1280.0, 720.0));
    h.run_steps(2);
    assert!(h.state().state.time > 0.5);
}

#[test]
fn a_narrow_window_keeps_room_for_the_view() {
    let mut h = harness_sized(paused(), [760.0, 560.0]);
    h.state_mut().state.settings.plots = PlotToggles::ALL;
    let params = h.state().state.settings.params;
    assert!(h.state_mut().state.amplitude.wait(&params).is_some());
    h.run_steps(3);
    // The plots panel gives way (its titles cut short with …) and the legend
    // goes under the view switch.
    let [w, _] = h.state().viewport_texture_size().unwrap();
    assert!(w >= 190, "the 3D view is {w} px wide in a 760 px window");
    snapshot(&mut h, "app_narrow");
}

/// The app's "Save PNG" of a view at a time is, byte for byte, what
/// `slewsway render` draws for the same view, time, models and size: both
/// record through the same history and tracks, and draw the same scene.
#[test]
fn an_exported_png_equals_slewsway_render() {
    let dir = tempfile::tempdir().unwrap();
    let app_png = dir.path().join("app.png");
    let cli_png = dir.path().join("cli.png");
    let mut h = harness_sized(paused(), [1280.0, 2000.0]);
    h.run_steps(2);
    h.state_mut().state.time = 15.0;
    h.run_steps(1);
    // The default camera, fitted at t = 15 s as `render` fits it.
    h.state_mut().state.viewport.rigs = [None; 6];
    h.run_steps(1);
    let size = h.state().viewport_texture_size().unwrap();
    {
        let s = &mut h.state_mut().state.settings;
        s.png_path = app_png.to_str().unwrap().to_string();
        s.png_size = size;
    }
    click(&mut h, "Export");
    click(&mut h, "Save PNG");
    h.get_by_label_contains("Wrote");
    let s = &h.state().state.settings;
    let (width, height) = (size[0].to_string(), size[1].to_string());
    assert_cmd::Command::cargo_bin("slewsway")
        .unwrap()
        .args([
            "render",
            "--time",
            "15",
            "--deterministic",
            "--model",
            "both",
        ])
        .args(["--view", s.view.name(), "--paths", s.paths.name()])
        .args(["--exaggerate", &s.exaggeration.to_string()])
        .args(["--width", &width, "--height", &height])
        .arg("--out")
        .arg(&cli_png)
        .env("XDG_RUNTIME_DIR", std::env::temp_dir())
        .assert()
        .success();
    let load = |p: &std::path::Path| slewsway::render::RgbaImage::load_png(p).unwrap();
    let differing = load(&app_png).differing_pixels(&load(&cli_png));
    assert_eq!(differing, 0, "{differing} pixels differ");
}

/// The energy panel on a driven boom that hoists: ΔT, ΔV, the drive's work,
/// the friction loss and the hoist's work, and the residual on its own axis.
#[test]
fn energy_panel_books_every_power() {
    let scenario = slewsway::scenario::preset("motor-start").unwrap();
    let mut params = scenario.params("motor-start").unwrap();
    params.hoist = Some(slewsway::physics::Move {
        target: 0.6,
        start: 2.0,
        speed: 0.05,
        accel: 0.1,
    });
    params.drag = 0.05;
    let mut plots = PlotToggles::NONE;
    plots.energy = true;
    let mut h = harness(AppOptions {
        start: StartUp {
            params: Some((params, None)),
            display: vec![("plots", plots.list())],
            paused: true,
            ..StartUp::default()
        },
        ..AppOptions::default()
    });
    for _ in 0..3 {
        h.key_press_modifiers(Modifiers::SHIFT, Key::ArrowRight);
        h.run_steps(1);
    }
    h.run_steps(2);
    for name in [
        "ΔT",
        "ΔV",
        "drive work",
        "− friction loss",
        "− drag loss",
        "hoist work",
        "residual",
    ] {
        h.get_by_label(name);
    }
    assert!(
        h.query_by_label("trolley work").is_none(),
        "no trolley move, no line"
    );
    snapshot(&mut h, "app_energy");
}

/// The app paused on `params` (from `preset`) with the anti-sway plots open.
fn anti_sway_open(
    params: slewsway::physics::Params,
    preset: &str,
) -> Harness<'static, SlewswayApp> {
    let mut plots = PlotToggles::NONE;
    plots.anti_sway = true;
    harness(AppOptions {
        start: StartUp {
            params: Some((params, Some(preset.to_string()))),
            display: vec![("plots", plots.list())],
            paused: true,
            ..StartUp::default()
        },
        ..AppOptions::default()
    })
}

/// The app's sensitivity curve of `params` along `axis`, waited for, and
/// its point nearest ratio 1.
fn sensitivity_curve(
    h: &mut Harness<'static, SlewswayApp>,
    params: slewsway::physics::Params,
    axis: SensitivityAxis,
) -> (Vec<SensitivityPoint>, SensitivityPoint) {
    let curve = h
        .state_mut()
        .state
        .sensitivity
        .wait(&(params, axis))
        .expect("a shaper, so a curve")
        .points
        .clone()
        .expect("the curve's points");
    let near = *curve
        .iter()
        .min_by(|a, b| (a.ratio - 1.0).abs().total_cmp(&(b.ratio - 1.0).abs()))
        .expect("a point");
    (curve, near)
}

/// The shaped stop: the anti-sway plots (the rate command shaped and
/// unshaped, the sway of both runs, the sensitivity curve), the ghost of
/// the unshaped payload in the view, and the residual readouts.
#[test]
fn anti_sway_shows_the_ghost_and_its_plots() {
    let params = slewsway::scenario::preset("shaped-stop")
        .unwrap()
        .params("shaped-stop")
        .unwrap();
    let mut h = anti_sway_open(params, "shaped-stop");
    h.run_steps(1);
    h.state_mut().state.time = 22.0;
    h.run_steps(3);
    assert!(h.state().state.history.recorded_until() >= 22.0);
    assert!(!h.state().state.history.ghost_samples().is_empty());
    for label in [
        "unshaped ghost (exact, no ZVD)",
        "shaper time penalty",
        "t_rest",
    ] {
        h.get_by_label_contains(label);
    }
    // Computed in the background: wait for it, then draw it.
    let (_, at_design) = sensitivity_curve(&mut h, params, SensitivityAxis::Length);
    h.run_steps(1);
    assert!(at_design.residual_ratio < 0.05, "{at_design:?}");
    snapshot(&mut h, "app_anti_sway");
}

/// With a hook block the sensitivity curve can vary the rigging or the
/// hook mass instead of the cable: "Vary" picks the axis, and the curve
/// is the one `slewsway shaping --axis rigging-length` computes (the
/// shaper designed for this crane, its own rigging at ratio 1).
#[test]
fn the_sensitivity_curve_varies_the_hook_block() {
    let mut params = slewsway::scenario::preset("heavy-hook")
        .unwrap()
        .params("heavy-hook")
        .unwrap();
    params.shaper = slewsway::physics::Shaping::new(slewsway::physics::ShaperKind::Zvd);
    let mut h = anti_sway_open(params, "heavy-hook");
    h.run_steps(2);
    h.get_by_label("rigging length").click();
    h.run_steps(1);
    assert_eq!(
        h.state().state.sensitivity_axis,
        SensitivityAxis::RiggingLength
    );
    let (curve, own) = sensitivity_curve(&mut h, params, SensitivityAxis::RiggingLength);
    h.state_mut().state.time = 10.0;
    h.run_steps(3);
    // The cable stays, the rigging varies; at ratio 1 the crane itself.
    assert!(curve.iter().all(|c| c.length == params.length));
    assert!(
        (own.rigging_length - params.rigging_length).abs() < 0.03 * params.rigging_length,
        "{own:?}"
    );
    let first = curve.first().unwrap();
    assert!((first.rigging_length / params.rigging_length - first.ratio).abs() < 1e-12);
    h.get_by_label_contains("against l_r / l_r,d");
    snapshot(&mut h, "app_anti_sway_rigging");
}

/// Driving live: keys held over some frames become commands at step
/// boundaries; "Save run" writes them; `slewsway simulate --scenario` of
/// that file gives, number for number, the CSV the app exports.
#[test]
fn a_run_driven_live_replays_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let path = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    let mut params = slewsway::physics::Params::paper();
    params.hoist = Some(slewsway::physics::Move {
        target: params.length,
        start: 0.0,
        speed: 0.1,
        accel: 0.2,
    });
    let mut h = harness_sized(
        AppOptions {
            start: StartUp {
                params: Some((params, None)),
                ..StartUp::default()
            },
            ..AppOptions::default()
        },
        [1280.0, 2000.0],
    );
    h.run_steps(1);
    h.state_mut().state.set_operating(true);
    h.run_steps(1);
    // Slew left for 2 s (8 frames of a quarter second), then hoist up while
    // the slew runs down, then everything off.
    h.key_down(Key::A);
    h.run_steps(8);
    h.key_up(Key::A);
    h.key_down(Key::W);
    h.run_steps(6);
    h.key_up(Key::W);
    h.run_steps(8);
    let st = &h.state().state;
    let commands = st.history.commands().unwrap().to_vec();
    assert!(commands.len() >= 3, "{commands:?}");
    assert!(
        commands
            .iter()
            .all(|c| (c.t * 100.0).round() / 100.0 == c.t),
        "on the grid"
    );
    assert!(st.history.exact_samples().last().unwrap().slew_angle > 0.1);
    snapshot(&mut h, "app_driving");
    {
        let s = &mut h.state_mut().state.settings;
        s.scenario_path = path("run.toml");
        s.csv_path = path("run.csv");
    }
    click(&mut h, "Export");
    click(&mut h, "Save exact CSV");
    click(&mut h, "Save run");
    let app_csv = std::fs::read_to_string(path("run.csv"))
        .unwrap_or_else(|e| panic!("{e}: {:?}", h.state().state.message));
    let last_t = app_csv
        .lines()
        .last()
        .unwrap()
        .split(',')
        .next()
        .unwrap()
        .to_string();
    let out = assert_cmd::Command::cargo_bin("slewsway")
        .unwrap()
        .args([
            "simulate",
            "--dt",
            "0.01",
            "--duration",
            &last_t,
            "--scenario",
            &path("run.toml"),
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let cli_csv = String::from_utf8(out.stdout).unwrap();
    assert_eq!(app_csv.lines().count(), cli_csv.lines().count());
    for (i, (a, b)) in app_csv.lines().zip(cli_csv.lines()).enumerate() {
        assert_eq!(a, b, "row {i}");
    }
}

/// "Save animation": the last seconds of the view as a looping GIF, one
/// frame per 1/fps at the PNG size.
#[test]
fn the_app_exports_an_animation() {
    let dir = tempfile::tempdir().unwrap();
    let gif_path = dir.path().join("last.gif");
    let mut h = harness_sized(paused(), [1280.0, 2000.0]);
    h.state_mut().state.time = 4.0;
    h.run_steps(2);
    {
        let s = &mut h.state_mut().state.settings;
        s.anim_path = gif_path.to_str().unwrap().to_string();
        s.anim_seconds = 2.0;
        s.anim_fps = 5.0;
        s.anim_size = [160, 90];
    }
    click(&mut h, "Export");
    click(&mut h, "Save animation");
    // A frame an app frame (the window stays live), with the progress shown.
    h.run_steps(3);
    let message = h.state().state.message.clone().unwrap();
    assert!(message.0.starts_with("Saving"), "{message:?}");
    // Frames are encoded off the UI thread: on a loaded machine they take
    // longer than a hundred app frames.
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(120);
    while h.state().saving_animation() && std::time::Instant::now() < deadline {
        h.run_steps(1);
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    let message = h.state().state.message.clone().unwrap();
    assert!(message.0.starts_with("Wrote") && !message.1, "{message:?}");
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::Indexed);
    let mut decoder = options
        .read_info(std::fs::File::open(&gif_path).unwrap())
        .unwrap();
    assert_eq!((decoder.width(), decoder.height()), (160, 90));
    let mut frames = 0;
    while decoder.read_next_frame().unwrap().is_some() {
        frames += 1;
    }
    assert_eq!(frames, 11, "2 s at 5 fps, both ends");
}

/// The task mode: the paper's task driven with the keys (the ZVD assist
/// on), done, its result kept as the best; the zone drawn in the view.
#[test]
fn a_task_driven_with_the_keys_is_done_and_kept() {
    let s = slewsway::scenario::preset("task-paper").unwrap();
    let mut params = s.params("task-paper").unwrap();
    params.shaper = slewsway::physics::Shaping::new(slewsway::physics::ShaperKind::Zvd);
    let mut h = harness_sized(
        AppOptions {
            start: StartUp {
                params: Some((params, Some("task-paper".to_string()))),
                task: s.task,
                ..StartUp::default()
            },
            ..AppOptions::default()
        },
        [1280.0, 1400.0],
    );
    h.run_steps(1);
    assert!(h.state().state.operating.is_some(), "a task is driven");
    // Slew left a quarter turn (7.5 s at ω), pay out 12.5 cm (2.5 s at
    // 5 cm/s), run the trolley out 11 cm (2.25 s): each key held as long as
    // its axis must travel, in frames of a quarter second.
    for (key, frames) in [(Key::A, 30), (Key::S, 10), (Key::E, 9)] {
        h.key_down(key);
        h.run_steps(frames);
        h.key_up(key);
        h.run_steps(1);
    }
    let mut steps = 0;
    while h.state().state.task.as_ref().unwrap().outcome().is_none() && steps < 60 {
        h.run_steps(1);
        steps += 1;
    }
    let st = &h.state().state;
    let o = st.task.as_ref().unwrap().outcome();
    let o = o.unwrap_or_else(|| {
        panic!(
            "not done: {:?}, t = {}, {:?}, {:?}",
            st.task.as_ref().unwrap().status(),
            st.time,
            st.history.commands(),
            st.history.exact_samples().last()
        )
    });
    assert!(o.arrival_sway <= 0.01 && o.time < 20.0, "{o:?}");
    assert_eq!(st.settings.task_best.get("task-paper"), Some(&o));
    assert!(st.message.as_ref().unwrap().0.contains("Task done"));
    snapshot(&mut h, "app_task_done");
}

/// The hook block and the wind in the app: the tower crane's container on
/// its hook block in a gusty wind, the hook drawn on its cable, both
/// tensions in the tension plot, the wind's work in the energy panel, its
/// speed in the wind plot, the windsock and the arrow at the tip, and
/// the sidebar's Hook block and Wind sections open with their rows.
#[test]
fn the_hook_block_and_the_wind_are_shown() {
    let scenario = slewsway::scenario::preset("tower-crane-wind").unwrap();
    let mut params = scenario.params("tower-crane-wind").unwrap();
    // The gust early, so that a few steps of the clock see it.
    params.wind.gust_start = 2.0;
    params.wind.gust_duration = 6.0;
    let mut plots = PlotToggles::NONE;
    plots.energy = true;
    plots.tension = true;
    plots.wind = true;
    let mut h = harness(AppOptions {
        start: StartUp {
            params: Some((params, Some("tower-crane-wind".to_string()))),
            display: vec![("plots", plots.list())],
            paused: true,
            ..StartUp::default()
        },
        ..AppOptions::default()
    });
    for _ in 0..6 {
        h.key_press_modifiers(Modifiers::SHIFT, Key::ArrowRight);
        h.run_steps(1);
    }
    h.run_steps(2);
    for name in ["wind work", "Hook mass m_h", "Mean wind V0"] {
        h.get_by_label(name);
    }
    snapshot(&mut h, "app_hook_wind");
}

/// Runs compared side by side: the open loop pinned, the controller
/// switched to LQR; the pinned run follows the same clock, its ghost is
/// named in the view's legend, it is a line in the plots, and its measures
/// stand beside the current run's.
#[test]
fn a_pinned_run_is_compared_with_the_current_one() {
    let scenario = slewsway::scenario::preset("feedback-stop").unwrap();
    let mut params = scenario.params("feedback-stop").unwrap();
    params.control.kind = slewsway::physics::ControllerKind::None;
    let mut plots = PlotToggles::NONE;
    plots.sway = true;
    plots.tension = true;
    let mut h = harness(AppOptions {
        start: StartUp {
            params: Some((params, Some("feedback-stop".to_string()))),
            display: vec![("plots", plots.list())],
            paused: true,
            ..StartUp::default()
        },
        ..AppOptions::default()
    });
    h.run_steps(1);
    click(&mut h, "Compare runs");
    click(&mut h, "Pin run");
    assert_eq!(h.state().state.pinned.runs().len(), 1);
    assert_eq!(h.state().state.pinned.runs()[0].name, "open loop");
    let mut lqr = params;
    lqr.control.kind = slewsway::physics::ControllerKind::Lqr;
    h.state_mut().state.set_params(lqr, None).unwrap();
    h.state_mut().state.time = 30.0;
    h.run_steps(3);
    let state = &h.state().state;
    let pinned = &state.pinned.runs()[0];
    assert!(pinned.history().recorded_until() >= 30.0);
    assert_eq!(
        pinned.params().control.kind,
        slewsway::physics::ControllerKind::None
    );
    // The open loop does not settle within the window; LQR does.
    assert_eq!(pinned.measures.unwrap().settle_time, None);
    assert!(state.info.measures.unwrap().settle_time.is_some());
    // Named in the view's legend and in the plots' legend.
    assert_eq!(h.query_all_by_label("pinned: open loop").count(), 2);
    h.get_by_label("settle (s)");
    snapshot(&mut h, "app_pinned");
}
