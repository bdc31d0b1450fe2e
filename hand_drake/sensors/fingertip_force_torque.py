"""A 6-axis fingertip force/moment sensor S from the plant's contact results.

App. C: "The fingertip tactile array sensor is attached to the finger body through a
force/moment sensor. This is a semiconductor straingage based sensor which allows a
determination of all six components of force and moment acting on the fingertip." It is
a secondary sensor, read by the 28 ms supervisor (App. C).

Model: the reading is the net contact wrench that everything else applies to the sensed
fingertip geometries, about S's origin, expressed in S. The fingertip's own weight and
inertia are not included (an ideal, gravity-compensated sensor); friction is.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import LeafSystem

from hand_drake.errors import InputError
from hand_drake.params.rates import MachineClock, Rates
from hand_drake.sensors._validation import names_tuple, positive_float, require_name
from hand_drake.sensors.attachment import attach
from hand_drake.sensors.contact_forces import ContactDigest, geometry_id_values
from hand_drake.sensors.imperfections import ForceTorqueNoise


@dataclass(frozen=True)
class ForceTorqueSensorConfig:
    """One force/moment sensor: its frame S and the geometries mounted on it."""

    name: str  # system name, e.g. "hand_thumb_tip_ft"
    frame_name: str  # the plant frame S (plain, or "model::frame")
    # Collision geometries whose contact wrench the sensor carries: names (plain or
    # "model::geometry") and/or bodies whose every collision geometry counts.
    geometry_names: tuple = ()
    body_names: tuple = ()

    def __post_init__(self):
        require_name("force/torque sensor name", self.name)
        require_name(f"{self.name}.frame_name", self.frame_name)
        object.__setattr__(self, "geometry_names", names_tuple(f"{self.name}.geometry_names", self.geometry_names))
        object.__setattr__(self, "body_names", names_tuple(f"{self.name}.body_names", self.body_names))


class FingertipForceTorque(LeafSystem):
    """Samples a 6-axis force/moment sensor every ``period_s``.

    Input ports:

    * ``contact_digest`` (abstract :class:`~hand_drake.sensors.contact_forces.ContactDigest`):
      the plant's contact results read once for every sensor, from a
      :class:`~hand_drake.sensors.contact_forces.ContactDigester` fed by
      ``plant.get_contact_results_output_port()`` (:func:`~hand_drake.sensors.attachment.add_sensor`
      wires one); with sampled output ports it reports the previous plant step, with
      live ones the contact of the state the plant is in.
    * ``body_poses`` (abstract list of RigidTransform X_WB, indexed by BodyIndex):
      ``plant.get_body_poses_output_port()``.

    Output ports (held in discrete state, updated every ``period_s``; zero before the
    first update that sees contact):

    * ``force`` (3, N): f_S, net contact force on the sensed geometries, expressed in S.
    * ``moment`` (3, N·m): m_So_S, net contact moment about S's origin, expressed in S.
    """

    def __init__(self, plant, scene_graph, config: ForceTorqueSensorConfig, *,
                 period_s: float = Rates().supervisor_period_s, geometry_ids=(),
                 noise: ForceTorqueNoise = ForceTorqueNoise(), clock: MachineClock | None = None):
        """``plant`` must be finalized; ``scene_graph`` is its SceneGraph (for geometry
        names). ``geometry_ids`` adds sensed GeometryIds to those the config names.
        ``noise``: white noise per axis on every reading (default none). ``clock``: when
        the samples are taken (default ``period_s`` from t = 0; a free-running sensor's own
        phase and tick period, :mod:`hand_drake.station.clocks`)."""
        super().__init__()
        self.noise = noise
        if not isinstance(config, ForceTorqueSensorConfig):
            raise InputError(f"config must be a ForceTorqueSensorConfig, got {type(config).__name__}")
        period = positive_float(f"{config.name} period_s", period_s, "s")
        self.config = config
        self.period_s = period
        self.clock = MachineClock(period) if clock is None else clock
        if self.clock.period_s != period or self.clock.offset_s < 0.0:
            raise InputError(f"{config.name} clock must have the nominal period {period!r} s, got {self.clock!r}")
        self.attachment = attach(plant, scene_graph, config.frame_name, config.geometry_names,
                                 config.body_names, geometry_ids, sensor_name=config.name)
        self.set_name(config.name)

        self._sensed_ids = geometry_id_values(self.attachment.geometry_ids)
        self._contact_digest_port = self.DeclareAbstractInputPort(
            "contact_digest", AbstractValue.Make(ContactDigest()))
        self._body_poses_port = self.DeclareAbstractInputPort(
            "body_poses", AbstractValue.Make([RigidTransform()]))
        self._force_state = self.DeclareDiscreteState(3)
        self._moment_state = self.DeclareDiscreteState(3)
        self.DeclarePeriodicDiscreteUpdateEvent(self.clock.tick_period_s, self.clock.offset_s, self._update)
        self.DeclareStateOutputPort("force", self._force_state)
        self.DeclareStateOutputPort("moment", self._moment_state)

    def X_WS(self, context) -> RigidTransform:
        """Pose of the sensor frame S in the world, from the ``body_poses`` input."""
        X_WB = self._body_poses_port.Eval(context)[self.attachment.body_index]
        return X_WB @ self.attachment.X_BK

    def compute_wrench_S(self, context) -> tuple[np.ndarray, np.ndarray]:
        """``(f_S, m_So_S)`` of the inputs now (what the next update will store)."""
        X_WS = self.X_WS(context)
        m_W, f_W = self._contact_digest_port.Eval(context).wrench(self._sensed_ids, X_WS.translation())
        R_SW = X_WS.rotation().matrix().T
        return R_SW @ f_W, R_SW @ m_W

    def _update(self, context, discrete_state):
        f_S, m_S = self.compute_wrench_S(context)
        if self.noise.active:
            f_S, m_S = self.noise.apply(f_S, m_S, self.config.name, self.clock.sample_index(context.get_time()))
        discrete_state.set_value(self._force_state, f_S)
        discrete_state.set_value(self._moment_state, m_S)
