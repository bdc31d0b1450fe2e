"""Torsional friction of the soft fingertips: the moment about the contact normal that a
pressed elastomer patch resists and Drake's point contact leaves out.

The fingertips are elastomer pads (App. C) and the tip grip's closure is judged on the
soft-finger model (two soft contacts resist a twist about the line between them,
:mod:`hand_drake.grasp.closure`), but a point contact transmits no moment about its
normal: a cube held between two opposed tips swings on the line between them as the lift
starts, or creeps round it under its own weight, however hard the tips squeeze.

Model (the soft-finger contact of Howe & Cutkosky, "Practical force-motion models for
sliding manipulation", 1996): a Hertzian patch of radius a = √(R·δ), with R the tip's
radius (6 mm, App. C) and δ = N / k the pad's indentation under the normal force N at its
point-contact stiffness k, resists a twist up to M_max = (3π/16)·μ·a·N (full sliding of a
Hertz pressure distribution), μ the pair's Coulomb coefficient combined as Drake combines
them. Below the limit the patch sticks: an elastic twist φ (integrated from the relative
angular velocity about the normal, the object's less the tip's) gives M = −K·φ − D·φ̇;
past the limit φ is held at the limit and the patch slides at M_max. The moment acts on
the object about the normal and its reaction on the fingertip's link.

The patch's stiffness K and damping D are chosen for the step, not measured: this system
updates every plant step and its moment acts during the next, an explicit one-step delay
that is stable for K·h² and D·h small against the object's smallest central moment of
inertia I (K = 0.05·I/h², D = 0.1·I/h per fingertip, h the plant step; three tips together
stay within 0.15·I/h², damping ratio ≈ 0.2 per tip). Stiffer than any real patch for a
heavy object, still stiff for the 2 cm cube (its weight 5 mm off the line between two
tips twists them 0.3°).
"""

from __future__ import annotations

import math

import numpy as np
from pydrake.common.value import Value
from pydrake.multibody.math import SpatialForce
from pydrake.multibody.plant import (CalcContactFrictionFromSurfaceProperties, CoulombFriction,
                                     ExternallyAppliedSpatialForce)
from pydrake.systems.framework import LeafSystem

from hand_drake.params.upenn_hand import FINGERS

# Per fingertip, in units of the object's smallest central moment of inertia I: the
# twist stiffness K = STIFFNESS·I/h² and damping D = DAMPING·I/h (see the module).
STIFFNESS_PER_INERTIA = 0.05
DAMPING_PER_INERTIA = 0.1
HERTZ_TORSION = 3.0 * math.pi / 16.0  # M_max / (μ·a·N) for a Hertz pressure distribution


def fingertip_geometry_names(finger: str) -> tuple:
    """The collision geometries of one fingertip: its crowned barrel and the pad behind it."""
    return (f"hand_{finger}_tip", f"hand_{finger}_tip_pad")


def combined_friction(mu_a: float, mu_b: float) -> float:
    """The Coulomb coefficient Drake uses for a pair of static coefficients, 2·μa·μb / (μa + μb):
    the plant's own rule (``CalcContactFrictionFromSurfaceProperties``), not a copy of it."""
    return CalcContactFrictionFromSurfaceProperties(CoulombFriction(mu_a, mu_a),
                                                    CoulombFriction(mu_b, mu_b)).static_friction()


def torsion_limit_Nm(normal_force_N: float, mu: float, *, tip_radius_m: float, pad_stiffness_N_per_m: float) -> float:
    """M_max = (3π/16)·μ·a·N (N·m), the patch radius a = √(R·N/k) (m) of a tip of radius R
    pressed with N into a pad of point-contact stiffness k."""
    patch_radius_m = math.sqrt(tip_radius_m * normal_force_N / pad_stiffness_N_per_m)
    return HERTZ_TORSION * mu * patch_radius_m * normal_force_N


def patch_twist(twist_rad: float, w_rel_rad_per_s: float, limit_Nm: float, *, stiffness_Nm_per_rad: float,
                damping_Nm_s_per_rad: float, step_s: float) -> tuple:
    """One step of the patch: ``(twist φ after the step (rad), moment M on the object about
    the normal (N·m))`` from the twist before it, the relative angular velocity about the
    normal and the limit. Sticking, M = −K·φ − D·φ̇; past the limit φ stays at ±M_max/K
    (the patch slides) and |M| ≤ M_max."""
    bound = limit_Nm / stiffness_Nm_per_rad
    phi = min(max(twist_rad + w_rel_rad_per_s * step_s, -bound), bound)
    moment = -stiffness_Nm_per_rad * phi - damping_Nm_s_per_rad * w_rel_rad_per_s
    return phi, min(max(moment, -limit_Nm), limit_Nm)


class SoftFingertipTorsion(LeafSystem):
    """The fingertips' torsional friction on one object (see the module).

    Inputs: ``contact_results`` (the plant's ContactResults), ``body_spatial_velocities``
    (the plant's, by BodyIndex) and, optional, ``applied_spatial_force_in`` (other applied
    forces, e.g. a knock, passed through). Output ``applied_spatial_force`` (list of
    ExternallyAppliedSpatialForce, for the plant's input): the moments of the last update
    and whatever came in. State: per fingertip the elastic twist φ (rad) and the moment
    about W (N·m, on the object) it applies until the next update.
    """

    def __init__(self, plant, hand, object_body, *, tip_radius_m: float, pad_stiffness_N_per_m: float,
                 pad_friction: float):
        super().__init__()
        inspector = hand.scene_graph.model_inspector()
        self._step_s = plant.time_step()
        self._tip_radius_m, self._pad_stiffness = float(tip_radius_m), float(pad_stiffness_N_per_m)
        self._object = object_body.index()
        self._object_int = int(self._object)  # as the contact results and velocities index bodies
        self._tips = {}  # fingertip GeometryId -> finger index
        self._tip_body = []  # per finger the BodyIndex of the link carrying its tip
        for i, finger in enumerate(FINGERS):
            for name in fingertip_geometry_names(finger):
                gid = hand.geometry_id(name)
                self._tips[gid] = i
            self._tip_body.append(plant.GetBodyFromFrameId(inspector.GetFrameId(gid)).index())
        self._tip_bodies = {int(b) for b in self._tip_body}
        # Per fingertip, the records of its moment on the object and the opposite one on the
        # tip's link, built once (building them cost ≈ 7 µs each, six per plant step).
        self._applied = []
        for tip_body in self._tip_body:
            records = []
            for body in (self._object, tip_body):
                f = ExternallyAppliedSpatialForce()
                f.body_index = body
                f.p_BoBq_B = np.zeros(3)
                records.append(f)
            self._applied.append(tuple(records))
        self._mu = {}  # object GeometryId -> μ combined with the pads'
        for gid in plant.GetCollisionGeometriesForBody(object_body):
            friction = inspector.GetProximityProperties(gid).GetProperty("material", "coulomb_friction")
            self._mu[gid] = combined_friction(pad_friction, friction.static_friction())
        inertia = object_body.default_spatial_inertia().Shift(object_body.default_com()).CalcRotationalInertia()
        smallest_moment = float(np.min(inertia.CalcPrincipalMomentsOfInertia()))
        self._K = STIFFNESS_PER_INERTIA * smallest_moment / self._step_s**2
        self._D = DAMPING_PER_INERTIA * smallest_moment / self._step_s

        self._contact_port = self.DeclareAbstractInputPort("contact_results", plant.get_contact_results_output_port().Allocate())
        self._velocity_port = self.DeclareAbstractInputPort(
            "body_spatial_velocities", plant.get_body_spatial_velocities_output_port().Allocate())
        forces = Value[list[ExternallyAppliedSpatialForce]]([])
        self._other_port = self.DeclareAbstractInputPort("applied_spatial_force_in", forces)
        n = len(FINGERS)
        self._twist = self.DeclareDiscreteState(n)  # φ per fingertip, rad
        self._moment = self.DeclareDiscreteState(3 * n)  # M_W on the object per fingertip, N·m
        self.DeclareAbstractOutputPort("applied_spatial_force", lambda: forces, self._output,
                                       prerequisites_of_calc={self.xd_ticket(),
                                                              self._other_port.ticket()})
        self.DeclarePeriodicDiscreteUpdateEvent(self._step_s, 0.0, self._update)

    def _update(self, context, discrete_state):
        twist = context.get_discrete_state(self._twist).get_value().copy()
        normal_force = np.zeros(len(FINGERS))
        normal_W = np.zeros((len(FINGERS), 3))
        mu = np.zeros(len(FINGERS))
        results = self._contact_port.Eval(context)
        obj = self._object_int
        for k in range(results.num_point_pair_contacts()):
            info = results.point_pair_contact_info(k)
            # Only a pair of the object and a fingertip's link can be a fingertip contact;
            # reading the bodies first spares the others' point pairs (the update's cost).
            a, b = int(info.bodyA_index()), int(info.bodyB_index())
            if (b if a == obj else a if b == obj else None) not in self._tip_bodies:
                continue
            pair = info.point_pair()
            for tip_id, other_id, sign in ((pair.id_A, pair.id_B, 1.0), (pair.id_B, pair.id_A, -1.0)):
                if tip_id in self._tips and other_id in self._mu:
                    finger = self._tips[tip_id]
                    n_W = sign * np.asarray(pair.nhat_BA_W)  # from the object towards the tip
                    N = abs(float(np.dot(info.contact_force(), n_W)))
                    normal_force[finger] += N
                    normal_W[finger] += N * n_W
                    mu[finger] = self._mu[other_id]
        velocities = None
        moment = np.zeros((len(FINGERS), 3))
        for finger in range(len(FINGERS)):
            N = normal_force[finger]
            if N <= 0.0:
                twist[finger] = 0.0
                continue
            if velocities is None:
                velocities = self._velocity_port.Eval(context)
            n_W = normal_W[finger] / np.linalg.norm(normal_W[finger])
            w_rel = float(np.dot(velocities[obj].rotational()
                                 - velocities[int(self._tip_body[finger])].rotational(), n_W))
            limit = torsion_limit_Nm(N, mu[finger], tip_radius_m=self._tip_radius_m,
                                     pad_stiffness_N_per_m=self._pad_stiffness)
            twist[finger], M = patch_twist(twist[finger], w_rel, limit, stiffness_Nm_per_rad=self._K,
                                           damping_Nm_s_per_rad=self._D, step_s=self._step_s)
            moment[finger] = M * n_W
        discrete_state.set_value(self._twist, twist)
        discrete_state.set_value(self._moment, moment.reshape(-1))

    def _output(self, context, output):
        moment = context.get_discrete_state(self._moment).get_value().reshape(-1, 3)
        forces = list(self._other_port.Eval(context)) if self._other_port.HasValue(context) else []
        for finger, M_W in enumerate(moment):
            if not M_W.any():
                continue
            for f, sign in zip(self._applied[finger], (1.0, -1.0)):
                f.F_Bq_W = SpatialForce(sign * M_W, np.zeros(3))
                forces.append(f)
        output.set_value(forces)  # copied into the port's C++ list: the records can be reused


def add_soft_fingertip_torsion(builder, plant, hand, object_body, hand_params) -> SoftFingertipTorsion | None:
    """Adds the fingertips' torsional friction on ``object_body`` to a finalised ``plant``
    and feeds the plant's applied spatial forces from it (None, nothing added, without an
    object). Other applied forces go to its ``applied_spatial_force_in``."""
    if object_body is None:
        return None
    pad = hand_params.contact.pad
    torsion = builder.AddNamedSystem("soft_fingertip_torsion", SoftFingertipTorsion(
        plant, hand, object_body, tip_radius_m=hand_params.finger.tip_radius_m,
        pad_stiffness_N_per_m=pad.stiffness_N_per_m, pad_friction=pad.friction_coefficient))
    builder.Connect(plant.get_contact_results_output_port(), torsion.GetInputPort("contact_results"))
    builder.Connect(plant.get_body_spatial_velocities_output_port(), torsion.GetInputPort("body_spatial_velocities"))
    builder.Connect(torsion.GetOutputPort("applied_spatial_force"), plant.get_applied_spatial_force_input_port())
    return torsion
