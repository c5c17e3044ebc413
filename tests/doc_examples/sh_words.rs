//! Where the shell commands of the docs are (```` ```sh ```` blocks, backticked prose spans)
//! and how one line splits into simple commands and words (quotes, `\`, `#` comments,
//! `&&`/`||`/`;`/`|`, redirections). The checks are in `sh.rs`.

/// One command line of the docs: a logical line of an sh block (continuations joined) or one
/// backticked span of the prose.
#[derive(Debug, Clone, PartialEq)]
pub struct ShLine {
    pub file: String,
    /// Where it starts (1-based).
    pub line: usize,
    /// The line of its block's opening fence (0 for prose): `cd` holds within one block.
    pub block: usize,
    pub text: String,
    pub prose: bool,
}

/// The fence languages whose lines are shell commands.
pub const SH_LANGS: [&str; 3] = ["sh", "bash", "shell"];

/// The lines of the sh blocks of one Markdown text, and the problems of its fences (a fence
/// without a language is refused: it would escape every check).
pub fn sh_lines_of(text: &str, file: &str) -> (Vec<ShLine>, Vec<String>) {
    let mut out = Vec::new();
    let mut errors = Vec::new();
    // `Some(opening line)` inside a fence; `sh` says whether its lines are kept.
    let mut fence: Option<usize> = None;
    let mut sh = false;
    let mut pending: Option<ShLine> = None;
    for (i, line) in text.lines().enumerate() {
        let t = line.trim_start();
        if let Some(info) = t.strip_prefix("```") {
            if fence.take().is_some() {
                out.extend(pending.take());
                continue;
            }
            let info = info.trim();
            if info.is_empty() {
                errors.push(format!(
                    "{file}:{}: a fence without a language (mark it sh, console, text, …)",
                    i + 1
                ));
            }
            fence = Some(i + 1);
            sh = SH_LANGS.contains(&info);
            continue;
        }
        let Some(block) = fence.filter(|_| sh) else {
            continue;
        };
        let l = pending.get_or_insert_with(|| ShLine {
            file: file.to_string(),
            line: i + 1,
            block,
            text: String::new(),
            prose: false,
        });
        match line.trim_end().strip_suffix('\\') {
            Some(head) => {
                l.text.push_str(head);
                l.text.push(' ');
            }
            None => {
                l.text.push_str(line);
                out.extend(pending.take());
            }
        }
    }
    out.extend(pending);
    out.retain(|l| !l.text.trim().is_empty());
    (out, errors)
}

/// Whether a backticked span of the prose is a command to check: `halfstep …`, `cargo …`,
/// `mdbook …`, `pytest …`, `sbatch …`, `python X.py …`, `bash X.sh`, `scripts/X.sh …`. Other
/// spans (names, paths, `pip install`, `bash -n`) are left alone.
fn is_command_span(s: &str) -> bool {
    let mut w = s.split_whitespace();
    match w.next() {
        Some("halfstep" | "target/release/halfstep" | "cargo" | "mdbook" | "pytest" | "sbatch") => {
            true
        }
        Some("python" | "python3") => w.next().is_some_and(|s| s.ends_with(".py")),
        Some("bash" | "sh") => w.next().is_some_and(|s| s.ends_with(".sh")),
        Some(p) => p.contains('/') && (p.ends_with(".sh") || p.ends_with(".py")),
        None => false,
    }
}

/// The command spans of the prose (outside fences) of one Markdown text. A span may run over
/// a line break of its paragraph, not over a blank line.
pub fn prose_spans(text: &str, file: &str) -> Vec<ShLine> {
    let mut prose = String::new();
    let mut in_fence = false;
    for line in text.lines() {
        let fence = line.trim_start().starts_with("```");
        if !(fence || in_fence) {
            prose.push_str(line);
        }
        in_fence ^= fence;
        prose.push('\n');
    }
    let b = prose.as_bytes();
    let run = |mut i: usize| {
        let s = i;
        while i < b.len() && b[i] == b'`' {
            i += 1;
        }
        i - s
    };
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if b[i] != b'`' {
            i += 1;
            continue;
        }
        let n = run(i);
        let start = i + n;
        let mut j = start;
        let mut end = None;
        while j < b.len() {
            if b[j] == b'`' {
                let m = run(j);
                if m == n {
                    end = Some(j);
                    break;
                }
                j += m;
            } else if b[j..].starts_with(b"\n\n") {
                break;
            } else {
                j += 1;
            }
        }
        let Some(end) = end else {
            i = start;
            continue;
        };
        let span = prose[start..end]
            .split_whitespace()
            .collect::<Vec<_>>()
            .join(" ");
        if is_command_span(&span) {
            out.push(ShLine {
                file: file.to_string(),
                line: prose[..start].matches('\n').count() + 1,
                block: 0,
                text: span,
                prose: true,
            });
        }
        i = end + n;
    }
    out
}

/// One shell line as simple commands of words: quotes and backslashes removed, a word starting
/// with `#` ends the line, `&&`, `||`, `;`, `|` and `&` separate commands, redirections
/// (`> FILE`, `2>&1`) are dropped. Command substitution is refused (the checker could not see
/// what runs).
pub fn commands_of(line: &str) -> Result<Vec<Vec<String>>, String> {
    let mut cmds = vec![Vec::new()];
    let mut cs = line.chars().peekable();
    loop {
        while cs.peek().is_some_and(|c| c.is_whitespace()) {
            cs.next();
        }
        let Some(&c) = cs.peek() else { break };
        match c {
            '#' => break,
            '&' | '|' | ';' => {
                cs.next();
                if c != ';' && cs.peek() == Some(&c) {
                    cs.next();
                }
                cmds.push(Vec::new());
            }
            '>' | '<' => {
                cs.next();
                while matches!(cs.peek(), Some('>' | '&')) {
                    cs.next();
                }
                while cs.peek().is_some_and(|c| c.is_whitespace()) {
                    cs.next();
                }
                word(&mut cs)?; // the redirection's target
            }
            _ => {
                let w = word(&mut cs)?;
                // `2>&1`, `2> FILE`: the descriptor belongs to the redirection.
                let fd = !w.is_empty() && w.chars().all(|c| c.is_ascii_digit());
                if !(fd && matches!(cs.peek(), Some('>' | '<'))) {
                    cmds.last_mut().unwrap().push(w);
                }
            }
        }
    }
    cmds.retain(|c| !c.is_empty());
    Ok(cmds)
}

fn word(cs: &mut std::iter::Peekable<std::str::Chars>) -> Result<String, String> {
    let subst = || Err("command substitution (`$(…)`, backquotes) is not checked".to_string());
    let mut w = String::new();
    while let Some(&c) = cs.peek() {
        if c.is_whitespace() || matches!(c, '&' | '|' | ';' | '<' | '>') {
            break;
        }
        cs.next();
        match c {
            '\'' => loop {
                match cs.next() {
                    Some('\'') => break,
                    Some(x) => w.push(x),
                    None => return Err("an unclosed '".into()),
                }
            },
            '"' => loop {
                match cs.next() {
                    Some('"') => break,
                    Some('\\') => {
                        let x = cs.next().ok_or("an unclosed \"")?;
                        if !matches!(x, '"' | '\\' | '$' | '`') {
                            w.push('\\');
                        }
                        w.push(x);
                    }
                    Some('`') => return subst(),
                    Some('$') if cs.peek() == Some(&'(') => return subst(),
                    Some(x) => w.push(x),
                    None => return Err("an unclosed \"".into()),
                }
            },
            // A backslash-newline continues the line; any other backslash quotes its char.
            '\\' => w.extend(cs.next().filter(|c| *c != '\n')),
            '`' => return subst(),
            '$' if cs.peek() == Some(&'(') => return subst(),
            _ => w.push(c),
        }
    }
    Ok(w)
}
