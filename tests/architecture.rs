//! The layer rule of `ARCHITECTURE.md`, checked on the source: every
//! `crate::module` a file of `src/` names in code (comments aside) must be
//! one its layer may use, and the core names neither egui nor eframe.
//!
//! physics ← sim ← scenario ← settings ← {report, share}; scene on physics,
//! sim, render; ui on the core; app on ui and the core; cli and web are
//! front ends over the core and app's entry point; only main.rs names cli.

use std::collections::BTreeSet;
use std::path::Path;

/// What each top-level module may use besides itself.
fn allowed(module: &str) -> Option<&'static [&'static str]> {
    Some(match module {
        "format" => &[],
        "physics" => &["format"],
        "palette" | "choices" => &["physics", "format"],
        "render" => &["format"],
        "sim" => &["physics", "format"],
        "scenario" => &["physics", "choices", "format"],
        "settings" => &["physics", "choices", "format", "scenario"],
        "report" => &["physics", "sim", "scenario", "format"],
        "share" => &["physics", "choices", "scenario", "settings", "format"],
        "scene" => &["physics", "sim", "render", "choices", "palette", "format"],
        "jobs" => &["physics", "sim", "scenario", "report", "format"],
        "picture" => &[
            "physics", "sim", "scene", "render", "choices", "settings", "format",
        ],
        "ui" => &[
            "physics", "sim", "scenario", "settings", "report", "share", "choices", "palette",
            "format", "scene", "render",
        ],
        "app" => &[
            "physics", "sim", "scenario", "settings", "report", "share", "choices", "palette",
            "format", "scene", "render", "ui",
        ],
        "cli" => &[
            "physics", "sim", "scenario", "settings", "report", "share", "choices", "palette",
            "format", "scene", "render", "jobs", "picture", "app",
        ],
        "web" => &[
            "physics", "sim", "scenario", "settings", "report", "share", "choices", "palette",
            "format", "scene", "render", "jobs", "picture", "app",
        ],
        _ => return None,
    })
}

/// The core: no egui, no eframe, no front end.
const CORE: &[&str] = &[
    "format", "physics", "palette", "choices", "render", "sim", "scenario", "settings", "report",
    "share", "scene", "jobs", "picture",
];

fn rust_files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for entry in std::fs::read_dir(dir).expect("src/ is readable") {
        let path = entry.expect("src/ is readable").path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The file's code without its comments (line comments are enough here).
fn code(text: &str) -> String {
    text.lines()
        .map(|l| match l.find("//") {
            Some(i) => &l[..i],
            None => l,
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// The top-level modules `code` names as `crate::NAME`.
fn named_modules(code: &str) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    let ident = |s: &str| -> String {
        s.trim_start()
            .chars()
            .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
            .collect()
    };
    for (i, _) in code.match_indices("crate::") {
        let rest = &code[i + "crate::".len()..];
        if let Some(group) = rest.strip_prefix('{') {
            // `crate::{a::X, b}`: the first name of each entry at depth 0.
            let mut depth = 0;
            let mut entry_start = true;
            for (j, c) in group.char_indices() {
                match c {
                    '{' => depth += 1,
                    '}' if depth == 0 => break,
                    '}' => depth -= 1,
                    ',' if depth == 0 => entry_start = true,
                    _ if entry_start && !c.is_whitespace() => {
                        out.insert(ident(&group[j..]));
                        entry_start = false;
                    }
                    _ => {}
                }
            }
        } else {
            out.insert(ident(rest));
        }
    }
    out.remove("");
    out
}

#[test]
fn every_module_uses_only_its_layers() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    let mut broken = Vec::new();
    for file in &files {
        let rel = file.strip_prefix(&src).unwrap();
        let first = rel
            .components()
            .next()
            .unwrap()
            .as_os_str()
            .to_string_lossy();
        let module = first.trim_end_matches(".rs").to_string();
        let text = code(&std::fs::read_to_string(file).unwrap());
        if module == "lib" {
            continue;
        }
        if module == "main" {
            assert!(
                !text.contains("crate::"),
                "main.rs is a binary: it names slewsway::"
            );
            continue;
        }
        let Some(may) = allowed(&module) else {
            panic!(
                "src/{} is in no layer; add it to ARCHITECTURE.md and this test",
                rel.display()
            );
        };
        for used in named_modules(&text) {
            if used != module && !may.contains(&used.as_str()) {
                broken.push(format!("src/{} uses crate::{used}", rel.display()));
            }
        }
        if CORE.contains(&module.as_str()) {
            for word in ["egui", "eframe", "winit"] {
                if text.contains(word) {
                    broken.push(format!("src/{} (core) names {word}", rel.display()));
                }
            }
        }
        if module != "render" && module != "ui" && module != "app" && module != "web" {
            // wgpu is the renderer's, the bridge's and the window's.
            if text.contains("wgpu::") {
                broken.push(format!("src/{} names wgpu", rel.display()));
            }
        }
    }
    assert!(
        broken.is_empty(),
        "layer rule broken:\n{}",
        broken.join("\n")
    );
}

#[test]
fn the_check_sees_a_broken_rule() {
    let sample = "use crate::physics::Params;\nuse crate::{sim::X, cli};\nfn f() { crate::ui::x(); } // crate::app";
    let named = named_modules(&code(sample));
    assert_eq!(
        named.into_iter().collect::<Vec<_>>(),
        ["cli", "physics", "sim", "ui"].map(String::from)
    );
    assert!(!allowed("physics").unwrap().contains(&"ui"));
}

/// The layers inside `src/physics`, from the bottom up: a file may use
/// files of its own layer or below, never above, and no files may reach
/// each other in a circle (ARCHITECTURE.md, "physics").
const PHYSICS_LAYERS: &[&[&str]] = &[
    // Plain data and geometry.
    &["kinematics", "frames", "sample", "wind_field"],
    // Input shapers as impulses and the LQR's design: pure formulas.
    &["shaper", "lqr"],
    // The crane and its validation, the trapezoidal move, the paper's
    // analytic solution; the task's zone (its ranges are `Limits`).
    &["params", "moves", "linear", "task"],
    // Operator command tracks through the rate limiter; the sway sensor.
    &["operator", "sensor"],
    // The motions a run follows, shaped, and the wind it blows in; the
    // controllers and their loop.
    &["motions", "air", "control"],
    // The equations of motion: the single pendulum, the hook block.
    &["dynamics"],
    &["hook"],
    // The integrator: the method, the step size, the two steps, the model.
    &[
        "gauss_legendre",
        "linalg",
        "stage_solver",
        "step_size",
        "paper_step",
        "general_step",
        "exact",
    ],
    // Analyses that simulate.
    &["antisway", "sweep"],
];

/// The files of `src/physics` that `code` names (`super::x`,
/// `crate::physics::x`, and the names inside `super::{...}` groups).
fn physics_modules_named(code: &str, files: &BTreeSet<String>) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    for prefix in ["super::", "crate::physics::"] {
        for (i, _) in code.match_indices(prefix) {
            let rest = &code[i + prefix.len()..];
            let names: Vec<&str> = match rest.strip_prefix('{') {
                Some(group) => group[..group.find('}').unwrap_or(group.len())]
                    .split(',')
                    .map(|e| e.trim().split("::").next().unwrap_or(""))
                    .collect(),
                None => vec![rest
                    .split(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
                    .next()
                    .unwrap_or("")],
            };
            for n in names {
                if files.contains(n) {
                    out.insert(n.to_string());
                }
            }
        }
    }
    out
}

/// Each physics file and the physics files it uses.
fn physics_graph() -> Vec<(String, BTreeSet<String>)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("src/physics");
    let mut paths = Vec::new();
    rust_files(&dir, &mut paths);
    let stem = |p: &Path| p.file_stem().expect("a file").to_string_lossy().to_string();
    let files: BTreeSet<String> = paths.iter().map(|p| stem(p)).collect();
    paths
        .iter()
        .filter(|p| stem(p) != "mod")
        .map(|p| {
            let text = code(&std::fs::read_to_string(p).expect("src/physics is readable"));
            let mut used = physics_modules_named(&text, &files);
            used.remove(&stem(p));
            used.remove("mod");
            (stem(p), used)
        })
        .collect()
}

fn layer_of(file: &str) -> Option<usize> {
    PHYSICS_LAYERS.iter().position(|l| l.contains(&file))
}

/// The files of `graph` that reach themselves through their imports.
fn circles(graph: &[(String, BTreeSet<String>)]) -> Vec<String> {
    fn reaches(
        graph: &[(String, BTreeSet<String>)],
        from: &str,
        to: &str,
        seen: &mut BTreeSet<String>,
    ) -> bool {
        let Some((_, next)) = graph.iter().find(|(f, _)| f == from) else {
            return false;
        };
        next.iter()
            .any(|n| n == to || (seen.insert(n.clone()) && reaches(graph, n, to, seen)))
    }
    graph
        .iter()
        .filter(|(f, _)| reaches(graph, f, f, &mut BTreeSet::new()))
        .map(|(f, _)| f.clone())
        .collect()
}

#[test]
fn physics_files_import_one_way() {
    let graph = physics_graph();
    let mut broken = Vec::new();
    for (file, used) in &graph {
        let Some(mine) = layer_of(file) else {
            broken.push(format!(
                "src/physics/{file}.rs is in no layer: add it to PHYSICS_LAYERS and ARCHITECTURE.md"
            ));
            continue;
        };
        for u in used {
            if layer_of(u).is_some_and(|theirs| theirs > mine) {
                broken.push(format!("src/physics/{file}.rs uses {u}, a layer above it"));
            }
        }
    }
    let circle = circles(&graph);
    assert!(circle.is_empty(), "physics files in a circle: {circle:?}");
    assert!(broken.is_empty(), "{}", broken.join("\n"));
}

#[test]
fn the_physics_check_sees_a_circle_and_an_upward_import() {
    let files: BTreeSet<String> = ["shaper", "moves", "antisway"]
        .map(String::from)
        .into_iter()
        .collect();
    let named = physics_modules_named(
        &code("use super::{moves::Trapezoid, antisway};\nfn f() { crate::physics::shaper::x(); } // super::zz"),
        &files,
    );
    assert_eq!(
        named.into_iter().collect::<Vec<_>>(),
        ["antisway", "moves", "shaper"]
    );
    let set = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<BTreeSet<_>>();
    let graph = vec![
        ("moves".to_string(), set(&["shaper"])),
        ("shaper".to_string(), set(&["moves"])),
        ("antisway".to_string(), set(&["moves"])),
    ];
    assert_eq!(circles(&graph), ["moves", "shaper"]);
    assert!(layer_of("shaper") < layer_of("moves"));
}

/// The Python package's crate (python/) is a front end over the core: it
/// names only core modules of slewsway, never another front end (cli, app,
/// ui, web).
#[test]
fn the_python_package_uses_only_the_core() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("python/src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    assert!(!files.is_empty(), "python/src has the package's crate");
    let mut broken = Vec::new();
    for file in &files {
        let text = code(&std::fs::read_to_string(file).unwrap()).replace("slewsway::", "crate::");
        for used in named_modules(&text) {
            if !CORE.contains(&used.as_str()) {
                broken.push(format!("{} uses slewsway::{used}", file.display()));
            }
        }
    }
    assert!(
        broken.is_empty(),
        "front end rule broken:\n{}",
        broken.join("\n")
    );
}
