//! The house's layering: each top-level module of `src/` may import only the modules below it (the
//! README's ARCHITECTURE table), and the math core stays pure: no GUI, GPU, file-format or dialog
//! crates, no file or process I/O. Test modules (`#[cfg(test)]` and what follows it) are exempt: a
//! unit test may build its input with a higher layer.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::{Path, PathBuf};

/// Every module of `src/` with the `crate::` modules its production code may name. Keep in sync
/// with the ARCHITECTURE section of the README.
const ALLOWED: &[(&str, &[&str])] = &[
    ("interp", &[]),
    ("fileio", &[]),
    ("mesh", &["interp", "fileio"]),
    ("rig", &["interp", "mesh", "fileio"]),
    ("demo", &["interp", "mesh", "rig", "fileio"]),
    ("gpu", &["interp", "mesh"]),
    ("ui", &["interp", "mesh", "rig", "demo", "gpu", "fileio"]),
    (
        "cli",
        &["interp", "mesh", "rig", "demo", "gpu", "fileio", "ui"],
    ),
];

/// What the pure math core never names, in code (comments are ignored).
const IMPURE: &[&str] = &[
    "egui",
    "eframe",
    "wgpu",
    "gltf",
    "rfd",
    "ufbx",
    "image::",
    "std::fs",
    "std::io",
    "std::net",
    "std::process",
    "std::env",
    "File::",
    "println!",
    "eprintln!",
];

fn rust_files(path: &Path, out: &mut Vec<PathBuf>) {
    if path.is_dir() {
        for entry in std::fs::read_dir(path).unwrap() {
            rust_files(&entry.unwrap().path(), out);
        }
    } else if path.extension().is_some_and(|e| e == "rs") {
        out.push(path.to_path_buf());
    }
}

/// The production code of a file, line by line: everything before its first `#[cfg(test)]`, with
/// line comments removed.
fn code_lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    text.lines()
        .enumerate()
        .take_while(|(_, line)| line.trim() != "#[cfg(test)]")
        .map(|(n, line)| (n + 1, line.split("//").next().unwrap_or("")))
}

/// The layering violations in one file of module `module`: each `crate::X` that the table does not
/// allow, and for `interp` each impure name.
fn violations(module: &str, file: &str, text: &str) -> Vec<String> {
    let allowed = ALLOWED
        .iter()
        .find(|(m, _)| *m == module)
        .map(|(_, a)| *a)
        .unwrap_or_else(|| panic!("module {module} is missing from the layering table"));
    let mut found = Vec::new();
    for (number, code) in code_lines(text) {
        for (at, _) in code.match_indices("crate::") {
            let target: String = code[at + "crate::".len()..]
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                .collect();
            if target != module && !allowed.contains(&target.as_str()) {
                found.push(format!("{file}:{number}: {module} imports crate::{target}"));
            }
        }
        if module == "interp" {
            for word in IMPURE {
                if code.contains(word) {
                    found.push(format!("{file}:{number}: interp names {word}"));
                }
            }
        }
    }
    found
}

#[test]
fn every_module_imports_only_the_layers_below_it() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut all = Vec::new();
    let mut modules = std::collections::BTreeSet::new();
    for entry in std::fs::read_dir(&src).unwrap() {
        let path = entry.unwrap().path();
        let Some(stem) = path.file_stem().and_then(|s| s.to_str()) else {
            continue;
        };
        if stem == "lib" || stem == "main" {
            continue;
        }
        // `src/x.rs` and `src/x/` are both module `x`: each is scanned as its own entry.
        let mut files = Vec::new();
        rust_files(&path, &mut files);
        modules.insert(stem.to_owned());
        for file in files {
            let text = std::fs::read_to_string(&file).unwrap();
            all.extend(violations(stem, &file.display().to_string(), &text));
        }
    }
    assert!(
        modules.len() >= ALLOWED.len(),
        "src/ modules not found: {modules:?}"
    );
    assert!(all.is_empty(), "layering violations:\n{}", all.join("\n"));
}

#[test]
fn an_upward_import_is_caught() {
    let text = "use crate::interp::Weights;\nuse crate::ui::EditorApp;\n";
    assert_eq!(
        violations("mesh", "x.rs", text),
        ["x.rs:2: mesh imports crate::ui"]
    );
    assert_eq!(
        violations(
            "interp",
            "y.rs",
            "let f = std::fs::read(p); // std::io in a comment\n"
        ),
        ["y.rs:1: interp names std::fs"]
    );
}

#[test]
fn test_modules_may_use_higher_layers() {
    let text = "use crate::mesh::Mesh;\n#[cfg(test)]\nmod tests {\n    use crate::demo::demo_project;\n}\n";
    assert!(violations("rig", "z.rs", text).is_empty());
}
