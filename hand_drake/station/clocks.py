"""The clocks of the station's machines (App. C, Fig. 27): phase-locked, or free-running.

App. C: "There is no need to synchronize machines, because all communication is buffered or
DMA; however, because the Puma controller runs at a 7 ms interrupt rate, it is convenient to
run the PC/AT and the VAXstation at a multiple of this". By default the station runs them
phase-locked (every clock ticks from t = 0 on its exact nominal period, the hand servo half
a period after its sensors). With ``rates: {free_running: true}`` each machine ticks on a
clock of its own (:func:`station_clocks`): a phase drawn uniformly within its period and a
rate error drawn uniformly within ± ``clock_rate_tolerance_ppm``, both from the scenario's
seed (a stream of their own, so the sensors' noise stays as it was).

The machines, in the order of the draw:

* the PC/AT (``hand_sensors``, ``hand_servo``): it samples the primary sensors (encoders,
  potentiometers, tendon tension) on its clock and runs the servo half a tick later (its
  computation delay, :class:`~hand_drake.control.hand_servo.HandServo`);
* the PUMA controller (``puma_controller``);
* the VAXstation (``supervisor``);
* the tactile arrays' and fingertip F/T sensors' electronics (``secondary_sensors``): they
  sample on a clock of their own at the supervisor's nominal period, and the VAXstation reads
  their latest frame at its own tick.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hand_drake.errors import require_finite_in_range
from hand_drake.params.rates import MachineClock

_CLOCK_STREAM = 0xC10C  # keeps the clocks' draw apart from every sensor's noise stream

# The machines in the order their (phase, rate error) pairs are drawn.
MACHINES = ("pc_at", "puma_controller", "supervisor", "secondary_sensors")


@dataclass(frozen=True)
class StationClocks:
    """Each periodic controller's and sensor's :class:`MachineClock` in one station."""

    hand_sensors: MachineClock
    hand_servo: MachineClock
    puma_controller: MachineClock
    supervisor: MachineClock
    secondary_sensors: MachineClock
    free_running: bool = False


def phase_locked_clocks(*, hand_servo_period_s: float, puma_controller_period_s: float,
                        supervisor_period_s: float) -> StationClocks:
    """Every clock on its exact nominal period from t = 0, the servo half a period after
    its sensors (the station's default schedule)."""
    return StationClocks(hand_sensors=MachineClock(hand_servo_period_s),
                         hand_servo=MachineClock(hand_servo_period_s, 0.5 * hand_servo_period_s),
                         puma_controller=MachineClock(puma_controller_period_s),
                         supervisor=MachineClock(supervisor_period_s),
                         secondary_sensors=MachineClock(supervisor_period_s))


def free_running_clocks(*, hand_servo_period_s: float, puma_controller_period_s: float, supervisor_period_s: float,
                        clock_rate_tolerance_ppm: float, seed: int) -> StationClocks:
    """Each machine's clock with a phase drawn uniformly in [0, its tick period) and a rate
    error uniformly in ± ``clock_rate_tolerance_ppm`` (ppm), from ``seed``."""
    tolerance = 1e-6 * require_finite_in_range("rates.clock_rate_tolerance_ppm", clock_rate_tolerance_ppm,
                                               0.0, 10000.0, unit="ppm")
    rng = np.random.default_rng([int(seed), _CLOCK_STREAM])
    periods = {"pc_at": hand_servo_period_s, "puma_controller": puma_controller_period_s,
               "supervisor": supervisor_period_s, "secondary_sensors": supervisor_period_s}
    clocks = {}
    for machine in MACHINES:
        phase_fraction, rate_error = float(rng.uniform(0.0, 1.0)), float(rng.uniform(-tolerance, tolerance))
        tick = periods[machine] * (1.0 + rate_error)
        clocks[machine] = MachineClock(periods[machine], phase_fraction * tick, rate_error)
    pc_at = clocks["pc_at"]
    servo_offset = (pc_at.offset_s + 0.5 * pc_at.tick_period_s) % pc_at.tick_period_s
    return StationClocks(hand_sensors=pc_at, hand_servo=MachineClock(pc_at.period_s, servo_offset, pc_at.rate_error),
                         puma_controller=clocks["puma_controller"], supervisor=clocks["supervisor"],
                         secondary_sensors=clocks["secondary_sensors"], free_running=True)


def station_clocks(rates, seed: int) -> StationClocks:
    """The clocks for a scenario's ``rates`` (a RatesConfig) and ``seed``."""
    periods = {"hand_servo_period_s": rates.hand_servo_period_s,
               "puma_controller_period_s": rates.puma_controller_period_s,
               "supervisor_period_s": rates.supervisor_period_s}
    if not rates.free_running:
        return phase_locked_clocks(**periods)
    return free_running_clocks(**periods, clock_rate_tolerance_ppm=rates.clock_rate_tolerance_ppm, seed=seed)
