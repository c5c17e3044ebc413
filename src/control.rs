//! The regulators of the paper (Eqs. 1–6, Tables 1–2), each with its own state and gain schedule.
//!
//! Per sample tᵢ the simulation calls, in order: [`ZmpRegulator::update`] with the ZMP deviation,
//! then the local regulator with the joint errors, then [`apply_twins`]. The zone test is per
//! direction for the ZMP gains (x-joints look at |ΔZMP_x|, y-joints at |ΔZMP_y|) and on the whole
//! deviation (both components inside) for the local gains and k_fuzzy.

use crate::error::{Error, Result};
use crate::scenario::{Control, Schedule, ScheduledPid, Twin};

/// A gain that grows by `inc` per sample up to `max`, or shrinks by `dec` down to `min`
/// (Tables 1–2, k_fuzzy).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScheduledGain {
    /// Current value.
    pub value: f64,
    /// Least value.
    pub min: f64,
    /// Greatest value.
    pub max: f64,
    /// Growth per sample.
    pub inc: f64,
    /// Shrinkage per sample.
    pub dec: f64,
}

impl ScheduledGain {
    /// From a scenario row.
    pub fn new(s: &Schedule) -> ScheduledGain {
        ScheduledGain {
            value: s.initial,
            min: s.min,
            max: s.max,
            inc: s.inc,
            dec: s.dec,
        }
    }
    /// One sample of the schedule: grow when `grow`, else shrink; clamped.
    #[inline]
    pub fn step(&mut self, grow: bool) {
        self.value = if grow {
            (self.value + self.inc).min(self.max)
        } else {
            (self.value - self.dec).max(self.min)
        };
    }
}

/// The three scheduled gains of one joint's PID.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PidGains {
    /// Proportional.
    pub kp: ScheduledGain,
    /// Integral.
    pub ki: ScheduledGain,
    /// Derivative.
    pub kd: ScheduledGain,
}

/// A discrete PID as in Eqs. 2–4: `k_p e + k_i Σe + k_d (e − e_prev)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PidState {
    /// Σ e over the samples so far.
    pub sum: f64,
    /// e at the previous sample.
    pub prev: f64,
    /// Whether `prev` holds a value (the first sample has no difference term).
    pub started: bool,
}

impl PidState {
    /// A fresh state.
    pub const NEW: PidState = PidState {
        sum: 0.0,
        prev: 0.0,
        started: false,
    };
    /// One sample: returns the output for error `e`.
    #[inline]
    pub fn step(&mut self, g: &PidGains, e: f64) -> f64 {
        self.sum += e;
        let de = if self.started { e - self.prev } else { 0.0 };
        self.prev = e;
        self.started = true;
        g.kp.value * e + g.ki.value * self.sum + g.kd.value * de
    }
}

fn gains_for(pid: &ScheduledPid, joint: usize, what: &str) -> Result<PidGains> {
    let find = |rows: &[Schedule], g: &str| {
        rows.iter()
            .find(|r| r.joints.contains(&joint))
            .map(ScheduledGain::new)
            .ok_or_else(|| {
                Error::input(
                    format!("{what}.{g}"),
                    format!("no row covers joint {joint}"),
                )
            })
    };
    Ok(PidGains {
        kp: find(&pid.kp, "kp")?,
        ki: find(&pid.ki, "ki")?,
        kd: find(&pid.kd, "kd")?,
    })
}

/// Direction of a ZMP-compensating joint.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dir {
    /// Compensates ΔZMP_x (Eq. 2).
    X,
    /// Compensates ΔZMP_y (Eq. 3).
    Y,
}

/// One joint of the ZMP regulator.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ZmpJoint {
    /// Joint index.
    pub joint: usize,
    /// Which deviation it compensates.
    pub dir: Dir,
    /// Sign of its correction.
    pub sign: f64,
    /// Scheduled gains (Table 1).
    pub gains: PidGains,
    /// PID state.
    pub state: PidState,
}

/// Δu_ZMP (Eqs. 2–3) with Table 1's schedule: gains grow outside the zone, shrink inside.
#[derive(Clone, Debug, PartialEq)]
pub struct ZmpRegulator {
    /// The compensating joints (the zone test is [`ZoneTest`]'s).
    pub joints: Vec<ZmpJoint>,
}

impl ZmpRegulator {
    /// From the scenario's control section.
    pub fn new(c: &Control) -> Result<ZmpRegulator> {
        let mut joints = Vec::new();
        for (list, dir) in [(&c.zmp_x_joints, Dir::X), (&c.zmp_y_joints, Dir::Y)] {
            for &j in list {
                let sign = c.zmp_signs.get(&j.to_string()).copied().unwrap_or(1.0);
                joints.push(ZmpJoint {
                    joint: j - 1,
                    dir,
                    sign,
                    gains: gains_for(&c.zmp_pid, j, "control.zmp_pid")?,
                    state: PidState::NEW,
                });
            }
        }
        Ok(ZmpRegulator { joints })
    }
    /// One sample: `dev_mm` = ZMP reference − sensed (x, y), mm; `outside` = that direction is
    /// outside the zone (see [`ZoneTest`]); adds Δu_ZMP into `du`. Table 1's gains are per mm of
    /// deviation (V/mm), as the paper measures the zone.
    pub fn update(&mut self, dev_mm: [f64; 2], outside: [bool; 2], du: &mut [f64]) {
        for z in self.joints.iter_mut() {
            let (e, outside) = match z.dir {
                Dir::X => (dev_mm[0], outside[0]),
                Dir::Y => (dev_mm[1], outside[1]),
            };
            z.gains.kp.step(outside);
            z.gains.ki.step(outside);
            z.gains.kd.step(outside);
            du[z.joint] += z.sign * z.state.step(&z.gains, e);
        }
    }
}

/// The zone test of the schedules, per direction, with optional hysteresis: a direction turns
/// outside once |ΔZMP| > zone + h and inside again once |ΔZMP| < zone − h (h = 0: the paper's
/// plain |ΔZMP| > zone).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ZoneTest {
    /// Zone half-width, mm.
    pub zone_mm: f64,
    /// Hysteresis h, mm.
    pub hysteresis_mm: f64,
    /// Whether x and y are outside now.
    pub outside: [bool; 2],
}

impl ZoneTest {
    /// From the scenario's control section; starts inside.
    pub fn new(c: &Control) -> ZoneTest {
        ZoneTest {
            zone_mm: c.zone_mm,
            hysteresis_mm: c.zone_hysteresis_mm,
            outside: [false; 2],
        }
    }
    /// One sample with the deviation `dev_mm` (x, y); returns the outside flags.
    pub fn update(&mut self, dev_mm: [f64; 2]) -> [bool; 2] {
        for k in 0..2 {
            let e = dev_mm[k].abs();
            let h = self.hysteresis_mm;
            self.outside[k] = if self.outside[k] {
                e > self.zone_mm - h
            } else {
                e > self.zone_mm + h
            };
        }
        self.outside
    }
    /// Both directions inside (the test of Table 2's schedule and k_fuzzy).
    pub fn inside(&self) -> bool {
        !self.outside[0] && !self.outside[1]
    }
}

/// The local PID (Eq. 4) with Table 2's schedule: gains grow inside the zone, shrink outside.
#[derive(Clone, Debug, PartialEq)]
pub struct LocalPid {
    /// (joint index, gains, state).
    pub joints: Vec<(usize, PidGains, PidState)>,
}

impl LocalPid {
    /// From the scenario's control section.
    pub fn new(c: &Control) -> Result<LocalPid> {
        let joints = c
            .local_joints
            .iter()
            .map(|&j| {
                Ok((
                    j - 1,
                    gains_for(&c.local_pid, j, "control.local_pid")?,
                    PidState::NEW,
                ))
            })
            .collect::<Result<_>>()?;
        Ok(LocalPid { joints })
    }
    /// One sample: `err[j]` = q_ref − q (rad); `inside` = ZMP inside the zone; adds into `du`.
    pub fn update(&mut self, err: &[f64], inside: bool, du: &mut [f64]) {
        for (j, g, s) in self.joints.iter_mut() {
            g.kp.step(inside);
            g.ki.step(inside);
            g.kd.step(inside);
            du[*j] += s.step(g, err[*j]);
        }
    }
}

/// Adds each twin's share of the support joint's correction: `du[to] += sign · du[from]`
/// (the source values are read before any twin is written; any number of twins). `add` is a
/// work buffer of `du`'s length (overwritten), so that the per-sample path does not allocate.
pub fn apply_twins(twins: &[Twin], du: &mut [f64], add: &mut [f64]) {
    debug_assert_eq!(du.len(), add.len());
    add.fill(0.0);
    for t in twins {
        add[t.to - 1] += t.sign * du[t.from - 1];
    }
    for (d, a) in du.iter_mut().zip(add.iter()) {
        *d += *a;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn schedule_grows_and_shrinks_within_bounds() {
        let mut g = ScheduledGain {
            value: 0.0,
            min: 0.0,
            max: 0.25,
            inc: 0.1,
            dec: 0.01,
        };
        g.step(true);
        g.step(true);
        assert!((g.value - 0.2).abs() < 1e-15);
        g.step(true);
        assert_eq!(g.value, 0.25);
        g.step(false);
        assert!((g.value - 0.24).abs() < 1e-15);
        for _ in 0..100 {
            g.step(false);
        }
        assert_eq!(g.value, 0.0);
    }

    #[test]
    fn zone_test_hysteresis() {
        let mut z = ZoneTest {
            zone_mm: 5.0,
            hysteresis_mm: 1.0,
            outside: [false; 2],
        };
        let seq = [5.5, 6.1, 5.0, 4.2, 3.9, 5.9, 6.0, 6.01];
        let out: Vec<bool> = seq.iter().map(|&e| z.update([e, 0.0])[0]).collect();
        assert_eq!(out, [false, true, true, true, false, false, false, true]);
        // h = 0 is the paper's plain test.
        z.hysteresis_mm = 0.0;
        z.outside = [false; 2];
        let out: Vec<bool> = seq.iter().map(|&e| z.update([e, -e])[1]).collect();
        assert_eq!(out, seq.map(|e| e > 5.0));
    }

    #[test]
    fn pid_is_eq4() {
        let k = |v| ScheduledGain {
            value: v,
            min: v,
            max: v,
            inc: 0.0,
            dec: 0.0,
        };
        let g = PidGains {
            kp: k(2.0),
            ki: k(0.5),
            kd: k(3.0),
        };
        let mut s = PidState::NEW;
        assert_eq!(s.step(&g, 1.0), 2.0 + 0.5); // no difference at the first sample
        assert_eq!(s.step(&g, 0.5), 1.0 + 0.5 * 1.5 + 3.0 * -0.5);
    }
}
