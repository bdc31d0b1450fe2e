"""What the hand senses, drawn in Meshcat: taxel pressures on the pads, the inferred clutch
states, and the running primitive (issue 14, items 1–3).

:class:`HandStateDisplay` is a publish-only LeafSystem (it has no state and no outputs, so it
cannot change a simulation). In Meshcat's scene tree:

* ``/hand_drake/tactile/<array name>/r<row>c<col>``: every taxel of every App. C array
  (1503 in all) as a thin tile on the pad it covers, flat or round the fingertip's 6 mm
  radius, coloured by its pressure on the fixed kPa scale of
  :mod:`hand_drake.station.tactile_colour_scale`; updated every period of the arrays (the
  supervisor's 28 ms by default) from their ``pressure_image`` outputs.
* ``/hand_drake/clutch/<finger>``: a stripe on the back of each finger's link 1 coloured by
  the clutch state the servo *infers* (``clutch_state_inferred``: engaged green, slipping
  orange, rewinding blue), never the drive model's own state.
* ``/hand_drake/status/<k>``: the label "attempt N · angle° · primitive", then "program done:
  success" or "program done: failure" (the supervisor's verdict), from the supervisor's
  ``status`` and the program's step names; one textured quad per distinct text
  (:mod:`hand_drake.station.text_label`), the current one visible.

The array frames and the stripes follow their links at the visualizer's publish period (so
they move with the drawn links frame by frame); colours, stripes and labels change at the
arrays' period, and only the taxels whose colour level changed are sent. Every change is
also written to Meshcat's current animation (``Meshcat.get_mutable_recording()``), which a
recording started with ``MeshcatVisualizer.StartRecording()`` publishes with the rest: the
array transforms as transform tracks, the taxel and stripe colours as
``<object>.material.color`` tracks, the label as ``visible`` tracks.

Input ports:
  ``body_poses`` (abstract, the plant's X_WB by BodyIndex);
  ``<array name>.pressure_image`` (rows·cols, Pa) per tactile array;
  ``clutch_state_inferred`` (3: 0 / 1 / 2 = engaged / slipping / rewinding; thumb, finger_a,
  finger_b);
  ``supervisor_status`` (5: step index, attempt, approach angle deg, finished, success).

What it remembers of what it sent (the colour level of each taxel, the clutch states, the
labels made) lives in the system, not the Context, as in Drake's own MeshcatVisualizer: it
is the viewer's state, not the simulation's, and is reset by the initialization event.
"""

from __future__ import annotations

import math
import tempfile

import numpy as np
from pydrake.geometry import Box, Mesh, Rgba
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix
from pydrake.systems.framework import LeafSystem

from hand_drake.params.upenn_hand import FINGERS
from hand_drake.station.tactile_colour_scale import CLUTCH_RGB, LEVEL_RGB, clutch_state, linear_rgb, pressure_levels
from hand_drake.station.text_label import write_label_mesh
from hand_drake.units import MM

PREFIX = "/hand_drake"
TAXEL_FILL = 0.8  # a tile covers this fraction of its taxel's pitch, so the grid shows
TAXEL_THICKNESS_M = 0.4 * MM
TAXEL_LIFT_M = 0.5 * MM  # tile centre above the pad's surface, clear of it
STRIPE_THICKNESS_M = 1.0 * MM


class HandStateDisplay(LeafSystem):
    def __init__(self, meshcat, plant, sensors: dict, hand_model, program, *, sensor_period_s: float,
                 pose_period_s: float, X_WL: RigidTransform):
        """``sensors``: the station's secondary sensors by name (the tactile arrays are those
        with a ``grid``); ``program``: the GraspProgram (its step names label the status);
        ``sensor_period_s``: the arrays' period, s; ``pose_period_s``: the visualizer's publish
        period, s; ``X_WL``: where the status label stands in the world."""
        super().__init__()
        self.set_name("hand_state_display")
        self._meshcat = meshcat
        self._program = program
        self._X_WL = X_WL
        self._arrays = {n: s for n, s in sensors.items() if hasattr(s, "grid")}
        finger = hand_model.params.finger
        self._stripe_size = (0.8 * finger.link1_length_m, 0.6 * finger.width_base_m, STRIPE_THICKNESS_M)
        # The stripe lies on link 1's back: the link's thickness behind the pad surface (K).
        self._X_KS = RigidTransform([0.0, 0.0, -(finger.thickness_m + 0.5 * STRIPE_THICKNESS_M)])
        self._link1_arrays = [self._arrays[f"hand_{f}_link1_tactile"] for f in FINGERS]

        self._body_poses = self.DeclareAbstractInputPort("body_poses", plant.get_body_poses_output_port().Allocate())
        self._images = {name: self.DeclareVectorInputPort(f"{name}.pressure_image", s.config.num_taxels)
                        for name, s in self._arrays.items()}
        self._clutch = self.DeclareVectorInputPort("clutch_state_inferred", len(FINGERS))
        self._status = self.DeclareVectorInputPort("supervisor_status", 5)
        self.DeclareInitializationPublishEvent(self._initialize)
        self.DeclarePeriodicPublishEvent(pose_period_s, 0.0, self._publish_poses)
        self.DeclarePeriodicPublishEvent(sensor_period_s, 0.0, self._publish_sensing)
        self._reset_memory()

    def _reset_memory(self):
        self._levels = {name: np.zeros(s.config.num_taxels, dtype=int) for name, s in self._arrays.items()}
        self._clutch_sent = [None] * len(FINGERS)
        self._labels = {}  # text -> path
        self._label_shown = None

    # --- paths ---------------------------------------------------------------------
    @staticmethod
    def array_path(name: str) -> str:
        return f"{PREFIX}/tactile/{name}"

    @staticmethod
    def taxel_path(name: str, row: int, col: int) -> str:
        return f"{PREFIX}/tactile/{name}/r{row:02d}c{col:02d}"

    @staticmethod
    def clutch_path(finger: str) -> str:
        return f"{PREFIX}/clutch/{finger}"

    def label_paths(self) -> dict:
        """The status labels made so far: {text: scene path}."""
        return dict(self._labels)

    # --- events --------------------------------------------------------------------
    def _initialize(self, context):
        m = self._meshcat
        m.Delete(PREFIX)
        self._reset_memory()
        grey = Rgba(*LEVEL_RGB[0], 1.0)
        for name, sensor in self._arrays.items():
            grid, h = sensor.grid, sensor.config.pitch_m
            tile = Box(TAXEL_FILL * h, TAXEL_FILL * h, TAXEL_THICKNESS_M)
            positions, normals = grid.taxel_positions_K(), grid.taxel_normals_K()
            for i in range(sensor.config.rows):
                for j in range(sensor.config.cols):
                    n = normals[i, j]
                    # Tile x along the surface's u (round the cylinder), z along its normal.
                    R = RotationMatrix.MakeYRotation(math.atan2(n[0], n[2]))
                    path = self.taxel_path(name, i, j)
                    m.SetObject(path, tile, grey)
                    m.SetTransform(path, RigidTransform(R, positions[i, j] + TAXEL_LIFT_M * n))
        for finger in FINGERS:
            m.SetObject(self.clutch_path(finger), Box(*self._stripe_size), Rgba(*CLUTCH_RGB[0], 1.0))
        m.SetTransform(f"{PREFIX}/status", self._X_WL)
        self._publish_poses(context)
        self._publish_sensing(context)

    def _publish_poses(self, context):
        poses = self._body_poses.Eval(context)
        animation = self._meshcat.get_mutable_recording()
        frame = animation.frame(context.get_time())
        for name, sensor in self._arrays.items():
            X_WK = poses[sensor.attachment.body_index] @ sensor.attachment.X_BK
            self._set_transform(animation, frame, self.array_path(name), X_WK)
        for finger, sensor in zip(FINGERS, self._link1_arrays):
            X_WS = poses[sensor.attachment.body_index] @ sensor.attachment.X_BK @ self._X_KS
            self._set_transform(animation, frame, self.clutch_path(finger), X_WS)

    def _set_transform(self, animation, frame, path, X_WP):
        # Always live, also with no page open: a page that opens later (after the run) must
        # find the arrays where the links are.
        self._meshcat.SetTransform(path, X_WP)
        animation.SetTransform(frame, path, X_WP)

    def _publish_sensing(self, context):
        animation = self._meshcat.get_mutable_recording()
        frame = animation.frame(context.get_time())
        for name, sensor in self._arrays.items():
            levels = pressure_levels(self._images[name].Eval(context))
            old = self._levels[name]
            changed = np.flatnonzero(levels != old)
            cols = sensor.config.cols
            for k in changed:
                self._set_colour(animation, frame, self.taxel_path(name, k // cols, k % cols),
                                 LEVEL_RGB[old[k]], LEVEL_RGB[levels[k]])
            self._levels[name] = levels
        states = self._clutch.Eval(context)
        for i, finger in enumerate(FINGERS):
            state = clutch_state(float(states[i]))
            if state != self._clutch_sent[i]:
                old = CLUTCH_RGB[self._clutch_sent[i] if self._clutch_sent[i] is not None else state]
                self._set_colour(animation, frame, self.clutch_path(finger), old, CLUTCH_RGB[state])
                self._clutch_sent[i] = state
        self._show_label(animation, frame, self.status_text(self._status.Eval(context)))

    def _set_colour(self, animation, frame, path, old_rgb, new_rgb):
        """Live colour now; in the animation a step: the old colour one frame before (colour
        tracks interpolate linearly between keys), the new one at ``frame``."""
        new_linear = linear_rgb(new_rgb)
        self._meshcat.SetProperty(path, "color", [*new_linear, 1.0])
        if frame > 0:
            animation.SetProperty(frame - 1, f"{path}/<object>", "material.color", linear_rgb(old_rgb))
        animation.SetProperty(frame, f"{path}/<object>", "material.color", new_linear)

    def status_text(self, status) -> str:
        """The label for a supervisor ``status`` vector (5: step, attempt, angle, finished, success)."""
        if status[3] > 0.5:
            return "program done: success" if status[4] > 0.5 else "program done: failure"
        if status[1] < 0.5:
            return "starting"  # before the supervisor's first period
        step = self._program.steps[int(round(status[0]))]
        doing = "ready for the operator" if step.primitive == "await_operator" else step.primitive
        return f"attempt {int(round(status[1]))} · {status[2]:+.0f}° · {doing}"

    def _show_label(self, animation, frame, text):
        if text == self._label_shown:
            return
        m = self._meshcat
        if text not in self._labels:
            path = f"{PREFIX}/status/{len(self._labels)}"
            with tempfile.TemporaryDirectory(prefix="hand_drake_label_") as directory:
                obj = write_label_mesh(text, directory, "label", height_m=0.04)
                m.SetObject(path, Mesh(str(obj)), Rgba(1, 1, 1, 1))
            if frame > 0:
                animation.SetProperty(0, path, "visible", False)
            self._labels[text] = path
        if self._label_shown is not None:
            old = self._labels[self._label_shown]
            m.SetProperty(old, "visible", False)
            animation.SetProperty(frame, old, "visible", False)
        path = self._labels[text]
        m.SetProperty(path, "visible", True)
        animation.SetProperty(frame, path, "visible", True)
        self._label_shown = text


def label_pose_W(object_xy_m, table_top_z_m: float, camera_from_W=(1.15, -0.75)) -> RigidTransform:
    """Where the status label stands: 15 cm beyond the object's spot (+x, away from the arm),
    32 cm above the table top (clear of the arm in the grasp CLI's default view), turned
    about z to face a camera standing at ``camera_from_W`` (x, y in W, m; that view's)."""
    p = np.array([object_xy_m[0] + 0.15, object_xy_m[1] + 0.05, table_top_z_m + 0.32])
    towards_camera = np.array(camera_from_W) - p[:2]
    # The quad faces −y in its frame: turn −y onto the camera's horizontal direction.
    yaw = math.atan2(towards_camera[1], towards_camera[0]) + math.pi / 2
    return RigidTransform(RollPitchYaw(0.0, 0.0, yaw), p)


def add_hand_state_display(builder, meshcat, *, plant, sensors, sensor_block, hand_model, hand_outputs, supervisor,
                           program, sensor_period_s, pose_period_s, X_WL) -> HandStateDisplay:
    """Adds a :class:`HandStateDisplay` to ``builder`` and wires it: the plant's body poses,
    every array's ``pressure_image`` from ``sensor_block`` (the secondary sensors'
    sub-diagram), the servo's ``clutch_state_inferred`` (``hand_outputs``) and the
    ``supervisor``'s ``status``."""
    display = builder.AddSystem(HandStateDisplay(meshcat, plant, sensors, hand_model, program,
                                                 sensor_period_s=sensor_period_s, pose_period_s=pose_period_s,
                                                 X_WL=X_WL))
    builder.Connect(plant.get_body_poses_output_port(), display.GetInputPort("body_poses"))
    for name in display._images:
        builder.Connect(sensor_block.GetOutputPort(f"{name}.pressure_image"),
                        display.GetInputPort(f"{name}.pressure_image"))
    builder.Connect(hand_outputs["clutch_state_inferred"], display.GetInputPort("clutch_state_inferred"))
    builder.Connect(supervisor.GetOutputPort("status"), display.GetInputPort("supervisor_status"))
    return display
