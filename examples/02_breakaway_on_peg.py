"""Example 2: the breakaway clutch wraps a finger round a fixed peg (ch. 4, "Function").

The UPenn Hand stands palm-up in the cylindrical mode with a can-sized peg across its
fingers. The servo closes all three fingers at 60 % of full speed: each first link meets
the peg, its clutch breaks away and holds τ_break, joint 2 keeps closing until link 2 wraps
onto the peg, and the motor stalls. Runs headless and prints what happened; pass
``--meshcat`` to watch it in the browser.

    python examples/02_breakaway_on_peg.py [--meshcat]
"""

import math
import sys

from hand_drake.station.hand_demo import HandDemoConfig, run_hand_demo


def main() -> int:
    meshcat = None
    if "--meshcat" in sys.argv[1:]:
        from hand_drake.visualization import start_meshcat

        meshcat = start_meshcat()
        print(f"Meshcat: {meshcat.web_url()}")
    report = run_hand_demo(HandDemoConfig(duration_s=0.6), meshcat=meshcat,
                           realtime_rate=1.0 if meshcat is not None else 0.0)
    for finger, entry in report["summary"]["fingers"].items():
        breakaway = entry["breakaway"]
        q1, q2 = (math.degrees(q) for q in entry["final_joint_position_rad"])
        print(f"{finger}: joint 1 met the peg and broke away at {breakaway['time_s'] * 1000:.0f} ms "
              f"(τ_break {entry['break_torque_Nm']:.3f} N·m); joint 2 kept closing and wrapped link 2 on.")
        print(f"    final joint 1 {q1:.1f}°, joint 2 {q2:.1f}°, clutch {entry['final_clutch_state']}; "
              f"tendon torque {entry['tendon_torque_Nm']:.3f} N·m "
              f"(Eq. 1, static at the stalled motor's torque: {entry['eq1_tendon_torque_Nm']:.3f} N·m)")
    contacts = sorted({c["geometry_a"] for c in report["samples"][-1]["contacts"]})
    print(f"surfaces on the peg at the end: {', '.join(contacts)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
