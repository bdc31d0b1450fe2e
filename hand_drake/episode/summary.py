"""A grasp episode's report as the few lines a person reads first."""


def summary_text(report) -> str:
    verdict = "SUCCESS" if report["success"] else f"FAILED: {report['failure_reason']}"
    lines = [f"hand-drake grasp: {report['object']} in {report['mode']} mode, τ_break {report['break_torque']:.2f} N·m: "
             f"{verdict}",
             f"  {report['attempts']} attempt(s), last approach angle {report['approach_angle_deg']:g}°; lifted "
             f"{report['lift_height_m'] * 100:.1f} cm, slip {report['object_slip_m'] * 1e3:.1f} mm, largest contact "
             f"force {report['max_contact_force_N']:.1f} N",
             f"  simulated {report['sim_time_s']:.2f} s in {report['wall_time_s']:.2f} s "
             f"({report['realtime_factor']:.2f}x real time)"]
    for p in report["primitives"]:
        lines.append(f"    {p['t_start']:6.2f}–{p['t_end']:6.2f} s  {p['name']:<13} {p['outcome']:<7} {p['detail']}")
    return "\n".join(lines)
