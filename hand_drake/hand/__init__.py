"""The UPenn Hand plant: model, worm drives with the breakaway clutch, primary sensors.

Ulrich 1988, chapters 3–4 and appendices A–C. :mod:`hand_drake.hand.hand_model` adds the
model to a plant; :mod:`hand_drake.hand.breakaway_clutch` and
:mod:`hand_drake.hand.palm_drive` are the drives between the motors and the joints;
:mod:`hand_drake.hand.primary_sensors` are the encoders, potentiometers and tendon-tension
sensors the servo reads; :mod:`hand_drake.hand.drives_and_sensors` holds all four drives and
the primary sensors in one system (one Python callback per plant step). The station layer
(:mod:`hand_drake.station.hand_systems`) wires it with the 1.75 ms servo into a diagram.
"""
