//! The Markdown written next to the figures: `metrics.md` (the metrics of the four runs and the
//! paper's claims) and `figures.md` (every figure embedded with a one-line caption).

use super::super::experiment::metric_rows;
use halfstep::metrics::{self, Metrics};
use halfstep::scenario::Scenario;
use std::fmt::Write as _;
use std::path::PathBuf;

/// `metrics.md`: the metrics table of the four controllers and the paper's claims.
pub(super) fn metrics_md(
    sc: &Scenario,
    runs: &[(&str, Metrics)],
    fis: &halfstep::fuzzy::Fis,
) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# halfstep metrics: baseline, ZMP only, PID and fuzzy local regulator\n"
    );
    let _ = writeln!(
        s,
        "halfstep {}, scenario `{}` hash `{}`, fuzzy system `{}`. The figures: [figures.md](figures.md).\n",
        env!("CARGO_PKG_VERSION"),
        sc.name,
        sc.hash(),
        fis.name
    );
    let _ = write!(s, "| metric |");
    for (n, _) in runs {
        let _ = write!(s, " {n} |");
    }
    let _ = write!(s, "\n|---|");
    for _ in runs {
        let _ = write!(s, "---:|");
    }
    s.push('\n');
    for (label, f) in metric_rows() {
        let _ = write!(s, "| {} |", label.trim());
        for (_, m) in runs {
            let _ = write!(s, " {} |", f(m));
        }
        s.push('\n');
    }
    let by_name = |n: &str| runs.iter().find(|r| r.0 == n).map(|r| &r.1);
    if let (Some(pid), Some(fuzzy)) = (by_name("pid"), by_name("fuzzy")) {
        let c = metrics::claims(pid, fuzzy);
        let _ = writeln!(s, "\n## The paper's claims\n");
        for (ok, label) in [
            (
                c.both_balanced,
                "both regulators keep the ZMP inside the support polygon",
            ),
            (
                c.fuzzy_closer_final_posture,
                "at the end the fuzzy run's posture is closer to the reference",
            ),
            (
                c.fuzzy_calmer_zmp,
                "the fuzzy run's ZMP is calmer (smaller RMS ZMP velocity and total variation)",
            ),
            (
                c.fuzzy_smaller_effort,
                "the fuzzy run's corrective effort (sum of squared corrections over time) is smaller",
            ),
        ] {
            let _ = writeln!(
                s,
                "- {label}: **{}**",
                if ok { "holds" } else { "does not hold" }
            );
        }
    }
    s
}

/// `figures.md`: each figure (by file stem, in the order written) embedded as its PNG (the SVG
/// when only that was written) with a one-line caption and a link to the other format.
pub(super) fn figures_md(sc: &Scenario, files: &[PathBuf]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# halfstep figures\n\nhalfstep {}, scenario `{}` hash `{}`; made by `halfstep figures`. \
         The metrics of the same runs: [metrics.md](metrics.md).\n",
        env!("CARGO_PKG_VERSION"),
        sc.name,
        sc.hash()
    );
    let mut stems: Vec<(String, Vec<String>)> = Vec::new();
    for f in files {
        let (Some(stem), Some(name)) = (f.file_stem(), f.file_name()) else {
            continue;
        };
        let (stem, name) = (
            stem.to_string_lossy().into_owned(),
            name.to_string_lossy().into_owned(),
        );
        if !(name.ends_with(".png") || name.ends_with(".svg")) {
            continue;
        }
        match stems.iter_mut().find(|e| e.0 == stem) {
            Some(e) => e.1.push(name),
            None => stems.push((stem, vec![name])),
        }
    }
    for (stem, names) in stems {
        let shown = names
            .iter()
            .find(|n| n.ends_with(".png"))
            .unwrap_or(&names[0]);
        let _ = writeln!(s, "## `{stem}`\n\n![{stem}]({shown})\n");
        let _ = write!(s, "{}.", describe(&stem));
        for other in names.iter().filter(|n| *n != shown) {
            let ext = other.rsplit('.').next().unwrap_or("").to_uppercase();
            let _ = write!(s, " Also as [{ext}]({other}).");
        }
        s.push_str("\n\n");
    }
    s
}

/// The one-line caption of a figure, by its file stem.
pub(super) fn describe(stem: &str) -> &'static str {
    if stem.contains("zmp_time") {
        "ZMP x and y against time (ms): reference, actual (ground reaction) and sensed ZMP, with the zone band around the reference"
    } else if stem.starts_with("fig8") || stem.starts_with("fig9") {
        "Stick diagram, reference (blue) vs actual (dark) posture; left: start, right: end of the half-step; caption strip with scenario, controller, times and grid spacing"
    } else if stem.starts_with("fig10") || stem.starts_with("fig11") {
        "Top view at the end: left both feet, right zoomed on the ZMP traces; ZMP, capture point and CoM over the half-step, support polygon and reachable region; scale bars in mm"
    } else if stem.starts_with("boundary") {
        "Small-disturbance boundary: final perturbed-joint error (deg) against the perturbation amplitude (deg), one panel per sign pattern, one line per controller"
    } else if stem.starts_with("perturbed_errors") {
        "The perturbed joints' errors q − q_ref (deg) and their norm against time (ms), for the four runs of compare (baseline, zmp_only, PID, fuzzy)"
    } else if stem.starts_with("effort") {
        "Corrective effort: cumulative Σ (Δu_ZMP + Δu_local)² dt over all joints (V²·s) against time (ms), the four runs; the end value is the metrics' effort"
    } else if stem.starts_with("fig7") {
        "Fig. 7: the fuzzy regulator's transfer surface over its two inputs as a heat map, colour bar in output units, black line: output 0"
    } else if stem.starts_with("fig5") || stem.starts_with("fig6") {
        "Figs. 5–6: membership functions (NB … PB) over the variable's range, degree 0–1"
    } else {
        "figure"
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn figures_md_embeds_the_png_and_links_the_svg() {
        let sc = Scenario::paper();
        let files: Vec<PathBuf> = [
            "a/boundary.png",
            "a/boundary.svg",
            "a/fig7_surface.svg",
            "a/metrics.md",
        ]
        .iter()
        .map(PathBuf::from)
        .collect();
        let md = figures_md(&sc, &files);
        assert!(md.contains("![boundary](boundary.png)\n"), "{md}");
        assert!(md.contains("Also as [SVG](boundary.svg)."), "{md}");
        assert!(md.contains("![fig7_surface](fig7_surface.svg)\n"), "{md}");
        assert!(!md.contains("metrics.md)\n\n## "), "{md}");
        assert_eq!(md.matches("## `").count(), 2, "{md}");
    }
}
