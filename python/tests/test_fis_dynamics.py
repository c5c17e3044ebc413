"""Fis.eval (vectorised) and the dynamics functions against the CLI and against each other."""

import json

import numpy as np
import pytest

import halfstep as hs
from conftest import ROOT

FIS = ROOT / "assets" / "paper-regulator.fis"


def test_fis_eval_is_vectorised_and_equals_the_cli(cli):
    fis = hs.Fis.load(FIS)
    assert fis.inputs == ["error", "error_change"] and fis.outputs == ["du"]
    rng = np.random.default_rng(1)
    lo, hi = fis.input_ranges[:, 0], fis.input_ranges[:, 1]
    x = lo + (hi - lo) * rng.random((50, 2)) * 1.2 - 0.1 * (hi - lo)  # some beyond the ranges
    y = fis.eval(x)
    assert y.shape == (50, 1)
    for row, out in zip(x[:5], y[:5]):
        assert fis.eval(row).shape == (1,)
        assert fis.eval(row)[0] == out[0]
        p = cli("fis", "eval", FIS, *(repr(float(c)) for c in row))
        assert p.returncode == 0, p.stderr
        assert float(p.stdout.split()[0]) == out[0]
    # The built-in paper regulator is the same system; odd symmetry of the PD-like rules.
    assert np.array_equal(hs.Fis.paper().eval(x), y)
    assert np.allclose(fis.eval(-x), -y, atol=1e-12)
    assert np.array_equal(hs.Scenario.builtin("paper-fuzzy").fuzzy_system().eval(x), y)


def random_state(n, seed):
    rng = np.random.default_rng(seed)
    return (rng.uniform(-0.3, 0.3, (n, 54)), rng.uniform(-1, 1, (n, 54)), rng.uniform(-2, 2, (n, 54)))


def test_dynamics_equal_the_cli(cli):
    q, v, a = (x[0] for x in random_state(1, 2))
    p = cli("dynamics", stdin=json.dumps({"q": q.tolist(), "v": v.tolist(), "a": a.tolist()}))
    assert p.returncode == 0, p.stderr
    want = json.loads(p.stdout)
    assert np.allclose(hs.dynamics.rnea(q, v, a), want["tau"], rtol=1e-12, atol=1e-9)
    assert np.allclose(hs.dynamics.com(q), want["com"], rtol=0, atol=1e-14)
    assert np.allclose(hs.dynamics.zmp(q, v, a), want["zmp"], rtol=1e-10, atol=1e-12)
    tau = np.array(want["tau"])
    assert np.allclose(hs.dynamics.aba(q, v, tau), want["a"], rtol=1e-9, atol=1e-6)


def test_dynamics_are_consistent_and_vectorised():
    q, v, a = random_state(4, 3)
    tau = hs.dynamics.rnea(q, v, a)
    assert tau.shape == (4, 54)
    # ABA inverts RNEA (the bare tree has cond(M) ~ 3.5e6: ~1e-9 of round-off).
    assert np.allclose(hs.dynamics.aba(q, v, tau), a, rtol=0, atol=1e-6)
    m = hs.dynamics.crba(q)
    assert m.shape == (4, 54, 54)
    assert np.allclose(m, np.transpose(m, (0, 2, 1)))
    h = hs.dynamics.rnea(q, v, np.zeros_like(a))
    assert np.allclose(np.einsum("nij,nj->ni", m, a) + h, tau, rtol=1e-9, atol=1e-8)
    # Row by row equals the batch.
    assert np.array_equal(hs.dynamics.rnea(q[1], v[1], a[1]), tau[1])
    assert hs.dynamics.com(q).shape == (4, 3) and hs.dynamics.zmp(q, v, a).shape == (4, 2)
    # Standing still: the ZMP is the CoM's ground projection (metres).
    z = np.zeros(54)
    assert np.allclose(hs.dynamics.zmp(z, z, z), hs.dynamics.com(z)[:2], atol=1e-9)
    # A scenario's model has the actuators' armature: M grows on the diagonal.
    ms = hs.dynamics.crba(z, scenario=hs.Scenario.builtin("paper-pid"))
    assert np.all(np.diag(ms)[6:] >= np.diag(hs.dynamics.crba(z))[6:])
    assert np.any(np.diag(ms) > np.diag(hs.dynamics.crba(z)))
