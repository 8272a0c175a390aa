//! The library's layers (docs/architecture.md): a module imports from its own layer or below,
//! never above. Perception (`grasp`, `nets`, `sensor`) therefore cannot reach the trial's
//! judging code or the simulator's truth beyond what it is handed, and there are no import
//! cycles between the top-level modules.
use std::path::Path;

/// Top-level modules by layer, lowest first.
const LAYERS: &[&[&str]] = &[
    &["mujoco", "os", "fingerprint", "faults", "files"],
    &["robot", "assets"],
    &["control", "tools", "sensor", "images"],
    &["scenes"],
    &["grasp"],
    &["nets"],
    &["trial"],
    &["batch", "dataset", "training", "bench"],
    &["benchmark"],
    &["cli"],
];

fn layer_of(module: &str) -> Option<usize> {
    LAYERS.iter().position(|l| l.contains(&module))
}

/// The top-level modules a source file names as `crate::NAME`, outside comments and its unit
/// tests.
fn imports(text: &str) -> Vec<String> {
    let code: String = text
        .split("#[cfg(test)]\nmod tests")
        .next()
        .unwrap_or("")
        .lines()
        .map(|l| l.split("//").next().unwrap_or(""))
        .collect::<Vec<_>>()
        .join("\n");
    let mut out = Vec::new();
    for (i, _) in code.match_indices("crate::") {
        let name: String = code[i + 7..].chars().take_while(|c| c.is_ascii_alphanumeric() || *c == '_').collect();
        if !name.is_empty() && !out.contains(&name) {
            out.push(name);
        }
    }
    out
}

fn files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

#[test]
fn no_module_imports_from_a_layer_above_it() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut all = Vec::new();
    files(&src, &mut all);
    let mut violations = Vec::new();
    for p in &all {
        let rel = p.strip_prefix(&src).unwrap();
        let top = rel.components().next().unwrap().as_os_str().to_string_lossy().trim_end_matches(".rs").to_string();
        if top == "lib" || top == "main" {
            continue;
        }
        let own = layer_of(&top).unwrap_or_else(|| panic!("src/{}: module '{top}' is in no layer of this test", rel.display()));
        for m in imports(&std::fs::read_to_string(p).unwrap()) {
            let theirs = layer_of(&m).unwrap_or_else(|| panic!("src/{}: imports 'crate::{m}', which is in no layer", rel.display()));
            if theirs > own {
                violations.push(format!("src/{} ({top}) imports crate::{m}", rel.display()));
            }
        }
    }
    assert!(violations.is_empty(), "upward imports:\n{}", violations.join("\n"));
}

#[test]
fn the_scan_sees_imports_and_skips_comments() {
    let text = "use crate::grasp::maps;\n// crate::cli in a comment\nfn f() { crate::nets::x(); }\n#[cfg(test)]\nmod tests {\n use crate::batch;\n}\n";
    assert_eq!(imports(text), ["grasp", "nets"]);
}
