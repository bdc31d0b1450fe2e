"""Faults: each is wired into the station through the scenario, and a
grasp episode with it survives and reports: no exception, no NaN anywhere in the report, no
hang (the program finishes before ``max_sim_time_s``), a failure with its reason, and the
arm at rest afterwards."""

import json

import numpy as np
import pytest

from hand_drake.campaign.trial import non_finite_fields
from hand_drake.control.panic import PanicCause, panic_side
from hand_drake.errors import InputError
from hand_drake.episode.runner import run_episode
from hand_drake.station.faults import EncoderNoise, ObjectKnock
from hand_drake.station.scenario import scenario_from_data

MAX_SIM_TIME_S = 30.0


def _episode(data):
    data = dict(data, max_sim_time_s=MAX_SIM_TIME_S)
    data.setdefault("program", {}).setdefault("max_attempts", 1)
    return run_episode(scenario_from_data(data))


def _assert_survived_and_reported(result):
    report = result.report
    assert non_finite_fields(report) == []
    json.dumps(report, allow_nan=False, default=lambda o: o.tolist())
    assert report["sim_time_s"] < MAX_SIM_TIME_S - 1.0, "the program did not finish"
    assert report["success"] is False and report["failure_reason"]
    # The failed grasp stopped the arm: one more simulated second, and its reference is at
    # rest and so is the arm (to 0.01 rad/s: pressed on the table, SAP's regularised
    # friction lets the fingertips creep by millimetres per second).
    station, simulator = result.station, result.simulator
    simulator.AdvanceTo(simulator.get_context().get_time() + 1.0)
    context = simulator.get_context()
    assert np.abs(station.diagram.GetOutputPort("puma.velocity_commanded").Eval(context)).max() == 0.0
    plant_context = station.plant.GetMyContextFromRoot(context)
    assert np.abs(station.plant.GetVelocities(plant_context, station.puma)).max() < 0.01
    return report


def test_a_weak_motor_is_found_by_the_reset_and_the_grasp_aborts():
    # App. B: τ_break is set by the torque the motor holds against the open stops, so
    # motors at 30 % of their commanded torque leave the clutches at 30 % of the target.
    result = _episode({"faults": {"motor_torque_fraction": 0.3}})
    report = _assert_survived_and_reported(result)
    assert report["failure_reason"].startswith("reset failed: breakaway torques [0.24, 0.24, 0.24] N·m did not "
                                               "reach 0.800 N·m")
    assert [p["name"] for p in report["primitives"]] == ["plan", "reset"]


def test_an_arm_move_into_the_table_trips_the_panic_line():
    # With nothing on the table and the palm array dead (so the reach cannot stop on
    # touching the table), a program whose reach may go 35 cm drives the palm (facing down,
    # spherical mode) on into the table. The PUMA controller trips on its tracking error
    # and the arm brakes to rest.
    result = _episode({"object": {"present": False}, "hand": {"mode": "spherical"},
                       "faults": {"tactile_dead": True},
                       "program": {"steps": [{"primitive": "reset"}, {"primitive": "approach"},
                                             {"primitive": "reach", "params": {"max_distance_m": 0.35}}]}})
    report = _assert_survived_and_reported(result)
    assert report["failure_reason"].startswith("panic line tripped: arm:")
    context = result.simulator.get_context()
    cause = int(result.station.diagram.GetOutputPort("puma.panic_cause").Eval(context)[0])
    assert panic_side(cause) == "arm" and cause in (PanicCause.ARM_TRACKING_ERROR, PanicCause.ARM_TORQUE_SATURATED)
    plant = result.station.plant
    plant_context = plant.GetMyContextFromRoot(context)
    hand_bodies = set(plant.GetBodyIndices(result.station.hand.model_instance))
    contacts = plant.get_contact_results_output_port().Eval(plant_context)
    world = plant.world_body().index()
    touching = [i for i in range(contacts.num_point_pair_contacts())
                if {contacts.point_pair_contact_info(i).bodyA_index(),
                    contacts.point_pair_contact_info(i).bodyB_index()} & hand_bodies
                and world in {contacts.point_pair_contact_info(i).bodyA_index(),
                              contacts.point_pair_contact_info(i).bodyB_index()}]
    assert touching, "the hand should rest on the table it was driven into"


@pytest.mark.slow
def test_a_dead_palm_array_is_grasped_round_where_the_object_must_stand():
    """The palm never senses the can: the reach ends 2 cm short of its estimated centre and
    the fingers wrap it there; Eq. 6 needs the palm's contact, friction holds it."""
    report = _episode({"faults": {"tactile_dead": True}}).report
    assert non_finite_fields(report) == []
    reach = [p for p in report["primitives"] if p["name"] == "reach"][0]
    assert reach["detail"].startswith("no palm contact by")
    assert report["success"], report["failure_reason"]
    assert report["closure"]["method"] == "eq6+lp"


@pytest.mark.slow
def test_encoder_noise_is_survived():
    """Two counts (σ) of encoder noise: the servo still holds the fingers, resets the
    clutches and closes them; the default grasp is held at its single attempt."""
    result = _episode({"faults": {"encoder_noise_counts": 2.0}})
    report = result.report
    assert non_finite_fields(report) == []
    assert report["success"], report["failure_reason"]
    assert [p["name"] for p in report["primitives"][:2]] == ["plan", "reset"]
    # The noise reaches the servo and the supervisor: the exported reading is off the
    # encoders' own by whole counts.
    station, context = result.station, result.simulator.get_context()
    noisy = station.diagram.GetOutputPort("hand.motor_position_measured").Eval(context)
    encoders = station.hand_systems.encoders
    true = encoders.GetOutputPort("motor_position_measured").Eval(encoders.GetMyContextFromRoot(context))
    counts = (noisy - true) / encoders.rad_per_count
    assert np.allclose(counts, np.round(counts), atol=1e-6)


@pytest.mark.slow
def test_an_object_too_slippery_to_lift_is_a_slip_during_the_lift():
    # μ = 0.003 (wet soap): the fingers wrap and squeeze it, but it slides out as the arm
    # lifts. The program lifts without the closure test (which is frictionless, ch. 5,
    # and so cannot tell a slippery object from a grippy one).
    steps = [{"primitive": "reset"}, {"primitive": "approach"}, {"primitive": "reach"}, {"primitive": "flex"},
             {"primitive": "squeeze", "params": {"tendon_torque_Nm": 1.2}},
             {"primitive": "retract", "params": {"direction": "up", "distance_m": 0.12}},
             {"primitive": "hold", "params": {"duration_s": 1.0}}, {"primitive": "finish"}]
    result = _episode({"object": {"friction": 0.003}, "program": {"steps": steps}})
    report = _assert_survived_and_reported(result)
    assert report["failure_reason"].startswith("retract failed: object slipped")
    assert report["object_slip_m"] > 0.005 and report["lift_height_m"] < 0.10


@pytest.mark.slow
def test_an_object_knocked_away_mid_flex_fails_the_flex():
    # Flex runs from about 5.4 s to 6.4 s in the default grasp; the knock comes at 5.55 s,
    # before the fingers have wrapped (once they have, the grip shrugs a 1 N·s knock off).
    result = _episode({"faults": {"knock_object_at_s": 5.55}})
    report = _assert_survived_and_reported(result)
    flex = [p for p in report["primitives"] if p["name"] == "flex"]
    assert flex and flex[0]["t_start"] < 5.55 < flex[0]["t_end"] and flex[0]["outcome"] == "failure"
    assert report["failure_reason"] == "next_approach failed: no stable grasp in 1 attempts"


def test_every_fault_is_spliced_into_the_station():
    from hand_drake.station.builder import build_station

    station = build_station(scenario_from_data({"faults": {
        "tactile_dead": True, "encoder_noise_counts": 1.0, "motor_torque_fraction": 0.5, "weak_motors": ["thumb"],
        "knock_object_at_s": 0.01}}))
    assert set(station.faults) == {"tactile_dead.contact_detected", "tactile_dead.normal_force",
                                   "tactile_dead.center_of_pressure", "encoder_noise", "weak_motors", "knock_object"}
    simulator = station.create_simulator()
    simulator.AdvanceTo(0.05)
    context = simulator.get_context()
    weak = station.faults["weak_motors"]
    commanded = weak.get_input_port().Eval(weak.GetMyContextFromRoot(context))
    applied = weak.get_output_port().Eval(weak.GetMyContextFromRoot(context))
    assert np.allclose(applied, commanded * [0.5, 1.0, 1.0, 1.0])
    supervisor_context = station.supervisor.GetMyContextFromRoot(context)
    assert station.supervisor.GetInputPort("hand_palm_tactile.contact_detected").Eval(supervisor_context)[0] == 0.0
    # The knocked object moved: 1 N·s on 0.21 kg along W y.
    plant_context = station.plant.GetMyContextFromRoot(context)
    v = station.plant.EvalBodySpatialVelocityInWorld(plant_context, station.object_body).translational()
    assert abs(v[1]) > 1.0


def test_encoder_noise_is_whole_counts_seeded_and_of_the_given_size():
    from pydrake.systems.framework import BasicVector

    noise = EncoderNoise(4, rad_per_count=2 * np.pi / 4000, noise_std_counts=3.0, period_s=0.00175, seed=5)
    context = noise.CreateDefaultContext()
    noise.get_input_port().FixValue(context, BasicVector(np.full(4, 0.1)))
    samples = np.array([noise.noise_counts(k * 0.00175) for k in range(4000)])
    assert np.array_equal(samples, np.round(samples))
    assert samples.std() == pytest.approx(3.0, rel=0.05) and abs(samples.mean()) < 0.2
    again = EncoderNoise(4, rad_per_count=2 * np.pi / 4000, noise_std_counts=3.0, period_s=0.00175, seed=5)
    assert np.array_equal(again.noise_counts(0.7), noise.noise_counts(0.7))
    context.SetTime(0.7)
    reading = noise.get_output_port().Eval(context)
    assert np.allclose(reading, 0.1 + noise.noise_counts(0.7) * 2 * np.pi / 4000)


def test_every_servo_tick_reads_its_own_encoder_noise_sample():
    """The servo reads half a period after each plant step: consecutive ticks must not
    share a sample (round-half-to-even paired them), and readers at one time agree."""
    period = 0.00175
    noise = EncoderNoise(4, rad_per_count=2 * np.pi / 4000, noise_std_counts=3.0, period_s=period, seed=5)
    ticks = [noise.noise_counts((k + 0.5) * period) for k in range(200)]
    repeats = sum(np.array_equal(a, b) for a, b in zip(ticks, ticks[1:]))
    assert repeats <= 2  # chance only: P(4 equal whole-count draws) is tiny
    assert np.array_equal(noise.noise_counts(16 * period), noise.noise_counts(16 * period * (1 + 1e-12)))


def test_the_knock_delivers_its_impulse_in_its_window_only():
    from pydrake.multibody.tree import BodyIndex
    from pydrake.systems.analysis import Simulator

    knock = ObjectKnock(BodyIndex(3), impulse_Ns=[0.0, 1.0, 0.5], start_s=0.014, duration_s=0.007)
    simulator = Simulator(knock)
    step = 0.000875
    impulse, on_steps = np.zeros(3), []
    for k in range(60):
        simulator.AdvanceTo((k + 0.5) * step)  # mid-step: the force the plant uses for step k
        forces = knock.get_output_port().Eval(simulator.get_context())
        if forces:
            assert len(forces) == 1 and forces[0].body_index == BodyIndex(3)
            impulse += forces[0].F_Bq_W.translational() * step
            on_steps.append(k)
    assert on_steps == list(range(16, 24))  # 14 ms to 21 ms
    assert np.allclose(impulse, [0.0, 1.0, 0.5])


@pytest.mark.parametrize("faults, message", [
    ({"encoder_noise_counts": -1}, r"faults\.encoder_noise_counts must be in \[0, 1000\] counts"),
    ({"motor_torque_fraction": 1.5}, r"faults\.motor_torque_fraction must be in \[0, 1\]"),
    ({"weak_motors": ["pinky"]}, r"faults\.weak_motors: 'pinky' is not one of thumb, finger_a, finger_b, palm"),
    ({"knock_impulse_Ns": [0, 20, 0]}, r"faults\.knock_impulse_Ns\[1\] must be in \[-10, 10\] N·s"),
    ({"tactile_dead": "yes"}, r"faults\.tactile_dead must be true or false"),
])
def test_bad_faults_name_the_field(faults, message):
    with pytest.raises(InputError, match=message):
        scenario_from_data({"faults": faults})
