"""Index layout of the flat arrays handed to the compiled loop.

The loop takes plain float/int arrays so that numba compiles it once for every scenario; these names
keep the code readable. Angles are rad, rates rad/s, times s, torques N·m.
"""

from __future__ import annotations

# --- P: fixed parameters (float64) -------------------------------------------------------------
P_TC = 0  # [s] flight-software period while loops are closed (one tick)
P_TAU_X = 1  # [N·m] couple torque magnitude incl. scale error, x
P_TAU_Y = 2
P_TAU_Z = 3
P_MIS_X = 4  # [rad] couple axis tilt: x toward y
P_MIS_Y = 5  # y toward z
P_MIS_Z = 6  # z toward x
P_MIN_PULSE = 7  # [s]
P_MDOT_X = 8  # [kg/s] propellant flow while the x couple fires
P_MDOT_Y = 9
P_MDOT_Z = 10
P_FINE_COS_FOV = 11  # [-] cos of the fine sun sensor half-angle
P_FINE_NOISE = 12  # [rad] 1-sigma
P_FINE_BIAS_X = 13  # [rad]
P_FINE_BIAS_Y = 14
P_FINE_QUANT = 15  # [rad]
P_COARSE_NOISE = 16  # [rad]
P_HANDOVER = 17  # [rad] coarse -> fine sensors below this error
P_GYRO_NOISE = 18  # [rad/s] 1-sigma
P_GYRO_BIAS_X = 19  # [rad/s]
P_GYRO_BIAS_Y = 20
P_GYRO_BIAS_Z = 21
P_GYRO_DRIFT = 22  # [rad/s/sqrt(s)] bias random walk
P_GYRO_SF_X = 23  # [-]
P_GYRO_SF_Y = 24
P_GYRO_SF_Z = 25
P_GYRO_QUANT = 26  # [rad/s]
P_SPIN_REF = 27  # [rad/s] scan spin reference (revs per orbit x orbit rate)
P_INTERVAL = 28  # [s] control interval length
P_ARM_DELAY = 29  # [s] first arming point after sunrise
P_ZC_TOL = 30  # [rad] pitch zero-crossing window
P_PERIOD = 31  # [s] orbit period known to the flight software
P_ACQ_DONE_ERR = 32  # [rad] acquisition complete below this error ...
P_ACQ_DONE_HOLD = 33  # [s] ... held this long
P_OFFSET = 34  # [rad] initial offset of the Mode 3 reference from the Sun line
P_OFFSET_AZ = 35  # [rad] its direction from x_i toward y_i
P_MAX_RATE = 36  # [rad/s] divergence limit
P_SUNRISE_REF = 37  # [s] last sunrise before t = 0 (ground-loaded clock)
P_MIS_COS_X = 38  # [-] cos of the three tilts, x y z (set with P_MIS_*: constant per run) ...
P_MIS_SIN_X = 41  # [-] ... and their sines
P_GYRO_IDEAL = 44  # 1.0 when the gyros have no error at all (no scale, bias, drift, noise, quantum)
P_SIZE = 45

# --- PI: integer parameters --------------------------------------------------------------------
PI_COARSE_TICKS = 0  # ticks per RK4 step while loops are open
PI_SAMPLE_TICKS = 1  # ticks per telemetry sample
PI_INITIAL_MODE = 2
PI_AUTO_SCAN = 3  # 1: acquisition -> celestial scan when complete
PI_NOISE = 4  # 1: any noise source is on
PI_K_TOTAL = 5  # the run's last tick
PI_REC_MASK = 6  # bit j set: REC row j is written (the rows of the channels kept and of the metrics)
PI_DENSE = 7  # 1: dense steps while the loops are closed (engine.sim.loop); 0: every tick integrated
PI_SIZE = 8

# --- LAW[mode_set, axis, field]: rate-plus-position law and modulator (mutable by commands) -----
LAW_ACQ = 0
LAW_SCAN = 1
LAW_D = 0  # [rad] deadzone (on threshold)
LAW_KP = 1  # [-] position gain
LAW_KR = 2  # [s] rate gain
LAW_H = 3  # [-] hysteresis fraction: off threshold = D (1 - H)
LAW_LIMIT = 4  # [rad] error limit (inf: none)
LAW_FIELDS = 5

# --- Modes -------------------------------------------------------------------------------------
MODE_FREE = 0
MODE_ACQ = 1
MODE_SCAN = 2
MODE_OFFSET = 3

# --- CMD[n, CMD_WIDTH]: time-tagged commands, sorted by tick ----------------------------------
CMD_TICK = 0
CMD_TYPE = 1
CMD_A = 2
CMD_WIDTH = 12
CMD_MODE = 1  # A: mode code
CMD_OFFSET = 2  # A: offset [rad], B: azimuth [rad]
CMD_GAINS = 3  # A: law set, B: axis, C..G: D, KP, KR, H, LIMIT
CMD_GROUND = 4  # A: attitude noise [rad], B: bias correction flag, C..E: three unit normals

# --- EV[n, EV_WIDTH]: events -------------------------------------------------------------------
EV_TYPE = 0
EV_T = 1
EV_AXIS = 2
EV_SIGN = 3
EV_VALUE = 4  # pulse width [s], new mode, ...
EV_WIDTH = 5
EV_MODE = 1
EV_ARM = 2
EV_CTRL_START = 3
EV_CTRL_END = 4
EV_ECLIPSE_IN = 5
EV_ECLIPSE_OUT = 6
EV_PULSE = 7
EV_ACQ_DONE = 8
EV_GROUND = 9
EV_OFFSET = 10
EV_SUNRISE_SEEN = 11
EVENT_NAMES = {
    EV_MODE: "mode_change",
    EV_ARM: "armed",
    EV_CTRL_START: "control_start",
    EV_CTRL_END: "control_end",
    EV_ECLIPSE_IN: "eclipse_entry",
    EV_ECLIPSE_OUT: "eclipse_exit",
    EV_PULSE: "thruster_pulse",
    EV_ACQ_DONE: "acquisition_complete",
    EV_GROUND: "ground_update",
    EV_OFFSET: "offset_change",
    EV_SUNRISE_SEEN: "sunrise_detected",
}

# --- IV[n, IV_WIDTH]: control intervals --------------------------------------------------------
IV_START = 0  # [s]
IV_END = 1  # [s]
IV_PULSES_X = 2
IV_PULSES_Y = 3
IV_PULSES_Z = 4
IV_IMP_X = 5  # [N·m·s] |torque| x on-time
IV_IMP_Y = 6
IV_IMP_Z = 7
IV_X_START = 8  # 7 state values at the start
IV_X_END = 15  # 7 state values at the end
IV_HGG_I = 22  # 3: gravity-gradient angular impulse (frame I) since the previous interval's end
IV_HTHR_I = 25  # 3: thruster angular impulse (frame I) during the interval
IV_WIDTH = 28

# --- REC[REC_WIDTH, n]: recorded channels per telemetry sample, one row per channel -------------
# (column-major: a channel is read out as one contiguous row, and rows nobody writes are never touched)
REC_T = 0
REC_X = 1  # 7 state values
REC_MODE = 8
REC_MU_X = 9
REC_MU_Y = 10
REC_SUN_VALID = 11
REC_GYRO = 12  # 3
REC_ERR_X = 15
REC_ERR_Y = 16
REC_PSI1 = 17
REC_THR = 18  # 3: signed on-fraction over the sample interval
REC_IMPULSE = 21
REC_PROP = 22
REC_ECLIPSE = 23
REC_ACTIVE = 24
REC_REF_ERR = 25  # true angle between z_b and the reference axis
REC_HGG_I = 26  # 3: cumulative gravity-gradient angular impulse, frame I
REC_HTHR_I = 29  # 3: cumulative thruster angular impulse, frame I
REC_WIDTH = 32
REC_ALL = (1 << REC_WIDTH) - 1  # every row, the impulse accounting's included

# --- Noise columns per tick ---------------------------------------------------------------------
NZ_FINE_X = 0
NZ_FINE_Y = 1
NZ_COARSE = 2  # 3
NZ_GYRO = 5  # 3
NZ_DRIFT = 8  # 3
NZ_WIDTH = 11
