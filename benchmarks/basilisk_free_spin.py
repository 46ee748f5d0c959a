"""The gg-free-spin case in Basilisk (bsk): the reference point of the engine benchmarks.

Same vehicle (4580, 53700, 55700 slug·ft²), 200 nmi circular orbit at 28.5 deg, 0.109 rpm about z,
gravity-gradient torque, RK4 at 0.5 s for 12000 s. Prints the in-loop time of ExecuteSimulation.
Run: python benchmarks/basilisk_free_spin.py   (needs `pip install bsk`)
"""

from __future__ import annotations

import math
import sys
import time


def run(duration_s: float = 12000.0, step_s: float = 0.5) -> dict[str, float]:
    from Basilisk.simulation import GravityGradientEffector, spacecraft
    from Basilisk.utilities import SimulationBaseClass, macros, orbitalMotion, simIncludeGravBody

    slug_ft2 = 1.3558179483314004  # [kg·m²]
    sim = SimulationBaseClass.SimBaseClass()
    proc = sim.CreateNewProcess("dyn")
    proc.addTask(sim.CreateNewTask("task", macros.sec2nano(step_s)))
    sc = spacecraft.Spacecraft()
    sc.ModelTag = "sc"
    sc.hub.mHub = 1000.0
    sc.hub.IHubPntBc_B = [[4580 * slug_ft2, 0, 0], [0, 53700 * slug_ft2, 0], [0, 0, 55700 * slug_ft2]]
    sim.AddModelToTask("task", sc)
    grav = simIncludeGravBody.gravBodyFactory()
    earth = grav.createEarth()
    earth.isCentralBody = True
    grav.addBodiesTo(sc)
    gg = GravityGradientEffector.GravityGradientEffector()
    gg.ModelTag = "gg"
    gg.addPlanetName(earth.planetName)
    sc.addDynamicEffector(gg)
    sim.AddModelToTask("task", gg)
    oe = orbitalMotion.ClassicElements()
    oe.a = earth.radEquator + 370400.0
    oe.e = 0.0
    oe.i = math.radians(28.5)
    oe.Omega = 0.0
    oe.omega = 0.0
    oe.f = 0.0
    r, v = orbitalMotion.elem2rv(earth.mu, oe)
    sc.hub.r_CN_NInit = r
    sc.hub.v_CN_NInit = v
    sc.hub.sigma_BNInit = [[0.0], [0.0], [0.0]]
    sc.hub.omega_BN_BInit = [[0.0], [0.0], [0.109 * 2 * math.pi / 60]]
    sim.InitializeSimulation()
    sim.ConfigureStopTime(macros.sec2nano(duration_s))
    t0 = time.perf_counter()
    sim.ExecuteSimulation()
    loop_s = time.perf_counter() - t0
    steps = round(duration_s / step_s)
    return {"loop_s": loop_s, "steps": steps, "ns_per_step": loop_s / steps * 1e9}


if __name__ == "__main__":
    result = run()
    print(f"basilisk gg-free-spin: {result['steps']} RK4 steps in {result['loop_s']:.3f} s "
          f"({result['ns_per_step']:.0f} ns/step)")  # fmt: skip
    sys.exit(0)
