//! The editor's modules import each other without a circle: `app.rs` uses the panels, and no panel
//! uses `app` (only `apply.rs`, which adds the command handling to the app, does).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// `module -> modules of src/ui it names through super::`, for the files directly in src/ui.
fn ui_imports() -> BTreeMap<String, BTreeSet<String>> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("src/ui");
    let mut modules = BTreeMap::new();
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "rs") {
            continue;
        }
        let name = path.file_stem().unwrap().to_string_lossy().into_owned();
        let text = std::fs::read_to_string(&path).unwrap();
        // Unit tests may use anything.
        let code = text.split("#[cfg(test)]").next().unwrap_or_default();
        let mut uses = BTreeSet::new();
        for (i, _) in code.match_indices("super::") {
            let rest = &code[i + "super::".len()..];
            let used: String = rest
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                .collect();
            if !used.is_empty() && used != name && rest[used.len()..].starts_with("::") {
                uses.insert(used);
            }
        }
        modules.insert(name, uses);
    }
    modules
}

#[test]
fn no_panel_imports_the_app_and_there_is_no_import_circle() {
    let modules = ui_imports();
    assert!(modules.contains_key("app") && modules.contains_key("regions"));
    for (module, uses) in &modules {
        if module != "apply" {
            assert!(!uses.contains("app"), "src/ui/{module}.rs imports app");
        }
    }
    // Depth-first search for a circle among the modules.
    fn visit(
        m: &str,
        modules: &BTreeMap<String, BTreeSet<String>>,
        stack: &mut Vec<String>,
        done: &mut BTreeSet<String>,
    ) {
        if done.contains(m) {
            return;
        }
        if let Some(at) = stack.iter().position(|x| x == m) {
            panic!("import circle: {} -> {m}", stack[at..].join(" -> "));
        }
        stack.push(m.to_owned());
        for next in modules.get(m).into_iter().flatten() {
            visit(next, modules, stack, done);
        }
        stack.pop();
        done.insert(m.to_owned());
    }
    let mut done = BTreeSet::new();
    for module in modules.keys() {
        visit(module, &modules, &mut Vec::new(), &mut done);
    }
}
