"""``closure`` (can a stable grasp be had, and with which torques) and ``squeeze`` (the
motor torques raised to hold it), with the squeeze of each grip in :data:`SQUEEZE_BY_GRIP`."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hand_drake.grasp.closure import sensed_closure
from hand_drake.control.hand_commands import MotorCommand
from hand_drake.grasp.primitives.base import Outcome, Primitive, elapsed


class Closure(Primitive):
    """Decides, from the sensed contacts and joint angles, whether a stable grasp can be
    had, and with which squeeze torques (ch. 5: "a boolean function ... it would also
    compute τ1 and τ2")."""

    name = "closure"
    instant = True

    def step(self, seq, setup, params, memory, obs):
        verdict = sensed_closure(setup, obs)
        seq.closure = verdict
        return Outcome(bool(verdict["stable"]), verdict["reason"])


@dataclass
class SqueezeMemory:
    tau_Nm: list  # per finger the tendon torque target (N·m)


class TendonSqueeze:
    """Force control of each flexing finger's tendon torque τ2."""

    def start(self, seq, setup, params, obs) -> SqueezeMemory:
        tau = params.get("tendon_torque_Nm")
        if tau is None and seq.closure is not None:
            tau = seq.closure.get("tendon_torque_Nm")
        if tau is None:
            tau = setup.squeeze_tendon_torque_Nm
        taus = np.broadcast_to(np.asarray(tau, dtype=float), (3,))
        commands = [MotorCommand("force", float(taus[i])) if use else seq.hand_command.motors[i]
                    for i, use in enumerate(setup.behaviour.flex_fingers)]
        seq.hand_command = seq.hand_command.with_fingers(commands)
        return SqueezeMemory(taus.tolist())

    def done(self, seq, setup, memory: SqueezeMemory, obs) -> Outcome:
        fingers = [i for i, use in enumerate(setup.behaviour.flex_fingers) if use]
        return Outcome(True, f"tendon torques {obs.tendon_torque[fingers].round(3).tolist()} N·m "
                             f"(targets {np.round(np.asarray(memory.tau_Nm)[fingers], 3).tolist()})")


class PalmSqueeze(TendonSqueeze):
    """The lateral pinch presses with the palm motor (its fingers do not flex)."""

    def start(self, seq, setup, params, obs):
        memory = super().start(seq, setup, params, obs)
        seq.hand_command = seq.hand_command.with_motor(3, MotorCommand("force", setup.settings.pinch_motor_torque_Nm))
        return memory

    def done(self, seq, setup, memory, obs):
        return Outcome(True, f"the palm motor presses the pinch with {setup.settings.pinch_motor_torque_Nm:g} N·m")


class NoSqueeze:
    """A passive hook: the worms hold the pre-curled fingers; nothing to squeeze."""

    def start(self, seq, setup, params, obs):
        return SqueezeMemory([0.0, 0.0, 0.0])

    def done(self, seq, setup, memory, obs):
        return Outcome(True, "a passive hook: nothing to squeeze")


class ViseSqueeze(TendonSqueeze):
    """The fingers squeeze in force control, then the motors stop where the squeeze left
    them and the non-backdrivable worms hold the fingers: "because the fingers are not
    backdrivable, fingers will conform to object shape and hold on like a vise" (App. B).
    Left in force control, a finger yields to whatever load the lift adds: opposed
    fingertips have no stiffness along the line between them (a 2 cm cube rolled 8–14° on
    the tips), and a wrapped prism turning in the wrap as the lift begins pushes a
    finger open until it loses contact."""

    def done(self, seq, setup, memory, obs):
        outcome = super().done(seq, setup, memory, obs)
        seq.hand_command = seq.hand_command.with_fingers(
            [MotorCommand("position", float(obs.motor_angle[i])) if use else seq.hand_command.motors[i]
             for i, use in enumerate(setup.behaviour.flex_fingers)])
        return Outcome(True, f"{outcome.detail}; the worms hold the fingers there")


SQUEEZE_BY_GRIP = {"envelop": ViseSqueeze(), "fingertip": ViseSqueeze(), "hook": NoSqueeze(),
                   "lateral_pinch": PalmSqueeze()}


class Squeeze(Primitive):
    """Raises the finger motors' torques: force control of each flexing finger's tendon
    torque τ2 to the value closure computed (or ``tendon_torque_Nm``). The lateral pinch
    presses with the palm motor; a passive hook squeezes nothing. Done once the torques
    have had ``squeeze_settle_s`` to settle."""

    name = "squeeze"
    PARAMS = {"tendon_torque_Nm": (0.0, 12.0)}

    def start(self, seq, setup, params, obs):
        return SQUEEZE_BY_GRIP[setup.behaviour.grip].start(seq, setup, params, obs)

    def step(self, seq, setup, params, memory, obs):
        if elapsed(seq, obs) < setup.settings.squeeze_settle_s:
            return None
        return SQUEEZE_BY_GRIP[setup.behaviour.grip].done(seq, setup, memory, obs)
