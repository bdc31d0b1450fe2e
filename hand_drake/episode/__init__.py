"""Runs on the station: one grasp episode judged by ground truth, and the arm and hand runs.

- :mod:`~hand_drake.episode.runner`: build the station, run the program to its end, report.
- :mod:`~hand_drake.episode.arm_move`: a joint-space arm move run on the station.
- :mod:`~hand_drake.episode.hand_close`: the breakaway wrap (reset → flex) on the station.
- :mod:`~hand_drake.episode.plotting`: an episode's joint angles, torques and forces.
- :mod:`~hand_drake.episode.summary`: a report as the lines a person reads first.
"""
