"""Shared fixtures: the repository root and the `halfstep` binary the results are compared with."""

import json
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _binary() -> Path:
    """$HALFSTEP_BIN, else target/release/halfstep (CI's `cargo test --release` builds it), else
    the core-only binary built here (`--no-default-features`, its own target dir)."""
    env = os.environ.get("HALFSTEP_BIN")
    if env:
        return Path(env)
    built = ROOT / "target" / "release" / "halfstep"
    if built.exists():
        return built
    target = ROOT / "python" / "target" / "cli"
    subprocess.run(
        ["cargo", "build", "--release", "--no-default-features", "--bin", "halfstep",
         "--target-dir", str(target)],
        cwd=ROOT, check=True,
    )
    return target / "release" / "halfstep"


@pytest.fixture(scope="session")
def halfstep_bin() -> Path:
    return _binary()


@pytest.fixture(scope="session")
def cli(halfstep_bin):
    """cli(*args, stdin=None) -> CompletedProcess of the halfstep binary (text)."""

    def run(*args, stdin=None, cwd=None):
        return subprocess.run([str(halfstep_bin), *map(str, args)], input=stdin,
                              capture_output=True, text=True, cwd=cwd)

    return run


@pytest.fixture(scope="session")
def cli_json(cli):
    """cli_json(*args) -> the JSON the binary prints (it must succeed)."""

    def run(*args, stdin=None):
        p = cli(*args, stdin=stdin)
        assert p.returncode == 0, p.stderr
        return json.loads(p.stdout)

    return run


def cli_error(proc) -> str:
    """The one-line message of a failed CLI call, without `halfstep: `."""
    assert proc.returncode == 2, (proc.returncode, proc.stdout, proc.stderr)
    line = proc.stderr.strip()
    assert "\n" not in line, line
    assert line.startswith("halfstep: "), line
    return line[len("halfstep: "):]
