"""The layout of the PUMA controller's "memory": one discrete state group holding
everything an update reads back at the next, so that an update reads one vector from
the Context (each read or write through pydrake costs about a microsecond or two).

The groups behind the controller's output ports are written from the memory and
mirrored in it (``position``, ``velocity``, ``saturated``, ``reached``, ``phase``,
``line_progress``, ``line_unreachable``, ``panic_out``, ``panic_cause``,
``panic_trip_time``); the rest lives only here. Indices and slices into the memory
vector:
"""

from __future__ import annotations

from hand_drake.control.puma_controller_params import NUM_JOINTS

_n = NUM_JOINTS
POSITION = slice(0, _n)  # reference joint angles q_ref (rad); mirror of position_commanded
VELOCITY = slice(_n, 2 * _n)  # v_ref (rad/s); mirror of velocity_commanded
ACCELERATION = slice(2 * _n, 3 * _n)  # a_ref (rad/s²)
REFERENCE = slice(0, 3 * _n)  # q_ref, v_ref, a_ref in one
SATURATED = slice(3 * _n, 4 * _n)  # 1 where the torque was clamped; mirror of torque_saturated
REACHED = 4 * _n  # mirror of target_reached
PHASE = REACHED + 1  # MotionPhase code; mirror of motion_phase
LINE_PROGRESS = PHASE + 1  # s (m); mirror of line_progress_m
LINE_UNREACHABLE = LINE_PROGRESS + 1  # mirror of line_unreachable
PANIC_OUT = LINE_UNREACHABLE + 1  # mirrors of panic_out, panic_cause, panic_trip_time_s
PANIC_CAUSE = PANIC_OUT + 1
PANIC_TRIP_TIME = PANIC_CAUSE + 1
PANIC_RESET_INPUT = PANIC_TRIP_TIME + 1  # the last panic_reset input (rising-edge test)
SATURATED_TIME = PANIC_RESET_INPUT + 1  # how long (s) some joint's torque has been clamped in a row
# ṡ (m/s), s̈ (m/s²), then the line's speed, acceleration and jerk limits.
LINE_MOTION = slice(SATURATED_TIME + 1, SATURATED_TIME + 6)
# The active line: R_AT_start row-major, p_ATo_A at the start (m), direction_A, and the
# joint angles at its start (rad).
LINE = slice(LINE_MOTION.stop, LINE_MOTION.stop + 15 + _n)
LINE_GEOMETRY = slice(LINE.start, LINE.start + 15)  # R_AT_start, p_ATo_A, direction_A
LINE_R = slice(LINE.start, LINE.start + 9)
LINE_P = slice(LINE.start + 9, LINE.start + 12)
LINE_D = slice(LINE.start + 12, LINE.start + 15)
LINE_Q0 = slice(LINE.start + 15, LINE.stop)
# The line's LineReach: scanned_m, reachable_m, boundary_found, q_at_scanned_rad.
LINE_REACH = slice(LINE.stop, LINE.stop + 3 + _n)
SIZE = LINE_REACH.stop

# Output group -> the memory it mirrors.
MIRRORED_OUTPUTS = {"position": POSITION, "velocity": VELOCITY, "saturated": SATURATED,
                    "reached": slice(REACHED, REACHED + 1), "phase": slice(PHASE, PHASE + 1),
                    "line_progress": slice(LINE_PROGRESS, LINE_PROGRESS + 1),
                    "line_unreachable": slice(LINE_UNREACHABLE, LINE_UNREACHABLE + 1),
                    "panic_out": slice(PANIC_OUT, PANIC_OUT + 1), "panic_cause": slice(PANIC_CAUSE, PANIC_CAUSE + 1),
                    "panic_trip_time": slice(PANIC_TRIP_TIME, PANIC_TRIP_TIME + 1)}
