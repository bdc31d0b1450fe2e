"""The grasp logic of chapter 5: programs (Fig. 20), primitives, their sequencer and the
28 ms supervisor that runs them on what the hand and arm sense.

- :mod:`~hand_drake.grasp.program`: a grasp program, its steps and branches.
- :mod:`~hand_drake.grasp.primitives`: reach, flex, squeeze, closure, retract and the rest.
- :mod:`~hand_drake.grasp.sequencer`: steps a program's primitives on observations.
- :mod:`~hand_drake.grasp.supervisor`: the VAXstation supervisor (LeafSystem).
- :mod:`~hand_drake.grasp.approach`, :mod:`~hand_drake.grasp.setup`,
  :mod:`~hand_drake.grasp.object_estimate`: where the palm goes and what it knows.
- :mod:`~hand_drake.grasp.closure`, :mod:`~hand_drake.grasp.finger_sweep`: closure tests on
  sensed contacts, and the fingers' free-closing geometry.
"""
