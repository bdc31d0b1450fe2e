# A success map of the default can grasp: the can stands anywhere in a 22 cm × 30 cm patch of
# the table (x 0.50–0.72 m, y −0.15–0.15 m in W, the PUMA base at the origin) at any yaw.
#   hand-drake campaign --scenario can_patch --trials 100 --workers 2 --out out/can_patch.csv
# writes out/can_patch.map.png beside the rows: where on the table the arm and hand succeed.
name: can_patch
object:
  name: cylinder
  xy_m: [0.61, 0.0]
campaign:
  objects: [cylinder]
  x_offset_m: [-0.11, 0.11]
  y_offset_m: [-0.15, 0.15]
  yaw_deg: [-180.0, 180.0]
