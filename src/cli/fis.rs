//! The `halfstep fis ...` subcommands over the library's fuzzy engine.

use clap::Subcommand;
use halfstep::fuzzy::{Dialect, Fis};
use halfstep::{Error, Result};
use std::io::Write;
use std::path::{Path, PathBuf};

/// `halfstep fis <command>`: evaluate, plot and convert fuzzy systems (.fis, .fll, .toml, .json).
#[derive(Debug, Subcommand)]
pub enum FisCmd {
    /// Print the crisp output(s) for the given inputs, one per line (inputs clamped to their ranges
    /// as the file's dialect says: always for .fis, with `lock-range` for .fll).
    #[command(allow_negative_numbers = true)]
    Eval {
        /// System file (.fis, .fll, .toml or .json).
        file: PathBuf,
        /// One value per input, in the file's input order.
        #[arg(required = true)]
        inputs: Vec<f64>,
    },
    /// Evaluate many points: one line of inputs per line of stdin (blank-separated), one line of
    /// outputs per line of stdout, evaluated in order (fuzzylite's `lock-previous` sees the
    /// previous line). `nan` is printed for a NaN output.
    Batch {
        /// System file (.fis, .fll, .toml or .json).
        file: PathBuf,
        /// Evaluate with another tool's semantics than the file's: matlab, octave (Octave's
        /// fuzzy-logic-toolkit) or fuzzylite.
        #[arg(long)]
        dialect: Option<String>,
    },
    /// Write the transfer surface over the first two inputs as CSV (`in1,in2,out...`);
    /// further inputs are held at the midpoints of their ranges.
    Surface {
        /// System file.
        file: PathBuf,
        /// Points per input axis, range ends included.
        #[arg(long, default_value_t = 101)]
        n: usize,
        /// CSV file to write.
        #[arg(long)]
        csv: PathBuf,
    },
    /// Convert between formats, chosen by the extensions (.fis, .fll, .toml, .json).
    Convert {
        /// Source file.
        input: PathBuf,
        /// Destination file.
        output: PathBuf,
    },
}

/// Runs one `fis` subcommand, writing any report to `out`.
pub fn run(cmd: &FisCmd, out: &mut dyn Write) -> Result<()> {
    let io = |e: std::io::Error| Error::Io {
        path: "<stdout>".into(),
        source: e,
    };
    match cmd {
        FisCmd::Eval { file, inputs } => {
            for y in eval_file(file, inputs)? {
                writeln!(out, "{y}").map_err(io)?;
            }
            Ok(())
        }
        FisCmd::Batch { file, dialect } => {
            batch(file, dialect.as_deref(), &mut std::io::stdin().lock(), out)
        }
        FisCmd::Surface { file, n, csv } => surface_csv(file, *n, csv),
        FisCmd::Convert { input, output } => Fis::load(input)?.save(output),
    }
}

/// The crisp outputs of the system in `file` for `inputs`.
pub fn eval_file(file: &Path, inputs: &[f64]) -> Result<Vec<f64>> {
    let fis = Fis::load(file)?;
    let mut ev = fis.compile()?;
    if inputs.len() != ev.n_inputs() {
        return Err(Error::input(
            file.display().to_string(),
            format!(
                "the system takes {} inputs ({}), got {}",
                ev.n_inputs(),
                fis.inputs
                    .iter()
                    .map(|v| v.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", "),
                inputs.len()
            ),
        ));
    }
    let mut y = vec![0.0; ev.n_outputs()];
    ev.eval(inputs, &mut y)?;
    Ok(y)
}

/// The surface CSV text: header `in1name,in2name,out1name[,...]`, then one row per
/// point, `in2` outer, `in1` inner.
pub fn surface_text(fis: &Fis, n: usize) -> Result<String> {
    if fis.inputs.len() < 2 {
        return Err(Error::input(
            &fis.name,
            "a surface needs a system with at least two inputs",
        ));
    }
    if n < 2 {
        return Err(Error::input(
            "--n",
            format!("needs at least 2 points, got {n}"),
        ));
    }
    let mut ev = fis.compile()?;
    let base: Vec<f64> = fis
        .inputs
        .iter()
        .map(|v| 0.5 * (v.range[0] + v.range[1]))
        .collect();
    let surfaces: Vec<_> = (0..ev.n_outputs())
        .map(|o| ev.surface(0, 1, o, n, &base))
        .collect::<Result<_>>()?;
    let mut s = format!("{},{}", fis.inputs[0].name, fis.inputs[1].name);
    for o in &fis.outputs {
        s.push(',');
        s.push_str(&o.name);
    }
    s.push('\n');
    let (xs, ys) = (&surfaces[0].xs, &surfaces[0].ys);
    for (j, y) in ys.iter().enumerate() {
        for (i, x) in xs.iter().enumerate() {
            s.push_str(&format!("{x},{y}"));
            for sf in &surfaces {
                s.push_str(&format!(",{}", sf.z[j * xs.len() + i]));
            }
            s.push('\n');
        }
    }
    Ok(s)
}

/// Writes [`surface_text`] of the system in `file` to `csv` (atomically).
pub fn surface_csv(file: &Path, n: usize, csv: &Path) -> Result<()> {
    let text = surface_text(&Fis::load(file)?, n)?;
    halfstep::io::write_atomic(csv, text.as_bytes()).map_err(|source| Error::Io {
        path: csv.display().to_string(),
        source,
    })
}

/// `fis batch`: evaluates the lines of `input` in order, writing one line of outputs each.
pub fn batch(
    file: &Path,
    dialect: Option<&str>,
    input: &mut dyn std::io::BufRead,
    out: &mut dyn Write,
) -> Result<()> {
    let mut fis = Fis::load(file)?;
    if let Some(d) = dialect {
        fis.dialect = match d {
            "matlab" => Dialect::Matlab,
            "octave" => Dialect::Octave,
            "fuzzylite" => Dialect::Fuzzylite,
            d => {
                return Err(Error::input(
                    "--dialect",
                    format!("unknown dialect '{d}' (matlab, octave or fuzzylite)"),
                ));
            }
        };
    }
    let mut ev = fis.compile()?;
    let io = |e: std::io::Error| Error::Io {
        path: "<stdio>".into(),
        source: e,
    };
    let mut y = vec![0.0; ev.n_outputs()];
    let mut x = Vec::with_capacity(ev.n_inputs());
    let mut line = String::new();
    let mut ln = 0;
    loop {
        line.clear();
        if input.read_line(&mut line).map_err(io)? == 0 {
            return Ok(());
        }
        ln += 1;
        x.clear();
        for t in line.split_whitespace() {
            x.push(
                t.parse::<f64>()
                    .map_err(|_| Error::parse("<stdin>", ln, format!("'{t}' is not a number")))?,
            );
        }
        if x.is_empty() {
            continue;
        }
        if x.len() != ev.n_inputs() {
            return Err(Error::parse(
                "<stdin>",
                ln,
                format!("{} values for {} inputs", x.len(), ev.n_inputs()),
            ));
        }
        ev.eval(&x, &mut y)?;
        let row: Vec<String> = y.iter().map(|v| format!("{v}")).collect();
        writeln!(out, "{}", row.join(" ")).map_err(io)?;
    }
}
