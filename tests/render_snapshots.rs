//! Screenshot regression tests: `slewsway render --deterministic` (no MSAA) at
//! 480×270, compared with the PNGs in `tests/snapshots/`.
//!
//! * `UPDATE_SNAPSHOTS=1 cargo test --test render_snapshots` rewrites them.
//! * A failing comparison writes `<name>.actual.png` and `<name>.diff.png`
//!   next to the snapshot (git ignores both); the diff shows the snapshot
//!   dimmed, with every pixel over the tolerance in red.
//! * Without a graphics adapter these tests FAIL (exit code 3 from the CLI,
//!   with the message saying what to install): a skipped screenshot test is
//!   not a passing one. On Debian/Ubuntu: `apt-get install mesa-vulkan-drivers`.
//!
//! The snapshots were made on Mesa's lavapipe (Vulkan on the CPU), where a
//! deterministic frame is the same bytes on every run, debug or release.

use slewsway::render::RgbaImage;
use std::path::{Path, PathBuf};
use std::process::Command;

/// A pixel counts as different when any channel differs by more than this
/// (out of 255). 4 absorbs last-bit differences in shading and in the shader's
/// sRGB encoding (`pow`) between Mesa/LLVM versions or GPUs, while a colour
/// change, a lighting change or a moved object differs by far more.
const CHANNEL_TOLERANCE: u8 = 4;

/// How many pixels may differ (0.05 % of 480×270 = 129,600): room for a few
/// edge pixels whose coverage flips when another rasteriser rounds a vertex
/// differently. Anything a reader would notice changes more: the 2-px cable
/// alone covers some 150 pixels, the payload 250, a line of label text 400.
const MAX_DIFFERENT_PIXELS: usize = 64;

const SIZE: [&str; 4] = ["--width", "480", "--height", "270"];

fn snapshot_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/snapshots")
}

/// Runs `slewsway render … --deterministic` at the snapshot size; the image it wrote.
fn render(name: &str, args: &[&str]) -> RgbaImage {
    let dir = tempfile::tempdir().expect("temporary directory");
    let out = dir.path().join(format!("{name}.png"));
    let output = Command::new(env!("CARGO_BIN_EXE_slewsway"))
        .arg("render")
        .args(args)
        .args(SIZE)
        .arg("--deterministic")
        .arg("--out")
        .arg(&out)
        .env("XDG_RUNTIME_DIR", std::env::temp_dir())
        .output()
        .expect("the slewsway binary runs");
    assert!(
        output.status.success(),
        "`slewsway render {}` failed with {}: {}",
        args.join(" "),
        output.status,
        String::from_utf8_lossy(&output.stderr).trim()
    );
    RgbaImage::load_png(&out).expect("the PNG it wrote reads back")
}

/// Pixels over the tolerance, and the largest channel difference.
fn compare(a: &RgbaImage, b: &RgbaImage) -> (Vec<bool>, usize, u8) {
    let mut worst = 0;
    let mask: Vec<bool> = a
        .rgba
        .chunks_exact(4)
        .zip(b.rgba.chunks_exact(4))
        .map(|(p, q)| {
            let d = (0..3).map(|i| p[i].abs_diff(q[i])).max().unwrap_or(0);
            worst = worst.max(d);
            d > CHANNEL_TOLERANCE
        })
        .collect();
    let count = mask.iter().filter(|m| **m).count();
    (mask, count, worst)
}

/// The snapshot dimmed, with the differing pixels in red.
fn diff_image(expected: &RgbaImage, mask: &[bool]) -> RgbaImage {
    let rgba = expected
        .rgba
        .chunks_exact(4)
        .zip(mask)
        .flat_map(|(p, &bad)| {
            if bad {
                [255, 0, 0, 255]
            } else {
                let g = ((u32::from(p[0]) + u32::from(p[1]) + u32::from(p[2])) / 6) as u8 + 100;
                [g, g, g, 255]
            }
        })
        .collect();
    RgbaImage {
        width: expected.width,
        height: expected.height,
        rgba,
    }
}

fn check_snapshot(name: &str, args: &[&str]) {
    let actual = render(name, args);
    let dir = snapshot_dir();
    let expected_path = dir.join(format!("{name}.png"));
    let actual_path = dir.join(format!("{name}.actual.png"));
    let diff_path = dir.join(format!("{name}.diff.png"));
    let _ = std::fs::remove_file(&actual_path);
    let _ = std::fs::remove_file(&diff_path);
    if std::env::var_os("UPDATE_SNAPSHOTS").is_some_and(|v| v == "1") {
        std::fs::create_dir_all(&dir).expect("snapshot directory");
        actual.save_png(&expected_path).expect("snapshot written");
        return;
    }
    let expected = match RgbaImage::load_png(&expected_path) {
        Ok(image) => image,
        Err(e) => {
            actual.save_png(&actual_path).expect("actual image written");
            panic!(
                "no usable snapshot {name} ({e}); the new image is {}; run with UPDATE_SNAPSHOTS=1 to accept it",
                actual_path.display()
            );
        }
    };
    if (expected.width, expected.height) != (actual.width, actual.height) {
        actual.save_png(&actual_path).expect("actual image written");
        panic!(
            "{name}: the image is {}×{}, the snapshot {}×{}; see {}",
            actual.width,
            actual.height,
            expected.width,
            expected.height,
            actual_path.display()
        );
    }
    let (mask, count, worst) = compare(&expected, &actual);
    if count > MAX_DIFFERENT_PIXELS {
        actual.save_png(&actual_path).expect("actual image written");
        diff_image(&expected, &mask)
            .save_png(&diff_path)
            .expect("diff image written");
        panic!(
            "{name}: {count} pixels differ from the snapshot by more than {CHANNEL_TOLERANCE}/255 \
             (at most {MAX_DIFFERENT_PIXELS} may; largest difference {worst}/255); see {} and {}, \
             or run with UPDATE_SNAPSHOTS=1 if the change is intended",
            actual_path.display(),
            diff_path.display()
        );
    }
}

#[test]
fn inertial_view_paper_preset_at_15_s() {
    check_snapshot(
        "inertial_paper_t15",
        &["--preset", "paper", "--time", "15", "--view", "inertial"],
    );
}

#[test]
fn boom_view_paper_preset_at_15_s() {
    check_snapshot(
        "boom_paper_t15",
        &["--preset", "paper", "--time", "15", "--view", "boom"],
    );
}

#[test]
fn top_view_paper_preset_at_15_s() {
    check_snapshot(
        "top_paper_t15",
        &["--preset", "paper", "--time", "15", "--view", "top"],
    );
}

#[test]
fn top_view_paper_preset_exaggerated() {
    check_snapshot(
        "top_paper_t15_x10",
        &[
            "--preset",
            "paper",
            "--time",
            "15",
            "--view",
            "top",
            "--exaggerate",
            "10",
        ],
    );
}

#[test]
fn inertial_view_after_the_stop_exaggerated() {
    check_snapshot(
        "inertial_stop180_t22_x10",
        &[
            "--preset",
            "stop-at-180",
            "--time",
            "22",
            "--view",
            "inertial",
            "--exaggerate",
            "10",
        ],
    );
}

#[test]
fn boom_view_after_the_stop_without_trails() {
    check_snapshot(
        "boom_stop180_t22_no_trails",
        &[
            "--preset",
            "stop-at-180",
            "--time",
            "22",
            "--view",
            "boom",
            "--trails",
            "off",
        ],
    );
}

#[test]
fn both_models_overlaid() {
    check_snapshot(
        "inertial_both_models_t15_x10",
        &[
            "--preset",
            "paper",
            "--time",
            "15",
            "--model",
            "both",
            "--exaggerate",
            "10",
        ],
    );
}

#[test]
fn short_cable_is_framed() {
    check_snapshot(
        "inertial_short_cable_t15",
        &[
            "--preset", "paper", "--length", "0.05", "--time", "15", "--view", "inertial",
        ],
    );
}

#[test]
fn long_boom_is_framed() {
    check_snapshot(
        "boom_long_boom_t15",
        &[
            "--preset", "paper", "--radius", "20", "--time", "15", "--view", "boom",
        ],
    );
}

/// Each crane model in each camera, late in the run (the boom past 90°),
/// and Fig. 1's annotations on both models.
#[test]
fn each_crane_model_in_each_camera_and_annotated() {
    for (model, preset, time, sway) in [
        ("lab", "stop-at-180", "22", "5"),
        ("tower", "tower-crane", "70", "3"),
    ] {
        for view in ["inertial", "boom", "top", "follow", "cab", "hook"] {
            check_snapshot(
                &format!("{model}_{view}"),
                &[
                    "--preset",
                    preset,
                    "--crane",
                    model,
                    "--time",
                    time,
                    "--view",
                    view,
                    "--exaggerate",
                    sway,
                ],
            );
        }
        check_snapshot(
            &format!("{model}_annotated"),
            &[
                "--preset",
                preset,
                "--crane",
                model,
                "--time",
                "4.28",
                "--view",
                "inertial",
                "--exaggerate",
                sway,
                "--annotate",
            ],
        );
    }
}
