"""Example 1: move the simulated PUMA 560 from qz (the "L" pose) to qr (straight up).

The 7 ms joint controller follows a jerk-limited trajectory with gravity compensation.
Runs headless and prints what the move did:

    python examples/01_arm_move.py
"""

from hand_drake.station.arm_bench import run_arm_move
from hand_drake.puma.named_poses import named_pose


def main():
    result, _ = run_arm_move(named_pose("qr"), q_initial=named_pose("qz"))
    print(f"qz -> qr: planned {result.planned_duration_s:.3f} s, simulated {result.sim_time_s:.3f} s "
          f"in {result.wall_time_s:.3f} s ({result.real_time_factor:.1f}x real time)")
    print(f"final joint errors (rad): {[f'{e:+.1e}' for e in result.final_joint_error_rad]}")
    print(f"max tracking error {result.max_tracking_error_rad:.2e} rad, settled at {result.settle_time_s} s, "
          f"target reached: {result.target_reached}")


if __name__ == "__main__":
    main()
