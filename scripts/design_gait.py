#!/usr/bin/env python3
"""Design the default leg keyframes of the paper scenario (a reconstruction: the paper's gait
figures are lost).

Idea: choose the ZMP reference (heel -> toes) and a linear-inverted-pendulum CoM path that it
implies; place the pelvis so that the whole body's CoM (with the trunk upright) follows that path;
solve the legs' inverse kinematics for the pelvis and a swing-foot path (toe-off behind, heel
strike ahead, ground clearance). The semi-inverse solver in halfstep then corrects the remaining
ZMP error with the trunk, which therefore stays small. The output is the `[gait]` TOML block with
joint keyframes in degrees; halfstep splines them (C2) at run time.

Usage: scripts/design_gait.py [path/to/halfstep] [--walk [--ds=T] [--step=L]]   (needs numpy; uses `halfstep dynamics` for CoM)

--walk (issue 19, scenarios/walk-*.toml): a half-step that repeats itself across an instantaneous
support exchange, mirrored. The paper's half-step runs from toe-off to heel strike and leaves the
double support out, so at its heel strike the CoM is 0.13 m lateral of the landing sole and the
next half-step cannot start from there. Here the swing foot goes flat from one step length behind
to one step length ahead (+-STEP_L), and the CoM's boundary values make the gait periodic under
the mirror: x from c0 - STEP_L/2 to c0 + STEP_L/2 (c0 the ZMP path's midpoint; the LIP solution
is then antisymmetric, so its end velocity equals its start velocity), y from the midline back to
the midline (hip_w/2; its end velocity is minus its start velocity, which the mirror undoes).

--ds=T (with --walk; scenarios/walk-ds-pid.toml): the same for a walk with a double support of T s
after each heel strike: the single support's CoM covers STEP_L less what the double support carries
it (its speed times T), and starts and ends nearer its support foot by half the lateral distance
the double support carries it.
"""
import json, subprocess, sys
import numpy as np

ARGS = [a for a in sys.argv[1:] if not a.startswith("--")]
WALK = "--walk" in sys.argv
# --ds=T (with --walk): a double support of T s follows each heel strike (walk.double_support).
DS = float(next((a.split("=", 1)[1] for a in sys.argv[1:] if a.startswith("--ds=")), "0"))
EXE = ARGS[0] if ARGS else "target/release/halfstep"
STEP_L = float(next((a.split("=", 1)[1] for a in sys.argv[1:] if a.startswith("--step=")), "0.30"))
# --walk: ankle-to-ankle step length, m (--step=L; default 0.30)
H = 1.75
T = 0.50            # single-support duration, s (normal gait: 0.4-0.5 s)
NK = 11             # keyframes
h_a, L_s, L_t = 0.0390 * H, 0.2493 * H, 0.2425 * H
hip_w = 0.100 * H
L_f = 0.1482 * H
x_heel = -0.25 * L_f
x_tip = x_heel + L_f
ZMP_X0, ZMP_X1, ZMP_Y = -0.02, 0.09, 0.005
G = 9.81

def Rx(a):
    c, s = np.cos(a), np.sin(a); return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
def Ry(a):
    c, s = np.cos(a), np.sin(a); return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])

def smooth(s):  # quintic 0->1 with zero velocity and acceleration at both ends
    s = np.clip(s, 0, 1); return s**3 * (10 - 15 * s + 6 * s * s)

def zmp_ref(t):
    return ZMP_X0 + (ZMP_X1 - ZMP_X0) * smooth(t / T), ZMP_Y

def support_fk(q7, q9, q10, q13, q15):
    """Pelvis frame (at the support hip) from the support ankle (world (0,0,h_a))."""
    R = Ry(q7) @ Rx(q9)
    knee = np.array([0, 0, h_a]) + R @ np.array([0, 0, L_s])
    R = R @ Ry(q10)
    hip = knee + R @ np.array([0, 0, L_t])
    R = R @ Ry(q13) @ Rx(q15)
    return hip, R

def swing_fk(hip_r, Rp, q16, q18, q19, q22, q24):
    hip = hip_r + Rp @ np.array([0, hip_w, 0])
    R = Rp @ Rx(q16) @ Ry(q18)
    knee = hip + R @ np.array([0, 0, -L_t])
    R = R @ Ry(q19)
    ank = knee + R @ np.array([0, 0, -L_s])
    R = R @ Rx(q22) @ Ry(q24)
    return ank, R

def newton(f, x0, iters=50):
    x = np.array(x0, float)
    for _ in range(iters):
        r = f(x)
        if np.max(np.abs(r)) < 1e-12: break
        J = np.zeros((len(r), len(x)))
        for k in range(len(x)):
            d = np.zeros(len(x)); d[k] = 1e-7
            J[:, k] = (f(x + d) - r) / 1e-7
        # A damped step (at most 0.2 rad a joint): a full Newton step can jump by whole turns.
        x = x - np.clip(np.linalg.lstsq(J, r, rcond=None)[0], -0.2, 0.2)
    if np.max(np.abs(f(x))) > 1e-8:
        sys.exit(f"design_gait: the leg IK does not converge (residual {np.max(np.abs(f(x))):.2e})")
    return x

def ik_support(hip_target, guess):
    def f(x):
        hip, R = support_fk(*x)
        # pelvis upright: R's z axis vertical and x axis horizontal
        return np.concatenate([hip - hip_target, [R[0, 2], R[1, 2]]])
    return newton(f, guess)

def ik_swing(hip_r, Rp, ank_target, pitch, guess):
    def f(x):
        ank, R = swing_fk(hip_r, Rp, *x)
        Rt = Ry(pitch)
        return np.concatenate([ank - ank_target, [R[1, 2] - Rt[1, 2], R[0, 2] - Rt[0, 2]]])
    return newton(f, guess)

def swing_foot_walk(t):
    """Flat from -STEP_L to +STEP_L (sole 1 mm above the ground at both ends), lifted between."""
    s = t / T
    x = -STEP_L + 2 * STEP_L * smooth(s)
    lift = 0.055 * np.sin(np.pi * s) ** 2
    return np.array([x, hip_w, h_a + 0.001 + lift]), 0.0

def swing_foot(t):
    if WALK:
        return swing_foot_walk(t)
    s = t / T
    x = -0.26 + (0.30 + 0.26) * smooth(s)
    pitch = np.radians(15) * (1 - smooth(s)) + np.radians(-10) * smooth(s)   # toes down -> toes up
    # ankle height with the toe tip (start) / heel (end) 2 mm above the ground, plus a lift
    z0 = 0.002 + np.sin(np.radians(15)) * x_tip + np.cos(np.radians(15)) * h_a
    z1 = 0.002 + np.sin(np.radians(-10)) * x_heel + np.cos(np.radians(-10)) * h_a
    lift = 0.055 * np.sin(np.pi * s) ** 2
    return np.array([x, hip_w, z0 + (z1 - z0) * smooth(s) + lift]), pitch

def com_of(q):
    out = subprocess.run([EXE, "dynamics"], input=json.dumps({"q": list(q), "v": [0.0] * 54, "a": [0.0] * 54}),
                         capture_output=True, text=True, check=True).stdout
    return np.array(json.loads(out)["com"])

def full_q(xs, xw):
    q = np.zeros(54)
    q[6], q[8], q[9], q[12], q[14] = xs
    q[15], q[17], q[18], q[21], q[23] = xw
    return q

def lipm_path(p, t, z, b0, b1):
    """x'' = w^2 (x - p) with x(0) = b0, x(T) = b1, finite differences."""
    n = len(t); dt = t[1] - t[0]; w2 = G / z
    A = np.zeros((n, n)); rhs = np.zeros(n)
    A[0, 0] = 1; rhs[0] = b0; A[-1, -1] = 1; rhs[-1] = b1
    for i in range(1, n - 1):
        A[i, i - 1] = A[i, i + 1] = 1 / dt**2; A[i, i] = -2 / dt**2 - w2; rhs[i] = -w2 * p[i]
    return np.linalg.solve(A, rhs)

tf = np.linspace(0, T, 201)
px = np.array([zmp_ref(t)[0] for t in tf])
z_com = 0.99
if WALK:
    c0 = (ZMP_X0 + ZMP_X1) / 2
    # With a double support of DS s the CoM advances by about v DS in it (v its speed at the
    # exchange), so the single support covers STEP_L - v DS; laterally it moves toward the new
    # support by |v_y| DS, so the single support starts and ends |v_y| DS / 2 nearer its support
    # foot than the midline. A fixed point in v (DS = 0: the instantaneous exchange's gait).
    dx, dy = STEP_L, 0.0
    for _ in range(30):
        cx = lipm_path(px, tf, z_com, c0 - dx / 2, c0 + dx / 2)
        cy = lipm_path(np.full_like(tf, ZMP_Y), tf, z_com, hip_w / 2 - dy, hip_w / 2 - dy)
        vx, vy = (cx[1] - cx[0]) / (tf[1] - tf[0]), (cy[1] - cy[0]) / (tf[1] - tf[0])
        dx, dy = STEP_L - vx * DS, abs(vy) * DS / 2
    if DS > 0:
        print(f"# double support {DS} s: single support covers {dx:.4f} m in x, lateral offset {dy:.4f} m "
              f"(v_x {vx:.3f}, v_y {vy:.3f} m/s at its start)", file=sys.stderr)
else:
    cx = lipm_path(px, tf, z_com, ZMP_X0 - 0.075, ZMP_X1 + 0.075)
    cy = lipm_path(np.full_like(tf, ZMP_Y), tf, z_com, 0.045, 0.045)
tk = np.linspace(0, T, NK)
ck = np.array([[np.interp(t, tf, cx), np.interp(t, tf, cy)] for t in tk])

keys = []
gs, gw = [0.0, 0.0, -0.2, 0.2, 0.0], [0.0, -0.3, 0.5, 0.0, -0.2]
for t, c in zip(tk, ck):
    hip = np.array([c[0], c[1] - hip_w / 2, 0.902 + 0.012 * np.sin(np.pi * t / T)])  # hip height: a flat arc
    for _ in range(6):
        xs = ik_support(hip, gs)
        hip_r, Rp = support_fk(*xs)
        ank, pitch = swing_foot(t)
        xw = ik_swing(hip_r, Rp, ank, pitch, gw)
        com = com_of(full_q(xs, xw))
        err = np.array([c[0] - com[0], c[1] - com[1], 0])
        hip = hip + err
        gs, gw = xs, xw
        if np.max(np.abs(err[:2])) < 1e-5: break
    keys.append((t, xs, xw, com))
    print(f"# t={t:.3f} com=({com[0]:+.4f},{com[1]:+.4f},{com[2]:.4f}) hip_z={hip_r[2]:.4f}", file=sys.stderr)

names = {7: "xs0", 9: "xs1", 10: "xs2", 13: "xs3", 15: "xs4", 16: "xw0", 18: "xw1", 19: "xw2", 22: "xw3", 24: "xw4"}
print("times_s = [" + ", ".join(f"{t:.3f}" for t, *_ in keys) + "]")
for j, (side, k) in zip([7, 9, 10, 13, 15, 16, 18, 19, 22, 24], [("s", 0), ("s", 1), ("s", 2), ("s", 3), ("s", 4), ("w", 0), ("w", 1), ("w", 2), ("w", 3), ("w", 4)]):
    vals = [np.degrees(xs[k] if side == "s" else xw[k]) for _, xs, xw, _ in keys]
    print(f"\"{j}\" = [" + ", ".join(f"{v:.3f}" for v in vals) + "]")
