//! Designing a reference half-step for any model with leg roles (issue 23): the method of
//! `scripts/design_gait.py`, which designed the paper body's shipped gait, written over the
//! model's roles instead of the paper body's hand-coded legs, so that a robot imported from URDF
//! gets its gait from its own size (`halfstep design-gait`).
//!
//! The ZMP path goes from heel to toe inside the support sole (a quintic blend, [`DesignOptions`]
//! says where); the CoM follows the linear inverted pendulum over it (ẍ = ω²(x − p), boundary
//! values at both ends, solved by finite differences); the pelvis is placed, upright, so that the
//! whole body's CoM (trunk and arms at 0) is on that path; both legs' five main joints by inverse
//! kinematics (support: the hip centre and the pelvis's tilt; swing: the ankle on its path and the
//! foot's pitch), at each keyframe. The semi-inverse method then corrects what remains with the
//! trunk. Lengths scale with the hip height of the straight-legged model, so the paper body's
//! 0.30 m step becomes 0.30 · (h / 0.93 m) on a robot whose hip is at h.

use crate::dynamics::{self, Data};
use crate::error::{Error, Result};
use crate::model::Model;
use crate::scenario::ZmpReference;
use crate::spatial::V3;
use crate::walk::replan::{Newton, ik5, point_and_tilt};
use std::collections::BTreeMap;

/// The paper body's straight-legged hip height, m (what the paper gait's lengths are relative to).
const PAPER_HIP_M: f64 = 0.929;

/// The design's choices; lengths relative to the paper body are scaled by hip height.
#[derive(Clone, Debug)]
pub struct DesignOptions {
    /// The walk's periodic gait (`--walk`): the swing foot flat from one step behind to one step
    /// ahead, the CoM from the midline back to it. Otherwise the paper's half-step: toe-off
    /// (toes 15° down) behind to heel strike (toes 10° up) ahead.
    pub walk: bool,
    /// Step length (walk: ankle to ankle), m; `None`: 0.30 m scaled.
    pub step_m: Option<f64>,
    /// The hip's height over the straight-legged one (the knees' bend): 0.97, the paper gait's.
    pub hip_height_fraction: f64,
    /// Keyframes over the half-step (the paper scenario's 11).
    pub keyframes: usize,
    /// Key the keyframes by joint number (the built-in body's scenarios) instead of joint name
    /// (a robot's).
    pub keys_by_number: bool,
    /// A standing posture of the joints off the legs (joint index, rad): held through the
    /// half-step (constant keyframes) instead of 0; an SRDF's (`Scenario::robot_posture`).
    pub posture: Vec<(usize, f64)>,
}

impl Default for DesignOptions {
    fn default() -> Self {
        DesignOptions {
            walk: false,
            step_m: None,
            hip_height_fraction: 0.97,
            keyframes: 11,
            keys_by_number: false,
            posture: Vec::new(),
        }
    }
}

/// A designed gait: the scenario's `[gait]` keyframes and `[zmp_reference]`.
#[derive(Clone, Debug)]
pub struct Design {
    /// Keyframe times, s.
    pub times_s: Vec<f64>,
    /// Keyframes in degrees, by scenario key (joint numbers or names: `keys_by_number`).
    pub joints_deg: BTreeMap<String, Vec<f64>>,
    /// The ZMP path.
    pub zmp: ZmpReference,
    /// The CoM (x, y, z) the design put at each keyframe, m.
    pub com_m: Vec<V3>,
    /// The scale of the paper body's lengths (hip height / 0.929 m).
    pub scale: f64,
}

const IK: Newton = Newton {
    iters: 50,
    h: 1e-7,
    tol: 1e-11,
    accept: 1e-8,
    max_step: 0.2,
};

fn smooth(s: f64) -> f64 {
    let s = s.clamp(0.0, 1.0);
    s * s * s * (10.0 - 15.0 * s + 6.0 * s * s)
}

/// x'' = ω²(x − p) on the grid `t` (uniform) with x(0) = b0, x(T) = b1, by finite differences
/// (a tridiagonal solve).
fn lip_path(p: &[f64], dt: f64, w2: f64, b0: f64, b1: f64) -> Vec<f64> {
    let n = p.len();
    let (mut c, mut d) = (vec![0.0; n], vec![0.0; n]);
    let (a, b) = (1.0 / (dt * dt), -2.0 / (dt * dt) - w2);
    d[0] = b0;
    for i in 1..n - 1 {
        let rhs = -w2 * p[i] - if i == 1 { a * b0 } else { 0.0 };
        let rhs = rhs - if i == n - 2 { a * b1 } else { 0.0 };
        let den = b - if i > 1 { a * c[i - 1] } else { 0.0 };
        c[i] = a / den;
        d[i] = (rhs - if i > 1 { a * d[i - 1] } else { 0.0 }) / den;
    }
    let mut x = vec![0.0; n];
    x[0] = b0;
    x[n - 1] = b1;
    for i in (1..n - 1).rev() {
        x[i] = d[i] - if i < n - 2 { c[i] * x[i + 1] } else { 0.0 };
    }
    x
}

/// Designs the half-step of `model` (re-rooted at its support sole, with leg roles) for a
/// half-step of `duration_s`, its ZMP path keeping `margin_m` from the sole's edge.
pub fn design_gait(
    model: &Model,
    duration_s: f64,
    margin_m: f64,
    opts: &DesignOptions,
) -> Result<Design> {
    let support = model.roles.support_leg()?.main();
    let swing = model.roles.swing_leg()?.main();
    let hip = model.roles.support_hip()?;
    let (pelvis, ankle) = (model.pelvis, model.swing_foot[0]);
    let nv = model.nv();
    let mut d = Data::new(model);
    // The posture off the legs (the legs' ten main joints are designed).
    let legs: Vec<usize> = support.iter().chain(swing.iter()).copied().collect();
    let posture: Vec<(usize, f64)> = opts
        .posture
        .iter()
        .copied()
        .filter(|(j, _)| *j < nv && !legs.contains(j) && !model.roles.held.contains(*j))
        .collect();
    let mut q0 = vec![0.0; nv];
    for &(j, v) in &posture {
        q0[j] = v;
    }
    dynamics::forward_kinematics(model, &mut d, &q0);
    let hip0 = d.o_m_i[hip].p;
    let ankle0 = d.o_m_i[ankle].p;
    let scale = hip0.z / PAPER_HIP_M;
    // The support sole's extent, and the swing sole's around its ankle (toe-off and heel strike).
    let sole = crate::gait::standing_sole(model);
    let ([x0, y0], [x1, y1]) = sole.bounds();
    if !(x1 - x0 > 2.0 * margin_m + 0.02 && y1 - y0 > 2.0 * margin_m) {
        return Err(Error::input(
            "zmp_reference.margin_m",
            format!(
                "the support sole ({:.0} x {:.0} mm) leaves no room for a ZMP path {:.0} mm inside it",
                (x1 - x0) * 1e3,
                (y1 - y0) * 1e3,
                margin_m * 1e3
            ),
        ));
    }
    let (mut sx0, mut sx1) = (f64::MAX, f64::MIN);
    for &l in &model.swing_foot {
        for p in &model.links[l].sole_m {
            let w = d.o_m_i[l].point(*p) - ankle0;
            (sx0, sx1) = (sx0.min(w.x), sx1.max(w.x));
        }
    }
    let h_a = ankle0.z;
    // The ZMP path: the paper's −0.02 → 0.09 m on a sole spanning [−0.065, 0.195] m with a 0.02 m
    // margin, i.e. from 11 % to 61 % of the room inside the margin; 5 % of the sole's width
    // toward the swing side (the paper's 5 mm medial).
    let (rx0, rx1) = (x0 + margin_m, x1 - margin_m);
    let zx0 = rx0 + 0.114 * (rx1 - rx0);
    let zx1 = rx0 + 0.614 * (rx1 - rx0);
    let side = (ankle0.y - 0.5 * (y0 + y1)).signum();
    let zy = 0.5 * (y0 + y1) + side * 0.05 * (y1 - y0);
    let nk = opts.keyframes.max(3);
    let times: Vec<f64> = (0..nk)
        .map(|k| duration_s * k as f64 / (nk - 1) as f64)
        .collect();
    let zmp_x = |t: f64| zx0 + (zx1 - zx0) * smooth(t / duration_s);
    // The swing foot's path and the CoM's boundary values.
    let step = opts.step_m.unwrap_or(0.30 * scale);
    let lift = 0.055 * scale;
    // The midline between the feet (the support sole's centre and the swing ankle).
    let mid_y = 0.5 * (ankle0.y + 0.5 * (y0 + y1));
    let foot = |t: f64| -> (V3, f64) {
        let s = t / duration_s;
        let up = lift * (std::f64::consts::PI * s).sin().powi(2);
        if opts.walk {
            let x = -step + 2.0 * step * smooth(s);
            // 1 mm above the ground at lift-off, 3 mm below it at the end: the foot strikes
            // the ground (moving down) just before the single support's end.
            let z = h_a + 0.001 - 0.004 * smooth(s) + up;
            (V3::new(x, ankle0.y, z), 0.0)
        } else {
            let (xa, xb) = (-0.26 / 0.30 * step, step);
            let x = xa + (xb - xa) * smooth(s);
            let (p0, p1) = (15f64.to_radians(), (-10f64).to_radians());
            let pitch = p0 * (1.0 - smooth(s)) + p1 * smooth(s);
            let z0 = 0.002 + p0.sin() * sx1 + p0.cos() * h_a;
            let z1 = 0.002 + p1.sin() * sx0 + p1.cos() * h_a;
            (V3::new(x, ankle0.y, z0 + (z1 - z0) * smooth(s) + up), pitch)
        }
    };
    // CoM height: the standing crouch's; then the LIP over a fine grid.
    let nf = 201;
    let dt = duration_s / (nf - 1) as f64;
    let px: Vec<f64> = (0..nf).map(|i| zmp_x(i as f64 * dt)).collect();
    let hip_z = opts.hip_height_fraction * hip0.z;
    let z_com = dynamics::center_of_mass(model, &mut d, &q0).z - (hip0.z - hip_z);
    let w2 = -model.gravity.z / z_com;
    let (cx, cy) = if opts.walk {
        let c0 = 0.5 * (zx0 + zx1);
        (
            lip_path(&px, dt, w2, c0 - step / 2.0, c0 + step / 2.0),
            lip_path(&vec![zy; nf], dt, w2, mid_y, mid_y),
        )
    } else {
        let b = 0.075 * scale;
        let cy0 = zy + 0.485 * (mid_y - zy);
        (
            lip_path(&px, dt, w2, zx0 - b, zx1 + b),
            lip_path(&vec![zy; nf], dt, w2, cy0, cy0),
        )
    };
    let at = |c: &[f64], t: f64| {
        let u = (t / dt).clamp(0.0, (nf - 1) as f64);
        let i = (u.floor() as usize).min(nf - 2);
        c[i] + (c[i + 1] - c[i]) * (u - i as f64)
    };
    // Keyframes: pelvis placed so that the CoM is on the path; each solve starts from the last.
    let mut q = q0.clone();
    // A bent-knee start (the straight leg is singular): each knee toward the side of its limits
    // (the reversed support chain's angles are minus the anatomical ones, so its knee bends the
    // other way).
    let bend = 2.0 * (opts.hip_height_fraction.clamp(0.5, 1.0)).acos();
    let knee_s = model.roles.support_leg()?.knee;
    let knee_w = model.roles.swing_leg()?.knee;
    let mut vals: Vec<[f64; 10]> = Vec::with_capacity(nk);
    let mut com_m = Vec::with_capacity(nk);
    for (k, &t) in times.iter().enumerate() {
        let c = V3::new(at(&cx, t), at(&cy, t), 0.0);
        let arc = 0.012 * scale * (std::f64::consts::PI * t / duration_s).sin();
        let mut goal = V3::new(c.x, c.y + (hip0.y - mid_y), hip_z + arc);
        let (a, pitch) = foot(t);
        let mut com = V3::ZERO;
        for it in 0..30 {
            let hip_goal = [goal.x, goal.y, goal.z, 0.0, 0.0];
            let ankle_goal = [a.x, a.y, a.z, pitch.sin(), 0.0];
            let mut solve = |q: &mut Vec<f64>| {
                ik5(
                    model,
                    &mut d,
                    q,
                    support,
                    &point_and_tilt(hip, pelvis),
                    hip_goal,
                    IK,
                )
                .is_some()
                    && ik5(
                        model,
                        &mut d,
                        q,
                        swing,
                        &point_and_tilt(ankle, ankle),
                        ankle_goal,
                        IK,
                    )
                    .is_some()
            };
            if k == 0 && it == 0 {
                // Each knee bends to the side its limits allow (the larger range).
                for j in [knee_s, knee_w] {
                    let (lo, hi) = model.joints[j].limits_rad;
                    q[j] = if hi.abs() >= lo.abs() { bend } else { -bend };
                }
            }
            let ok = solve(&mut q);
            if !ok {
                return Err(Error::input(
                    "design",
                    format!(
                        "the legs cannot reach their targets at t = {t:.3} s (hip at ({:.3}, {:.3}, {:.3}) m, swing ankle at ({:.3}, {:.3}, {:.3}) m)",
                        goal.x, goal.y, goal.z, a.x, a.y, a.z
                    ),
                ));
            }
            com = dynamics::center_of_mass(model, &mut d, &q);
            let e = V3::new(c.x - com.x, c.y - com.y, 0.0);
            goal += e;
            if e.x.abs().max(e.y.abs()) < 1e-7 {
                break;
            }
        }
        if let Some(&j) = support.iter().chain(swing.iter()).find(|&&j| {
            !(model.joints[j].limits_rad.0..=model.joints[j].limits_rad.1).contains(&q[j])
        }) {
            return Err(Error::input(
                "design",
                format!(
                    "at t = {t:.3} s joint {} ({}) is {:.1} deg, outside its limits",
                    j + 1,
                    model.joints[j].name,
                    q[j].to_degrees()
                ),
            ));
        }
        let mut row = [0.0; 10];
        for (k, &j) in support.iter().chain(swing.iter()).enumerate() {
            row[k] = q[j];
        }
        vals.push(row);
        com_m.push(com);
    }
    let key = |j: usize| -> String {
        if opts.keys_by_number {
            (j + 1).to_string()
        } else {
            model.joints[j].name.clone()
        }
    };
    let mut joints_deg = BTreeMap::new();
    for (k, &j) in support.iter().chain(swing.iter()).enumerate() {
        joints_deg.insert(key(j), vals.iter().map(|r| r[k].to_degrees()).collect());
    }
    for &(j, v) in &posture {
        joints_deg.insert(key(j), vec![v.to_degrees(); nk]);
    }
    Ok(Design {
        zmp: ZmpReference {
            x_m: times.iter().map(|&t| zmp_x(t)).collect(),
            y_m: vec![zy; nk],
            times_s: times.clone(),
            margin_m,
        },
        times_s: times,
        joints_deg,
        com_m,
        scale,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// On the built-in body the design reproduces the shipped gait (made by
    /// `scripts/design_gait.py`, whose CoM height is a fixed 0.99 m where this one uses the
    /// crouched body's) to within 1° at every keyframe, and its ZMP path to 0.5 mm.
    #[test]
    fn the_paper_body_gets_the_shipped_gait_back() {
        let sc = crate::scenario::Scenario::paper();
        let model = sc.build_model().unwrap();
        let opts = DesignOptions {
            keys_by_number: true,
            ..DesignOptions::default()
        };
        let d = design_gait(&model, 0.5, 0.02, &opts).unwrap();
        assert_eq!(d.joints_deg.len(), 10);
        let mut worst: f64 = 0.0;
        for (k, v) in &sc.gait.joints_deg {
            let mine = &d.joints_deg[k];
            for (a, b) in mine.iter().zip(v) {
                worst = worst.max((a - b).abs());
            }
        }
        assert!(worst < 1.0, "{worst} deg");
        for (a, b) in d.zmp.x_m.iter().zip(&sc.zmp_reference.x_m) {
            assert!((a - b).abs() < 5e-4, "{a} vs {b}");
        }
        assert!((d.scale - 1.0).abs() < 0.01);
    }

    #[test]
    fn the_lip_path_meets_its_ends_and_its_equation() {
        let n = 101;
        let dt = 0.005;
        let p: Vec<f64> = (0..n).map(|i| 0.01 * i as f64 * dt).collect();
        let w2 = 9.81;
        let x = lip_path(&p, dt, w2, -0.05, 0.1);
        assert!((x[0] + 0.05).abs() < 1e-15 && (x[n - 1] - 0.1).abs() < 1e-15);
        for i in 1..n - 1 {
            let acc = (x[i + 1] - 2.0 * x[i] + x[i - 1]) / (dt * dt);
            assert!((acc - w2 * (x[i] - p[i])).abs() < 1e-9, "{i}");
        }
    }
}
