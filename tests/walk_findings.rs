//! The guide's walk findings table is what `scripts/walk_findings.sh` prints today (issue 19's
//! findings, issue 22's "output checked where the text claims something"): the script runs the
//! 40 walks with the binary this test suite built and every row it prints must appear, verbatim,
//! in `docs/guide/findings.md`. Needs bash and python3 (the script's table); skipped with a line
//! saying so where either is missing.

use std::path::Path;
use std::process::Command;

#[test]
fn the_guides_walk_table_is_the_scripts_output() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    for tool in ["bash", "python3"] {
        if Command::new(tool).arg("--version").output().is_err() {
            eprintln!("SKIPPED: {tool} is not installed");
            return;
        }
    }
    let bin = env!("CARGO_BIN_EXE_halfstep");
    let out = Command::new("bash")
        .current_dir(root)
        .arg("scripts/walk_findings.sh")
        .arg(bin)
        .output()
        .expect("runs the script");
    assert!(
        out.status.success(),
        "walk_findings.sh failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let table = String::from_utf8(out.stdout).unwrap();
    let rows: Vec<&str> = table.lines().filter(|l| l.starts_with('|')).collect();
    assert_eq!(rows.len(), 11, "header, rule and 9 rows:\n{table}");
    let guide = std::fs::read_to_string(root.join("docs/guide/findings.md")).unwrap();
    let missing: Vec<&&str> = rows.iter().filter(|r| !guide.contains(**r)).collect();
    assert!(
        missing.is_empty(),
        "rows of scripts/walk_findings.sh not in docs/guide/findings.md (rerun it and update the table):\n{}",
        missing
            .iter()
            .map(|r| r.to_string())
            .collect::<Vec<_>>()
            .join("\n")
    );
}
