//! The local regulator of Eq. 1 (PID or fuzzy) as the simulation runs it.

use super::*;

/// The local regulator in use.
#[derive(Clone, Debug)]
pub enum LocalRegulator {
    /// None (the baseline and zmp_only runs).
    Off,
    /// PID of Eq. 4 with Table 2's schedule.
    Pid(LocalPid),
    /// Fuzzy regulator of Eqs. 5–6.
    Fuzzy(Box<FuzzyLocal>),
}

/// The fuzzy local regulator: `Δu = k_fuzzy · scale · fis(e, e − e_prev)` (Eqs. 5–6).
#[derive(Clone, Debug)]
pub struct FuzzyLocal {
    /// The compiled system.
    pub eval: Evaluator,
    /// Regulated joint indices.
    pub joints: Vec<usize>,
    /// Previous error per regulated joint, rad.
    pub prev: Vec<f64>,
    /// Whether `prev` is set.
    pub started: bool,
    /// k_fuzzy and its schedule.
    pub k_fuzzy: ScheduledGain,
    /// Input and output scales.
    pub scales: [f64; 3],
    /// The last crisp outputs (before k_fuzzy and the scale), per regulated joint.
    pub last_output: Vec<f64>,
}

impl FuzzyLocal {
    /// From the scenario's fuzzy section; `history` carries (previous errors, started) over
    /// from an earlier regulator when the joint list is unchanged (live retuning).
    pub(super) fn new(sc: &Scenario, history: Option<(Vec<f64>, bool)>) -> Result<FuzzyLocal> {
        let f = &sc.control.fuzzy;
        let m = sc.control.local_joints.len();
        let (prev, started) = history
            .filter(|(p, _)| p.len() == m)
            .unwrap_or((vec![0.0; m], false));
        Ok(FuzzyLocal {
            eval: load_fis(sc)?.compile()?,
            joints: sc.control.local_joints.iter().map(|j| j - 1).collect(),
            prev,
            started,
            k_fuzzy: ScheduledGain::new(&f.k_fuzzy),
            scales: [f.error_scale, f.error_change_scale, f.output_scale],
            last_output: vec![0.0; m],
        })
    }

    pub(super) fn update(&mut self, err: &[f64], inside: bool, du: &mut [f64]) -> Result<()> {
        self.k_fuzzy.step(inside);
        for (k, &j) in self.joints.iter().enumerate() {
            let e = err[j];
            let x = fuzzy_inputs(
                [self.scales[0], self.scales[1]],
                e,
                self.started.then(|| self.prev[k]),
            );
            self.prev[k] = e;
            let out = self.eval.eval1(&x)?;
            if !out.is_finite() {
                // A fuzzylite system answers its `default` (NaN unless set) when no rule fires.
                return Err(crate::Error::input(
                    "fuzzy regulator",
                    format!(
                        "output is {out} at inputs ({}, {}) (a fuzzylite system answers its \
                         `default:`, NaN unless set, when no rule fires)",
                        x[0], x[1]
                    ),
                ));
            }
            self.last_output[k] = out;
            du[j] += self.k_fuzzy.value * self.scales[2] * out;
        }
        self.started = true;
        Ok(())
    }
}

/// The fuzzy regulator's two inputs for one joint: the scaled error and the scaled error change,
/// `[scales[0]·e, scales[1]·(e − e_prev)]` (the change is 0 on the first sample, `prev_err`
/// None); `scales` are the scenario's `error_scale` and `error_change_scale`, `err` in rad.
pub fn fuzzy_inputs(scales: [f64; 2], err: f64, prev_err: Option<f64>) -> [f64; 2] {
    let de = prev_err.map_or(0.0, |p| err - p);
    [scales[0] * err, scales[1] * de]
}

/// Loads the scenario's fuzzy system.
pub fn load_fis(sc: &Scenario) -> Result<Fis> {
    let f = &sc.control.fuzzy;
    if let Some(v) = &f.inline {
        let fis: Fis = v.clone().try_into().map_err(|e: toml::de::Error| {
            Error::input("control.fuzzy.inline", e.message().to_string())
        })?;
        fis.validate()?;
        return Ok(fis);
    }
    match f.file.as_deref() {
        None | Some("builtin:paper-regulator") => Ok(Fis::paper_default()),
        Some(p) => Fis::load(sc.resolve(p)),
    }
}

/// Names of the scheduled gains recorded per sample, in order.
pub fn gain_names(sc: &Scenario) -> Vec<String> {
    let c = &sc.control;
    let mut v = Vec::new();
    for &j in c.zmp_x_joints.iter().chain(&c.zmp_y_joints) {
        for g in ["kp", "ki", "kd"] {
            v.push(format!("{g}_zmp_{j}"));
        }
    }
    for &j in &c.local_joints {
        for g in ["kp", "ki", "kd"] {
            v.push(format!("{g}_local_{j}"));
        }
    }
    v.push("k_fuzzy".into());
    v
}
