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
:class:`~hand_drake.hand.palm_drive_step.PalmDriveState`; this system only reads that state
and the inputs from its Context and writes the new state and worm torque back.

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
    PalmDriveConstants, PalmDriveState, palm_state_at_rest, step_palm_drive)


def palm_inertia_kg_m2(model: UPennHandModel) -> float:
    """Inertia of the coupled palm DOF (kg·m², about the lobe axes, both fingers) at the
    plant's default configuration: M_aa + 2 M_ab + M_bb of the mass matrix."""
    plant = model.plant
    context = plant.CreateDefaultContext()
    mass = plant.CalcMassMatrix(context)
    a, b = (model.joint(name).velocity_start() for name in PALM_JOINTS)
    return float(mass[a, a] + 2.0 * mass[a, b] + mass[b, b])


class PalmDrive(LeafSystem):
    """The palm DOF's motor and worm (module docstring).

    Args:
        model: the hand in the plant (finalised).
        period_s: update period (s); the plant step is the physical choice.
        offset_s: update phase (s); default half a period (after the plant's update).
        worm_efficiency: η; default the palm drive's (0.65).
    """

    def __init__(self, model: UPennHandModel, *, period_s: float, offset_s: float | None = None,
                 worm_efficiency: float | None = None):
        super().__init__()
        p = model.params
        period = require_finite_in_range("drive period", period_s, 1e-6, 0.1, unit="s")
        offset = 0.5 * period if offset_s is None else require_finite_in_range(
            "drive offset", offset_s, 0.0, period, unit="s")
        eta = p.palm_drive.worm_efficiency if worm_efficiency is None else require_finite_in_range(
            "worm efficiency", worm_efficiency, 0.05, 1.0)
        self._constants = PalmDriveConstants.from_params(p, period, eta, palm_inertia_kg_m2(model))
        self._psi_min, self._psi_max = p.palm.palm_dof_min_rad, p.palm.palm_dof_max_rad
        self._iq = model.position_index(PALM_JOINTS[0])
        self._iv = model.velocity_index(PALM_JOINTS[0])

        # One discrete-state group per output port (PalmDriveState's fields in order, and
        # the worm torque a step returns) and one for the drive's memory.
        self._torque_in = self.DeclareVectorInputPort("torque_commanded", 1)
        self._state_in = self.DeclareVectorInputPort("hand_state", model.num_states)
        self._desired = self.DeclareDiscreteState(BasicVector([self._psi_min, 0.0]))
        self._motor_state = self.DeclareDiscreteState(2)
        self._joint_torque = self.DeclareDiscreteState(1)
        self._memo = self.DeclareDiscreteState(2)
        self.DeclareStateOutputPort("desired_state", self._desired)
        self.DeclareStateOutputPort("motor_state", self._motor_state)
        self.DeclareStateOutputPort("joint_torque", self._joint_torque)
        self.DeclarePeriodicDiscreteUpdateEvent(period, offset, self._update)

    def set_palm_angle(self, context, psi: float):
        """Puts the drive in this system's ``context`` at rest with its wheel at ψ (rad)."""
        psi = require_finite_in_range("palm angle", psi, self._psi_min, self._psi_max, unit="rad")
        self._write(context.get_mutable_discrete_state(),
                    palm_state_at_rest(self._constants, self.palm_state(context), psi))

    def palm_state(self, context) -> PalmDriveState:
        """The drive's :class:`PalmDriveState` in this system's ``context``."""
        state = context.get_discrete_state()
        return PalmDriveState(*state.get_value(self._desired).tolist(), *state.get_value(self._motor_state).tolist(),
                              *state.get_value(self._memo).tolist())

    def _update(self, context, discrete_state):
        # Plain Python floats (this runs every plant step).
        x = self._state_in.Eval(context).tolist()
        new, tau = step_palm_drive(self._constants, self.palm_state(context), x[self._iq], x[self._iv],
                                   float(self._torque_in.Eval(context)[0]))
        discrete_state.set_value(self._joint_torque, [tau])
        self._write(discrete_state, new)

    def _write(self, discrete_state, new: PalmDriveState):
        discrete_state.set_value(self._desired, new[0:2])
        discrete_state.set_value(self._motor_state, new[2:4])
        discrete_state.set_value(self._memo, new[4:6])
