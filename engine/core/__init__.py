"""The engine's numerical core: the compiled kernels of the truth model, the sensors, the flight
software (Fig. 3), the actuators and the step loop, pure functions on flat arrays (engine/core/layout.py).

It imports nothing of the engine's edge (scenario set-up, results, analysis, reports), of schemas/
or service/, nor any web or database library: SI units and plain arrays in, plain arrays out.
"""
