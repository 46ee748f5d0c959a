"""The arrays of one run: what the compiled loop reads and writes, built by engine.setup."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from engine.analysis.orbit import CircularOrbit
from engine.core.frames import Inertia9
from schemas.scenario import Scenario


@dataclass
class RunArrays:
    """Everything the loop reads and writes for one run."""

    scenario: Scenario
    orbit: CircularOrbit
    I_B: np.ndarray
    I9: Inertia9
    Iinv9: Inertia9
    orb: np.ndarray
    eph: np.ndarray
    P: np.ndarray
    PI: np.ndarray
    LAW: np.ndarray
    CMD: np.ndarray
    S: np.ndarray
    F: np.ndarray
    A: np.ndarray
    C: np.ndarray
    REC: np.ndarray
    EV: np.ndarray
    IV: np.ndarray
    NK: np.ndarray  # uint64 round keys of the sensor noise (engine.core.noise)
    Z: np.ndarray  # the unit normals of the tick being processed (zeros when noise-free)
    tick_s: float
    k_total: int
    spin_ref_rad_s: float
