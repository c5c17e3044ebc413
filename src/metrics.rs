//! Metrics of a recorded run (issue 5): ZMP deviation, zone and margin, final posture errors,
//! corrective effort and the ZMP's calmness.

use crate::dynamics::{self, Data};
use crate::model::Model;
use crate::sim::{Balance, Recording, outcome_text};
use serde::Serialize;

/// The metrics of one run. JSON keys are stable (see README).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Metrics {
    /// The ZMP stayed inside the sole and nothing diverged.
    pub balance_kept: bool,
    /// "balance kept", "balance lost at t = … s", "diverged at t = … s".
    pub outcome: String,
    /// Largest distance between actual and reference ZMP, mm.
    pub zmp_dev_max_mm: f64,
    /// RMS distance between actual and reference ZMP, mm.
    pub zmp_dev_rms_mm: f64,
    /// Largest |ΔZMP_x|, mm.
    pub zmp_dev_x_max_mm: f64,
    /// Largest |ΔZMP_y|, mm.
    pub zmp_dev_y_max_mm: f64,
    /// RMS ΔZMP_x, mm.
    pub zmp_dev_x_rms_mm: f64,
    /// RMS ΔZMP_y, mm.
    pub zmp_dev_y_rms_mm: f64,
    /// Time the ZMP spent outside the zone, s.
    pub time_outside_zone_s: f64,
    /// Least signed distance of the ZMP to the sole's edge, mm (negative: outside).
    pub zmp_margin_min_mm: f64,
    /// Norm of q − q_ref over all joints at the end, deg.
    pub final_joint_error_deg: f64,
    /// Norm of q − q_ref over the perturbed joints at the end, deg.
    pub final_perturbed_joint_error_deg: f64,
    /// Distance of the pelvis (link 15 origin) from its reference at the end, mm.
    pub final_pelvis_error_mm: f64,
    /// Distance of the head (link 48 CoM) from its reference at the end, mm.
    pub final_head_error_mm: f64,
    /// Σ over samples and joints of (Δu_ZMP + Δu_local)² · dt.
    pub effort: f64,
    /// RMS of the ZMP's velocity, mm/s.
    pub zmp_velocity_rms_mm_s: f64,
    /// Total variation of the ZMP path (Σ |Δ ZMP| between samples), mm.
    pub zmp_total_variation_mm: f64,
    /// Duration simulated, s.
    pub duration_s: f64,
    /// Time the actual swing foot reaches the ground (touch-down, the start of double support;
    /// the run ends there when `timing.end_at_touchdown`), s; null when it does not within the
    /// half-step.
    pub swing_touchdown_s: Option<f64>,
    /// Ringing of the true ZMP at the sampling rate: the RMS of its second difference
    /// `z[i+1] − 2 z[i] + z[i−1]`, the larger of x and y, mm (the ZMP's own slow motion hardly
    /// counts: 0.003 mm with no regulator on the paper scenario).
    pub zmp_ringing_mm: f64,
    /// Lag-1 autocorrelation of the true ZMP's sample-to-sample steps, the smaller of x and y
    /// (near +1: smooth motion; negative: the steps alternate, the loop rings).
    pub zmp_step_lag1: f64,
    /// Largest distance of the capture point ξ from the reference's ξ_ref, mm.
    pub capture_point_dev_max_mm: f64,
    /// Least signed distance of ξ to the region the step reaches (hull of the support sole and
    /// the planned landing sole), mm; negative: outside.
    pub capture_point_margin_min_mm: f64,
    /// When ξ first left that region, s; null if it never did.
    pub capture_point_left_region_s: Option<f64>,
    /// ξ at the end of the run (x, y), m.
    pub capture_point_final_m: [f64; 2],
    /// Norm of q − q_ref over the perturbed joints at the start, deg.
    pub perturbed_error_initial_deg: f64,
    /// Norm of q − q_ref over the perturbed joints at the end, deg.
    pub perturbed_error_final_deg: f64,
    /// The paper's "small" disturbance in joint space (footnote 1): the perturbed joints' error
    /// norm ends below its start and its maximum over the second half of the run is below it.
    pub perturbed_error_diminishing: bool,
    /// Lowest point of the swing foot's soles over the second half of the half-step, mm above
    /// the ground (negative: through it; there is no swing-foot contact, so only a run that
    /// goes on past the touch-down pushes it through).
    pub swing_sole_min_mm: f64,
    /// The metrics of a walk (`timing.steps` > 1; absent for the paper's single half-step).
    #[serde(flatten)]
    pub walk: Option<WalkMetrics>,
}

/// The metrics of a walk (issue 19), per step in step order. Positions are world x, y.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct WalkMetrics {
    /// Steps that ended by a heel strike.
    pub steps_completed: usize,
    /// The walk fell (trunk tilt, CoM height, a slipping landing, the support foot tilted 20°).
    pub fell: bool,
    /// When, s; null if it did not.
    pub fall_s: Option<f64>,
    /// On which step (1-based); null if it did not.
    pub fall_step: Option<usize>,
    /// Heel strike of each completed step, s.
    pub touchdown_s: Vec<f64>,
    /// The landing sole's centre at each heel strike, m.
    pub foothold_m: Vec<[f64; 2]>,
    /// Distance of each landing from the nominal plan's, mm.
    pub foothold_shift_mm: Vec<f64>,
    /// |ξ − ξ_ref| at each heel strike relative to the landing sole (see
    /// `StepInfo::capture_point_error_at_touchdown_mm`), mm.
    pub capture_point_error_at_touchdown_mm: Vec<f64>,
    /// The trunk's lean at each heel strike (pelvis-to-head line from the vertical toward world
    /// +x and +y; see `StepInfo::trunk_lean_at_touchdown_deg`), deg.
    pub trunk_lean_at_touchdown_deg: Vec<[f64; 2]>,
    /// The first step from which |ξ − ξ_ref| at heel strike stays under `walk.recovered_mm`
    /// for the rest of a walk that neither falls nor diverges; null if never.
    pub recovered_at_step: Option<usize>,
    /// Per step begun: the landing one step would need to capture ξ (world x, y, found 20 ms into
    /// the swing by the LIP; null if the step ended before), m.
    pub capture_landing_m: Vec<Option<[f64; 2]>>,
    /// Per step begun: how far that landing lies beyond the reach limits (0: reachable; the
    /// cross-over limit and the widest step of `[walk.capture_step]`), mm.
    pub capture_landing_beyond_reach_mm: Vec<Option<f64>>,
    /// Steps (1-based) whose reference is not the re-plan from the actual state (it failed:
    /// the nominal legs blended from the actual state, or the nominal half-step itself; see
    /// `StepInfo::reference_note`).
    pub nominal_reference_steps: Vec<usize>,
    /// Per step begun: the largest shift of its ZMP reference path that steered its trunk to the
    /// periodic gait's end state (null: the first step, or not steered), mm.
    pub trunk_steer_mm: Vec<Option<f64>>,
    /// Per step begun: the fraction of the full steering shift the sole allowed (1: the trunk
    /// ends the step in the periodic state; null: not steered).
    pub trunk_steer_fraction: Vec<Option<f64>>,
    /// Per step begun: `capture_step`'s re-planned offset of the ZMP path (x, y in the step
    /// frame, `gait::ZmpOffset`), mm (null: none, e.g. the first step or another controller).
    pub zmp_offset_mm: Vec<Option<[f64; 2]>>,
    /// Per step begun: how long its double-support phase held both soles, s (null: none).
    /// Absent when no step had one asked for (`walk.double_support.duration_s` = 0).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub double_support_s: Vec<Option<f64>>,
    /// Per step begun: how its double support ended, or why there was none. Absent with the
    /// previous key.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub double_support_note: Vec<Option<String>>,
}

/// The walk metrics of a recording (None for a single half-step).
pub fn walk_metrics(rec: &Recording, recovered_mm: f64) -> Option<WalkMetrics> {
    if rec.steps_planned <= 1 {
        return None;
    }
    let done: Vec<&crate::sim::StepInfo> = rec
        .steps
        .iter()
        .filter(|s| s.touchdown_s.is_some())
        .collect();
    let (fall_s, fall_step) = match (&rec.fall, rec.end) {
        (Some(f), _) => (Some(f.at_s), Some(f.step)),
        (None, Balance::Fallen { at_s, .. } | Balance::LiftOff { at_s, .. }) => {
            (Some(at_s), Some(rec.steps.len()))
        }
        _ => (None, None),
    };
    let diverged = matches!(rec.end, Balance::Diverged { .. });
    let any_ds = rec
        .steps
        .iter()
        .any(|s| s.double_support_s.is_some() || s.double_support_note.is_some());
    let errs: Vec<f64> = done
        .iter()
        .map(|s| s.capture_point_error_at_touchdown_mm.unwrap_or(f64::NAN))
        .collect();
    let recovered_at_step = if fall_s.is_some() || diverged || errs.is_empty() {
        None
    } else {
        let mut k = errs.len();
        while k > 0 && errs[k - 1] < recovered_mm {
            k -= 1;
        }
        (k < errs.len()).then_some(k + 1)
    };
    Some(WalkMetrics {
        steps_completed: done.len(),
        fell: fall_s.is_some(),
        fall_s,
        fall_step,
        touchdown_s: done.iter().filter_map(|s| s.touchdown_s).collect(),
        foothold_m: done
            .iter()
            .map(|s| s.foothold_m.unwrap_or([f64::NAN; 2]))
            .collect(),
        foothold_shift_mm: done
            .iter()
            .map(|s| {
                let f = s.foothold_m.unwrap_or([f64::NAN; 2]);
                1e3 * (f[0] - s.nominal_foothold_m[0]).hypot(f[1] - s.nominal_foothold_m[1])
            })
            .collect(),
        capture_point_error_at_touchdown_mm: errs,
        trunk_lean_at_touchdown_deg: done
            .iter()
            .map(|s| s.trunk_lean_at_touchdown_deg.unwrap_or([f64::NAN; 2]))
            .collect(),
        recovered_at_step,
        capture_landing_m: rec.steps.iter().map(|s| s.capture_landing_m).collect(),
        capture_landing_beyond_reach_mm: rec
            .steps
            .iter()
            .map(|s| s.capture_landing_beyond_reach_m.map(|x| x * 1e3))
            .collect(),
        nominal_reference_steps: rec
            .steps
            .iter()
            .enumerate()
            .filter(|(_, s)| {
                s.reference_note
                    .as_deref()
                    .is_some_and(|n| !n.starts_with("re-planned"))
            })
            .map(|(k, _)| k + 1)
            .collect(),
        trunk_steer_mm: rec.steps.iter().map(|s| s.trunk_steer_mm).collect(),
        trunk_steer_fraction: rec.steps.iter().map(|s| s.trunk_steer_fraction).collect(),
        zmp_offset_mm: rec.steps.iter().map(|s| s.zmp_offset_mm).collect(),
        double_support_s: if any_ds {
            rec.steps.iter().map(|s| s.double_support_s).collect()
        } else {
            Vec::new()
        },
        double_support_note: if any_ds {
            rec.steps
                .iter()
                .map(|s| s.double_support_note.clone())
                .collect()
        } else {
            Vec::new()
        },
    })
}

/// Computes the metrics of `rec` on `model`; `zone_mm` the zone half-width, `perturbed` the
/// perturbed joint indices.
pub fn metrics(model: &Model, rec: &Recording, zone_mm: f64, perturbed: &[usize]) -> Metrics {
    let n = rec.len();
    let dt = rec.dt;
    let (mut max, mut sum2, mut mx, my, mut sx, mut sy) = (0.0f64, 0.0, 0.0f64, 0.0f64, 0.0, 0.0);
    let mut my = my;
    let mut outside = 0usize;
    let mut margin = f64::INFINITY;
    let mut tv = 0.0;
    let mut vel2 = 0.0;
    let mut effort = 0.0;
    for i in 0..n {
        let (z, r) = (rec.zmp[i], rec.zmp_ref[i]);
        let (dx, dy) = ((z[0] - r[0]) * 1e3, (z[1] - r[1]) * 1e3);
        let d = dx.hypot(dy);
        max = max.max(d);
        sum2 += d * d;
        mx = mx.max(dx.abs());
        my = my.max(dy.abs());
        sx += dx * dx;
        sy += dy * dy;
        if dx.abs() > zone_mm || dy.abs() > zone_mm {
            outside += 1;
        }
        margin = margin.min(rec.support[i].signed_distance(z) * 1e3);
        if i > 0 {
            let p = rec.zmp[i - 1];
            let step = ((z[0] - p[0]).hypot(z[1] - p[1])) * 1e3;
            tv += step;
            vel2 += (step / dt).powi(2);
        }
        for j in 0..rec.nv {
            let du = rec.du_zmp[i * rec.nv + j] + rec.du_local[i * rec.nv + j];
            effort += du * du * dt;
        }
    }
    let last = n.saturating_sub(1);
    let q = rec.row(&rec.q, last);
    let qr = rec.row(&rec.q_ref, last);
    let err_all = (0..rec.nv)
        .map(|j| (q[j] - qr[j]).powi(2))
        .sum::<f64>()
        .sqrt()
        .to_degrees();
    let mut d = Data::new(model);
    let m_end = crate::sim::model_for_sample(model, rec, last);
    dynamics::forward_kinematics(&m_end, &mut d, q);
    let (pl, hd) = (model.pelvis, model.head);
    let head_com = model.links[hd].inertia.com_m;
    let (pelvis, head) = (d.o_m_i[pl].p, d.o_m_i[hd].point(head_com));
    dynamics::forward_kinematics(model, &mut d, qr);
    let (pelvis_r, head_r) = (d.o_m_i[pl].p, d.o_m_i[hd].point(head_com));
    // Once lost, balance stays lost for the run's outcome: the first state that is not `Kept`,
    // or the final fall / divergence that followed it.
    // `rec.end` holds a divergence or fall found past the last recorded sample.
    let balance = match rec
        .balance
        .iter()
        .copied()
        .chain(std::iter::once(rec.end))
        .find(|b| !matches!(b, Balance::Kept))
    {
        None => Balance::Kept,
        Some(first) => {
            // A foot that tipped, landed flat again and tipped once more lost balance the first
            // time: the fall keeps that time.
            let first_s = match first {
                Balance::Tipping { since_s, .. }
                | Balance::Fallen {
                    lost_s: since_s, ..
                }
                | Balance::LiftOff {
                    lost_s: since_s, ..
                } => Some(since_s),
                _ => None,
            };
            match (rec.end, first_s) {
                (Balance::Fallen { at_s, .. }, Some(lost_s)) => Balance::Fallen { lost_s, at_s },
                (Balance::LiftOff { at_s, .. }, Some(lost_s)) => Balance::LiftOff { lost_s, at_s },
                (
                    last @ (Balance::Fallen { .. }
                    | Balance::LiftOff { .. }
                    | Balance::Diverged { .. }),
                    _,
                ) => last,
                _ => first,
            }
        }
    };
    let nf = n.max(1) as f64;
    let (ringing, lag1) = ringing(&rec.zmp);
    let (e0, e1, late_max) = perturbed_errors(rec, perturbed);
    let (cp_dev, cp_margin, cp_left) = capture_point_metrics(rec);
    let mut outcome = if rec.steps_planned > 1 {
        rec.walk_outcome()
    } else {
        outcome_text(balance)
    };
    if let Some(t) = cp_left {
        outcome.push_str(&format!(
            "; capture point left the reachable region at t = {t:.3} s"
        ));
    }
    let (touchdown, swing_min) = swing_foot(model, &mut d, rec);
    Metrics {
        balance_kept: matches!(balance, Balance::Kept),
        outcome,
        zmp_dev_max_mm: max,
        zmp_dev_rms_mm: (sum2 / nf).sqrt(),
        zmp_dev_x_max_mm: mx,
        zmp_dev_y_max_mm: my,
        zmp_dev_x_rms_mm: (sx / nf).sqrt(),
        zmp_dev_y_rms_mm: (sy / nf).sqrt(),
        time_outside_zone_s: outside as f64 * dt,
        zmp_margin_min_mm: margin,
        final_joint_error_deg: err_all,
        final_perturbed_joint_error_deg: e1,
        final_pelvis_error_mm: (pelvis - pelvis_r).norm() * 1e3,
        final_head_error_mm: (head - head_r).norm() * 1e3,
        effort,
        zmp_velocity_rms_mm_s: (vel2 / (n.saturating_sub(1).max(1)) as f64).sqrt(),
        zmp_total_variation_mm: tv,
        duration_s: rec.t.last().copied().unwrap_or(0.0),
        swing_touchdown_s: touchdown.map(|i| rec.t[i]),
        swing_sole_min_mm: swing_min * 1e3,
        zmp_ringing_mm: ringing,
        zmp_step_lag1: lag1,
        capture_point_dev_max_mm: cp_dev,
        capture_point_margin_min_mm: cp_margin,
        capture_point_left_region_s: cp_left,
        capture_point_final_m: rec.capture_point.last().copied().unwrap_or([f64::NAN; 2]),
        perturbed_error_initial_deg: e0,
        perturbed_error_final_deg: e1,
        perturbed_error_diminishing: n > 1 && e1 < e0 && late_max < e0,
        walk: None,
    }
}

/// The swing foot over the later part, in one pass: the first sample on the ground (past the
/// first 40 %, so not the toe-off: the simulation's rule) and its lowest sole point over the
/// second half, m.
fn swing_foot(model: &Model, d: &mut Data, rec: &Recording) -> (Option<usize>, f64) {
    let n = rec.len();
    let (mut touchdown, mut swing_min) = (None, f64::INFINITY);
    let from = crate::sim::touchdown_search_start(rec.samples.max(n.saturating_sub(1)));
    for i in from.min(n / 2)..n {
        let h = crate::pose::recorded_swing_sole_height_m(model, d, rec, i);
        if touchdown.is_none() && i >= from && h <= 0.0 {
            touchdown = Some(i);
        }
        if i >= n / 2 && h.is_finite() {
            swing_min = swing_min.min(h);
        }
    }
    (touchdown, swing_min)
}

/// The perturbed joints' error norm (deg): at the start, at the end, and its largest value over
/// the second half of the run.
fn perturbed_errors(rec: &Recording, perturbed: &[usize]) -> (f64, f64, f64) {
    let n = rec.len();
    let norm = |i: usize| {
        let (q, qr) = (rec.row(&rec.q, i), rec.row(&rec.q_ref, i));
        perturbed
            .iter()
            .map(|&j| (q[j] - qr[j]).powi(2))
            .sum::<f64>()
            .sqrt()
            .to_degrees()
    };
    if n == 0 {
        return (0.0, 0.0, 0.0);
    }
    let late_max = (n / 2..n).map(norm).fold(0.0, f64::max);
    (norm(0), norm(n - 1), late_max)
}

/// The capture point's largest deviation from ξ_ref (mm), its least margin to the reachable
/// region (mm) and when it first left it (s).
fn capture_point_metrics(rec: &Recording) -> (f64, f64, Option<f64>) {
    let (mut dev, mut margin, mut left) = (0.0f64, f64::INFINITY, None);
    for i in 0..rec.capture_point.len() {
        let (x, r) = (rec.capture_point[i], rec.capture_point_ref[i]);
        dev = dev.max((x[0] - r[0]).hypot(x[1] - r[1]) * 1e3);
        let m = rec.reach_region.signed_distance(x) * 1e3;
        margin = margin.min(m);
        if m < 0.0 && left.is_none() {
            left = Some(rec.t[i]);
        }
    }
    (dev, margin, left)
}

/// The ZMP's ringing at the sampling rate: (RMS of the second difference, mm, the larger of x
/// and y; lag-1 autocorrelation of the first difference, the smaller of x and y). Paths shorter
/// than four samples give (0, 1).
pub fn ringing(zmp: &[[f64; 2]]) -> (f64, f64) {
    let n = zmp.len();
    if n < 4 {
        return (0.0, 1.0);
    }
    let (mut rms, mut lag1) = (0.0f64, f64::INFINITY);
    for k in 0..2 {
        let d2 = (1..n - 1).map(|i| (zmp[i + 1][k] - 2.0 * zmp[i][k] + zmp[i - 1][k]) * 1e3);
        let r = (d2.map(|x| x * x).sum::<f64>() / (n - 2) as f64).sqrt();
        rms = rms.max(r);
        let d: Vec<f64> = (1..n).map(|i| zmp[i][k] - zmp[i - 1][k]).collect();
        let mean = d.iter().sum::<f64>() / d.len() as f64;
        let var: f64 = d.iter().map(|x| (x - mean).powi(2)).sum();
        let cov: f64 = d.windows(2).map(|w| (w[0] - mean) * (w[1] - mean)).sum();
        lag1 = lag1.min(if var > 0.0 { cov / var } else { 1.0 });
    }
    (rms, lag1)
}

/// The paper's claims (Section 3.3: balance, final posture, calmer ZMP, smaller forces) checked on a
/// PID run and a fuzzy run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Claims {
    /// Both runs keep the ZMP inside the support polygon to the end.
    pub both_balanced: bool,
    /// The fuzzy run ends closer to the reference posture (norm of the joint error, all joints).
    pub fuzzy_closer_final_posture: bool,
    /// The fuzzy run's ZMP is calmer: smaller RMS ZMP velocity and smaller total variation.
    pub fuzzy_calmer_zmp: bool,
    /// The fuzzy run's corrective effort Σ Δu² dt is smaller (the paper's "smaller intensity
    /// of forces"), reported whichever way it comes out.
    pub fuzzy_smaller_effort: bool,
}

/// Checks the claims.
pub fn claims(pid: &Metrics, fuzzy: &Metrics) -> Claims {
    Claims {
        both_balanced: pid.balance_kept && fuzzy.balance_kept,
        fuzzy_closer_final_posture: fuzzy.final_joint_error_deg < pid.final_joint_error_deg,
        fuzzy_calmer_zmp: fuzzy.zmp_velocity_rms_mm_s < pid.zmp_velocity_rms_mm_s
            && fuzzy.zmp_total_variation_mm < pid.zmp_total_variation_mm,
        fuzzy_smaller_effort: fuzzy.effort < pid.effort,
    }
}

/// One row of the metrics table that the CLI (`run`, `compare`, `figures`' metrics.md) and the
/// workbench's metrics panel both show: what it measures, its unit, and a run's value as text.
#[derive(Clone, Copy, Debug)]
pub struct Row {
    /// What is measured (e.g. "ZMP deviation max"; parts of a combined row may carry their own
    /// unit in it).
    pub label: &'static str,
    /// The unit ("mm", "s", …), empty when the value has none.
    pub unit: &'static str,
    /// The value of a run as text; "-" where it is not finite.
    pub value: fn(&Metrics) -> String,
}

impl Row {
    /// The label with its unit, as the tables print it: "ZMP deviation max (mm)".
    pub fn heading(&self) -> String {
        if self.unit.is_empty() {
            self.label.to_string()
        } else {
            format!("{} ({})", self.label, self.unit)
        }
    }
}

/// `v` with `prec` decimals, "-" when not finite.
fn num(v: f64, prec: usize) -> String {
    if v.is_finite() {
        format!("{v:.prec$}")
    } else {
        "-".into()
    }
}

/// The metrics table's rows, in order (the outcome, a sentence, is not one of them).
///
/// Long on purpose: it is the table itself, one entry per row.
pub fn rows() -> &'static [Row] {
    const ROWS: &[Row] = &[
        Row {
            label: "ZMP deviation max",
            unit: "mm",
            value: |m| num(m.zmp_dev_max_mm, 2),
        },
        Row {
            label: "ZMP deviation RMS",
            unit: "mm",
            value: |m| num(m.zmp_dev_rms_mm, 2),
        },
        Row {
            label: "  x max / RMS",
            unit: "mm",
            value: |m| {
                format!(
                    "{} / {}",
                    num(m.zmp_dev_x_max_mm, 2),
                    num(m.zmp_dev_x_rms_mm, 2)
                )
            },
        },
        Row {
            label: "  y max / RMS",
            unit: "mm",
            value: |m| {
                format!(
                    "{} / {}",
                    num(m.zmp_dev_y_max_mm, 2),
                    num(m.zmp_dev_y_rms_mm, 2)
                )
            },
        },
        Row {
            label: "time outside the zone",
            unit: "s",
            value: |m| num(m.time_outside_zone_s, 3),
        },
        Row {
            label: "least ZMP margin",
            unit: "mm",
            value: |m| num(m.zmp_margin_min_mm, 1),
        },
        Row {
            label: "final joint error, all",
            unit: "deg",
            value: |m| num(m.final_joint_error_deg, 3),
        },
        Row {
            label: "final joint error, perturbed",
            unit: "deg",
            value: |m| num(m.final_perturbed_joint_error_deg, 3),
        },
        Row {
            label: "final pelvis / head error",
            unit: "mm",
            value: |m| {
                format!(
                    "{} / {}",
                    num(m.final_pelvis_error_mm, 1),
                    num(m.final_head_error_mm, 1)
                )
            },
        },
        Row {
            label: "corrective effort Σ Δu² dt",
            unit: "V²·s",
            value: |m| num(m.effort, 4),
        },
        Row {
            label: "ZMP velocity RMS",
            unit: "mm/s",
            value: |m| num(m.zmp_velocity_rms_mm_s, 1),
        },
        Row {
            label: "ZMP total variation",
            unit: "mm",
            value: |m| num(m.zmp_total_variation_mm, 1),
        },
        Row {
            label: "ZMP ringing: 2nd difference RMS",
            unit: "mm",
            value: |m| num(m.zmp_ringing_mm, 3),
        },
        Row {
            label: "ZMP steps' lag-1 autocorrelation",
            unit: "",
            value: |m| {
                if m.zmp_step_lag1.is_finite() {
                    format!("{:+.2}", m.zmp_step_lag1)
                } else {
                    "-".into()
                }
            },
        },
        Row {
            label: "capture point: dev max (mm) / margin",
            unit: "mm",
            value: |m| {
                format!(
                    "{} / {}",
                    num(m.capture_point_dev_max_mm, 0),
                    num(m.capture_point_margin_min_mm, 0)
                )
            },
        },
        Row {
            label: "capture point left the region",
            unit: "s",
            value: |m| {
                m.capture_point_left_region_s
                    .map_or("never".into(), |t| num(t, 3))
            },
        },
        Row {
            label: "perturbed error start -> end",
            unit: "deg",
            value: |m| {
                format!(
                    "{} -> {}{}",
                    num(m.perturbed_error_initial_deg, 1),
                    num(m.perturbed_error_final_deg, 1),
                    if m.perturbed_error_diminishing {
                        " (small)"
                    } else {
                        ""
                    }
                )
            },
        },
        Row {
            label: "swing foot: touch-down (s) / lowest",
            unit: "mm",
            value: |m| {
                let t = m.swing_touchdown_s.map_or("none".into(), |t| num(t, 3));
                format!("{t} / {}", num(m.swing_sole_min_mm, 1))
            },
        },
    ];
    ROWS
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ringing_tells_alternation_from_smooth_motion() {
        // A smooth ramp plus a parabola: second difference constant 2 µm, steps correlated.
        let smooth: Vec<[f64; 2]> = (0..200)
            .map(|i| {
                let t = i as f64;
                [1e-4 * t + 1e-6 * t * t, 0.0]
            })
            .collect();
        let (r, l) = ringing(&smooth);
        assert!((r - 2e-3).abs() < 1e-9, "{r}");
        assert!(l > 0.9, "{l}");
        // An alternation of ±0.5 mm: second difference ±2 mm, lag-1 autocorrelation −1.
        let alt: Vec<[f64; 2]> = (0..200)
            .map(|i| [0.0, if i % 2 == 0 { 5e-4 } else { -5e-4 }])
            .collect();
        let (r, l) = ringing(&alt);
        assert!((r - 2.0).abs() < 1e-9, "{r}");
        assert!(l < -0.99, "{l}");
    }
}
