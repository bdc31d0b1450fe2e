"""Faults a scenario can inject into the station, wired in by the builder.

Each fault is spliced into the built station's connections, so no controller or sensor
knows about it (the supervisor and the servo meet it as the real system would). The
encoder and motor faults sit inside the hand's sub-diagram, between its leaves
(:func:`apply_hand_faults`, which the builder hands to
:func:`~hand_drake.station.hand_systems.add_hand_systems` as its ``splice``), so that the
servo inside and the supervisor outside both meet them; the dead tactile array sits at the
top level, between the secondary-sensor sub-diagram and the supervisor's, and the knock
on the plant's input (:func:`apply_faults`):

* ``tactile_dead``: the palm's tactile array (the one *reach* stops on, ch. 5) reads
  nothing: its ``contact_detected``, ``normal_force`` and ``center_of_pressure`` reach the
  supervisor as zeros (and its ``pressure_image`` the viewer's hand-state display).
* ``encoder_noise_counts``: the hand's motor encoders miscount: every reading the servo
  and the supervisor get carries seeded Gaussian noise of that standard deviation,
  rounded to whole counts (4000 per revolution, App. C) (:class:`EncoderNoise`).
* ``motor_torque_fraction`` (with ``weak_motors``): those motors give only that fraction
  of the torque the servo commands (a ``MatrixGain`` between the servo and the drives;
  ``hand.motor_torque_commanded`` still reports what was commanded).
* ``knock_object_at_s``: an impulse ``knock_impulse_Ns`` (in W, at the object's centre of
  mass) spread over ``knock_duration_s`` hits the object (:class:`ObjectKnock`, on the
  plant's applied-spatial-force input); without an object there is nothing to knock.

Slippery objects are ``object.friction``; a move into the table is a program or an
object estimate that sends the arm there (the PUMA controller's panic line then stops
it, App. C).
"""

from __future__ import annotations

import math

import numpy as np
from pydrake.common.value import Value
from pydrake.multibody.plant import ExternallyAppliedSpatialForce
from pydrake.systems.framework import LeafSystem

from hand_drake.params.upenn_hand import MOTORS

PALM_ARRAY = "hand_palm_tactile"


# A reading at t = k·period exactly (to rounding) belongs to sample k.
SAMPLE_INDEX_TOLERANCE = 1e-6


class EncoderNoise(LeafSystem):
    """Encoder angles plus whole-count noise.

    Input ``motor_position_measured`` (n, rad: the encoders' count angles). Output
    ``motor_position_measured`` (n, rad): the input plus ``round(N(0, σ²))`` counts each,
    σ = ``noise_std_counts``. The noise of sample k (k = ⌊t / period_s⌋, the period the
    reading falls in) is drawn from a generator seeded with (seed, k), so every reader at
    one time sees the same reading and a run repeats exactly. The output is computed when
    read, i.e. at the servo's rate. (The servo reads half a period after the plant steps;
    k = round(t / period_s) rounded those half-way times to even, so that pairs of servo
    ticks shared one noise sample.)
    """

    def __init__(self, size: int, *, rad_per_count: float, noise_std_counts: float, period_s: float, seed: int):
        super().__init__()
        self._rad_per_count = float(rad_per_count)
        self._std = float(noise_std_counts)
        self._period = float(period_s)
        self._seed = int(seed)
        self._in = self.DeclareVectorInputPort("motor_position_measured", size)
        self.DeclareVectorOutputPort("motor_position_measured", size, self._calc)

    def noise_counts(self, time_s: float) -> np.ndarray:
        k = math.floor(time_s / self._period + SAMPLE_INDEX_TOLERANCE)
        rng = np.random.default_rng([self._seed, k])
        return np.round(rng.normal(0.0, self._std, self._in.size()))

    def _calc(self, context, output):
        counts = self.noise_counts(context.get_time())
        output.SetFromVector(self._in.Eval(context) + counts * self._rad_per_count)


class ObjectKnock(LeafSystem):
    """A knock on one body: a constant force for a while, as an applied spatial force.

    Output ``applied_spatial_force`` (abstract, list of ExternallyAppliedSpatialForce, for
    the plant's ``applied_spatial_force`` input): F = impulse / duration (N, in W) at the
    body's origin (the centre of mass for hand_drake's objects) from ``start_s`` for
    ``duration_s``, nothing otherwise. The force is state, switched by a periodic update
    of period ``duration_s`` starting at ``start_s``, so the plant reads it every step
    without calling Python.
    """

    def __init__(self, body_index, *, impulse_Ns, start_s: float, duration_s: float):
        super().__init__()
        from pydrake.multibody.math import SpatialForce

        self.start_s, self.duration_s = float(start_s), float(duration_s)
        knock = ExternallyAppliedSpatialForce()
        knock.body_index = body_index
        knock.p_BoBq_B = np.zeros(3)
        knock.F_Bq_W = SpatialForce(np.zeros(3), np.asarray(impulse_Ns, dtype=float) / self.duration_s)
        self._on, self._off = [knock], []
        # The plant's input type, std::vector<ExternallyAppliedSpatialForce<double>>.
        self._state = self.DeclareAbstractState(Value[list[ExternallyAppliedSpatialForce]](self._off))
        self.DeclareStateOutputPort("applied_spatial_force", self._state)
        self.DeclarePeriodicUnrestrictedUpdateEvent(self.duration_s, self.start_s, self._update)

    def _update(self, context, state):
        t = context.get_time()
        on = self.start_s - 1e-9 <= t < self.start_s + self.duration_s - 1e-9
        state.get_mutable_abstract_state(int(self._state)).set_value(self._on if on else self._off)


def _destinations(builder, source_port) -> list:
    """Every input port ``source_port`` is connected to in ``builder``."""
    system, index = source_port.get_system(), source_port.get_index()
    return [dest_system.get_input_port(int(dest_index))
            for (dest_system, dest_index), (src_system, src_index) in builder.connection_map().items()
            if src_system is system and int(src_index) == int(index)]


def _reroute(builder, old_source, new_source, *, except_system=None) -> None:
    """Moves every connection from ``old_source`` to ``new_source`` (but the one feeding
    ``except_system``, the system inserted in between)."""
    for dest in _destinations(builder, old_source):
        if except_system is not None and dest.get_system() is except_system:
            continue
        builder.Disconnect(old_source, dest)
        builder.Connect(new_source, dest)


def _on_plant_step(time_s: float, step_s: float) -> float:
    """``time_s`` rounded up to the plant's step grid (so that no step is split)."""
    return math.ceil(time_s / step_s - 1e-9) * step_s


def apply_hand_faults(builder, scenario, hand_systems) -> dict:
    """Splices the hand's faults of ``scenario.faults`` (encoder noise, weak motors) into the
    hand's sub-diagram: ``builder`` is its own builder and ``hand_systems`` the
    :class:`~hand_drake.station.hand_systems.HandSystems` of its leaf ports, everything inside
    connected and nothing exported yet (``add_hand_systems(..., splice=...)``). Returns the
    inserted systems by fault name; updates ``hand_systems.outputs["motor_position_measured"]``
    to the noisy reading, so that the sub-diagram exports that."""
    from pydrake.systems.primitives import MatrixGain

    faults = scenario.faults
    added = {}
    if faults.encoder_noise_counts > 0.0:
        encoders = hand_systems.encoders
        true_reading = encoders.GetOutputPort("motor_position_measured")
        # A noise stream of its own: the potentiometers draw from the seed, the tendon
        # sensors from seed + 1.
        noise = builder.AddNamedSystem("fault_encoder_noise", EncoderNoise(
            true_reading.size(), rad_per_count=encoders.rad_per_count, noise_std_counts=faults.encoder_noise_counts,
            period_s=scenario.rates.hand_servo_period_s, seed=scenario.seed + 7))
        builder.Connect(true_reading, noise.get_input_port())
        _reroute(builder, true_reading, noise.get_output_port(), except_system=noise)
        hand_systems.outputs["motor_position_measured"] = noise.get_output_port()
        added["encoder_noise"] = noise
    if faults.motor_torque_fraction < 1.0:
        commanded = hand_systems.servo.GetOutputPort("torque_commanded")
        fractions = [faults.motor_torque_fraction if m in faults.weak_motors else 1.0 for m in MOTORS]
        weak = builder.AddNamedSystem("fault_weak_motors", MatrixGain(np.diag(fractions)))
        builder.Connect(commanded, weak.get_input_port())
        _reroute(builder, commanded, weak.get_output_port(), except_system=weak)
        added["weak_motors"] = weak
    return added


def apply_faults(builder, scenario, *, plant, secondary_sensors, object_body, hand_faults=None,
                 applied_force_input=None) -> dict:
    """Splices the station-level faults of ``scenario.faults`` into the station being built
    (call after every connection, before exporting): the dead palm array between the
    ``secondary_sensors`` sub-diagram (its ``hand_palm_tactile.*`` outputs) and whatever
    reads them, and the knock on ``plant`` (through ``applied_force_input`` when another
    system already feeds the plant's applied forces). Returns every inserted system by fault name,
    those of the hand's sub-diagram (``hand_faults``, from :func:`apply_hand_faults`)
    included."""
    from pydrake.systems.primitives import ConstantVectorSource

    faults = scenario.faults
    added = {}
    if faults.tactile_dead:
        for port_name in ("contact_detected", "normal_force", "center_of_pressure", "pressure_image"):
            port = secondary_sensors.GetOutputPort(f"{PALM_ARRAY}.{port_name}")
            if port_name == "pressure_image" and not _destinations(builder, port):
                continue  # only the viewer's hand-state display reads the image
            zero = builder.AddNamedSystem(f"fault_dead_{PALM_ARRAY}_{port_name}",
                                          ConstantVectorSource(np.zeros(port.size())))
            _reroute(builder, port, zero.get_output_port())
            added[f"tactile_dead.{port_name}"] = zero
    added.update(hand_faults or {})
    if faults.knock_object_at_s is not None and object_body is not None:
        step = plant.time_step()
        duration = max(1, round(faults.knock_duration_s / step)) * step
        knock = builder.AddNamedSystem("fault_knock_object", ObjectKnock(
            object_body.index(), impulse_Ns=faults.knock_impulse_Ns,
            start_s=_on_plant_step(faults.knock_object_at_s, step), duration_s=duration))
        builder.Connect(knock.get_output_port(), applied_force_input or plant.get_applied_spatial_force_input_port())
        added["knock_object"] = knock
    return added
