"""The named layout of the kernel's arrays: what crosses the boundary with :mod:`stochsep.engine`.

Every row of the per-trajectory parameter columns ``P``, the integer columns ``I``, the globals
``G``, the outputs ``out`` and the recorded state ``rec`` has a name here; the kernel and the
engine index them by these names (numba folds the module-level integers to constants). Units
are SI and angles radians.
"""

from __future__ import annotations

# --- P: float64 (NP, n) or (NP_FREE, n), one column per trajectory -------------------------
P_V = 0  #: aircraft true airspeed (m/s)
P_KK = 1  #: rho S / (2 m) (1/m)
P_CL = 2  #: lift coefficient (angle of attack held) (1)
P_CD = 3  #: drag coefficient (angle of attack held) (1)
P_THETA = 4  #: store attitude (attitude held, or its initial value when free) or alpha (rad)
P_REACH = 5  #: R + tail thickness / 2: contact distance from the chord (m)
P_R = 6  #: store bounding radius (m)
P_AX = 7  #: tail leading edge x, door-relative earth axes (m)
P_AZ = 8  #: tail leading edge z (m)
P_BX = 9  #: tail trailing edge x (m)
P_BZ = 10  #: tail trailing edge z (m)
P_COS_A = 11  #: cos of the aircraft pitch attitude
P_SIN_A = 12  #: sin of the aircraft pitch attitude
P_XLIM = 13  #: aft limit in aircraft axes: trailing-edge x_A - R - 1 m (m)
P_X0 = 14  #: initial door-relative x (m)
P_Z0 = 15  #: initial door-relative z (m)
P_VX0 = 16  #: initial earth-frame velocity x (m/s)
P_VZ0 = 17  #: initial earth-frame velocity z (m/s)
P_CLA = 18  #: the aircraft's lift coefficient C_L,A (trim; 1): scales its flow field (G_FLOW)
# the aircraft's plunge in the same gusts (aircraft.gust_response: plunge, G_PLUNGE; theory §4.5)
P_LAG = 19  #: the plunge lag's length V tau = 2 m_A / (rho S_W C_L,alpha) (m)
P_PK1 = 20  #: stationary start: E[dd(0) | s] = P_PK1 s1 + P_PK2 s2 (1/1, s the w filter's state)
P_PK2 = 21
P_PL3 = 22  #: stationary start: the conditional standard deviation of dd(0) (m/s per unit z_a)
P_XW0 = 23  #: the wing quarter chord's earth x at release (m), x_w cos a_A - z_w sin a_A
#: rows of every trajectory
NP = 24
# rows read only when the attitude is free (aero.hold: free; theory §4.2)
P_KM = 24  #: rho S L / (2 I_yy) (1/m^2): ``q' = P_KM |w|^2 (C_m + C_mq q L / (2 |w|))``
P_DL = 25  #: cg_offset / L (1): static moment -C_N(alpha) cg_offset / L
P_MUNK = 26  #: munk_factor (k2 - k1) Vol / (S L) (1): Munk couple P_MUNK sin 2 alpha
P_CMQ = 27  #: constant pitch damping C_mq (1)
P_CS = 28  #: strip-theory damping: ``C_mq -= P_CS |sin alpha|`` (1)
P_LH = 29  #: L / 2 (m)
P_Q0 = 30  #: initial pitch rate (rad/s)
#: rows of a free-attitude batch
NP_FREE = 31

# --- I: int64 (NI, n) ------------------------------------------------------------------------
I_MODE = 0  #: aerodynamic mode (:data:`MODE_CONSTANT` ...)
I_LEVEL = 1  #: turbulence row in the gust table, -1 none
# the trajectory's spawn key (theory §5.4): the four 32-bit words, rows I_SPAWN ..
# I_SPAWN + N_SPAWN - 1 in this order, that key its random stream
I_STUDY = 2  #: hash of the study name (:func:`stochsep.engine.stream_key`)
I_STORE = 3  #: hash of the store name (0 without one)
I_CODE = 4  #: turbulence level code (its index in :data:`stochsep.turbulence.LEVELS`)
I_SAMPLE = 5  #: global sample index
#: the first row of the spawn key, and its rows
I_SPAWN = I_STUDY
N_SPAWN = 4
#: the row's route (:data:`ROUTE_COLUMNS` ...), written by the routing
#: (:func:`stochsep.core.routing.route`) before any lane runs; a lane loads only its own rows
I_ROUTE = 6
NI = 7

#: routes: the reference kernel (every input), the held-attitude lanes (plain, turbulent,
#: general), the free-attitude lanes, the calm lanes with the aircraft's flow field
ROUTE_COLUMNS = 0
ROUTE_LANES = 1
ROUTE_FREE = 2
ROUTE_FLOW = 3

#: coefficients constant along the trajectory, taken from P (angle of attack held)
MODE_CONSTANT = 0
#: Hoerner's model at the instantaneous angle of attack, attitude held
MODE_HOERNER = 1
#: the aerodynamic table at the instantaneous angle of attack, attitude held
MODE_TABLE = 2
#: Hoerner's model, attitude free (pitching dynamics)
MODE_FREE_HOERNER = 3
#: the aerodynamic table, attitude free
MODE_FREE_TABLE = 4

# --- consts: float64 (NC, 1) or (NC, n), the study's constants that fill_params takes -------
#: (one column for all trajectories, or one each when a config key varies per row)
C_RHO = 0  #: air density (kg/m^3)
C_HALF_T = 1  #: tail half-thickness (m)
C_LE_X = 2  #: tail leading edge x, aircraft axes from the door (m)
C_LE_Z = 3  #: tail leading edge z (m)
C_TE_X = 4  #: tail trailing edge x (m)
C_TE_Z = 5  #: tail trailing edge z (m)
C_X0 = 6  #: release offset x (m)
C_Z0 = 7  #: release offset z (m)
C_VX0 = 8  #: release velocity x, relative to the aircraft (m/s)
C_VZ0 = 9  #: release velocity z (m/s)
C_HK = 10  #: Hoerner k (1)
C_HCD0 = 11  #: C_D0 + dC_D0 (1)
NC = 12

# --- G: float64 globals ----------------------------------------------------------------------
G_DT = 0  #: RK4 step (s)
G_TMAX = 1  #: end time (s)
G_G = 2  #: gravity (m/s^2)
G_HK = 3  #: Hoerner k (1)
G_HCD0 = 4  #: cd0 + delta_cd0 (1)
G_PITCH_DT = 5  #: RK4 step of free-attitude trajectories, or the adaptive step's first (s)
G_CM_N = 6  #: breakpoints of the tabulated C_m(alpha) (aero.moment.table); 0 without a table
#: free attitude: 0 = classical RK4 at G_PITCH_DT; > 0 = adaptive Dormand-Prince 5(4) at this
#: tolerance (rtol = atol, SI units of the state), its steps at most G_DT
G_PITCH_TOL = 7
#: the aircraft's flow field at the store (aircraft.flow_field.model): :data:`FLOW_NONE`,
#: :data:`FLOW_HORSESHOE` or :data:`FLOW_TABLE`
G_FLOW = 8
#: index in G of the flow field's block (``FB_*`` below; 0 without a flow field)
G_FLOW_AT = 9
#: the aircraft's response to the gusts (aircraft.gust_response): 0 none, 1 plunge (theory §4.5)
G_PLUNGE = 10
NG = 11
#: with a C_m table, ``G[NG:]`` holds its breakpoints (rad, ``G[G_CM_N]`` of them), then its
#: piecewise-cubic coefficients (shape (4, n - 1), scipy PPoly layout) row by row; the flow
#: field's block follows at ``G[G_FLOW_AT]``

#: flow-field models (theory §4.4): none (the paper's free stream), one horseshoe vortex, a table
FLOW_NONE = 0
FLOW_HORSESHOE = 1
FLOW_TABLE = 2
# the horseshoe's block, G[G_FLOW_AT + FB_*]: aircraft axes from the door (m)
FB_XW = 0  #: x_A of the wing's quarter chord (m)
FB_ZW = 1  #: z_A of the wing's quarter chord (m)
FB_YD = 2  #: the door's station y_A, from the plane of symmetry (m)
FB_HALF = 3  #: half the vortex span, b' / 2 = pi b / 8 (m)
FB_RC2 = 4  #: the vortex core radius squared (m^2)
FB_GAMMA = 5  #: S_W / (2 b') (m): the circulation is Gamma = V C_L,A FB_GAMMA (m^2/s)
NFB_HORSESHOE = 6
# the table's block: FB_NX, FB_NZ, FB_NCL counts, then x_A (FB_NX, m), z_A (FB_NZ, m), C_L,A
# (FB_NCL), then u/V and w/V, each float64 (FB_NCL, FB_NX, FB_NZ) in C order
FB_NX = 0
FB_NZ = 1
FB_NCL = 2
NFB_TABLE_HEAD = 3

# --- out: float64 (NOUT, n) ------------------------------------------------------------------
O_CLEARANCE = 0  #: min distance to the chord minus reach = min clearance (m)
O_T = 1  #: time of the closest approach (s)
O_X = 2  #: x of the closest approach, aircraft axes (m)
O_Z = 3  #: z of the closest approach, aircraft axes (m)
O_T_END = 4  #: end time (s)
O_STEPS = 5  #: steps taken
O_THETA = 6  #: store attitude at the closest approach (rad; free attitude only)
O_VZA0 = 7  #: the aircraft's vertical velocity at release, dd(0) (m/s; 0 without the plunge)
O_DZA = 8  #: the aircraft's plunge d at the closest approach (m; 0 without the plunge)
NOUT = 9
#: the evaluation outputs by kernel output row (the engine's names)
OUTPUT_NAMES = ("min_clearance", "t_closest", "x_closest", "z_closest", "t_end")

# --- rec: float64 (n_rec, NREC) state after each step (trajectory records) ------------------
R_T, R_X, R_Z, R_VX, R_VZ, R_UG, R_WG, R_CLEARANCE, R_THETA, R_Q = range(10)
#: columns of a record with the attitude (a record of 8 columns leaves out theta and q)
NREC = 10
#: the door's plunge d (m, earth z), in a record of :data:`NREC_DOOR` columns
R_DZ = 10
NREC_DOOR = 11

#: the extra spawn-key word of the aircraft's stream (its stationary start's one deviate z_a):
#: the trajectory's key words, then this one
A_STREAM_WORD = 0x61697263

# --- the reference kernel's gust grid ------------------------------------------------------
#: gust ring-buffer length (grid points); points are generated lazily as the store advances
GUST_BUF = 1024
#: gust grid points generated per refill beyond the one needed (amortises the call)
GUST_AHEAD = 7

# --- flags: int64 (n,), bits of a trajectory's outcome ---------------------------------------
#: flag bit: the store struck the tail (min clearance <= 0)
FLAG_IMPACT = 1
#: flag bit: the angle of attack left the aerodynamic table (clamped)
FLAG_TABLE = 2
#: flag bit: the angle of attack left the tabulated C_m(alpha) (aero.moment.table; clamped)
FLAG_CM_TABLE = 8
#: flag bit (steered runs): the trajectory needed more gust grid points than its innovations hold
FLAG_SHORT = 4
