"""A hand-only bench: the UPenn Hand welded palm-up to the world, an optional fixed peg,
the drives, primary sensors and servo, and a simulator (SAP, "similar", 0.875 ms).

Used by the ``hand-drake hand`` demo and the hand tests. The peg hangs on a prismatic
joint (along H x) that is *locked*, so it is as fixed as a weld, yet
:meth:`HandBench.move_peg` can shift it between simulation phases (the object moving
away, to re-couple a clutch). Frames: W is the world, M (``hand_mount``) is at
``X_WM`` (identity by default: palm up, gravity along −H z), H 8 cm above it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from hand_drake.errors import require_finite_in_range
from hand_drake.hand.hand_model import PALM_JOINTS, add_upenn_hand, finger_joint_names, set_default_grasp_mode
from hand_drake.hand.primary_sensors import POTENTIOMETER_JOINTS
from hand_drake.params.hand_servo import HandServoParams
from hand_drake.params.rates import Rates
from hand_drake.station.hand_systems import add_hand_systems
from hand_drake.station.parts import add_discrete_plant
from hand_drake.units import CM
from hand_drake.visualization import add_meshcat_visualizer


@dataclass(frozen=True)
class Peg:
    """A cylinder along H y, fixed above the palm at ``p_HoPo_H`` (m)."""

    radius_m: float
    p_HoPo_H: tuple
    length_m: float = 9.0 * CM
    stiffness_N_per_m: float = 1.0e7  # choice: a steel peg, far stiffer than the pads
    hunt_crossley_dissipation_s_per_m: float = 20.0
    friction_coefficient: float = 0.5
    mass_kg: float = 0.2  # locked in place, so the mass only matters once it is released


class HandBench:
    """Builds and holds the diagram, its simulator and context.

    Args:
        mode: grasp mode (Fig. 7) for the palm DOF; fingers start fully open.
        peg: the peg, or None.
        break_torque_Nm, worm_efficiency: passed to the finger drives.
        meshcat: draw (illustration + contact forces) in this Meshcat, or None.
        servo_params: servo gains and limits (default HandServoParams).
        time_step_s: the plant's step (s; default the station's, ``Rates().plant_time_step_s``).
    """

    def __init__(self, *, mode: str = "cylindrical", peg: Peg | None = None, break_torque_Nm=None,
                 worm_efficiency=None, meshcat=None, servo_params=None, extra_systems=None,
                 time_step_s: float | None = None):
        from pydrake.systems.analysis import Simulator
        from pydrake.systems.framework import DiagramBuilder

        self.servo_params = servo_params or HandServoParams()
        builder = DiagramBuilder()
        step = Rates().plant_time_step_s if time_step_s is None else require_finite_in_range(
            "hand bench time_step_s", time_step_s, 1e-5, 0.01, unit="s")
        self.plant, self.scene_graph = add_discrete_plant(builder, time_step_s=step)
        self.model = add_upenn_hand(self.plant)
        self.peg = peg
        self._peg_joint = self._add_peg(peg) if peg is not None else None
        self.palm_angle_rad = set_default_grasp_mode(self.model, mode)
        self.plant.Finalize()
        self.systems = add_hand_systems(builder, self.plant, self.model, servo_params=self.servo_params,
                                        break_torque_Nm=break_torque_Nm, worm_efficiency=worm_efficiency)
        self.systems.export(builder)
        if extra_systems is not None:
            extra_systems(builder, self)
        self.visualizer = None
        if meshcat is not None:
            from pydrake.multibody.meshcat import ContactVisualizer, ContactVisualizerParams

            self.visualizer = add_meshcat_visualizer(builder, self.scene_graph, meshcat)
            # Hand contact forces are tens of newtons on an 11.5 cm finger: 1 cm per 10 N.
            ContactVisualizer.AddToBuilder(builder, self.plant, meshcat, ContactVisualizerParams(
                newtons_per_meter=1000.0, newton_meters_per_meter=100.0))
        self.diagram = builder.Build()
        self.simulator = Simulator(self.diagram)
        self.context = self.simulator.get_mutable_context()
        self.plant_context = self.plant.GetMyMutableContextFromRoot(self.context)
        if self._peg_joint is not None:
            self._peg_joint.Lock(self.plant_context)
        self.systems.match_plant(self.model, self.context)
        self.hold()

    def _add_peg(self, peg: Peg):
        from pydrake.geometry import AddContactMaterial, Cylinder, ProximityProperties
        from pydrake.math import RigidTransform, RotationMatrix
        from pydrake.multibody.plant import CoulombFriction
        from pydrake.multibody.tree import FixedOffsetFrame, PrismaticJoint, SpatialInertia, UnitInertia

        plant = self.plant
        instance = plant.AddModelInstance("peg")
        shape = Cylinder(peg.radius_m, peg.length_m)
        body = plant.AddRigidBody("peg", instance, SpatialInertia(
            peg.mass_kg, np.zeros(3), UnitInertia.SolidCylinder(peg.radius_m, peg.length_m, [0.0, 0.0, 1.0])))
        props = ProximityProperties()
        mu = peg.friction_coefficient
        AddContactMaterial(dissipation=peg.hunt_crossley_dissipation_s_per_m, point_stiffness=peg.stiffness_N_per_m,
                           friction=CoulombFriction(mu, mu), properties=props)
        plant.RegisterCollisionGeometry(body, RigidTransform(), shape, "peg", props)
        plant.RegisterVisualGeometry(body, RigidTransform(), shape, "peg", [0.85, 0.85, 0.8, 0.5])  # see-through
        # The peg's frame: its axis (Drake cylinders lie along z) along H y; the slide is
        # along the frame's x = H x.
        H = self.model.frames["hand_palm"]
        X_HP = RigidTransform(RotationMatrix.MakeXRotation(math.pi / 2), list(peg.p_HoPo_H))
        mount = plant.AddFrame(FixedOffsetFrame("peg_mount", H, X_HP))
        return plant.AddJoint(PrismaticJoint("peg_slide", mount, body.body_frame(), [1.0, 0.0, 0.0]))

    # --- commands and time ---------------------------------------------------------------
    def command(self, modes, setpoints):
        """Fixes the servo inputs: ``modes`` and ``setpoints`` per motor (thumb, finger_a,
        finger_b, palm; see :class:`~hand_drake.control.hand_servo.HandServo`)."""
        self.diagram.GetInputPort("hand.servo_mode").FixValue(self.context, np.asarray(modes, dtype=float))
        self.diagram.GetInputPort("hand.servo_setpoint").FixValue(self.context, np.asarray(setpoints, dtype=float))

    def set_finger(self, finger: str, q1: float, q2: float | None = None):
        """Starts ``finger`` at joint angles (q1, q2) rad, its drive at rest there with no
        clutch memory when ``q2`` is None (q2 then follows the gear ratio), and holds it
        there in position mode. Call before advancing."""
        f = self.model.params.finger
        g = self.model.params.gear_train
        if q2 is None:
            q2 = f.joint2_open_rad + (q1 - f.joint1_open_rad) * g.joint1_ratio / g.joint2_ratio
        for name, angle in zip(finger_joint_names(finger), (q1, q2)):
            self.model.joint(name).set_angle(self.plant_context, angle)
        drive = self.systems.drive(finger)
        drive.set_joint_angles(drive.GetMyMutableContextFromRoot(self.context), q1, q2)
        sensors = self.systems.drives_and_sensors
        sensors.sample_now(sensors.GetMyMutableContextFromRoot(self.context), tendon=False)  # encoders, potentiometers
        self.hold()

    def palm_motor_angle(self, psi_rad: float) -> float:
        """Palm motor angle (rad) that puts the palm DOF at ψ."""
        p = self.model.params
        return p.palm_drive.gear_ratio * (psi_rad - p.palm.palm_dof_min_rad)

    def hold(self):
        """Every motor in position mode, holding where it is (fingers open, palm at ψ)."""
        angles = [self.drive_output(m, "motor_state")[0] for m in ("thumb", "finger_a", "finger_b")]
        self.command([0, 0, 0, 0], angles + [self.palm_motor_angle(self.palm_angle_rad)])

    def advance(self, t: float):
        self.simulator.AdvanceTo(t)

    @property
    def time(self) -> float:
        return self.context.get_time()

    # --- readings ------------------------------------------------------------------------
    def output(self, name: str) -> np.ndarray:
        """The value of an exported output (``hand.*``)."""
        return self.diagram.GetOutputPort(name).Eval(self.context).copy()

    def joint_angle(self, name: str) -> float:
        """True joint angle (rad) from the plant."""
        return self.model.joint(name).get_angle(self.plant_context)

    def finger_angles(self, finger: str):
        return tuple(self.joint_angle(j) for j in finger_joint_names(finger))

    def joint_angles(self) -> np.ndarray:
        """True angles (rad) of ``POTENTIOMETER_JOINTS``."""
        return np.array([self.joint_angle(j) for j in POTENTIOMETER_JOINTS])

    def palm_angles(self):
        return tuple(self.joint_angle(j) for j in PALM_JOINTS)

    def drive_output(self, motor: str, port: str) -> np.ndarray:
        """``motor``'s output ``port`` (as its single-drive system's: ``motor_state``, ...)."""
        drive = self.systems.drive(motor)
        return drive.output(drive.GetMyContextFromRoot(self.context), port)

    def contacts(self):
        """[(geometry A name, geometry B name, force on B in W (N), point in W (m))] from the
        plant's contact results (they report the last plant step)."""
        inspector = self.scene_graph.model_inspector()
        results = self.plant.get_contact_results_output_port().Eval(self.plant_context)
        out = []
        for i in range(results.num_point_pair_contacts()):
            info = results.point_pair_contact_info(i)
            pair = info.point_pair()
            out.append((inspector.GetName(pair.id_A).split("::")[-1], inspector.GetName(pair.id_B).split("::")[-1],
                        info.contact_force().copy(), info.contact_point().copy()))
        return out

    def contact_moment(self, geometry_prefix: str, joint_name: str) -> float:
        """Moment (N·m) about ``joint_name``'s axis, positive closing, of the contact forces
        on the hand geometries whose names start with ``geometry_prefix``."""
        joint = self.model.joint(joint_name)
        X_WJ = joint.frame_on_child().CalcPoseInWorld(self.plant_context)
        axis_W = X_WJ.rotation() @ joint.revolute_axis()
        total = 0.0
        for name_a, name_b, force_on_b, point in self.contacts():
            if name_a.startswith(geometry_prefix):
                force = -force_on_b
            elif name_b.startswith(geometry_prefix):
                force = force_on_b
            else:
                continue
            total += float(np.cross(point - X_WJ.translation(), force) @ axis_W)
        return total

    def gravity_torque(self, joint_name: str) -> float:
        """Generalized gravity force (N·m, positive closing) on a hand joint."""
        tau = self.plant.CalcGravityGeneralizedForces(self.plant_context)
        return float(tau[self.model.joint(joint_name).velocity_start()])

    def move_peg(self, dx_m: float):
        """Shifts the (locked) peg by ``dx_m`` along H x."""
        self._peg_joint.set_translation(self.plant_context, self._peg_joint.get_translation(self.plant_context) + dx_m)

    def apply_joint_torques(self, torques: dict):
        """Applies constant external torques (N·m) to hand joints, by joint name."""
        tau = np.zeros(self.plant.num_velocities())
        for name, value in torques.items():
            tau[self.model.joint(name).velocity_start()] = value
        self.plant.get_applied_generalized_force_input_port().FixValue(self.plant_context, tau)
