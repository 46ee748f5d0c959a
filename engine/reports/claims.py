"""The paper's quantitative claims, each figure once: the validation report and the tests read them here."""

from __future__ import annotations

K_RAD_S2 = 3.90e-6  # [rad/s²] K = 3 g0 / S_M at 200 nmi (Appendix)
I_EXCESS_SLUG_FT2 = 2.66e4  # [slug·ft²] I = Izz - (Ixx + Iyy) / 2 of the scan vehicle
PEAK_SECULAR_TORQUE_FT_LB = 2.60e-2  # [ft·lb] K I / 4
MAXIMA_COUNT = 160  # maxima of the secular torque, 28.5 deg, 1 deg grid, ±0.1 % (the "computer search")
HALF_ORBIT_MIN = 46.0  # [min]
INTERVAL_ORBIT_ANGLE_DEG = 13.1  # [deg] a 200 s control interval in orbit angle
ACQUISITION_TIME_S = 250.0  # [s] sun acquisition from 180 deg with 1 deg/s about each axis, within
Z_RATE_AFTER_ACQUISITION_DEG_S = 6.55e-3  # [deg/s] "controlled to be less than 6.55 x 10^-3 deg/sec"
SINGLE_AXIS_ACQUISITION_S = (120.0, 240.0)  # [s] "approximately 3 min", read as 2 to 4 min
INTERVALS_IN_200_MIN = 4  # control intervals of the celestial scan in 200 min (Fig. 5)
DEADZONE_DEG = 0.4  # [deg] errors after each control interval, within
PULSES_ROLL = 6  # thruster pulses in one interval, roll ...
PULSES_PITCH = 5  # ... and pitch
EFFICIENCY = 0.75  # control efficiency (propellant), better than
EFFICIENCY_CLOSE = 0.65  # ... read as close down to this
SPIN_RATE_VARIATION_PCT = 1.0  # [%] uncontrolled spin-rate variation, less than
SPIN_RATE_ACCURACY_PCT = 0.1  # [%] spin speed after each interval, within, of the reference
