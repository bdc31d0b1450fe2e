"""The objects hand_drake grasps: shapes, masses, inertias and friction, and how to add
one to a MultibodyPlant.

Each object has a body frame O at its centre of mass; "resting" means O's z axis is up
and the object's lowest point is ``rest_height_m`` below O. Masses follow from a stated
density (solid, uniform) unless the object is a composite (the hammer), whose parts carry
their own densities.

Modules: :mod:`~hand_drake.objects.spec` (the data model: parts, stands, object specs),
:mod:`~hand_drake.objects.geometry` (part and polygon geometry, the prism OBJ text),
:mod:`~hand_drake.objects.catalogue` (the shipped objects and their look-up),
:mod:`~hand_drake.objects.payload` (the mass the arm may carry),
:mod:`~hand_drake.objects.mesh` (a mesh part's mass properties, from its OBJ file) and
:mod:`~hand_drake.objects.drake_adapter` (adding an object to a MultibodyPlant); the last
two are the only ones that import pydrake. A scenario's own objects
(:mod:`hand_drake.station.user_objects`) join the catalogue's through the same look-up.
"""
