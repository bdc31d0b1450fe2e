"""The UPenn Hand's secondary sensors (App. C, "Sensors") as configurations.

App. C: "There are three joint one arrays, which contain 72 taxels spaced 2.5 mm (0.100
in) apart, a palm sensor with 630 sites spaced 2.5 mm (0.100 in) apart, and a fingertip
tactile sensor. The fingertip has two different taxel spacings. At the very tip, which is
curved in a 6 mm (0.25 in) radius, there are 165 sites spaced 1.25 mm (0.050 in) apart.
The remaining area has 54 taxels spaced 2.5 mm (0.100 in) apart." And: "The fingertip
tactile array sensor is attached to the finger body through a force/moment sensor".

The grid shapes are our choice (App. C gives counts only), fitted to the palm
(6.0 × 10.0 cm) and finger (2.25 → 2.0 cm wide) of App. A:

=====================  =======  ========================  ================================
array                  taxels   rows × cols               frame / sensed geometry
=====================  =======  ========================  ================================
palm                   630      21 (y) × 30 (x), 2.5 mm   ``hand_palm_tactile`` /
                                                          ``hand_palm_pad``
joint-one (× 3)        72       6 (y, across) × 12 (x,    ``hand_<f>_link1_tactile`` /
                                along the link), 2.5 mm   ``hand_<f>_link1_pad``
fingertip, tip (× 3)   165      11 (y, across) × 15       ``hand_<f>_tip_tactile`` /
                                (around), 1.25 mm         ``hand_<f>_tip``
fingertip, flat (× 3)  54       6 (y) × 9 (x), 2.5 mm     ``hand_<f>_tip_tactile``, offset /
                                                          ``hand_<f>_tip_pad``
force/moment (× 3)     6 axes                             ``hand_<f>_tip_ft`` (S) /
                                                          ``hand_<f>_tip_pad`` +
                                                          ``hand_<f>_tip``
=====================  =======  ========================  ================================

Both fingertip patches are drawn in the one fingertip frame ``hand_<f>_tip_tactile``
(F): at the tip's centre of curvature, x along the link towards the tip, z towards the
palmar side, y across. The curved patch (r = 6 mm, App. C) has K = F; its 15 columns at
1.25 mm span 18.75 mm of arc, 3.125 rad (179°): centred on the end of the finger
(φ_c = 90°, F's +x) it wraps the tip from the palmar face (φ ≈ 0, F's +z) over the end to
the back. The flat patch continues the palmar face towards the palm: its frame K sits on
the palmar surface (z = r in F) and its 9 columns (22.5 mm) start where the curve meets
the flat face (x = 0 in F), so K is at x = −11.25 mm, with the same axes as F.
"""

from __future__ import annotations

import math

from hand_drake.params.rates import Rates
from hand_drake.params.upenn_hand import FINGERS, FingerGeometry, check_finger
from hand_drake.sensors.attachment import add_sensor
from hand_drake.sensors.contact_forces import ContactDigester, add_contact_digester
from hand_drake.sensors.fingertip_force_torque import FingertipForceTorque, ForceTorqueSensorConfig
from hand_drake.sensors.imperfections import ForceTorqueNoise, TaxelImperfection
from hand_drake.sensors.tactile_array import TactileArray, TactileArrayConfig
from hand_drake.units import MM

TAXEL_PITCH_M = 2.5 * MM  # App. C: 2.5 mm (0.100 in)
TIP_TAXEL_PITCH_M = 1.25 * MM  # App. C: 1.25 mm (0.050 in)


def _scoped(name: str, model_instance: str | None) -> str:
    return f"{model_instance}::{name}" if model_instance else name


def palm_array(model_instance: str | None = None) -> TactileArrayConfig:
    """Palm array: 630 taxels = 21 × 30 at 2.5 mm (App. C)."""
    return TactileArrayConfig(
        name="hand_palm_tactile", frame_name=_scoped("hand_palm_tactile", model_instance),
        rows=21, cols=30, pitch_m=TAXEL_PITCH_M,
        geometry_names=(_scoped("hand_palm_pad", model_instance),))


def link1_array(finger: str, model_instance: str | None = None) -> TactileArrayConfig:
    """Joint-one array on the inner face of link 1: 72 taxels = 6 × 12 at 2.5 mm (App. C)."""
    name = f"hand_{check_finger(finger)}_link1_tactile"
    return TactileArrayConfig(
        name=name, frame_name=_scoped(name, model_instance), rows=6, cols=12, pitch_m=TAXEL_PITCH_M,
        geometry_names=(_scoped(f"hand_{finger}_link1_pad", model_instance),))


def tip_flat_array(finger: str, model_instance: str | None = None) -> TactileArrayConfig:
    """Fingertip array, flat part on link 2's palmar face: 54 taxels = 6 × 9 at 2.5 mm."""
    rows, cols = 6, 9
    return TactileArrayConfig(
        name=f"hand_{check_finger(finger)}_tip_flat_tactile",
        frame_name=_scoped(f"hand_{finger}_tip_tactile", model_instance),
        rows=rows, cols=cols, pitch_m=TAXEL_PITCH_M,
        offset_xyz_m=(-cols * TAXEL_PITCH_M / 2.0, 0.0, FingerGeometry().tip_radius_m),
        geometry_names=(_scoped(f"hand_{finger}_tip_pad", model_instance),))


def tip_curved_array(finger: str, model_instance: str | None = None) -> TactileArrayConfig:
    """Fingertip array, curved part: 165 taxels = 11 × 15 at 1.25 mm on the 6 mm tip radius."""
    return TactileArrayConfig(
        name=f"hand_{check_finger(finger)}_tip_curved_tactile",
        frame_name=_scoped(f"hand_{finger}_tip_tactile", model_instance),
        rows=11, cols=15, pitch_m=TIP_TAXEL_PITCH_M,
        patch="cylindrical", radius_m=FingerGeometry().tip_radius_m, arc_center_rad=math.pi / 2,
        geometry_names=(_scoped(f"hand_{finger}_tip", model_instance),))


def tip_force_torque(finger: str, model_instance: str | None = None) -> ForceTorqueSensorConfig:
    """Fingertip force/moment sensor S, carrying both parts of the fingertip array."""
    name = f"hand_{check_finger(finger)}_tip_ft"
    return ForceTorqueSensorConfig(
        name=name, frame_name=_scoped(name, model_instance),
        geometry_names=(_scoped(f"hand_{finger}_tip_pad", model_instance),
                        _scoped(f"hand_{finger}_tip", model_instance)))


def tactile_arrays(model_instance: str | None = None, fingers=FINGERS) -> tuple:
    """All App. C tactile arrays: the palm, then per finger link 1, tip (curved), tip (flat)."""
    arrays = [palm_array(model_instance)]
    for finger in fingers:
        arrays += [link1_array(finger, model_instance), tip_curved_array(finger, model_instance),
                   tip_flat_array(finger, model_instance)]
    return tuple(arrays)


def force_torque_sensors(model_instance: str | None = None, fingers=FINGERS) -> tuple:
    """The three fingertip force/moment sensors."""
    return tuple(tip_force_torque(finger, model_instance) for finger in fingers)


def add_upenn_hand_sensors(builder, plant, scene_graph, *, model_instance: str | None = None,
                           fingers=FINGERS, period_s: float | None = None, diagram_name: str | None = None,
                           taxel_imperfection: TaxelImperfection = TaxelImperfection(),
                           force_torque_noise: ForceTorqueNoise = ForceTorqueNoise(), clock=None) -> dict:
    """Adds every App. C tactile array and fingertip force/moment sensor to ``builder``,
    wired to the finalized ``plant``. Returns ``{system name: system}``.

    ``period_s`` defaults to the supervisor's 28 ms (App. C). With ``diagram_name`` the
    sensors go into one sub-diagram of that name (find it with
    ``builder.GetSubsystemByName(diagram_name)``): its inputs ``contact_results`` and
    ``body_poses`` come from the plant, and it exports every sensor output as
    ``<system name>.<port>`` (``hand_palm_tactile.normal_force``, ``hand_thumb_tip_ft.force``).
    ``taxel_imperfection`` and ``force_torque_noise`` apply to every array and F/T sensor
    (default ideal; :mod:`hand_drake.sensors.imperfections`). ``clock`` (a MachineClock
    of nominal period ``period_s``) sets when they all sample (default from t = 0).
    """
    from pydrake.systems.framework import DiagramBuilder

    period = Rates().supervisor_period_s if period_s is None else period_s
    sensors = [TactileArray(plant, scene_graph, config, period_s=period, imperfection=taxel_imperfection, clock=clock)
               for config in tactile_arrays(model_instance, fingers)]
    sensors += [FingertipForceTorque(plant, scene_graph, config, period_s=period, noise=force_torque_noise,
                                     clock=clock) for config in force_torque_sensors(model_instance, fingers)]
    if diagram_name is None:
        digest = add_contact_digester(builder, plant)
        return {sensor.config.name: add_sensor(builder, plant, sensor, digest) for sensor in sensors}
    inner = DiagramBuilder()
    digester = inner.AddNamedSystem("contact_digester", ContactDigester())  # one read for all sensors
    inner.ExportInput(digester.get_input_port(), "contact_results")
    for i, sensor in enumerate(sensors):
        inner.AddSystem(sensor)
        inner.Connect(digester.get_output_port(), sensor.GetInputPort("contact_digest"))
        if i == 0:
            inner.ExportInput(sensor.GetInputPort("body_poses"), "body_poses")
        else:
            inner.ConnectInput("body_poses", sensor.GetInputPort("body_poses"))
        for k in range(sensor.num_output_ports()):
            port = sensor.get_output_port(k)
            inner.ExportOutput(port, f"{sensor.config.name}.{port.get_name()}")
    diagram = inner.Build()
    diagram.set_name(diagram_name)
    builder.AddSystem(diagram)
    builder.Connect(plant.get_contact_results_output_port(), diagram.GetInputPort("contact_results"))
    builder.Connect(plant.get_body_poses_output_port(), diagram.GetInputPort("body_poses"))
    return {sensor.config.name: sensor for sensor in sensors}
