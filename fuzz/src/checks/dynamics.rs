//! The JSON state of `halfstep dynamics` (stdin: `q`, `v`, `a` or `tau`, optional `impact` and `weld`),
//! read by the binary's `src/cli/core.rs`. The reader is in the binary, not the library: the
//! libFuzzer target runs that very file in-process (`fuzz/src/dynamics_cmd.rs`), the stable
//! test runs the built binary; both hand the outcome to [`judge`].

use super::one_line;

/// Judges one run of `halfstep dynamics` on `input`: `Err` is the message the binary prints
/// after `halfstep: ` (exit 2), `Ok` its standard output. An error is one line naming the
/// JSON line and column, a field, or stdin; an output is one JSON object whose `tau` and `a`
/// have 54 numbers, `com` 3, and every output number is finite (`zmp` may be null: no vertical
/// force); an input so large that the dynamics overflow is an error naming the field.
pub fn judge(input: &[u8], outcome: Result<String, String>) {
    let text = String::from_utf8_lossy(input);
    match outcome {
        Err(m) => {
            one_line(&m);
            if m.starts_with("stdin: invalid JSON at line ") {
                let l = super::line_of(&m.replace("stdin: invalid JSON at line ", "x:"), "x");
                let lines = text.matches('\n').count() + 1;
                assert!(l.is_some_and(|l| l <= lines), "{m}");
            } else {
                assert!(
                    m.starts_with("field `")
                        || m.starts_with("stdin: ")
                        || m.starts_with("cannot read stdin: "),
                    "error names no field: {m}"
                );
            }
        }
        Ok(out) => {
            let v: serde_json::Value = serde_json::from_str(out.trim())
                .unwrap_or_else(|e| panic!("output is not one JSON object: {e}: {out}"));
            let len = |k: &str| v.get(k).and_then(|x| x.as_array()).map(Vec::len);
            assert_eq!(len("tau"), Some(54), "{out}");
            assert_eq!(len("a"), Some(54), "{out}");
            assert_eq!(len("com"), Some(3), "{out}");
            for k in ["tau", "a", "com", "root_wrench", "impact", "weld"] {
                let Some(o) = v.get(k) else { continue };
                let s = o.to_string();
                assert!(
                    !s.contains("null"),
                    "`{k}` has a non-finite number: {s}\ninput: {text}"
                );
            }
        }
    }
}
