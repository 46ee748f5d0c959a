"""Flight software (Fig. 3): estimator, mode logic, control law and pulse modulator, one module each.

It sees only the measurement tuple of engine/core/sensors.py, ground uplinks (commands, star-tracker
attitude, drift-bias estimate) and its own memory F; its output is the thruster on/off commands in
F_RELAY. The loop calls the four stages in the order of the block diagram (engine/core/loop.py).
"""
