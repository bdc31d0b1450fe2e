# Two objects of the user's own beside the catalogue's (README, "Your own objects"):
# a hexagonal can (a prism) and a rounded bottle (a closed OBJ mesh beside this file,
# written in cm, hence scale 0.01; it collides as its convex hull). Both stand on the
# table and suit the cylindrical grasp. `hand-drake objects --scenario FILE` lists them;
# `hand-drake grasp --scenario FILE --object bottle` grasps the bottle.
objects:
  hex_can:
    parts:
      - kind: prism
        vertices_m: [[0.04, 0.0], [0.02, 0.0346], [-0.02, 0.0346], [-0.04, 0.0], [-0.02, -0.0346], [0.02, -0.0346]]
        size_m: [0.10]
        density_kg_per_m3: 275
    friction: 0.8
    default_mode: cylindrical
    description: 8 cm hexagonal thin-walled plastic can, 10 cm tall, standing
    color_rgba: [0.85, 0.75, 0.2, 1.0]
  bottle:
    parts:
      - kind: mesh
        path: bottle.obj
        scale: 0.01
        density_kg_per_m3: 275
    friction: 0.8
    default_mode: cylindrical
    description: 7.6 cm rounded plastic bottle, 12 cm tall, standing (a 24-sided OBJ mesh)
    color_rgba: [0.3, 0.75, 0.85, 1.0]
object: {name: hex_can}
campaign:
  objects: [hex_can, bottle, cylinder]
