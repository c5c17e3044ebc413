//! Every character the figures and the workbench can draw has a glyph in the bundled fonts
//! (issue 22: a figure title drew a missing-glyph box where its text had an arrow).
//!
//! The strings are the string literals of the source files that produce drawn text: the figure
//! code and the animation captions (drawn with egui's Ubuntu Light alone, `render::font`), and
//! the workbench's panels and the metrics table (drawn by egui's proportional fonts as this
//! build configures them: Ubuntu Light and egui's icon subset; its emoji fonts are not enabled,
//! and Hack serves monospace text only, so it is not counted). The dynamic parts of those strings are numbers and
//! names (ASCII), so the literals hold every character that can be drawn.
#![cfg(feature = "gui")]

use ab_glyph::{Font, FontRef};
use std::path::{Path, PathBuf};

/// The string literals of a Rust source file (plain and raw; comments skipped), with the line of
/// each.
fn string_literals(src: &str) -> Vec<(usize, String)> {
    let b: Vec<char> = src.chars().collect();
    let (mut i, mut line, mut out) = (0, 1, Vec::new());
    while i < b.len() {
        let c = b[i];
        if c == '\n' {
            line += 1;
            i += 1;
        } else if c == '/' && b.get(i + 1) == Some(&'/') {
            while i < b.len() && b[i] != '\n' {
                i += 1;
            }
        } else if c == '/' && b.get(i + 1) == Some(&'*') {
            while i + 1 < b.len() && !(b[i] == '*' && b[i + 1] == '/') {
                line += (b[i] == '\n') as usize;
                i += 1;
            }
            i += 2;
        } else if c == '\'' {
            // A char literal ('x', '\n', '\u{..}') or a lifetime ('a): skip either.
            let close = (i + 2..(i + 12).min(b.len())).find(|&k| b[k] == '\'');
            match close {
                Some(k) if b[i + 1] != '\'' && (k == i + 2 || b[i + 1] == '\\') => i = k + 1,
                _ => i += 1,
            }
        } else if c == 'r' && matches!(b.get(i + 1), Some('"') | Some('#')) && !prev_ident(&b, i) {
            let mut k = i + 1;
            let mut hashes = 0;
            while b.get(k) == Some(&'#') {
                hashes += 1;
                k += 1;
            }
            if b.get(k) != Some(&'"') {
                i += 1;
                continue;
            }
            let start = k + 1;
            let mut j = start;
            loop {
                if j >= b.len() {
                    break;
                }
                if b[j] == '"' && (0..hashes).all(|h| b.get(j + 1 + h) == Some(&'#')) {
                    break;
                }
                j += 1;
            }
            let s: String = b[start..j.min(b.len())].iter().collect();
            out.push((line, s.clone()));
            line += s.matches('\n').count();
            i = j + 1 + hashes;
        } else if c == '"' {
            let mut j = i + 1;
            let mut s = String::new();
            while j < b.len() && b[j] != '"' {
                if b[j] == '\\' {
                    j += 1;
                    if b.get(j) == Some(&'\n') {
                        line += 1;
                    }
                } else {
                    s.push(b[j]);
                }
                j += 1;
            }
            out.push((line, s.clone()));
            line += s.matches('\n').count();
            i = j + 1;
        } else {
            i += 1;
        }
    }
    out
}

fn prev_ident(b: &[char], i: usize) -> bool {
    i > 0 && (b[i - 1].is_alphanumeric() || b[i - 1] == '_')
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") && !p.to_string_lossy().contains("test")
        {
            out.push(p);
        }
    }
}

/// Characters of the literals in `paths` that none of `fonts` has a glyph for, as
/// "file:line: 'c' (U+XXXX) in \"…\"".
fn missing(paths: &[&str], fonts: &[&[u8]]) -> Vec<String> {
    let fonts: Vec<FontRef> = fonts
        .iter()
        .map(|f| FontRef::try_from_slice(f).unwrap())
        .collect();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    for p in paths {
        let p = root.join(p);
        if p.is_dir() {
            rust_files(&p, &mut files);
        } else {
            files.push(p);
        }
    }
    assert!(files.len() >= paths.len(), "{files:?}");
    let mut out = Vec::new();
    let mut checked = 0;
    for f in &files {
        let src = std::fs::read_to_string(f).unwrap();
        for (line, s) in string_literals(&src) {
            for c in s.chars().filter(|c| !c.is_ascii()) {
                checked += 1;
                if !fonts.iter().any(|font| font.glyph_id(c).0 != 0) {
                    out.push(format!(
                        "{}:{line}: '{c}' (U+{:04X}) in {s:?}",
                        f.strip_prefix(root).unwrap().display(),
                        c as u32
                    ));
                }
            }
        }
    }
    assert!(
        checked > 20,
        "only {checked} non-ASCII characters seen: the scan is broken"
    );
    out
}

#[test]
fn the_lexer_finds_literals_and_skips_comments() {
    let src = "// \"no\" →\nlet a = \"x → y\"; let c = '\"'; let r = r#\"raw \"σ\"\"#; fn f<'a>() {}\n/* \"not\" */ \"last\"";
    let got: Vec<String> = string_literals(src).into_iter().map(|x| x.1).collect();
    assert_eq!(got, ["x → y", "raw \"σ\"", "last"]);
}

#[test]
fn every_figure_string_has_a_glyph_in_the_figure_font() {
    let bad = missing(
        &["src/cli/figures", "src/render/animation", "src/metrics.rs"],
        &[epaint_default_fonts::UBUNTU_LIGHT],
    );
    assert!(
        bad.is_empty(),
        "no glyph in the figures' font:\n{}",
        bad.join("\n")
    );
}

#[test]
fn every_workbench_string_has_a_glyph_in_eguis_fonts() {
    let bad = missing(
        &["src/workbench", "src/metrics.rs"],
        &[
            epaint_default_fonts::UBUNTU_LIGHT,
            epaint_default_fonts::EGUI_ICONS,
        ],
    );
    assert!(
        bad.is_empty(),
        "no glyph in egui's fonts:\n{}",
        bad.join("\n")
    );
}

/// The check itself can fail: the arrow that issue 22 found is not in Ubuntu Light.
#[test]
fn an_arrow_has_no_glyph_in_ubuntu_light() {
    let f = FontRef::try_from_slice(epaint_default_fonts::UBUNTU_LIGHT).unwrap();
    assert_eq!(f.glyph_id('→').0, 0);
    assert_ne!(f.glyph_id('σ').0, 0);
}
