# The tip grip (Fig. 7) of its default object, the 2 cm cube on its post, within ±2 cm and
# ±20° of its default spot: the tip trials of mode_defaults, on their own.
#   hand-drake campaign --scenario mode_defaults_tip --trials 20 --workers 2 --seed 0 \
#       --out out/mode_defaults_tip.csv
# The fingertips' torsional friction is modelled here by default (plant.soft_fingertip_torsion:
# "fingertip_grips"); add `plant: {soft_fingertip_torsion: false}` for point contact alone.
name: mode_defaults_tip
campaign:
  objects: [small_cube]
  modes: null
  x_offset_m: [-0.02, 0.02]
  y_offset_m: [-0.02, 0.02]
  yaw_deg: [-20.0, 20.0]
