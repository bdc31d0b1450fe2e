"""Secondary sensors of the UPenn Hand (App. C, "Sensors"), computed from contact results.

"Secondary sensors—tactile, fingertip force/moment, temperature, etc. are not integral to
the servoing of the hand and are therefore read by the VAXstation, to be used in the
higher-level planning" (App. C): so each sensor here is a LeafSystem that samples the
plant's contact results once per supervisor period (28 ms by default) and holds its
reading in discrete state. The results reach the sensors as a ``ContactDigest``, read once
for all of them by a ``ContactDigester``.

* :mod:`~hand_drake.sensors.tactile_array`: a taxel grid on a flat or cylindrical patch;
  outputs a pressure image, the sensed normal force, a contact flag and the centre of
  pressure.
* :mod:`~hand_drake.sensors.fingertip_force_torque`: the 6-axis force/moment sensor S
  through which the fingertip is attached to link 2.
* :mod:`~hand_drake.sensors.upenn_hand_sensors`: the App. C arrays and sensors of the
  UPenn Hand, as configurations naming the hand model's frames and geometries.
* :mod:`~hand_drake.sensors.plotting`: pressure images drawn for reports.

Underneath: :mod:`~hand_drake.sensors.taxel_grid` (grid geometry and pressure model, pure
numpy), :mod:`~hand_drake.sensors.contact_forces` (forces on given geometries from
ContactResults, point and hydroelastic; the digest and its digester) and :mod:`~hand_drake.sensors.attachment`
(resolving frame and geometry names in a plant; ``add_sensor`` wires a sensor to it).

The sensors are generic: a configuration names the frame that carries the sensor and the
collision geometries (by name or by body) whose contacts it senses.
"""
