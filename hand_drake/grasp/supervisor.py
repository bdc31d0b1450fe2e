"""The robot/hand supervisor (RCCL + HCCL on the VAXstation, App. C, Fig. 27) at 28 ms.

The place where HCCL/RCCL-level commands enter: each period it gathers what the
supervisor may know — the arm's measured joints and controller status, the hand servo's
primary sensors (encoders, potentiometers, tendon tension) and what the servo derives from
them (its encoder speed, the clutch state it infers, the τ_break it predicted at the last
reset; never the drives' own clutch state or τ_break, which no sensor gives), the secondary
sensors (tactile arrays, fingertip force/moment) — into an
:class:`~hand_drake.grasp.observation.Observation`, runs one tick of the grasp
:class:`~hand_drake.grasp.sequencer.Sequencer`, and holds the resulting arm command and
hand-servo modes and setpoints until the next period. The period is a scenario
parameter (28 ms, or 14 or 7 ms, App. C).

Input ports:
  ``arm_state`` (12: q rad, v rad/s), ``arm_target_reached`` (1), ``arm_line_progress_m``
  (1, m), ``arm_line_unreachable`` (1: the line cannot be followed to its distance),
  ``arm_panic_cause`` (1, PanicCause code);
  ``hand_motor_position`` (4, rad), ``hand_motor_velocity`` (4, rad/s),
  ``hand_joint_position`` (7, rad; potentiometer order), ``hand_tendon_torque`` (3, N·m),
  ``hand_clutch_state_inferred`` (3: the servo's slip inference, 0 / 1 / 2 = engaged /
  slipping / rewinding), ``hand_break_torque_predicted`` (3, N·m: the servo's prediction at
  the last reset), ``hand_panic_cause`` (1);
  per tactile array ``<array>.contact_detected`` (1), ``<array>.normal_force`` (1, N),
  ``<array>.center_of_pressure`` (3, m in K); per fingertip sensor ``<sensor>.force``
  (3, N in S); ``body_poses`` (abstract, the plant's) for the hand's kinematics; with
  ``operator`` (the bench) ``operator_request`` (abstract OperatorRequest: the operator's
  last click, for the ``await_operator`` step).
Output ports (from state):
  ``arm_command`` (abstract ArmCommand), ``servo_mode`` (4), ``servo_setpoint`` (4),
  ``status`` (5: step index, attempt, approach angle deg, finished 0/1, success 0/1).

The hand's kinematics (where a centre of pressure lies on a link, in the palm frame H) come
from the plant's body poses, i.e. forward kinematics of the joints the potentiometers
measure; the supervisor never reads the object's pose.
"""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem

from hand_drake.control.arm_command import ArmCommand
from hand_drake.errors import InputError
from hand_drake.grasp.approach import X_EH as default_X_EH
from hand_drake.grasp.observation import Observation
from hand_drake.grasp.primitives.await_operator import OperatorRequest
from hand_drake.grasp.sequencer import Sequencer, SequencerState
from hand_drake.grasp.unsensed_contact import unsensed_points_K
from hand_drake.hand.clutch_state_machine import SLIPPING
from hand_drake.params.rates import MachineClock, Rates
from hand_drake.params.upenn_hand import FINGERS
from hand_drake.puma.kinematics import flange_pose

STATUS_SIZE = 5


class _LinkGeometry:
    """Where link contacts lie: for one link body B, the joint origin and the unit axis
    along the link, in B, the tactile arrays (X_BK) on it, and the places an unsensed
    contact may lie (:func:`~hand_drake.grasp.unsensed_contact.unsensed_points_K`) as
    (point, unit normal of the force on the object) in B."""

    def __init__(self, joint_point_B, axis_B, arrays, unsensed_B):
        self.joint_point_B = np.asarray(joint_point_B, dtype=float)
        self.axis_B = np.asarray(axis_B, dtype=float) / np.linalg.norm(axis_B)
        self.arrays = arrays  # [(name, X_BK 4×4, curved: bool, body index)]
        self.unsensed_B = unsensed_B


class Supervisor(LeafSystem):
    def __init__(self, sequencer: Sequencer, plant, hand_model, sensors: dict, *,
                 period_s: float = Rates().supervisor_period_s, X_EH=None, clock: MachineClock | None = None,
                 operator: bool = False):
        """``clock`` (default: ``period_s`` from t = 0) is when the updates run: the
        VAXstation's own phase and tick period when the machines run free
        (:mod:`hand_drake.station.clocks`). ``operator``: the bench's operator-request
        input (``hand-drake bench``)."""
        super().__init__()
        self.sequencer = sequencer
        self.period_s = float(period_s)
        self.clock = MachineClock(self.period_s) if clock is None else clock
        if self.clock.period_s != self.period_s or self.clock.offset_s < 0.0:
            raise InputError(f"supervisor clock must have the nominal period {self.period_s!r} s, got {self.clock!r}")
        self._X_EH = default_X_EH(hand_model.params) if X_EH is None else np.asarray(X_EH)
        self._plant = plant
        self._palm_body_index = hand_model.frames["hand_palm"].body().index()
        self._X_BH_palm = hand_model.frames["hand_palm"].GetFixedPoseInBodyFrame().GetAsMatrix4()
        self._geometry = self._link_geometry(plant, hand_model, sensors)
        self._tactile_names = [n for n, s in sensors.items() if hasattr(s, "grid")]
        self._ft_names = [n for n, s in sensors.items() if not hasattr(s, "grid")]
        self._palm_array = "hand_palm_tactile"
        palm_sensor = sensors[self._palm_array]
        self._X_HK_palm = np.linalg.inv(self._X_BH_palm) @ palm_sensor.attachment.X_BK.GetAsMatrix4()

        vec = self.DeclareVectorInputPort
        self._in = {name: vec(name, size) for name, size in (
            ("arm_state", 12), ("arm_target_reached", 1), ("arm_line_progress_m", 1),
            ("arm_line_unreachable", 1), ("arm_panic_cause", 1),
            ("hand_motor_position", 4), ("hand_motor_velocity", 4), ("hand_joint_position", 7),
            ("hand_tendon_torque", 3), ("hand_clutch_state_inferred", 3), ("hand_break_torque_predicted", 3),
            ("hand_panic_cause", 1))}
        for name in self._tactile_names:
            for port, size in (("contact_detected", 1), ("normal_force", 1), ("center_of_pressure", 3)):
                self._in[f"{name}.{port}"] = vec(f"{name}.{port}", size)
        for name in self._ft_names:
            self._in[f"{name}.force"] = vec(f"{name}.force", 3)
        self._body_poses = self.DeclareAbstractInputPort("body_poses", plant.get_body_poses_output_port().Allocate())
        self._operator = (self.DeclareAbstractInputPort("operator_request", AbstractValue.Make(OperatorRequest()))
                          if operator else None)

        initial = sequencer.initial_state(ArmCommand.stop())
        self._seq_index = self.DeclareAbstractState(AbstractValue.Make(initial))
        self._arm_index = self.DeclareAbstractState(AbstractValue.Make(initial.arm_command))
        mode, setpoint = initial.hand_command.servo_vectors()
        self._mode_index = self.DeclareDiscreteState(mode)
        self._setpoint_index = self.DeclareDiscreteState(setpoint)
        self._status_index = self.DeclareDiscreteState(np.zeros(STATUS_SIZE))
        self.DeclareStateOutputPort("arm_command", self._arm_index)
        self.DeclareStateOutputPort("servo_mode", self._mode_index)
        self.DeclareStateOutputPort("servo_setpoint", self._setpoint_index)
        self.DeclareStateOutputPort("status", self._status_index)
        self.DeclarePeriodicUnrestrictedUpdateEvent(self.clock.tick_period_s, self.clock.offset_s, self._update)

    # --- setup --------------------------------------------------------------------
    @staticmethod
    def _link_geometry(plant, hand_model, sensors):
        geometry = {}
        for finger in FINGERS:
            j1 = hand_model.joint(f"hand_{finger}_joint_1")
            j2 = hand_model.joint(f"hand_{finger}_joint_2")
            p_B1_J1 = j1.frame_on_child().GetFixedPoseInBodyFrame().translation()
            p_B1_J2 = j2.frame_on_parent().GetFixedPoseInBodyFrame().translation()
            p_B2_J2 = j2.frame_on_child().GetFixedPoseInBodyFrame().translation()
            link1 = [(f"hand_{finger}_link1_tactile", sensors[f"hand_{finger}_link1_tactile"], False)]
            link2 = [(f"hand_{finger}_tip_flat_tactile", sensors[f"hand_{finger}_tip_flat_tactile"], False),
                     (f"hand_{finger}_tip_curved_tactile", sensors[f"hand_{finger}_tip_curved_tactile"], True)]
            tip_X_BK = sensors[f"hand_{finger}_tip_curved_tactile"].attachment.X_BK
            axis2 = tip_X_BK.rotation().matrix()[:, 0]
            geometry[finger] = tuple(
                _LinkGeometry(joint, axis, [(n, s.attachment.X_BK.GetAsMatrix4(), c, s.attachment.body_index)
                                            for n, s, c in arrays],
                              _unsensed_B(hand_model.params.finger, k + 1, arrays[0][1]))
                for k, (joint, axis, arrays) in enumerate(((p_B1_J1, p_B1_J2 - p_B1_J1, link1),
                                                           (p_B2_J2, axis2, link2))))
        return geometry

    # --- the periodic update --------------------------------------------------------
    def _update(self, context, state):
        # ``state`` holds Drake's deep copy of the context's (an unrestricted update starts
        # from one), so the tick runs on that copy in place: no copy of our own.
        seq = state.get_mutable_abstract_state(int(self._seq_index)).get_value()
        obs = self.observe(context)
        self.sequencer.tick(seq, obs)
        state.get_mutable_abstract_state(int(self._arm_index)).set_value(seq.arm_command)
        mode, setpoint = seq.hand_command.servo_vectors()
        state.get_mutable_discrete_state(int(self._mode_index)).set_value(mode)
        state.get_mutable_discrete_state(int(self._setpoint_index)).set_value(setpoint)
        state.get_mutable_discrete_state(int(self._status_index)).set_value(
            [seq.pc, seq.attempt, seq.approach_angle_deg, float(seq.finished), float(seq.success)])

    def sequencer_state(self, context) -> SequencerState:
        return context.get_abstract_state(int(self._seq_index)).get_value()

    def _value(self, context, name):
        return self._in[name].Eval(context)

    def observe(self, context) -> Observation:
        v = self._value
        arm = v(context, "arm_state")
        q_hand = v(context, "hand_joint_position")
        obs = Observation(
            time_s=context.get_time(), arm_q=arm[:6].copy(), arm_v=arm[6:].copy(),
            X_AH=flange_pose(arm[:6]) @ self._X_EH,
            arm_done=bool(v(context, "arm_target_reached")[0] > 0.5),
            line_progress_m=float(v(context, "arm_line_progress_m")[0]),
            line_unreachable=bool(v(context, "arm_line_unreachable")[0] > 0.5),
            finger_q1=q_hand[0:6:2].copy(), finger_q2=q_hand[1:6:2].copy(), palm_angle=float(q_hand[6]),
            motor_angle=v(context, "hand_motor_position").copy(), motor_speed=v(context, "hand_motor_velocity").copy(),
            tendon_torque=v(context, "hand_tendon_torque").copy(),
            clutch_slipping=v(context, "hand_clutch_state_inferred") == SLIPPING,
            break_torque=v(context, "hand_break_torque_predicted").copy(),
            panic=int(max(v(context, "arm_panic_cause")[0], v(context, "hand_panic_cause")[0])))
        if self._operator is not None:
            obs.operator_request = self._operator.Eval(context)
        poses = self._body_poses.Eval(context)
        X_WH = poses[int(self._palm_body_index)].GetAsMatrix4() @ self._X_BH_palm
        X_HW = np.linalg.inv(X_WH)
        palm = self._palm_array
        obs.palm_contact = bool(v(context, f"{palm}.contact_detected")[0] > 0.5)
        obs.palm_force = float(v(context, f"{palm}.normal_force")[0])
        obs.palm_cop = v(context, f"{palm}.center_of_pressure").copy()
        obs.palm_cop_H = (self._X_HK_palm @ np.append(obs.palm_cop, 1.0))[:3]
        if obs.palm_contact:
            obs.contacts_H.append((obs.palm_cop_H.copy(), self._X_HK_palm[:3, 2].copy()))
        for i, finger in enumerate(FINGERS):
            for k, link in enumerate(self._geometry[finger]):
                contact, force, point_B, normals_B, body_index = self._link_reading(context, link)
                X_HB = X_HW @ poses[body_index].GetAsMatrix4()
                obs.unsensed_contacts_H[i] += [(X_HB[:3, :3] @ p_B + X_HB[:3, 3], X_HB[:3, :3] @ n_B)
                                               for p_B, n_B in link.unsensed_B]
                if k == 0:
                    obs.link1_contact[i], obs.link1_force[i] = contact, force
                else:
                    obs.link2_contact[i], obs.link2_force[i] = contact, force
                if not contact:
                    continue
                distance = float((point_B - link.joint_point_B) @ link.axis_B)
                (obs.link1_distance if k == 0 else obs.link2_distance)[i] = distance
                (obs.link1_cop if k == 0 else obs.link2_cop)[i] = point_B
                for p_B, n_B in normals_B:
                    contact_H = ((X_HB @ np.append(p_B, 1.0))[:3], X_HB[:3, :3] @ n_B)
                    obs.contacts_H.append(contact_H)
                    obs.link_contacts_H[i][k].append(contact_H)
        for i, finger in enumerate(FINGERS):
            name = f"hand_{finger}_tip_ft"
            if f"{name}.force" in self._in:
                obs.fingertip_force_S[i] = v(context, f"{name}.force")
        return obs

    def _link_reading(self, context, link: _LinkGeometry):
        """(contact, total normal force N, force-weighted centre of pressure in B,
        [(point, unit normal of the force on the object) in B], body index)."""
        total, weighted = 0.0, np.zeros(3)
        points = []
        body_index = None
        for name, X_BK, curved, body in link.arrays:
            body_index = body
            if self._value(context, f"{name}.contact_detected")[0] <= 0.5:
                continue
            f = float(self._value(context, f"{name}.normal_force")[0])
            cop_K = self._value(context, f"{name}.center_of_pressure")
            if curved:
                radial = cop_K.copy()
                radial[1] = 0.0
                n_K = radial / max(np.linalg.norm(radial), 1e-9)
            else:
                n_K = np.array([0.0, 0.0, 1.0])
            p_B = (X_BK @ np.append(cop_K, 1.0))[:3]
            points.append((p_B, X_BK[:3, :3] @ n_K))
            total += f
            weighted += f * p_B
        if not points:
            return False, 0.0, np.zeros(3), [], body_index
        point = weighted / total if total > 0 else points[0][0]
        return True, total, point, points, body_index


def _unsensed_B(finger, link: int, sensor) -> list:
    """The places an unsensed contact may lie on ``link`` (1 or 2), in its body B, from the
    link's (flat) array ``sensor``: [(point, unit normal of the force on the object)]."""
    X_BK = sensor.attachment.X_BK.GetAsMatrix4()
    n_B = X_BK[:3, 2].copy()  # out of the palmar surface: the way the link pushes the object
    return [((X_BK @ np.append(p_K, 1.0))[:3], n_B)
            for p_K in unsensed_points_K(finger, link, 2.0 * sensor.grid.half_width_u_m)]
