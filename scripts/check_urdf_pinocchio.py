#!/usr/bin/env python3
"""halfstep's URDF import and re-rooting at a sole against Pinocchio (issue 23).

For each robot: Pinocchio builds the original URDF with a free flyer; halfstep imports it
(`halfstep import-urdf URDF --sole LINK --state S.json --json`) and re-roots the tree at the sole.
At random postures, velocities and accelerations of the movable joints, the sole held still
(Pinocchio: the base's pose, velocity and acceleration solved so that the sole frame stands where
halfstep's world puts it, with zero velocity and zero spatial acceleration), compare

  - the ground reaction wrench (world frame, about halfstep's world origin): Pinocchio's
    f = J_base^-T tau_base with J the sole frame's WORLD Jacobian,
  - the joint torques tau_j = rnea_j - J_j^T f, by joint name,
  - the centre of mass.

Mimic joints are independent joints in Pinocchio's model (buildModelFromUrdf's default); they
are set to halfstep's locked value (their offset) with zero velocity and acceleration.

Needs Pinocchio (`pip install pin`) and example-robot-data (`pip install example-robot-data`, or
its robots folder named by HALFSTEP_ROBOTS_DIR: Talos, Unitree G1); no robot file is copied into
the repository. Usage:

    cargo build --release --no-default-features --bin halfstep
    python scripts/check_urdf_pinocchio.py [--halfstep target/release/halfstep] [--trials 20]

Exit status 1 when a difference exceeds --tol (default 1e-8).
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np
import pinocchio as pin


def erd_robots():
    """The example-robot-data folder (`.../share/example-robot-data/robots`): $HALFSTEP_ROBOTS_DIR
    where set (as tests/robots.rs reads it: CI unpacks only the URDF/SRDF files there), else the
    installed package's."""
    if os.environ.get("HALFSTEP_ROBOTS_DIR"):
        return os.environ["HALFSTEP_ROBOTS_DIR"]
    try:
        import example_robot_data as erd  # noqa: F401  (pip package of the same name)

        return erd.getModelPath("talos_data/robots/talos_reduced.urdf").rsplit("/talos_data", 1)[0]
    except Exception:
        pass
    import pinocchio

    base = os.path.dirname(pinocchio.__file__)
    for up in range(6):
        d = os.path.join(base, *[".."] * up, "cmeel.prefix", "share", "example-robot-data", "robots")
        if os.path.isdir(d):
            return os.path.normpath(d)
    for p in sys.path:
        d = os.path.join(p, "cmeel.prefix", "share", "example-robot-data", "robots")
        if os.path.isdir(d):
            return d
    sys.exit("example-robot-data not found: pip install example-robot-data")


def halfstep_json(exe, args):
    r = subprocess.run([exe, "import-urdf", *args, "--json"], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"halfstep import-urdf {' '.join(args)}: {r.stderr.strip()}")
    return json.loads(r.stdout)


def check(exe, name, urdf, sole, trials, rng, pkg_dirs):
    extra = [a for d in pkg_dirs for a in ("--package-path", d)]
    info = halfstep_json(exe, [urdf, "--sole", sole, *extra])
    names = info["joint_names"]
    locked = {m["joint"]: m["offset_rad"] for m in info["mimic_locked"]}
    sw = info["rerooted"]["sole_in_world"]
    o_m_sole = pin.SE3(np.array(sw["r"]), np.array(sw["p"]))

    model = pin.buildModelFromUrdf(urdf, pin.JointModelFreeFlyer())
    data = model.createData()
    fid = model.getFrameId(sole)
    assert fid < model.nframes, f"{sole}: no such frame in Pinocchio's model"
    jid = {model.names[j]: j for j in range(1, model.njoints)}
    missing = [n for n in names if n not in jid]
    assert not missing, f"joints halfstep has and Pinocchio has not: {missing}"

    worst = {"ground reaction force N": 0.0, "ground reaction torque N·m": 0.0, "joint torques N·m": 0.0, "CoM m": 0.0}
    for _ in range(trials):
        qj = rng.uniform(-0.6, 0.6, len(names))
        vj = rng.normal(0.0, 1.0, len(names))
        aj = rng.normal(0.0, 3.0, len(names))
        with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
            json.dump({"q": qj.tolist(), "v": vj.tolist(), "a": aj.tolist()}, f)
            state = f.name
        try:
            hs = halfstep_json(exe, [urdf, "--sole", sole, "--state", state, *extra])["dynamics"]
        finally:
            os.unlink(state)

        q = pin.neutral(model)
        v = np.zeros(model.nv)
        a = np.zeros(model.nv)

        def put(jname, x, xd, xdd):
            jm = model.joints[jid[jname]]
            if jm.nq == 2:  # continuous: (cos, sin)
                q[jm.idx_q : jm.idx_q + 2] = [np.cos(x), np.sin(x)]
            else:
                q[jm.idx_q] = x
            v[jm.idx_v] = xd
            a[jm.idx_v] = xdd

        for k, n in enumerate(names):
            put(n, qj[k], vj[k], aj[k])
        for n, off in locked.items():
            put(n, off, 0.0, 0.0)
        # The base so that the sole stands at halfstep's pose in its world.
        pin.framesForwardKinematics(model, data, q)
        b_m_sole = data.oMf[fid]  # base at the identity
        q[:7] = pin.SE3ToXYZQUAT(o_m_sole * b_m_sole.inverse())
        pin.computeJointJacobians(model, data, q)
        pin.framesForwardKinematics(model, data, q)
        jl = pin.getFrameJacobian(model, data, fid, pin.LOCAL)
        v[:6] = -np.linalg.solve(jl[:, :6], jl[:, 6:] @ v[6:])
        a[:6] = 0.0
        pin.forwardKinematics(model, data, q, v, a)
        drift = pin.getFrameAcceleration(model, data, fid, pin.LOCAL).vector
        a[:6] = -np.linalg.solve(jl[:, :6], drift)
        pin.forwardKinematics(model, data, q, v, a)
        assert np.abs(pin.getFrameVelocity(model, data, fid, pin.LOCAL).vector).max() < 1e-9
        assert np.abs(pin.getFrameAcceleration(model, data, fid, pin.LOCAL).vector).max() < 1e-9
        tau = pin.rnea(model, data, q, v, a)
        pin.computeJointJacobians(model, data, q)
        jw = pin.getFrameJacobian(model, data, fid, pin.WORLD)
        wrench = np.linalg.solve(jw[:, :6].T, tau[:6])
        tau_j = tau - jw.T @ wrench
        com = pin.centerOfMass(model, data, q)

        gr = hs["ground_reaction"]
        worst["ground reaction force N"] = max(worst["ground reaction force N"], np.abs(wrench[:3] - gr["force"]).max())
        worst["ground reaction torque N·m"] = max(worst["ground reaction torque N·m"], np.abs(wrench[3:] - gr["torque"]).max())
        for k, n in enumerate(names):
            jm = model.joints[jid[n]]
            worst["joint torques N·m"] = max(worst["joint torques N·m"], abs(tau_j[jm.idx_v] - hs["tau"][k]))
        worst["CoM m"] = max(worst["CoM m"], np.abs(com - hs["com"]).max())
    rr = info["rerooted"]
    print(
        f"{name}: {len(names)} joints ({len(locked)} mimic locked, {len(info['merged'])} fixed merged), "
        f"{info['total_mass_kg']:.3f} kg; re-rooted at {sole}: {rr['nv']} joints; {trials} states"
    )
    for k, x in worst.items():
        print(f"  max |halfstep − Pinocchio| {k}: {x:.2e}")
    return max(worst.values())


def synthetic_urdf(path, rng):
    """A random biped-like tree exercising what the real robots do not: tilted and negative
    axes, rotated joint origins and inertial frames, fixed joints with mass, a continuous joint,
    elements in shuffled order."""

    def inertial():
        a = rng.normal(size=(3, 3))
        i = a @ a.T * 0.01 + np.eye(3) * 0.005
        c, r = rng.uniform(-0.1, 0.1, 3), rng.uniform(-1.0, 1.0, 3)
        return (
            f'<inertial><origin xyz="{c[0]} {c[1]} {c[2]}" rpy="{r[0]} {r[1]} {r[2]}"/>'
            f'<mass value="{rng.uniform(0.5, 5.0)}"/><inertia ixx="{i[0, 0]}" ixy="{i[0, 1]}" ixz="{i[0, 2]}" '
            f'iyy="{i[1, 1]}" iyz="{i[1, 2]}" izz="{i[2, 2]}"/></inertial>'
        )

    links, joints = [f'<link name="base">{inertial()}</link>'], []
    axes = ["0 -1 0", "-1 0 0", "0 0 -1"]

    def add(name, parent, kind, xyz, k):
        links.append(f'<link name="{name}">{inertial()}</link>')
        r = rng.uniform(-0.5, 0.5, 3)
        ax = axes[k % 3] if k % 2 else " ".join(str(x) for x in rng.normal(size=3))
        joints.append(
            f'<joint name="{name}_j" type="{kind}"><parent link="{parent}"/><child link="{name}"/>'
            f'<origin xyz="{xyz}" rpy="{r[0]} {r[1]} {r[2]}"/><axis xyz="{ax}"/>'
            f'<limit lower="-1" upper="1" effort="1" velocity="1"/></joint>'
        )

    for side, y in (("r", -0.1), ("l", 0.1)):
        parent = "base"
        for k in range(6):
            name = f"{side}{k}"
            add(name, parent, "continuous" if k == 3 else "revolute", f"0 {y if k == 0 else 0} {-0.05 if k == 0 else -0.3}", k)
            parent = name
        links.append(f'<link name="{side}_sole">{inertial()}</link>')
        joints.append(
            f'<joint name="{side}_sole_fix" type="fixed"><parent link="{parent}"/><child link="{side}_sole"/>'
            f'<origin xyz="0.02 0 -0.08" rpy="0.1 -0.2 0.3"/></joint>'
        )
    add("t0", "base", "revolute", "0 0 0.1", 1)
    add("t1", "t0", "revolute", "0 0 0.2", 2)
    links.append(f'<link name="head">{inertial()}</link>')
    joints.append('<joint name="head_fix" type="fixed"><parent link="t1"/><child link="head"/><origin xyz="0 0 0.3" rpy="0 0.3 0"/></joint>')
    parts = links + joints
    rng.shuffle(parts)
    with open(path, "w") as f:
        f.write('<?xml version="1.0"?>\n<robot name="synthetic">\n' + "\n".join(parts) + "\n</robot>\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    here = os.path.dirname(os.path.abspath(__file__))
    ap.add_argument("--halfstep", default=os.path.join(os.path.dirname(here), "target", "release", "halfstep"))
    ap.add_argument("--trials", type=int, default=20)
    ap.add_argument("--tol", type=float, default=1e-8)
    ap.add_argument("--seed", type=int, default=23)
    args = ap.parse_args()
    rng = np.random.default_rng(args.seed)
    robots = erd_robots()
    share = os.path.dirname(robots)  # holds example-robot-data/ → package://example-robot-data
    tmp = tempfile.mkdtemp()
    paper = os.path.join(tmp, "halfstep_paper.urdf")
    subprocess.run([args.halfstep, "export-urdf", "-o", paper], check=True)
    synth = os.path.join(tmp, "synthetic.urdf")
    synthetic_urdf(synth, rng)
    cases = [
        ("Talos (talos_reduced_box)", f"{robots}/talos_data/robots/talos_reduced_box.urdf", "right_sole_link"),
        ("Talos (talos_reduced, left sole)", f"{robots}/talos_data/robots/talos_reduced.urdf", "left_sole_link"),
        ("Unitree G1 (29 dof)", f"{robots}/g1_description/urdf/g1_29dof_rev_1_0.urdf", "right_ankle_roll_link"),
        ("halfstep paper body (export-urdf, left foot)", paper, "l24_foot_l"),
        ("synthetic (tilted/negative axes, rotated frames, shuffled)", synth, "r_sole"),
    ]
    worst = 0.0
    for name, urdf, sole in cases:
        worst = max(worst, check(args.halfstep, name, urdf, sole, args.trials, rng, [os.path.dirname(share)]))
    print(f"worst {worst:.2e} (target ≤ {args.tol:.0e})")
    sys.exit(0 if worst <= args.tol else 1)


if __name__ == "__main__":
    main()
