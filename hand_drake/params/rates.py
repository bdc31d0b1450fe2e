"""Controller rates of the GRASP Lab set-up (App. C, Fig. 27), the plant step, and the
clocks of the machines that run them.

"because the Puma controller runs at a 7 ms interrupt rate, it is convenient to run the
PC/AT and the VAXstation at a multiple of this: currently, the VAXen run at 28 ms and the
PC/AT at 1.75 ms. It is estimated that the interrupt rate on the VAXstation will be
increased to 14 or 7 ms." (App. C)

"There is no need to synchronize machines, because all communication is buffered or DMA"
(App. C): each machine's interrupt comes from its own clock, with a phase of its own and a
rate that differs from the nominal by its crystal's error (:class:`MachineClock`).
"""

from dataclasses import dataclass

from hand_drake.units import MS


@dataclass(frozen=True)
class Rates:
    puma_controller_period_s: float = 7.0 * MS  # App. C
    supervisor_period_s: float = 28.0 * MS  # App. C (may become 14 or 7 ms)
    hand_servo_period_s: float = 1.75 * MS  # App. C
    # Choice: divides 1.75, 7 and 28 ms, so every controller reads state on a plant step.
    plant_time_step_s: float = 0.875 * MS
    # Choice: the bound of a machine's clock-rate error, 100 ppm: a quartz crystal's
    # calibration tolerance at 25 °C (±30–50 ppm for the common HC-49/U parts of the
    # period's PC boards) plus its drift over 0–70 °C (±30–50 ppm). App. C gives none;
    # the PC/AT's 8254 timer, the VAXstation's interval clock and the PUMA controller's
    # 7 ms interrupt each count their own crystal.
    clock_rate_tolerance_ppm: float = 100.0


@dataclass(frozen=True)
class MachineClock:
    """When one machine's periodic interrupt fires: at ``offset_s + k · tick_period_s``
    (k = 0, 1, ...).

    ``period_s`` is the nominal period (s) the machine's program believes it runs at and
    computes with (its trajectories, integrals and timers); ``rate_error`` the fractional
    error of its clock, so the ticks come every ``period_s · (1 + rate_error)``;
    ``offset_s`` (s, ≥ 0) the first tick. ``MachineClock(T)`` is a clock exactly on the
    nominal period from t = 0."""

    period_s: float
    offset_s: float = 0.0
    rate_error: float = 0.0

    @property
    def tick_period_s(self) -> float:
        """The true interval between ticks, s."""
        return self.period_s * (1.0 + self.rate_error)

    def sample_index(self, time_s: float) -> int:
        """The index k of the tick at ``time_s`` (s), for seeding per-sample noise; 0 for a
        sample taken before the first tick (the initial reading at t = 0)."""
        return max(0, round((time_s - self.offset_s) / self.tick_period_s))
