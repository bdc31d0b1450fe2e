"""The hand's primary sensors, read by the hand servo (App. C, Fig. 27).

"Primary sensors are the optical encoders, the tendon tension sensors, and joint
potentiomotors. These are read directly by the PC/AT and used in the low-level control of
the hand." Each reading is a plain class (:class:`EncoderReading`,
:class:`PotentiometerReading`, :class:`TendonReading`); the station samples all three in
its :class:`~hand_drake.hand.drives_and_sensors.HandDrivesAndSensors` (with the drives, one
system), and each has a system of its own here, which samples its signal every
``period_s`` (the servo's 1.75 ms) into its state and outputs from state:

* :class:`MotorEncoders` — Disk Instruments size-11 encoders, 4000 counts/rev, on the four
  motor shafts: integer counts (a counter, so the count is floor(θ / count)) and the angle
  they stand for.
* :class:`JointPotentiometers` — the seven joint angles; an optional resolution (the
  reading is rounded to it) and white noise (Gaussian, seeded, drawn from the sample index
  so that a cloned context reads the same: :class:`~hand_drake.hand.seeded_noise.SeededNormal`
  gives numpy's ``default_rng([seed, index])`` draws without a generator per sample), both
  off by default.
* :class:`TendonTension` — the torque about each finger's joint 2 (the strain-gauged beam
  under the joint-2 tendon pulley, App. C): the drive's measured worm torque τ2, with the
  same optional resolution and noise, and an optional zero offset per finger (drawn once
  from the seed: a bridge's zero drift).

Sensors sample at phase 0 by default, so they read drive outputs from the update half a
plant step earlier; a ``clock`` (:class:`~hand_drake.params.rates.MachineClock`, the
PC/AT's) sets another phase and tick period (``rates: {free_running: true}``).
"""

from __future__ import annotations

import math

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from hand_drake.errors import InputError, require_finite_in_range
from hand_drake.hand.hand_model import PALM_JOINTS, UPennHandModel, finger_joint_names
from hand_drake.hand.seeded_noise import SeededNormal
from hand_drake.params.rates import MachineClock
from hand_drake.params.upenn_hand import FINGERS, MOTORS

# Joint order of the potentiometer vector (and of ``hand.joint_position_measured``).
POTENTIOMETER_JOINTS = tuple(j for f in FINGERS for j in finger_joint_names(f)) + (PALM_JOINTS[0],)


_OFFSET_STREAM = 0x0FF5E7  # keeps the tendon offsets' draw apart from the noise's


def check_sensor_period(period_s) -> float:
    """A sensor's sample period (s), or InputError outside [1 µs, 1 s]."""
    return require_finite_in_range("sensor period", period_s, 1e-6, 1.0, unit="s")


def sampling_clock(period_s, clock: MachineClock | None) -> MachineClock:
    """``clock``, or the nominal clock of ``period_s`` (s) from t = 0; InputError if they
    disagree on the nominal period."""
    period = check_sensor_period(period_s)
    if clock is None:
        return MachineClock(period)
    if clock.period_s != period:
        raise InputError(f"sensor clock's nominal period ({clock.period_s!r} s) must be the sensor period "
                         f"({period!r} s)")
    require_finite_in_range("sensor clock offset", clock.offset_s, 0.0, None, unit="s")
    require_finite_in_range("sensor clock tick period", clock.tick_period_s, 1e-6, 1.0, unit="s")
    return clock


class _Imperfection:
    """Optional rounding to a resolution and seeded Gaussian noise (0 = off)."""

    def __init__(self, name, resolution, noise_std, seed, unit):
        self.resolution = require_finite_in_range(f"{name} resolution", resolution, 0.0, None, unit=unit)
        self.noise_std = require_finite_in_range(f"{name} noise standard deviation", noise_std, 0.0, None, unit=unit)
        self.seed = int(seed)
        # The draws of default_rng([seed, sample index]), without a generator per sample.
        self._noise = SeededNormal(self.seed)

    @property
    def active(self) -> bool:
        return self.noise_std > 0.0 or self.resolution > 0.0

    def apply(self, values, sample_index):
        if self.noise_std > 0.0:
            values = values + self._noise.normal(sample_index, self.noise_std, values.size)
        if self.resolution > 0.0:
            values = np.rint(values / self.resolution) * self.resolution  # np.round(x) is rint, at half the cost
        return values


# --- the readings, in plain Python (the systems below, and HandDrivesAndSensors, call them)
class EncoderReading:
    """A size-11 encoder's counter: ``counts_per_rev`` counts per motor revolution."""

    def __init__(self, counts_per_rev: int):
        if isinstance(counts_per_rev, bool) or int(counts_per_rev) != counts_per_rev or counts_per_rev <= 0:
            raise InputError(f"encoder counts per revolution must be a positive integer, got {counts_per_rev!r}")
        self.rad_per_count = 2.0 * math.pi / counts_per_rev

    def counts(self, thetas) -> list:
        """The counts (floats, integer-valued) of motor angles ``thetas`` (rad): floor(θ / count)."""
        rad_per_count = self.rad_per_count
        return [float(math.floor(theta / rad_per_count)) for theta in thetas]

    def angles(self, counts) -> list:
        """The angles (rad) ``counts`` stand for."""
        return [c * self.rad_per_count for c in counts]


class PotentiometerReading:
    """The seven joint potentiometers (``POTENTIOMETER_JOINTS``) of the hand in ``model``,
    sampled every ``period_s`` from t = 0, or on ``clock`` (a MachineClock of nominal period
    ``period_s``); the noise of a sample is drawn from its index on that clock."""

    def __init__(self, model: UPennHandModel, *, period_s: float, resolution_rad: float = 0.0,
                 noise_std_rad: float = 0.0, seed: int = 0, clock: MachineClock | None = None):
        self.clock = sampling_clock(period_s, clock)
        self._imperfection = _Imperfection("potentiometer", resolution_rad, noise_std_rad, seed, "rad")
        self.indices = [model.position_index(j) for j in POTENTIOMETER_JOINTS]

    def read(self, hand_state: np.ndarray, time_s: float) -> np.ndarray:
        """The reading (rad) at ``time_s`` of the hand-instance state [q; v] (an array)."""
        angles = hand_state[self.indices]
        if self._imperfection.active:
            angles = self._imperfection.apply(angles, self.clock.sample_index(time_s))
        return angles


class TendonReading:
    """The three tendon-tension sensors (one per finger's joint 2), sampled every
    ``period_s`` from t = 0, or on ``clock`` (as :class:`PotentiometerReading`); the zero
    offsets are drawn once from ``seed``."""

    def __init__(self, *, period_s: float, resolution_Nm: float = 0.0, noise_std_Nm: float = 0.0,
                 offset_std_Nm: float = 0.0, seed: int = 0, clock: MachineClock | None = None):
        self.clock = sampling_clock(period_s, clock)
        self._imperfection = _Imperfection("tendon tension", resolution_Nm, noise_std_Nm, seed, "N·m")
        offset_std = require_finite_in_range("tendon tension offset standard deviation", offset_std_Nm, 0.0, None,
                                             unit="N·m")
        # Drawn once, from a stream of its own (the noise draws from (seed, sample index)).
        self.offsets_Nm = (np.random.default_rng([int(seed), _OFFSET_STREAM]).normal(0.0, offset_std, len(FINGERS))
                           if offset_std > 0.0 else np.zeros(len(FINGERS)))

    def read(self, torques: list, time_s: float):
        """The reading (N·m) at ``time_s`` of the fingers' joint-2 worm torques ``torques``."""
        if self.offsets_Nm.any():
            torques = np.array(torques) + self.offsets_Nm
        if self._imperfection.active:
            torques = self._imperfection.apply(np.array(torques), self.clock.sample_index(time_s))
        return torques


# --- each sensor as a Drake system of its own -------------------------------------------------
class MotorEncoders(LeafSystem):
    """Quantised motor angles of the four hand motors.

    Inputs ``motor_state_<motor>`` (2 each: [θ, ω], rad, rad/s) for motor in ``MOTORS``.
    Outputs ``encoder_counts`` (4, integer-valued) and ``motor_position_measured`` (4, rad:
    counts · 2π / counts_per_rev).
    """

    def __init__(self, counts_per_rev: int, *, period_s: float, clock: MachineClock | None = None):
        super().__init__()
        clock = sampling_clock(period_s, clock)
        self._reading = EncoderReading(counts_per_rev)
        self._inputs = [self.DeclareVectorInputPort(f"motor_state_{m}", 2) for m in MOTORS]
        self._counts = self.DeclareDiscreteState(len(MOTORS))
        self._angles = self.DeclareDiscreteState(len(MOTORS))
        self.DeclareStateOutputPort("encoder_counts", self._counts)
        self.DeclareStateOutputPort("motor_position_measured", self._angles)
        self.DeclarePeriodicDiscreteUpdateEvent(clock.tick_period_s, clock.offset_s, self._update)

    @property
    def rad_per_count(self) -> float:
        return self._reading.rad_per_count

    def sample_now(self, context):
        """Takes a sample into this system's ``context`` now (e.g. before simulating, so the
        first reading is not the state's initial zeros)."""
        self._update(context, context.get_mutable_discrete_state())

    def _update(self, context, discrete_state):
        counts = self._reading.counts([port.Eval(context)[0] for port in self._inputs])
        discrete_state.set_value(self._counts, counts)
        discrete_state.set_value(self._angles, self._reading.angles(counts))


class JointPotentiometers(LeafSystem):
    """The seven joint angles (``POTENTIOMETER_JOINTS``), rad.

    Input ``hand_state`` (16: the plant's hand-instance [q; v]). Output
    ``joint_position_measured`` (7, rad).
    """

    def __init__(self, model: UPennHandModel, *, period_s: float, resolution_rad: float = 0.0,
                 noise_std_rad: float = 0.0, seed: int = 0, clock: MachineClock | None = None):
        super().__init__()
        self._reading = PotentiometerReading(model, period_s=period_s, resolution_rad=resolution_rad,
                                             noise_std_rad=noise_std_rad, seed=seed, clock=clock)
        self._state_in = self.DeclareVectorInputPort("hand_state", model.num_states)
        self._angles = self.DeclareDiscreteState(len(POTENTIOMETER_JOINTS))
        self.DeclareStateOutputPort("joint_position_measured", self._angles)
        clock = self._reading.clock
        self.DeclarePeriodicDiscreteUpdateEvent(clock.tick_period_s, clock.offset_s, self._update)

    def sample_now(self, context):
        """Takes a sample into this system's ``context`` now."""
        self._update(context, context.get_mutable_discrete_state())

    def _update(self, context, discrete_state):
        discrete_state.set_value(self._angles, self._reading.read(self._state_in.Eval(context), context.get_time()))


class TendonTension(LeafSystem):
    """The torque about each finger's joint 2, N·m (App. C's tendon-tension sensor).

    Inputs ``joint_torque_<finger>`` (2: the drive's [τ1, τ2], N·m) for finger in
    ``FINGERS``. Output ``tendon_torque_measured`` (3, N·m).
    """

    def __init__(self, *, period_s: float, resolution_Nm: float = 0.0, noise_std_Nm: float = 0.0,
                 offset_std_Nm: float = 0.0, seed: int = 0, clock: MachineClock | None = None):
        super().__init__()
        self._reading = TendonReading(period_s=period_s, resolution_Nm=resolution_Nm, noise_std_Nm=noise_std_Nm,
                                      offset_std_Nm=offset_std_Nm, seed=seed, clock=clock)
        self._inputs = [self.DeclareVectorInputPort(f"joint_torque_{f}", 2) for f in FINGERS]
        self._torques = self.DeclareDiscreteState(BasicVector(np.zeros(len(FINGERS))))
        self.DeclareStateOutputPort("tendon_torque_measured", self._torques)
        clock = self._reading.clock
        self.DeclarePeriodicDiscreteUpdateEvent(clock.tick_period_s, clock.offset_s, self._update)

    @property
    def offsets_Nm(self) -> np.ndarray:
        """The sensors' zero offsets (N·m), drawn once."""
        return self._reading.offsets_Nm

    def sample_now(self, context):
        """Takes a sample into this system's ``context`` now."""
        self._update(context, context.get_mutable_discrete_state())

    def _update(self, context, discrete_state):
        torques = [port.Eval(context)[1] for port in self._inputs]
        discrete_state.set_value(self._torques, self._reading.read(torques, context.get_time()))
