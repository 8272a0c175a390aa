//! The closed-loop tables in the README and docs are generated from committed results: every
//! `<!-- table: PATH… -->` block must equal what `sim report --markdown-table PATH…` prints
//! (`make tables` rewrites them).
use std::path::{Path, PathBuf};
use std::process::Command;

use graspsim::benchmark::tables;

const SIM: &str = env!("CARGO_BIN_EXE_sim");

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn docs() -> Vec<PathBuf> {
    let mut d = vec![root().join("README.md")];
    for e in std::fs::read_dir(root().join("docs")).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "md") {
            d.push(p);
        }
    }
    d
}

#[test]
fn tables_in_the_readme_and_docs_match_the_committed_results() {
    std::env::set_current_dir(root()).unwrap();
    let mut blocks = 0;
    for doc in docs() {
        for b in tables::refresh(&doc, false).unwrap_or_else(|e| panic!("{e}")) {
            assert!(!b.stale, "{}:{}: the table from {} is stale: run `make tables`", doc.display(), b.line, b.args);
            blocks += 1;
        }
    }
    assert!(blocks >= 1, "no table blocks in the README or docs");
}

#[test]
fn a_stale_block_is_found_and_rewritten_to_what_sim_report_prints() {
    std::env::set_current_dir(root()).unwrap();
    let dir = std::env::temp_dir().join(format!("graspsim-tables-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let doc = dir.join("doc.md");
    std::fs::write(&doc, "# t\n\n<!-- table: results/standard-smoke -->\n| old | table |\n<!-- /table -->\ntail\n").unwrap();
    let b = tables::refresh(&doc, false).unwrap();
    assert!(b.len() == 1 && b[0].stale && b[0].line == 3, "{b:?}");
    let check = Command::new(SIM).args(["tables", "--check"]).arg(&doc).output().unwrap();
    assert!(!check.status.success());
    let err = String::from_utf8_lossy(&check.stderr);
    assert!(err.trim().lines().count() == 1 && err.contains("doc.md:3"), "{err}");

    let out = Command::new(SIM).args(["tables"]).arg(&doc).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let printed = Command::new(SIM).args(["report", "--markdown-table", "results/standard-smoke"]).output().unwrap();
    assert!(printed.status.success(), "{}", String::from_utf8_lossy(&printed.stderr));
    let want = format!("# t\n\n<!-- table: results/standard-smoke -->\n{}<!-- /table -->\ntail\n", String::from_utf8_lossy(&printed.stdout));
    assert_eq!(std::fs::read_to_string(&doc).unwrap(), want);
    assert!(tables::refresh(&doc, false).unwrap().iter().all(|b| !b.stale));

    std::fs::write(&doc, "<!-- table: results/standard-smoke -->\nno end\n").unwrap();
    let e = tables::refresh(&doc, false).unwrap_err();
    assert!(e.contains("doc.md:1") && e.contains("<!-- /table -->"), "{e}");
}
