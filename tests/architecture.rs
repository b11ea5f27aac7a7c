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
            "format", "scene", "render", "app",
        ],
        "web" => &[
            "physics", "sim", "scenario", "settings", "report", "share", "choices", "palette",
            "format", "scene", "render", "app",
        ],
        _ => return None,
    })
}

/// The core: no egui, no eframe, no front end.
const CORE: &[&str] = &[
    "format", "physics", "palette", "choices", "render", "sim", "scenario", "settings", "report",
    "share", "scene",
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
