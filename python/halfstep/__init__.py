"""halfstep: humanoid balance control (54-DOF biped, ZMP, PID vs fuzzy regulators) from Python.

The core is the Rust library of the workbench; these bindings call the same functions as the
``halfstep`` command line, so ``run(sc).metrics`` equals ``halfstep run --json`` and
``compare(sc)`` equals ``halfstep compare --json``. SI units (m, rad, s, N·m) throughout;
bad input raises ``ValueError`` with the CLI's message. The GIL is released while the core
runs, so Python threads run in parallel.
"""

from ._halfstep import Fis, Recording, ReferenceCache, Scenario, Sweep, compare, run, version
from . import dynamics

__all__ = ["Fis", "Recording", "ReferenceCache", "Scenario", "Sweep", "compare", "run", "version", "dynamics"]
__version__ = version()
