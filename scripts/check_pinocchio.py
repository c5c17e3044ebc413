#!/usr/bin/env python3
"""Cross-check halfstep's rigid-body dynamics against Pinocchio on halfstep's own URDF export.

Usage: check_pinocchio.py [BINARY] [--n 200] [--seed 0] [--rtol 1e-8] [--rtol-impact 1e-8] [--no-impact]
                          [--urdf PATH] [--json OUT]
  BINARY  path to the halfstep binary (default target/release/halfstep)

Needs Python with `pin` (Pinocchio >= 3) and numpy, e.g. /work/pinvenv/bin/python.

Compared per random state (q uniform in +-0.6 rad clipped to the URDF limits, v and a uniform in [-1, 1]):
  RNEA tau; ABA accelerations from a random tau; CRBA through M a + nle = tau (M, nle from Pinocchio,
  tau from halfstep's RNEA); CoM; root wrench (ground reaction, world frame, about the world origin);
  ZMP (p_x = -n_y/f_z, p_y = n_x/f_z). Also |aba(rnea(a)) - a| inside Pinocchio and inside halfstep,
  and cond(M) for a few states.
Weld: the closed-chain forward dynamics of a double support (`weld` input of `halfstep dynamics`:
  toes_l welded, joints 1-6 held) against pin.forwardDynamics with the constraint rows J (the link's
  LOCAL velocity, the held joints) and gamma (its LOCAL acceleration at ddq = 0); compared: the
  accelerations (--rtol-aba, as ABA's) and the weld's wrench in the world (--rtol).
Impact (unless --no-impact): the rigid plastic impact map (`impact` input of `halfstep dynamics`) against
  pin.impulseDynamics (r = 0, no damping) on the same URDF with a JointModelTranslation root (the
  free-floating tree of halfstep's impact: 3 world translations before joint 1, nu = (v_base, qdot)).
  Contact on the swing foot (halfstep's link foot_l) at a random point on it, 6 rows (kind link:
  the point's linear velocity, then the angular velocity, world axes) and 3 rows (kind point), for
  pre-impact base velocities zero and random. Compared: (v_base, qdot) after, the impulses, and
  delta KE (from Pinocchio's floating M); also J nu+ = 0 in Pinocchio for halfstep's nu+.
Each difference is judged relative to the magnitude of the reference (max(1, |ref|_inf)); the script
exits 1 when any relative difference exceeds --rtol (ABA accelerations use --rtol-aba, since they carry
cond(M) ~ 1e6-1e7 of round-off).
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin


def run_dyn(binary, q, v, a=None, tau=None, impact=None, weld=None):
    state = {"q": list(map(float, q)), "v": list(map(float, v))}
    if impact is not None:
        state["impact"] = impact
    if weld is not None:
        state["weld"] = weld
    if a is not None:
        state["a"] = list(map(float, a))
    else:
        state["tau"] = list(map(float, tau))
    p = subprocess.run([binary, "dynamics"], input=json.dumps(state), capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"halfstep dynamics failed (rc {p.returncode}): {p.stderr.strip()}")
    return json.loads(p.stdout)


def pin_root_wrench(model, data, q, v, a):
    """Ground reaction on the tree (world frame, about the world origin) from RNEA forces.

    data.f[1] is joint 1's spatial force in its own frame; joint 1's parent is the universe, so
    liMi[1] is its world placement (oMi is not refreshed by rnea)."""
    pin.rnea(model, data, q, v, a)
    f = data.liMi[1].act(data.f[1])
    return np.array(f.linear), np.array(f.angular)


def zmp_of(force, torque):
    """None when f_z <= 1e-9 (the tree would lift off: no ZMP), as halfstep's zmp_from_wrench."""
    if force[2] <= 1e-9:
        return None
    return np.array([-torque[1] / force[2], torque[0] / force[2]])


def skew(r):
    return np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])


def contact_jacobian(model, data, jid, point, kind):
    """Rows of the world velocity of `point` (world) on joint `jid`'s body: linear (3), then, for kind
    "link", angular (3), world axes (LOCAL_WORLD_ALIGNED, shifted from the joint origin to the point).
    Needs computeJointJacobians (and so the placements) at the current q."""
    J6 = pin.getJointJacobian(model, data, jid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
    r = point - data.oMi[jid].translation
    lin = J6[:3] - skew(r) @ J6[3:]  # v_p = v_o + w x r
    return np.vstack([lin, J6[3:]]) if kind == "link" else lin


def check_impact(args, binary, urdf, qs, rng, upd, failures):
    """The impact section: returns the number of impacts compared."""
    fmodel = pin.buildModelFromUrdf(urdf, pin.JointModelTranslation())
    fdata = fmodel.createData()
    nq = 54
    print(f"impact model: nq={fmodel.nq} nv={fmodel.nv} root {fmodel.joints[1].shortname()}, "
          f"max armature {float(np.max(np.abs(fmodel.armature))):.1e}")
    if fmodel.nv != nq + 3 or fmodel.nq != nq + 3:
        failures.append(f"impact model: nq={fmodel.nq}, nv={fmodel.nv}, expected {nq + 3}")
        return 0
    # Joints 2..55 must be halfstep's joints 1..54 in order, velocity index 3 + (joint number - 1).
    if fmodel.joints[1].shortname() != "JointModelTranslation" or any(
            not fmodel.names[i + 2].startswith(f"j{i + 1:02d}_") or fmodel.idx_vs[i + 2] != 3 + i
            for i in range(nq)):
        failures.append("impact model: joint order (translation root, then j01..j54) differs")
        return 0
    # halfstep's plain model has no armature (its CRBA check above agrees with Pinocchio's default 0).
    if np.any(fmodel.armature != 0.0):
        failures.append("impact model: nonzero armature in Pinocchio, none in halfstep's plain model")
    # The swing foot: halfstep link k is moved by joint k (0-based), i.e. the URDF child link of joint k.
    hs_model = json.loads(subprocess.run([binary, "model", "--json"], check=True, capture_output=True,
                                         text=True).stdout)
    links = [j["link"] for j in hs_model["joints"]]
    foot = links.index("foot_l")
    child = {j.find("child").get("link"): j.get("name") for j in ET.parse(urdf).getroot().iter("joint")}
    urdf_link = f"l{foot + 1:02d}_{links[foot]}"  # halfstep's urdf::link_name
    if urdf_link not in child:
        failures.append(f"impact: no URDF joint has child link {urdf_link}")
        return 0
    jname = child[urdf_link]
    jid = fmodel.getJointId(jname)
    if jid != foot + 2:
        failures.append(f"impact: foot_l (halfstep link {foot}) is Pinocchio joint {jid} ({jname}), "
                        f"expected {foot + 2}")
        return 0
    print(f"impact contact: halfstep link {foot} ({urdf_link}) = Pinocchio joint {jid} ({jname})")

    count = 0
    over = {"link": [], "point": []}  # states whose nu+ or impulse exceed --rtol-impact
    for s, q in enumerate(qs):
        v = rng.uniform(-1, 1, nq)
        local = rng.uniform(-0.1, 0.1, 3)  # a point on the foot, in its joint frame
        base = rng.uniform(-1, 1, 3) if s % 2 else np.zeros(3)
        qf = np.concatenate([np.zeros(3), q])  # the base translation's position is 0 (halfstep's world)
        pin.computeJointJacobians(fmodel, fdata, qf)
        point = np.array(fdata.oMi[jid].act(local))
        for kind in ("link", "point"):
            J = contact_jacobian(fmodel, fdata, jid, point, kind)
            nu0 = np.concatenate([base, v])
            hs = run_dyn(binary, q, v, a=np.zeros(nq), impact={
                "link": foot, "point": list(map(float, point)), "kind": kind,
                "base_vel": list(map(float, base))})["impact"]
            dq = pin.impulseDynamics(fmodel, fdata, qf, nu0, J, 0.0, 0.0).copy()
            lam = np.array(fdata.impulse_c).copy()
            M = np.triu(fdata.M) + np.triu(fdata.M, 1).T  # impulseDynamics ran crba at qf
            nu1 = np.concatenate([hs["base_vel"], hs["v"]])
            upd(f"impact_nu_{kind}", nu1, dq)
            upd(f"impact_impulse_{kind}", hs["impulse"], lam)
            rel = max(float(np.max(np.abs(nu1 - dq))) / max(1.0, float(np.max(np.abs(dq)))),
                      float(np.max(np.abs(np.array(hs["impulse"]) - lam))) / max(1.0, float(np.max(np.abs(lam)))))
            if rel > args.rtol_impact:
                over[kind].append(s)
            ke = lambda x: 0.5 * x @ M @ x
            upd(f"impact_dke_{kind}", hs["delta_ke"], ke(dq) - ke(nu0))
            # halfstep's nu+ stops the contact in Pinocchio's kinematics (relative to |J nu-|).
            upd(f"impact_J_nu_{kind}", (J @ nu1) / max(1.0, float(np.max(np.abs(J @ nu0)))), np.zeros(J.shape[0]))
            count += 1
    for kind, ss in over.items():
        print(f"impact kind {kind}: {len(ss)} of {len(qs)} states over --rtol-impact" + (f" (states {ss[:10]})" if ss else ""))
    return count


def check_weld(args, binary, model, data, qs, rng, upd, failures):
    """Closed-chain forward dynamics (the `weld` input of halfstep dynamics, the double support of
    issue 19) against pin.forwardDynamics with constraint rows: the welded link's LOCAL spatial
    velocity (6 rows: halfstep's toes_l, the trailing toes of a double support) and the held joints
    1-6 (one row each), gamma = the link's LOCAL spatial acceleration at ddq = 0 (gravity excluded).
    Pinocchio solves M ddq = tau - b + J^T lambda, J ddq = -gamma; compared: ddq and the weld's
    wrench in the world (lambda's first 6 rows, a LOCAL force at the joint frame). Returns the count."""
    hs_model = json.loads(subprocess.run([binary, "model", "--json"], check=True, capture_output=True,
                                         text=True).stdout)
    links = [j["link"] for j in hs_model["joints"]]
    toes = links.index("toes_l")
    jid = toes + 1  # Pinocchio joint k + 1 is halfstep joint k (checked in main)
    held = list(range(6))
    nq = model.nv
    count = 0
    for s, q in enumerate(qs):
        v = rng.uniform(-1, 1, nq)
        v[held] = 0.0
        tau = rng.uniform(-1, 1, nq) * 20.0
        pin.forwardKinematics(model, data, q, v, np.zeros(nq))
        gamma_w = np.array(data.a[jid].vector).copy()
        pin.computeJointJacobians(model, data, q)
        Jw = pin.getJointJacobian(model, data, jid, pin.ReferenceFrame.LOCAL)
        H = np.zeros((len(held), nq))
        for i, j in enumerate(held):
            H[i, j] = 1.0
        J = np.vstack([Jw, H])
        gamma = np.concatenate([gamma_w, np.zeros(len(held))])
        ddq = pin.forwardDynamics(model, data, q, v, tau, J, gamma, 0.0).copy()
        lam = np.array(data.lambda_c).copy()
        pin.forwardKinematics(model, data, q)
        fw = data.oMi[jid].act(pin.Force(lam[:6]))
        hs = run_dyn(binary, q, v, tau=tau, weld={"link": toes, "held": held})["weld"]
        upd("weld_a", hs["a"], ddq)
        upd("weld_wrench", np.concatenate([hs["wrench"]["force"], hs["wrench"]["torque"]]),
            np.concatenate([np.array(fw.linear), np.array(fw.angular)]))
        count += 1
    return count


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("binary", nargs="?", default="target/release/halfstep")
    ap.add_argument("--n", type=int, default=200, help="random states (default 200)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--rtol", type=float, default=1e-8, help="relative threshold (default 1e-8)")
    ap.add_argument("--rtol-aba", type=float, default=1e-6,
                    help="relative threshold for ABA accelerations (ill-conditioned M; default 1e-6)")
    ap.add_argument("--rtol-impact", type=float, default=1e-8,
                    help="relative threshold for the impact map (default 1e-8)")
    ap.add_argument("--no-impact", action="store_true", help="skip the impact check")
    ap.add_argument("--urdf", default=None, help="where to write the exported URDF (default: temp file)")
    ap.add_argument("--json", default=None, help="write the summary as JSON here")
    args = ap.parse_args()

    binary = os.path.abspath(args.binary)
    if not os.access(binary, os.X_OK):
        sys.exit(f"no executable at {binary} (build with cargo build --release)")
    urdf = args.urdf or os.path.join(tempfile.mkdtemp(prefix="halfstep_pin_"), "halfstep.urdf")
    subprocess.run([binary, "export-urdf", "-o", urdf], check=True)

    model = pin.buildModelFromUrdf(urdf)
    data = model.createData()
    nq = 54
    failures = []
    print(f"pinocchio {pin.__version__}; URDF {urdf}")
    print(f"model: nq={model.nq} nv={model.nv} njoints={model.njoints} gravity={np.array(model.gravity.linear)}")
    if model.nq != nq or model.nv != nq:
        sys.exit(f"FAIL: nq={model.nq}, nv={model.nv}, expected {nq}")

    # Joint order and names: Pinocchio's joints 1..54 must be the URDF's revolute joints jNN_ in paper order.
    names = list(model.names)[1:]
    bad = [(i + 1, n) for i, n in enumerate(names) if not n.startswith(f"j{i + 1:02d}_")]
    if bad:
        failures.append(f"joint order: {bad[:5]}")
    urdf_joints = [j.get("name") for j in ET.parse(urdf).getroot().iter("joint") if j.get("type") != "fixed"]
    if urdf_joints != names:
        failures.append("joint names differ between URDF and Pinocchio model")
    if any(model.joints[i].shortname() not in ("JointModelRX", "JointModelRY", "JointModelRZ",
                                                "JointModelRevoluteUnaligned") for i in range(1, model.njoints)):
        failures.append("non-revolute joint in Pinocchio model")
    if any(model.idx_qs[i] != i - 1 for i in range(1, model.njoints)):
        failures.append("idx_q != joint number - 1")
    print(f"joint order/names: {'OK' if not bad and urdf_joints == names else 'MISMATCH'} "
          f"({names[0]} .. {names[-1]})")

    # Total mass (Pinocchio) vs the mass halfstep's RNEA implies: static f_z = m g at any q.
    mass_pin = sum(model.inertias[i].mass for i in range(1, model.njoints))
    mass_urdf = sum(float(m.get("value")) for m in ET.parse(urdf).getroot().iter("mass"))

    rng = np.random.default_rng(args.seed)
    lo = np.maximum(model.lowerPositionLimit, -0.6)
    hi = np.minimum(model.upperPositionLimit, 0.6)
    swap = lo > hi  # a limit range that lies outside +-0.6: sample inside the limits
    lo[swap], hi[swap] = model.lowerPositionLimit[swap], model.upperPositionLimit[swap]

    keys = ["tau_rnea", "a_aba", "M_a_plus_nle", "com", "root_force", "root_torque", "zmp",
            "aba_rnea_pin", "aba_rnea_halfstep"]
    worst = {k: [0.0, 0.0] for k in keys}  # abs, rel
    conds = []
    mass_hs = None
    n_liftoff = 0

    def upd(k, x, ref):
        x, ref = np.atleast_1d(np.asarray(x, float)), np.atleast_1d(np.asarray(ref, float))
        d = float(np.max(np.abs(x - ref)))
        r = d / max(1.0, float(np.max(np.abs(ref))))
        worst[k][0] = max(worst[k][0], d)
        worst[k][1] = max(worst[k][1], r)

    qs = []
    for s in range(args.n):
        q = rng.uniform(lo, hi)
        v = rng.uniform(-1, 1, nq)
        a = rng.uniform(-1, 1, nq)
        tau_r = rng.uniform(-1, 1, nq) * 10.0
        if s == 0:
            q, v, a = np.zeros(nq), np.zeros(nq), np.zeros(nq)  # standing, static: f_z = m g
        qs.append(q)

        # Inverse dynamics and everything that goes with it (halfstep: tau, com, wrench, zmp at a).
        hs = run_dyn(binary, q, v, a=a)
        tau_p = pin.rnea(model, data, q, v, a).copy()
        upd("tau_rnea", hs["tau"], tau_p)

        M = pin.crba(model, data, q)
        M = np.triu(M) + np.triu(M, 1).T
        nle = pin.nonLinearEffects(model, data, q, v).copy()
        upd("M_a_plus_nle", M @ a + nle, np.array(hs["tau"]))  # halfstep tau vs Pinocchio's M and nle
        if s < 10:
            conds.append(float(np.linalg.cond(M)))

        upd("com", hs["com"], pin.centerOfMass(model, data, q))
        f_p, n_p = pin_root_wrench(model, data, q, v, a)
        upd("root_force", hs["root_wrench"]["force"], f_p)
        upd("root_torque", hs["root_wrench"]["torque"], n_p)
        z_p = zmp_of(f_p, n_p)
        if (hs["zmp"] is None) != (z_p is None):
            failures.append(f"state {s}: zmp null mismatch ({hs['zmp']} vs {z_p})")
        elif z_p is not None:
            upd("zmp", hs["zmp"], z_p)
        else:
            n_liftoff += 1
        if s == 0:
            mass_hs = hs["root_wrench"]["force"][2] / 9.81
        # halfstep's own aba(rnea(a)): its `a` output here is ABA of its RNEA tau.
        upd("aba_rnea_halfstep", hs["a"], a)

        # Forward dynamics from a random tau.
        hs2 = run_dyn(binary, q, v, tau=tau_r)
        a_p = pin.aba(model, data, q, v, tau_r).copy()
        upd("a_aba", hs2["a"], a_p)
        upd("aba_rnea_pin", pin.aba(model, data, q, v, pin.rnea(model, data, q, v, a)), a)

    # The impact map, on the same configurations (its own random v, base velocity and contact point).
    n_impacts = 0
    impact_keys = []
    if not args.no_impact:
        impact_keys = [f"impact_{x}_{k}" for k in ("link", "point") for x in ("nu", "impulse", "dke", "J_nu")]
        worst.update({k: [0.0, 0.0] for k in impact_keys})
        n_impacts = check_impact(args, binary, urdf, qs, np.random.default_rng([args.seed, 19]), upd, failures)
        keys = keys + impact_keys

    # The closed chain of a double support, on the same configurations.
    weld_keys = ["weld_a", "weld_wrench"]
    worst.update({k: [0.0, 0.0] for k in weld_keys})
    n_welds = check_weld(args, binary, model, data, qs, np.random.default_rng([args.seed, 23]), upd, failures)
    keys = keys + weld_keys
    print(f"weld: {n_welds} closed-chain solves (toes_l welded, joints 1-6 held)")

    # Summary.
    thr = {k: args.rtol for k in keys}
    thr["weld_a"] = args.rtol_aba
    thr["a_aba"] = thr["aba_rnea_pin"] = thr["aba_rnea_halfstep"] = args.rtol_aba
    for k in impact_keys:
        thr[k] = args.rtol_impact
    if impact_keys:
        print(f"impact: {n_impacts} impacts (kind link and point on {len(qs)} states; base_vel 0 on even states)")
    print(f"\nmass: Pinocchio {mass_pin:.12f} kg, URDF sum {mass_urdf:.12f} kg, "
          f"halfstep static f_z/g {mass_hs:.12f} kg")
    upd_mass = abs(mass_pin - mass_hs) / mass_pin
    if upd_mass > args.rtol:
        failures.append(f"mass differs: {mass_pin} vs {mass_hs}")
    print(f"cond(M) over {len(conds)} states: min {min(conds):.3e}, median {np.median(conds):.3e}, "
          f"max {max(conds):.3e}")
    print(f"ZMP: {n_liftoff} of {args.n} states have f_z <= 0 (no ZMP, null in both)")
    print(f"\n{args.n} states, seed {args.seed}; rel = abs / max(1, |ref|_inf)")
    print(f"{'quantity':<22} {'max abs diff':>14} {'max rel diff':>14} {'threshold':>10}  result")
    for k in keys:
        ok = worst[k][1] <= thr[k]
        if not ok:
            failures.append(f"{k}: rel {worst[k][1]:.3e} > {thr[k]:.0e}")
        print(f"{k:<22} {worst[k][0]:>14.3e} {worst[k][1]:>14.3e} {thr[k]:>10.0e}  {'ok' if ok else 'FAIL'}")
    print(f"{'mass':<22} {abs(mass_pin - mass_hs):>14.3e} {upd_mass:>14.3e} {args.rtol:>10.0e}  "
          f"{'ok' if upd_mass <= args.rtol else 'FAIL'}")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump({"n": args.n, "seed": args.seed, "mass_pin": mass_pin, "mass_halfstep": mass_hs, "zmp_null_states": n_liftoff,
                       "impacts": n_impacts,
                       "cond_M": conds, "max_abs": {k: worst[k][0] for k in keys},
                       "max_rel": {k: worst[k][1] for k in keys}, "failures": failures}, fh, indent=1)
    if failures:
        print("\nFAIL:\n  " + "\n  ".join(failures))
        return 1
    print("\nall checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
