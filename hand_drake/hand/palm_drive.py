"""The palm drive: the fourth motor turns both movable fingers about their lobes.

Ch. 3 ("One Special Set", Fig. 7): the two movable fingers revolve around the palm,
coupled into one degree of freedom. The plant couples ``hand_palm_joint_b`` to
``hand_palm_joint_a`` (an SDF mimic, parsed into a SAP coupler constraint) and holds
``hand_palm_joint_a`` to this drive's worm wheel with its implicit PD lock, so the wheel
torque is the whole palm load (both fingers' contacts reach joint a through the coupler).
The motor, gears and worm are the joint-1 parts (App. A), ``PalmDrive`` params; the worm is
non-backdrivable, modelled as in :mod:`hand_drake.hand.breakaway_clutch` but with a single
wheel rigid to the motor, ψ_wheel = ψ_min + θ/G_palm, and no clutch.

The physics of one update is the pure function
:func:`~hand_drake.hand.palm_drive_step.step_palm_drive` over a
:class:`~hand_drake.hand.palm_drive_step.PalmDriveState`; :class:`PalmDriveModel` holds the
validated constants and calls it. :class:`PalmDrive` (the palm alone, ports below) and the
station's :class:`~hand_drake.hand.drives_and_sensors.HandDrivesAndSensors` (all four drives
and the primary sensors in one system) only read that state and the inputs from their
Context and write the new state and worm torque back.

Ports
=====
Inputs:
    ``torque_commanded`` (1): motor torque command, N·m (clipped to the motor's peak).
    ``hand_state`` (16): the plant's hand-instance state [q; v] (rad, rad/s).
Outputs (all from state, updated every ``period_s``):
    ``desired_state`` (2): [ψ_wheel, ψ̇_wheel], rad and rad/s — to the plant's PD lock.
    ``motor_state`` (2): [θ, ω], motor rad (0 at ψ = 0) and rad/s.
    ``joint_torque`` (1): the worm torque about the lobe axes over the last step, N·m
        (positive turning the fingers' closing directions towards each other).

Timing as the finger drives: ``offset_s`` (default half a period) after each plant step.
"""

from __future__ import annotations

from pydrake.systems.framework import BasicVector, LeafSystem

from hand_drake.errors import require_finite_in_range
from hand_drake.hand.hand_model import PALM_JOINTS, UPennHandModel
from hand_drake.hand.palm_drive_step import (
    PALM_MEMO_START, PalmDriveConstants, PalmDriveState, palm_state_at_rest, step_palm_drive)
from hand_drake.hand.worm_drive import drive_offset


def palm_inertia_kg_m2(model: UPennHandModel) -> float:
    """Inertia of the coupled palm DOF (kg·m², about the lobe axes, both fingers) at the
    plant's default configuration: M_aa + 2 M_ab + M_bb of the mass matrix."""
    plant = model.plant
    context = plant.CreateDefaultContext()
    mass = plant.CalcMassMatrix(context)
    a, b = (model.joint(name).velocity_start() for name in PALM_JOINTS)
    return float(mass[a, a] + 2.0 * mass[a, b] + mass[b, b])


class PalmDriveModel:
    """The palm drive in plain Python: its validated constants, where the palm joint is in
    the hand state, its state at rest and its update (:func:`step_palm_drive`). It holds no
    state: :class:`PalmDrive` (the palm alone) and
    :class:`~hand_drake.hand.drives_and_sensors.HandDrivesAndSensors` (all four drives and
    the primary sensors in one system) keep the :class:`PalmDriveState` in their Context.

    Args:
        model: the hand in the plant (finalised).
        period_s: update period (s); the plant step is the physical choice.
        worm_efficiency: η; default the palm drive's (0.65).
    """

    def __init__(self, model: UPennHandModel, *, period_s: float, worm_efficiency: float | None = None):
        p = model.params
        period = require_finite_in_range("drive period", period_s, 1e-6, 0.1, unit="s")
        eta = p.palm_drive.worm_efficiency if worm_efficiency is None else require_finite_in_range(
            "worm efficiency", worm_efficiency, 0.05, 1.0)
        self.constants = PalmDriveConstants.from_params(p, period, eta, palm_inertia_kg_m2(model))
        self.psi_min, self.psi_max = p.palm.palm_dof_min_rad, p.palm.palm_dof_max_rad
        #: Indices of (ψ, ψ̇) in the hand-instance state [q; v].
        self.state_indices = (model.position_index(PALM_JOINTS[0]), model.velocity_index(PALM_JOINTS[0]))
        #: Initial wheel command [ψ_wheel, ψ̇_wheel] (on the lower stop, at rest); the rest of
        #: the state starts at zero.
        self.initial_desired = (self.psi_min, 0.0)

    @property
    def period(self) -> float:
        return self.constants.period

    def step(self, state: PalmDriveState, hand_state: list, torque_command: float) -> tuple[PalmDriveState, float]:
        """:func:`step_palm_drive` from the plant's hand state [q; v] (a list of floats)."""
        iq, iv = self.state_indices
        return step_palm_drive(self.constants, state, hand_state[iq], hand_state[iv], torque_command)

    def at_palm_angle(self, state: PalmDriveState, psi: float) -> PalmDriveState:
        """``state`` with the wheel and motor at rest at ψ (rad); InputError outside the stops."""
        psi = require_finite_in_range("palm angle", psi, self.psi_min, self.psi_max, unit="rad")
        return palm_state_at_rest(self.constants, state, psi)


class PalmDrive(LeafSystem):
    """The palm DOF's motor and worm, alone (module docstring); the station's hand holds all
    four drives in one system (:class:`~hand_drake.hand.drives_and_sensors.HandDrivesAndSensors`).

    Args:
        model: the hand in the plant (finalised).
        period_s: update period (s); the plant step is the physical choice.
        offset_s: update phase (s); default half a period (after the plant's update).
        worm_efficiency: η; default the palm drive's (0.65).
    """

    def __init__(self, model: UPennHandModel, *, period_s: float, offset_s: float | None = None,
                 worm_efficiency: float | None = None):
        super().__init__()
        self._drive = PalmDriveModel(model, period_s=period_s, worm_efficiency=worm_efficiency)
        period = self._drive.period
        offset = drive_offset(period, offset_s)

        # One discrete-state group per output port (PalmDriveState's fields in order, and
        # the worm torque a step returns) and one for the drive's memory.
        self._torque_in = self.DeclareVectorInputPort("torque_commanded", 1)
        self._state_in = self.DeclareVectorInputPort("hand_state", model.num_states)
        self._desired = self.DeclareDiscreteState(BasicVector(list(self._drive.initial_desired)))
        self._motor_state = self.DeclareDiscreteState(2)
        self._joint_torque = self.DeclareDiscreteState(1)
        self._memo = self.DeclareDiscreteState(len(PalmDriveState._fields) - PALM_MEMO_START)
        self.DeclareStateOutputPort("desired_state", self._desired)
        self.DeclareStateOutputPort("motor_state", self._motor_state)
        self.DeclareStateOutputPort("joint_torque", self._joint_torque)
        self.DeclarePeriodicDiscreteUpdateEvent(period, offset, self._update)

    def set_palm_angle(self, context, psi: float):
        """Puts the drive in this system's ``context`` at rest with its wheel at ψ (rad)."""
        self._write(context.get_mutable_discrete_state(), self._drive.at_palm_angle(self.palm_state(context), psi))

    def palm_state(self, context) -> PalmDriveState:
        """The drive's :class:`PalmDriveState` in this system's ``context``."""
        state = context.get_discrete_state()
        return PalmDriveState(*state.get_value(self._desired).tolist(), *state.get_value(self._motor_state).tolist(),
                              *state.get_value(self._memo).tolist())

    def _update(self, context, discrete_state):
        # Plain Python floats (this runs every plant step).
        new, tau = self._drive.step(self.palm_state(context), self._state_in.Eval(context).tolist(),
                                    float(self._torque_in.Eval(context)[0]))
        discrete_state.set_value(self._joint_torque, [tau])
        self._write(discrete_state, new)

    def _write(self, discrete_state, new: PalmDriveState):
        discrete_state.set_value(self._desired, new[0:2])
        discrete_state.set_value(self._motor_state, new[2:4])
        discrete_state.set_value(self._memo, new[PALM_MEMO_START:])
