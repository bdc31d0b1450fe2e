"""``move_arm``: an RCCL-level joint move of the arm to a named pose or a joint vector."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hand_drake.control.arm_command import ArmCommand
from hand_drake.errors import InputError, require_finite_in_range
from hand_drake.grasp.primitives.base import Outcome, Primitive, elapsed, joint_done
from hand_drake.puma.joint_targets import validate_joint_target
from hand_drake.puma.named_poses import NAMED_POSES, named_pose


@dataclass(frozen=True)
class MoveArmSettings:
    # Not done before this (s): the controller takes the command a supervisor period later.
    min_time_s: float = 0.05
    # How long (s) the move may take unless told.
    default_timeout_s: float = 30.0
    # The range (s) a program may set the timeout in.
    timeout_range_s: tuple = (0.1, 600.0)


class MoveArm(Primitive):
    """A joint-space move of the arm (the PUMA controller's jerk-limited trajectory) to a
    named pose (``pose``: qz, qr, qs, qn) or to ``joints_deg`` (6 angles, deg); succeeds
    when the arm is at rest on the target, fails after ``timeout_s`` (default 30 s)."""

    name = "move_arm"
    Settings = MoveArmSettings

    @classmethod
    def validate(cls, params, *, where):
        if not isinstance(params, dict):
            raise InputError(f"{where} must be a mapping, got {params!r}")
        unknown = set(params) - {"pose", "joints_deg", "timeout_s"}
        if unknown:
            raise InputError(f"{where}.{sorted(unknown)[0]} is not a parameter of move_arm; "
                             "allowed: joints_deg, pose, timeout_s")
        if ("pose" in params) == ("joints_deg" in params):
            raise InputError(f"{where} needs exactly one of pose (a named pose) or joints_deg (6 angles in deg)")
        if "pose" in params and params["pose"] not in NAMED_POSES:
            raise InputError(f"{where}.pose must be one of {', '.join(NAMED_POSES)}; got {params['pose']!r}")
        if "joints_deg" in params:
            joints = params["joints_deg"]
            if not isinstance(joints, (list, tuple)) or not all(
                    isinstance(x, (int, float)) and not isinstance(x, bool) for x in joints):
                raise InputError(f"{where}.joints_deg must be a list of 6 angles in degrees, got {joints!r}")
            validate_joint_target(np.radians(joints), name=f"{where}.joints_deg")
        if "timeout_s" in params:
            low, high = MoveArmSettings.timeout_range_s
            require_finite_in_range(f"{where}.timeout_s", params["timeout_s"], low, high, unit="s")

    @staticmethod
    def target_rad(params) -> np.ndarray:
        return named_pose(params["pose"]) if "pose" in params else np.radians(params["joints_deg"])

    def start(self, seq, setup, params, obs):
        seq.set_arm(ArmCommand.joint(self.target_rad(params)))
        return super().start(seq, setup, params, obs)

    def step(self, seq, setup, params, memory, obs):
        q = self.target_rad(params)
        if elapsed(seq, obs) > self.settings.min_time_s and joint_done(obs, q):
            return Outcome(True, f"at rest {np.degrees(np.max(np.abs(obs.arm_q - q))):.2f}° from the target")
        timeout = float(params.get("timeout_s", self.settings.default_timeout_s))
        if elapsed(seq, obs) > timeout:
            return Outcome(False, f"the arm did not reach its target in {timeout:g} s")
        return None
