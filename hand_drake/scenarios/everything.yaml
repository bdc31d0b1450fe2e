# Every optional part of the station turned on: the Meshcat viewer with contact forces and
# what the hand senses (tactile pressures, inferred clutch states, the running primitive),
# full logging, a supervisor at 14 ms (App. C: "the interrupt rate on the VAXstation will
# be increased to 14 or 7 ms"), the object's position known only to 5 mm, and a program
# that may try twelve approach angles.
name: everything
visualization:
  meshcat: true
  show_contact_forces: true
  show_hand_state: true
logging:
  enabled: true
  period_s: 0.007
rates:
  supervisor_period_s: 0.014
object:
  name: cylinder
  estimate_error_m: [0.005, -0.005, 0.0]
program:
  max_attempts: 12
  approach_angle_step_deg: 5.0
