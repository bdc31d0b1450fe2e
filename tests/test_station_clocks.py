"""The machines' clocks (App. C, Fig. 27; hand_drake/station/clocks.py): phase-locked by
default, free-running with ``rates: {free_running: true}`` (seeded phases within each
period, seeded clock-rate errors within the crystal tolerance), and the built station's
systems tick on them, the supervisor's commands passing through buffers."""

import pytest
from pydrake.systems.framework import EventStatus

from hand_drake.params.rates import MachineClock, Rates
from hand_drake.station.builder import build_station
from hand_drake.station.clocks import free_running_clocks, station_clocks
from hand_drake.station.scenario import Scenario, scenario_from_data

CLOCKS = ("hand_sensors", "hand_servo", "puma_controller", "supervisor", "secondary_sensors")
TOLERANCE_PPM = Rates().clock_rate_tolerance_ppm


def free(seed=0, **rates):
    return scenario_from_data({"seed": seed, "rates": {"free_running": True, **rates}})


def test_a_clock_ticks_from_its_offset_every_period_times_its_rate_error():
    clock = MachineClock(0.007, offset_s=0.002, rate_error=1e-4)
    assert clock.tick_period_s == pytest.approx(0.0070007, rel=1e-12)
    assert [clock.sample_index(0.002 + k * clock.tick_period_s) for k in (0, 1, 500)] == [0, 1, 500]
    assert clock.sample_index(0.0) == 0  # the initial reading, before the first tick
    assert MachineClock(0.00175).sample_index(0.0035) == round(0.0035 / 0.00175)  # phase-locked: as before


def test_phase_locked_clocks_are_the_nominal_periods_from_zero_with_the_servo_half_a_period_late():
    r = Scenario().rates
    c = station_clocks(r, seed=5)
    assert not c.free_running
    assert c.hand_sensors == MachineClock(r.hand_servo_period_s)
    assert c.hand_servo == MachineClock(r.hand_servo_period_s, 0.5 * r.hand_servo_period_s)
    assert c.puma_controller == MachineClock(r.puma_controller_period_s)
    assert c.supervisor == c.secondary_sensors == MachineClock(r.supervisor_period_s)


@pytest.mark.parametrize("seed", [0, 1, 2, 3, 4])
def test_free_running_clocks_are_seeded_within_their_periods_and_tolerance(seed):
    s = free(seed)
    c = station_clocks(s.rates, s.seed)
    assert c.free_running
    nominal = {"hand_sensors": s.rates.hand_servo_period_s, "hand_servo": s.rates.hand_servo_period_s,
               "puma_controller": s.rates.puma_controller_period_s, "supervisor": s.rates.supervisor_period_s,
               "secondary_sensors": s.rates.supervisor_period_s}
    for name in CLOCKS:
        clock = getattr(c, name)
        assert clock.period_s == nominal[name], name
        assert 0.0 <= clock.offset_s < clock.tick_period_s, name
        assert 0.0 < abs(clock.rate_error) <= TOLERANCE_PPM * 1e-6, name
    # The PC/AT runs its servo half a tick after it samples its sensors, on the same crystal.
    pc_at = c.hand_sensors
    assert c.hand_servo.rate_error == pc_at.rate_error
    assert (c.hand_servo.offset_s - pc_at.offset_s) % pc_at.tick_period_s == pytest.approx(0.5 * pc_at.tick_period_s)
    # The same seed gives the same clocks; the machines' phases differ from one another.
    assert station_clocks(s.rates, s.seed) == c
    assert len({round(getattr(c, n).offset_s / getattr(c, n).tick_period_s, 9) for n in CLOCKS}) == len(CLOCKS)


def test_free_running_clocks_differ_per_seed_and_follow_the_tolerance():
    draws = [station_clocks(free(seed).rates, seed) for seed in range(6)]
    for name in CLOCKS:
        assert len({getattr(c, name) for c in draws}) == len(draws), f"{name} repeats across seeds"
    zero = free_running_clocks(hand_servo_period_s=0.00175, puma_controller_period_s=0.007,
                               supervisor_period_s=0.028, clock_rate_tolerance_ppm=0.0, seed=3)
    assert all(getattr(zero, n).rate_error == 0.0 for n in CLOCKS)
    wide = station_clocks(free(3, clock_rate_tolerance_ppm=5000.0).rates, 3)
    assert max(abs(getattr(wide, n).rate_error) for n in CLOCKS) > TOLERANCE_PPM * 1e-6


def _periodic(system):
    event = system.GetUniquePeriodicDiscreteUpdateAttribute()
    return event.period_sec(), event.offset_sec()


@pytest.mark.parametrize("seed", [0, 7])
def test_the_built_station_ticks_each_machine_on_its_clock_and_buffers_the_commands(seed):
    station = build_station(free(seed))
    c = station.clocks
    assert c == station_clocks(station.scenario.rates, seed)
    tick = {name: (getattr(c, name).tick_period_s, getattr(c, name).offset_s) for name in CLOCKS}
    hs = station.hand_systems
    # The primary sensors sample inside the hand's drives-and-sensors system, whose other
    # periodic event is the drives' (tests/test_station_multirate.py times both events).
    assert hs.drives_and_sensors.sensor_clock == c.hand_sensors
    assert _periodic(hs.servo) == tick["hand_servo"]
    assert _periodic(station.puma_controller) == tick["puma_controller"]
    assert station.supervisor.clock == c.supervisor
    for sensor in station.sensors.values():
        assert _periodic(sensor) == tick["secondary_sensors"], sensor.get_name()
    # The servo's commands pass through buffers latched on the servo's own clock (the
    # arm's, an abstract-valued hold, is timed by the next test).
    assert set(station.buffers) == {"arm_command", "servo_mode", "servo_setpoint"}
    assert _periodic(station.buffers["servo_mode"]) == _periodic(station.buffers["servo_setpoint"]) == tick["hand_servo"]


def test_a_command_reaches_its_receiver_at_the_receiver_s_next_tick_through_the_buffer():
    """The supervisor writes a new command at its tick; the buffer takes it at the
    receiver's first tick after that (the receiver, updating at that instant, reads it at
    its next tick: one buffer later)."""
    station = build_station(free(seed=3))
    simulator = station.create_simulator()
    root = simulator.get_context()
    receivers = {"arm_command": station.clocks.puma_controller, "servo_mode": station.clocks.hand_servo,
                 "servo_setpoint": station.clocks.hand_servo}
    supervisor_block = station.blocks["supervisor"]
    last, changed, step_start = {}, {}, [0.0]

    def values():
        out = {}
        for signal, buffer in station.buffers.items():
            held = buffer.get_output_port().Eval(buffer.GetMyContextFromRoot(root))
            written = supervisor_block.GetOutputPort(signal).Eval(supervisor_block.GetMyContextFromRoot(root))
            out[signal] = (written, held) if signal == "arm_command" else (tuple(written), tuple(held))
        return out

    def monitor(context):
        for signal, (written, held) in values().items():
            if signal in last:
                for k, (now, before) in enumerate(zip((written, held), last[signal])):
                    if now != before and (signal, k) not in changed:
                        changed[(signal, k)] = step_start[0]  # written by that step's start's updates
            last[signal] = (written, held)
        step_start[0] = context.get_time()
        return EventStatus.Succeeded()

    simulator.set_monitor(monitor)
    simulator.AdvanceTo(0.25)
    for signal, clock in receivers.items():
        assert (signal, 0) in changed and (signal, 1) in changed, f"{signal} did not change in 0.25 s: {changed}"
        written, held = changed[(signal, 0)], changed[(signal, 1)]
        k = (held - clock.offset_s) / clock.tick_period_s
        assert k == pytest.approx(round(k), abs=1e-6), f"{signal}: buffer latched off the receiver's tick"
        assert 0.0 < held - written <= clock.tick_period_s + 1e-9, (signal, written, held)


@pytest.mark.parametrize("data", [{}, {"rates": {"free_running": True}}], ids=["phase-locked", "free-running"])
def test_no_machine_reads_another_machine_s_value_of_the_same_tick(data):
    """Every connection between the station's blocks leaves its source from state (no
    direct feedthrough), so a receiver reads the latest value its sender wrote before."""
    station = build_station(scenario_from_data(data))
    crossings = 0
    for (destination, _), (source, j) in station.diagram.connection_map().items():
        if source.get_name() == "scene_graph":  # the plant's geometry queries: physics, not a machine
            continue
        crossings += 1
        assert not source.HasDirectFeedthrough(j), \
            f"{source.get_name()}.{source.get_output_port(j).get_name()} → {destination.get_name()} is direct feedthrough"
    assert crossings > 50
    assert bool(station.buffers) == bool(data)
