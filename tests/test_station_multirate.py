"""The station's discrete systems fire only at their own rates (App. C, Fig. 27): sensors
sample every 1.75 ms (tactile arrays and fingertip F/T every supervisor period), the hand
servo computes every 1.75 ms, the PUMA controller every 7 ms, the supervisor every 28 ms.

Event times are logged from the simulation itself: every hand_drake system does its work in
an ``_update`` callback (and the hand's drives-and-sensors system its sensors' sampling in
``_sample``), which the test wraps to record the context time of each call.
Phases: the sensors, the PUMA controller and the supervisor fire at whole multiples of their
periods; the hand servo fires half a period after its encoders sample (its computation
delay, one plant step: HandServo docstring), and the drives half a plant step after each
plant step (the breakaway clutch's wheel loop, breakaway_clutch docstring). Free-running
(``rates: {free_running: true}``), each machine fires on its own seeded clock instead
(hand_drake/station/clocks.py): the same schedule with each clock's phase and tick period.
"""

from collections import defaultdict
from contextlib import contextmanager

import numpy as np
import pytest
from pydrake.systems.framework import EventStatus

from hand_drake.benchmarks.profile import callback_name, wrapped_updates
from hand_drake.station.builder import build_station
from hand_drake.station.clocks import station_clocks
from hand_drake.station.scenario import Scenario, scenario_from_data

DURATION_S = 0.2


@contextmanager
def logged_update_times():
    """While active, every ``_update`` of the station's systems appends the simulated time
    (s) of its call to the yielded {system name: [t, ...]}."""
    times = defaultdict(list)

    def wrap(original):
        def logged(self, context, *args, **kwargs):
            times[callback_name(self, original)].append(context.get_time())
            return original(self, context, *args, **kwargs)
        return logged

    with wrapped_updates(wrap):
        yield times


def _expected_schedule(scenario, clocks=None):
    """{system name prefix: (period s, phase s)} of the default station, or of one built
    with ``clocks`` (a StationClocks)."""
    r, h = scenario.rates, scenario.plant.time_step_s
    if clocks is not None:
        def tick(name):
            clock = getattr(clocks, name)
            return clock.tick_period_s, clock.offset_s
        return {"hand_drives_and_sensors sample": tick("hand_sensors"), "hand_servo": tick("hand_servo"),
                "hand_drives_and_sensors": (h, h / 2.0), "puma_controller": tick("puma_controller"),
                "supervisor": tick("supervisor"), "_tactile": tick("secondary_sensors"),
                "_tip_ft": tick("secondary_sensors"), "contact_digester": tick("secondary_sensors")}
    servo, arm, supervisor = r.hand_servo_period_s, r.puma_controller_period_s, r.supervisor_period_s
    return {"hand_drives_and_sensors sample": (servo, 0.0),  # the encoders, potentiometers, tendon sensors
            "hand_servo": (servo, servo / 2.0), "hand_drives_and_sensors": (h, h / 2.0), "puma_controller": (arm, 0.0),
            "supervisor": (supervisor, 0.0), "_tactile": (supervisor, 0.0), "_tip_ft": (supervisor, 0.0),
            # Not an event: the sensors' contact digest, computed when they sample.
            "contact_digester": (supervisor, 0.0)}


def _schedule_of(name, schedule):
    if name in schedule:
        return schedule[name]
    matches = [v for prefix, v in schedule.items() if name.startswith(prefix) or name.endswith(prefix)]
    assert len(matches) == 1, f"no expected rate for system {name!r}"
    return matches[0]


@pytest.mark.parametrize("supervisor_period_s, free_running, seed",
                         [(0.028, False, 0), (0.014, False, 0), (0.028, True, 0), (0.014, True, 5)])
def test_every_discrete_event_fires_on_its_own_period(supervisor_period_s, free_running, seed):
    scenario = scenario_from_data({"seed": seed, "rates": {"supervisor_period_s": supervisor_period_s,
                                                           "free_running": free_running}})
    with logged_update_times() as times:
        station = build_station(scenario)
        simulator = station.create_simulator()
        simulator.AdvanceTo(DURATION_S)
    schedule = _expected_schedule(scenario, station.clocks if free_running else None)
    assert {"hand_servo", "puma_controller", "supervisor", "hand_drives_and_sensors",
            "hand_drives_and_sensors sample"} <= set(times)
    for name, logged in times.items():
        period, phase = _schedule_of(name, schedule)
        t = np.array([x for x in logged if x > 0.0])  # initialisation events aside
        expected = phase + period * np.arange(1, round((DURATION_S - phase) / period) + 1)
        expected = expected[expected <= DURATION_S + 1e-9]
        # Every period exactly once (a drive may update once more at the end of the run).
        assert len(t) >= len(expected) - 1, f"{name}: {len(t)} events, expected {len(expected)}"
        k = (t - phase) / period
        np.testing.assert_allclose(k, np.round(k), atol=1e-6, err_msg=f"{name} fired off its period")
        assert len(np.unique(np.round(k))) == len(k), f"{name} fired twice in one period"


def change_times(scenario, ports, duration_s):
    """Simulates ``duration_s`` and returns, per exported port, the times at which its value
    changed. The simulator's monitor runs at the end of each step, before that instant's
    discrete updates: a new value it sees was written by the updates at the step's start."""
    station = build_station(scenario)
    simulator = station.create_simulator()
    diagram = station.diagram
    last, changes, step_start = {}, {name: [] for name in ports}, [0.0]

    def monitor(root_context):
        for name in ports:
            value = diagram.GetOutputPort(name).Eval(root_context).copy()
            if name in last and not np.array_equal(value, last[name]):
                changes[name].append(step_start[0])
            last[name] = value
        step_start[0] = root_context.get_time()
        return EventStatus.Succeeded()

    simulator.set_monitor(monitor)
    simulator.AdvanceTo(duration_s)
    return changes


@pytest.mark.parametrize("free_running", [False, True])
def test_controller_outputs_change_only_at_their_own_rates(free_running):
    scenario = scenario_from_data({"seed": 2, "rates": {"free_running": free_running}})
    clocks = station_clocks(scenario.rates, scenario.seed)
    ports = {"hand.motor_torque_commanded": clocks.hand_servo, "puma.torque_commanded": clocks.puma_controller,
             "supervisor.servo_setpoint": clocks.supervisor}
    if not free_running:  # the station's phase-locked schedule, as the thesis' rates give it
        r = scenario.rates
        assert {name: (c.tick_period_s, c.offset_s) for name, c in ports.items()} == {
            "hand.motor_torque_commanded": (r.hand_servo_period_s, r.hand_servo_period_s / 2.0),
            "puma.torque_commanded": (r.puma_controller_period_s, 0.0),
            "supervisor.servo_setpoint": (r.supervisor_period_s, 0.0)}
    ports = {name: (c.tick_period_s, c.offset_s) for name, c in ports.items()}
    changes = change_times(scenario, list(ports), 0.5)
    for name, (period, phase) in ports.items():
        assert changes[name], f"{name} never changed in 0.5 s"
        k = (np.array(changes[name]) - phase) / period
        np.testing.assert_allclose(k, np.round(k), atol=1e-6, err_msg=name)


def test_default_scenario_rates_are_the_thesis_rates():
    r = Scenario().rates
    assert (r.hand_servo_period_s, r.puma_controller_period_s, r.supervisor_period_s) == (0.00175, 0.007, 0.028)
