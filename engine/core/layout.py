"""Every index of the compiled core's flat arrays, and every code, declared once.

The loop takes plain float/int arrays so that numba compiles it once for every scenario. Each array
is a block of fields laid end to end: a field's offset and the block's size are derived here (a
field of width 3 is the x, y, z of a vector, index ``+ j``), and codes are numbered in declaration
order, their names kept beside them. Nothing else defines an index. Angles are rad, rates rad/s,
times s, torques N·m.
"""

from __future__ import annotations


class Block:
    """Fields laid end to end: :meth:`field` returns the next offset, :attr:`size` the width so far."""

    def __init__(self, name: str) -> None:
        self.name = name
        self.size = 0
        self.names: dict[str, int] = {}  # the named fields' offsets (telemetry rows by channel)
        self.widths: dict[int, int] = {}  # every field's width, by its offset

    def field(self, width: int = 1, name: str | None = None) -> int:
        offset = self.size
        self.size += width
        self.widths[offset] = width
        if name is not None:
            self.names[name] = offset
        return offset


class Codes:
    """Integer codes numbered from ``first`` in declaration order, each with its name."""

    def __init__(self, first: int = 0) -> None:
        self.next = first
        self.names: dict[int, str] = {}

    def code(self, name: str) -> int:
        value = self.next
        self.next += 1
        self.names[value] = name
        return value


# --- P: fixed parameters (float64) -------------------------------------------------------------
_P = Block("P")
P_TC = _P.field()  # [s] flight-software period while loops are closed (one tick)
P_TAU_X = _P.field(3)  # [N·m] couple torque magnitude incl. scale error, x y z
P_MIS_X = _P.field(3)  # [rad] couple axis tilt: x toward y, y toward z, z toward x
P_MIN_PULSE = _P.field()  # [s]
P_MDOT_X = _P.field(3)  # [kg/s] propellant flow while the couple fires, x y z
P_FINE_COS_FOV = _P.field()  # [-] cos of the fine sun sensor half-angle
P_FINE_NOISE = _P.field()  # [rad] 1-sigma
P_FINE_BIAS_X = _P.field()  # [rad]
P_FINE_BIAS_Y = _P.field()  # [rad]
P_FINE_QUANT = _P.field()  # [rad]
P_COARSE_NOISE = _P.field()  # [rad]
P_HANDOVER = _P.field()  # [rad] coarse -> fine sensors below this error
P_GYRO_NOISE = _P.field()  # [rad/s] 1-sigma
P_GYRO_BIAS_X = _P.field(3)  # [rad/s] x y z
P_GYRO_DRIFT = _P.field()  # [rad/s/sqrt(s)] bias random walk
P_GYRO_SF_X = _P.field(3)  # [-] scale-factor errors x y z
P_GYRO_QUANT = _P.field()  # [rad/s]
P_SPIN_REF = _P.field()  # [rad/s] scan spin reference (revs per orbit x orbit rate)
P_INTERVAL = _P.field()  # [s] control interval length
P_ARM_DELAY = _P.field()  # [s] first arming point after sunrise
P_ZC_TOL = _P.field()  # [rad] pitch zero-crossing window
P_PERIOD = _P.field()  # [s] orbit period known to the flight software
P_ACQ_DONE_ERR = _P.field()  # [rad] acquisition complete below this error ...
P_ACQ_DONE_HOLD = _P.field()  # [s] ... held this long
P_OFFSET = _P.field()  # [rad] initial offset of the Mode 3 reference from the Sun line
P_OFFSET_AZ = _P.field()  # [rad] its direction from x_i toward y_i
P_MAX_RATE = _P.field()  # [rad/s] divergence limit
P_SUNRISE_REF = _P.field()  # [s] last sunrise before t = 0 (ground-loaded clock)
P_MIS_COS_X = _P.field(3)  # [-] cos of the three tilts (set with P_MIS_X: constant per run) ...
P_MIS_SIN_X = _P.field(3)  # [-] ... and their sines
P_GYRO_IDEAL = _P.field()  # 1.0 when the gyros have no error at all (no scale, bias, drift, noise, quantum)
P_SIZE = _P.size

# --- PI: integer parameters --------------------------------------------------------------------
_PI = Block("PI")
PI_COARSE_TICKS = _PI.field()  # ticks per RK4 step while loops are open
PI_SAMPLE_TICKS = _PI.field()  # ticks per telemetry sample
PI_INITIAL_MODE = _PI.field()
PI_AUTO_SCAN = _PI.field()  # 1: acquisition -> celestial scan when complete
PI_NOISE = _PI.field()  # 1: any noise source is on
PI_K_TOTAL = _PI.field()  # the run's last tick
PI_REC_MASK = _PI.field()  # bit j set: REC row j is written (the rows of the channels kept and of the metrics)
PI_DENSE = _PI.field()  # 1: dense steps while the loops are closed (engine.core.loop); 0: every tick integrated
PI_SIZE = _PI.size

# --- ORB: the orbit and the Sun's motion (SI, rad) ---------------------------------------------
_ORB = Block("ORB")
ORB_RADIUS = _ORB.field()  # [m]
ORB_N = _ORB.field()  # [rad/s] mean motion
ORB_ALPHA0 = _ORB.field()  # [rad] position from the node at t = 0
ORB_BETA0 = _ORB.field()  # [rad] node angle at t = 0
ORB_BETA_RATE = _ORB.field()  # [rad/s] nodal regression
ORB_THETA0 = _ORB.field()  # [rad] Sun ecliptic angle at t = 0
ORB_THETA_RATE = _ORB.field()  # [rad/s] Sun apparent motion
ORB_XI = _ORB.field()  # [rad] inclination
ORB_GAMMA = _ORB.field()  # [rad] obliquity
ORB_K = _ORB.field()  # [rad/s²] 3 mu / r³
ORB_R_BODY = _ORB.field()  # [m] Earth radius (shadow)
ORB_COS_XI = _ORB.field()  # [-] cos(inclination), cached
ORB_SIN_XI = _ORB.field()  # [-] sin(inclination), cached
ORB_SIZE = _ORB.size

# --- EPH: the flight software's Sun ephemeris (uploaded) ---------------------------------------
_EPH = Block("EPH")
EPH_THETA0 = _EPH.field()  # [rad] theta_s at t = 0
EPH_THETA_RATE = _EPH.field()  # [rad/s]
EPH_GAMMA = _EPH.field()  # [rad] obliquity
EPH_COS_GAMMA = _EPH.field()  # cached
EPH_SIN_GAMMA = _EPH.field()
EPH_SIZE = _EPH.size

# --- LAW[mode_set, axis, field]: rate-plus-position law and modulator (mutable by commands) -----
LAW_ACQ = 0  # Table 1
LAW_SCAN = 1  # Table 2
_LAW = Block("LAW")
LAW_D = _LAW.field()  # [rad] deadzone (on threshold)
LAW_KP = _LAW.field()  # [-] position gain
LAW_KR = _LAW.field()  # [s] rate gain
LAW_H = _LAW.field()  # [-] hysteresis fraction: off threshold = D (1 - H)
LAW_LIMIT = _LAW.field()  # [rad] error limit (inf: none)
LAW_FIELDS = _LAW.size

# --- Modes (the paper's Mode 1-3, and free drift) ----------------------------------------------
_MODES = Codes(0)
MODE_FREE = _MODES.code("free")
MODE_ACQ = _MODES.code("acquisition")
MODE_SCAN = _MODES.code("celestial_scan")
MODE_OFFSET = _MODES.code("offset_scan")
MODE_NAMES = tuple(_MODES.names.values())  # by code
MODE_CODES = {name: code for code, name in _MODES.names.items()}

# --- Axis names ----------------------------------------------------------------------------------
AXES = ("x", "y", "z")  # the components of a vector field (width 3), channels name_x, _y, _z
LAW_AXES = ("roll", "pitch", "yaw")  # the control law's axes, about x, y, z

# --- S: truth state (only the loop touches it) -------------------------------------------------
_S = Block("S")
S_X = _S.field(7)  # q_BI (scalar first), omega_BI_B [rad/s]
S_HGG = _S.field(3)  # cumulative gravity-gradient angular impulse, frame I [N·m·s]
S_HTHR = _S.field(3)  # cumulative thruster angular impulse, frame I [N·m·s]
S_ECL = _S.field()  # 1 in shadow at the last sample
S_SHADOW = _S.field()  # shadow function [m] at the last sample
S_SHADOW_T = _S.field()  # [s] time of the last sample
S_GBIAS = _S.field(3)  # true gyro bias [rad/s] (random walk)
S_TRIG_K = _S.field()  # tick at which the cached orbit trig is valid
S_TRIG = _S.field(4)  # cached cos/sin alpha, cos/sin beta
S_SUN_K = _S.field()  # tick at which the cached Sun trig is valid
S_SUN = _S.field(2)  # cached cos/sin of theta_s
S_SIZE = _S.size

# --- C: int64 counters -------------------------------------------------------------------------
_C = Block("C")
C_K = _C.field()  # current tick
C_N_REC = _C.field()  # telemetry rows written
C_N_EV = _C.field()  # events written
C_N_IV = _C.field()  # control intervals opened
C_CMD = _C.field()  # next command index
C_STATUS = _C.field()  # STATUS_* below
C_EV_DROPPED = _C.field()  # events beyond the buffer
C_SIZE = _C.size

# --- Loop status -------------------------------------------------------------------------------
_STATUS = Codes(0)
STATUS_OK = _STATUS.code("ok")
STATUS_NONFINITE = _STATUS.code("non-finite-state")
STATUS_DIVERGED = _STATUS.code("numerical-divergence")
STATUS_NAMES = tuple(_STATUS.names.values())  # by code: a failed run's error type

# --- F: flight-software memory (only the flight software touches it) ---------------------------
_F = Block("F")
F_MODE = _F.field()
F_ACTIVE = _F.field()  # loops closed (acquisition, or inside a control interval)
F_RELAY = _F.field(3)  # modulator states = thruster commands (-1, 0, +1)
F_ARMED = _F.field()
F_INTERVAL = _F.field()  # 1 inside a periodic control interval
F_INTERVAL_END = _F.field()  # [s]
F_NEXT_ARM = _F.field()  # [s]
F_SUNRISE = _F.field()  # [s] last sunrise (ground-loaded, then observed)
F_QEST = _F.field(4)  # gyro-propagated attitude estimate q_BI
F_BIAS_EST = _F.field(3)  # gyro bias estimate [rad/s]
F_REF = _F.field(3)  # reference axis in frame I (Mode 3; the Sun line otherwise)
F_ACQ_TIMER = _F.field()  # [s] start of the current below-threshold stretch, -1 if none
F_SUN_PREV = _F.field()  # coarse sensor valid at the previous sample
F_T_PREV = _F.field()  # [s] time of the previous sample, -1 before the first
F_GYRO_PREV = _F.field(3)  # previous bias-corrected gyro rates [rad/s]
F_ERR_X = _F.field()  # [rad] roll error used by the law (after limiting), at the last sample that needed it
F_ERR_Y = _F.field()  # [rad] pitch error used by the law, likewise
F_OFFSET = _F.field()  # [rad] current Mode 3 offset
F_OFFSET_AZ = _F.field()  # [rad] its azimuth
F_EY_PREV = _F.field()  # [rad] pitch error (or its sine) at the previous sample, NaN when invalid: its sign is read
F_QEST_AGE = _F.field()  # samples propagated since F_QEST was last normalised
F_SIZE = _F.size

# --- A: actuator (valve) state -----------------------------------------------------------------
_A = Block("A")
A_SIGN = _A.field(3)  # -1, 0, +1 while open
A_OPEN_T = _A.field(3)  # [s] opening time of the current pulse
A_CLOSE_T = _A.field(3)  # [s] scheduled closing time (inf while commanded on)
A_ON_ACC = _A.field(3)  # [s] signed on-time since the last telemetry sample
A_IMPULSE = _A.field()  # [N·m·s] cumulative |torque| x on-time, all axes
A_PROP = _A.field()  # [kg] cumulative propellant
A_PULSES = _A.field(3)  # pulses per axis
A_IMP_AXIS = _A.field(3)  # [N·m·s] cumulative |torque| x on-time per axis
A_SIZE = _A.size

# --- CMD[n, CMD_WIDTH]: time-tagged commands, sorted by tick ----------------------------------
_CMD = Block("CMD")
CMD_TICK = _CMD.field()
CMD_TYPE = _CMD.field()
CMD_A = _CMD.field(10)  # the arguments A, B, C, ...
CMD_WIDTH = _CMD.size
_CMD_TYPES = Codes(1)
CMD_MODE = _CMD_TYPES.code("mode")  # A: mode code
CMD_OFFSET = _CMD_TYPES.code("offset")  # A: offset [rad], B: azimuth [rad]
CMD_GAINS = _CMD_TYPES.code("gains")  # A: law set, B: axis, C..G: D, KP, KR, H, LIMIT
# A: attitude noise [rad], B: bias correction flag, C..E: three unit normals
CMD_GROUND = _CMD_TYPES.code("ground_update")

# --- EV[n, EV_WIDTH]: events -------------------------------------------------------------------
_EV = Block("EV")
EV_TYPE = _EV.field()
EV_T = _EV.field()
EV_AXIS = _EV.field()
EV_SIGN = _EV.field()
EV_VALUE = _EV.field()  # pulse width [s], new mode, ...
EV_WIDTH = _EV.size
_EV_TYPES = Codes(1)
EV_MODE = _EV_TYPES.code("mode_change")
EV_ARM = _EV_TYPES.code("armed")
EV_CTRL_START = _EV_TYPES.code("control_start")
EV_CTRL_END = _EV_TYPES.code("control_end")
EV_ECLIPSE_IN = _EV_TYPES.code("eclipse_entry")
EV_ECLIPSE_OUT = _EV_TYPES.code("eclipse_exit")
EV_PULSE = _EV_TYPES.code("thruster_pulse")
EV_ACQ_DONE = _EV_TYPES.code("acquisition_complete")
EV_GROUND = _EV_TYPES.code("ground_update")
EV_OFFSET = _EV_TYPES.code("offset_change")
EV_SUNRISE_SEEN = _EV_TYPES.code("sunrise_detected")
EVENT_NAMES = dict(_EV_TYPES.names)

# --- IV[n, IV_WIDTH]: control intervals --------------------------------------------------------
_IV = Block("IV")
IV_START = _IV.field()  # [s]
IV_END = _IV.field()  # [s]
IV_PULSES_X = _IV.field(3)  # pulses x y z
IV_IMP_X = _IV.field(3)  # [N·m·s] |torque| x on-time, x y z
IV_X_START = _IV.field(7)  # state at the start
IV_X_END = _IV.field(7)  # state at the end
IV_HGG_I = _IV.field(3)  # gravity-gradient angular impulse (frame I) since the previous interval's end
IV_HTHR_I = _IV.field(3)  # thruster angular impulse (frame I) during the interval
IV_WIDTH = _IV.size

# --- REC[REC_WIDTH, n]: recorded channels per telemetry sample, one row per channel -------------
# (column-major: a channel is read out as one contiguous row, and rows nobody writes are never touched)
_REC = Block("REC")
REC_T = _REC.field()
REC_X = _REC.field(7)  # the state
REC_MODE = _REC.field(name="mode")
REC_MU_X = _REC.field(name="mu_x")
REC_MU_Y = _REC.field(name="mu_y")
REC_SUN_VALID = _REC.field(name="sun_valid")
REC_GYRO = _REC.field(3, name="gyro")
REC_ERR_X = _REC.field(name="err_x")
REC_ERR_Y = _REC.field(name="err_y")
REC_PSI1 = _REC.field(name="psi1")
REC_THR = _REC.field(3, name="thr")  # signed on-fraction over the sample interval
REC_IMPULSE = _REC.field(name="impulse")
REC_PROP = _REC.field(name="propellant")
REC_ECLIPSE = _REC.field(name="in_eclipse")
REC_ACTIVE = _REC.field(name="control_active")
REC_REF_ERR = _REC.field(name="ref_error")  # true angle between z_b and the reference axis
REC_HGG_I = _REC.field(3)  # cumulative gravity-gradient angular impulse, frame I
REC_HTHR_I = _REC.field(3)  # cumulative thruster angular impulse, frame I
REC_WIDTH = _REC.size
REC_ALL = (1 << REC_WIDTH) - 1  # every row, the impulse accounting's included
# The named rows that are vectors (channels name_x, _y, _z), by first row: their widths.
REC_WIDTHS = {row: _REC.widths[row] for row in _REC.names.values() if _REC.widths[row] > 1}
REC_CHANNEL_ROWS = dict(_REC.names)  # telemetry channel (vector: its name stem) -> first row
# While these rows are recorded, the flight software works out its errors at every sample.
REC_ERR_ROWS = (1 << REC_ERR_X) | (1 << REC_ERR_Y)

# --- Z: the unit normals of a tick (sensor noise) ----------------------------------------------
_NZ = Block("NZ")
NZ_FINE_X = _NZ.field()
NZ_FINE_Y = _NZ.field()
NZ_COARSE = _NZ.field(3)
NZ_GYRO = _NZ.field(3)
NZ_DRIFT = _NZ.field(3)
NZ_WIDTH = _NZ.size

# --- TR[TR_WIDTH, n]: the rows engine.core.truth.truth_rows can give, one a truth channel ------
_TR = Block("TR")
TR_THETA = _TR.field(name="theta")  # Euler angles of Eq. 2
TR_PHI = _TR.field(name="phi")
TR_PSI = _TR.field(name="psi")
TR_DELTA_X = _TR.field(name="delta_x")  # Sun-pointing errors, Eq. 15
TR_DELTA_Y = _TR.field(name="delta_y")
TR_ERROR = _TR.field(name="error")  # angle between z_b and the Sun line
TR_SPIN_RATE_ERROR = _TR.field(name="spin_rate_error")
TR_TORQUE_GG = _TR.field(3, name="torque_gg")  # body axes
TR_H = _TR.field(3, name="h")  # angular momentum, frame I
TR_ECLIPSE = _TR.field(name="in_eclipse")
TR_WIDTH = _TR.size
TRUTH_ROW_NAMES = tuple(  # the channel of each row, in order
    f"{name}_{axis}" if _TR.widths[row] > 1 else name
    for name, row in _TR.names.items()
    for axis in AXES[: _TR.widths[row]]
)

# --- Measurement: the tuple the sensors give the flight software at a sample ----------------------
_MEAS = Block("MEAS")
MEAS_MU_X = _MEAS.field()  # fine Sun sensor outputs mu_x, mu_y [-]
MEAS_MU_Y = _MEAS.field()
MEAS_FINE_VALID = _MEAS.field()  # 1.0 when the fine sensor sees the Sun
MEAS_COARSE = _MEAS.field(3)  # coarse Sun sensor, the Sun in body axes [-]
MEAS_COARSE_VALID = _MEAS.field()  # 1.0 when the coarse sensor sees the Sun
MEAS_GYRO = _MEAS.field(3)  # rate gyros [rad/s], x y z
MEAS_WIDTH = _MEAS.size

BLOCKS = (_P, _PI, _ORB, _EPH, _LAW, _S, _C, _F, _A, _CMD, _EV, _IV, _REC, _NZ, _TR, _MEAS)
