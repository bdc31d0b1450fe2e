"""The 7 ms PUMA joint controller: unit behaviour of the LeafSystem, and closed-loop
behaviour with the simulated arm (SAP plant at 0.875 ms)."""

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

from hand_drake.control.puma_controller import PumaController
from hand_drake.control.puma_controller_params import DEFAULT_MOTION_LIMITS, PumaControllerParams
from hand_drake.control.trajectories import MotionLimits
from hand_drake.errors import InputError
from hand_drake.params.rates import Rates
from hand_drake.puma.model import make_puma_controller_plant
from hand_drake.puma.named_poses import named_pose
from hand_drake.station.arm_bench import build_arm_diagram

PERIOD_S = Rates().puma_controller_period_s
STEP_S = Rates().plant_time_step_s


@pytest.fixture(scope="module")
def controller_plant():
    return make_puma_controller_plant()


def lone_controller(controller_plant, q_measured, target, params=PumaControllerParams()):
    """The controller alone in a diagram, with fixed inputs."""
    builder = DiagramBuilder()
    controller = builder.AddSystem(PumaController(controller_plant, params))
    diagram = builder.Build()
    simulator = Simulator(diagram)
    context = controller.GetMyMutableContextFromRoot(simulator.get_mutable_context())
    controller.GetInputPort("state_measured").FixValue(context, np.r_[q_measured, np.zeros(6)])
    controller.GetInputPort("position_target").FixValue(context, target)
    simulator.Initialize()
    return simulator, controller, context


def output(controller, context, name):
    return controller.GetOutputPort(name).Eval(context).copy()


def test_initial_torque_is_the_gravity_compensation(controller_plant):
    q = named_pose("qs")
    _, controller, context = lone_controller(controller_plant, q, q)
    plant_context = controller_plant.CreateDefaultContext()
    controller_plant.SetPositions(plant_context, q)
    np.testing.assert_allclose(output(controller, context, "torque_commanded"),
                               -controller_plant.CalcGravityGeneralizedForces(plant_context), atol=1e-12)
    np.testing.assert_allclose(output(controller, context, "position_commanded"), q)
    assert output(controller, context, "target_reached")[0] == 0.0


def test_reference_moves_towards_a_target_clamped_into_the_joint_limits(controller_plant):
    q0 = named_pose("qz")
    target = q0.copy()
    target[4] = 3.0  # beyond joint 5's 100°
    # The measured state is fixed, so the arm's own panic checks (tracking error) would
    # trip and stop the reference; they are tested in test_panic.py.
    simulator, controller, context = lone_controller(controller_plant, q0, target,
                                                     PumaControllerParams(panic_limits=None))
    simulator.AdvanceTo(0.5)
    reference = output(controller, context, "position_commanded")
    assert 0.0 < reference[4] < np.radians(100.0)
    assert np.all(np.abs(output(controller, context, "velocity_commanded")) <= DEFAULT_MOTION_LIMITS.max_velocity)
    simulator.AdvanceTo(3.0)
    assert output(controller, context, "position_commanded")[4] == pytest.approx(np.radians(100.0))
    # The arm input never moved, so the target is not reached.
    assert output(controller, context, "target_reached")[0] == 0.0


def test_saturation_is_clamped_and_reported(controller_plant):
    q = named_pose("qz")  # holding qz needs 37.5 N·m at joint 2
    params = PumaControllerParams(torque_limit_Nm=(50.0, 20.0, 50.0, 10.0, 10.0, 10.0))
    simulator, controller, context = lone_controller(controller_plant, q, q, params)
    simulator.AdvanceTo(PERIOD_S)
    torque = output(controller, context, "torque_commanded")
    assert torque[1] == pytest.approx(20.0)
    np.testing.assert_array_equal(output(controller, context, "torque_saturated"), [0, 1, 0, 0, 0, 0])


def run_arm(q_initial, targets, duration_s, log_every_step=False):
    """Closed loop; ``targets`` is a list of (time, target). Returns per-tick samples."""
    arm = build_arm_diagram()
    simulator = Simulator(arm.diagram)
    context = simulator.get_mutable_context()
    arm.plant.SetPositions(arm.plant.GetMyMutableContextFromRoot(context), arm.model, q_initial)
    target_port = arm.diagram.GetInputPort("puma.position_target")
    target_port.FixValue(context, targets[0][1])
    simulator.Initialize()
    samples = []
    dt = STEP_S if log_every_step else PERIOD_S
    pending = list(targets[1:])
    for k in range(1, int(round(duration_s / dt)) + 1):
        if pending and k * dt >= pending[0][0] - 1e-12:
            target_port.FixValue(context, pending.pop(0)[1])
        simulator.AdvanceTo(k * dt)
        samples.append({name: arm.diagram.GetOutputPort(f"puma.{name}").Eval(context).copy()
                        for name in ("state_measured", "position_commanded", "velocity_commanded",
                                     "torque_commanded", "torque_saturated", "target_reached")})
    return samples


def test_arm_tracks_a_move_under_gravity():
    # qz → qs swings the loaded shoulder and elbow through 90° against gravity.
    target = named_pose("qs")
    samples = run_arm(named_pose("qz"), [(0.0, target)], 3.0)
    q = np.array([s["state_measured"][:6] for s in samples])
    reference = np.array([s["position_commanded"] for s in samples])
    # The reference read at tick k+1 is the one the controller aimed at q at tick k.
    tracking = np.abs(q[:-1] - reference[1:]).max()
    assert tracking < 2e-3  # rad; measured ≈ 0.9 mrad
    assert np.abs(q[-1] - target).max() < 1e-5  # rad
    assert samples[-1]["target_reached"][0] == 1.0
    assert not any(s["torque_saturated"].any() for s in samples)


def test_arm_holds_a_pose_under_gravity():
    q = named_pose("qn")
    samples = run_arm(q, [(0.0, q)], 1.0)
    deviation = max(np.abs(s["state_measured"][:6] - q).max() for s in samples)
    assert deviation < 1e-6  # rad


def test_target_changed_mid_motion_is_followed_smoothly():
    limits = DEFAULT_MOTION_LIMITS
    samples = run_arm(named_pose("qz"), [(0.0, named_pose("qr")), (0.7, named_pose("qn"))], 4.5)
    p = np.array([s["position_commanded"] for s in samples])
    v = np.array([s["velocity_commanded"] for s in samples])
    assert np.all(np.abs(np.diff(p, axis=0)) <= np.array(limits.max_velocity) * PERIOD_S + 1e-9)
    assert np.all(np.abs(np.diff(v, axis=0)) <= np.array(limits.max_acceleration) * PERIOD_S + 1e-9)
    # It was moving towards qr when the target changed ...
    assert 0.2 < p[int(0.7 / PERIOD_S), 1] < np.pi / 2 - 0.2
    # ... and ends on qn.
    np.testing.assert_allclose(samples[-1]["state_measured"][:6], named_pose("qn"), atol=1e-4)
    assert samples[-1]["target_reached"][0] == 1.0


def test_outputs_change_only_at_the_7_ms_ticks():
    samples = run_arm(named_pose("qz"), [(0.0, named_pose("qr"))], 0.1, log_every_step=True)
    steps_per_tick = int(round(PERIOD_S / STEP_S))
    torque = np.array([s["torque_commanded"] for s in samples])
    reference = np.array([s["position_commanded"] for s in samples])
    # samples[m] is read at (m+1)·h; the update at tick k·T shows from k·T + h on.
    changed = np.flatnonzero(np.any(np.diff(torque, axis=0) != 0, axis=1) | np.any(np.diff(reference, axis=0) != 0, axis=1)) + 1
    assert changed.size > 5
    assert np.all(changed % steps_per_tick == 0), changed


@pytest.mark.parametrize("overrides, match", [
    (dict(kp_Nm_per_rad=(1.0, -1.0, 1.0, 1.0, 1.0, 1.0)), "kp_Nm_per_rad"),
    (dict(kd_Nm_s_per_rad=(1.0, float("nan"), 1.0, 1.0, 1.0, 1.0)), "kd_Nm_s_per_rad"),
    (dict(kp_Nm_per_rad=(1.0, 1.0)), "kp_Nm_per_rad must have 6"),
    (dict(torque_limit_Nm=(0.0,) * 6), "torque_limit_Nm"),
    (dict(period_s=0.0), "period_s"),
    (dict(position_tolerance_rad=float("inf")), "position_tolerance_rad"),
    (dict(motion_limits=MotionLimits((1.0,), (1.0,), (1.0,))), "motion_limits"),
])
def test_bad_gains_and_limits_are_rejected(overrides, match):
    with pytest.raises(InputError, match=match):
        PumaControllerParams(**overrides)


def test_design_inertias_are_the_smallest_mass_matrix_diagonal(controller_plant):
    from hand_drake.control.puma_controller_params import DESIGN_INERTIA_KG_M2

    context = controller_plant.CreateDefaultContext()
    rng = np.random.default_rng(5)
    lower, upper = controller_plant.GetPositionLowerLimits(), controller_plant.GetPositionUpperLimits()
    smallest = np.full(6, np.inf)
    for _ in range(500):
        controller_plant.SetPositions(context, rng.uniform(lower, upper))
        smallest = np.minimum(smallest, np.diag(controller_plant.CalcMassMatrix(context)))
    # Sampling finds the minimum from above. Gains designed for more inertia than the
    # lightest configuration has would be too stiff there.
    np.testing.assert_allclose(DESIGN_INERTIA_KG_M2, smallest, rtol=0.02)
    assert np.all(np.array(DESIGN_INERTIA_KG_M2) <= smallest * 1.001)


def test_controller_plant_must_be_the_six_joint_arm():
    from pydrake.multibody.plant import MultibodyPlant

    plant = MultibodyPlant(0.0)
    plant.Finalize()
    with pytest.raises(InputError, match="6 positions"):
        PumaController(plant)


def test_controller_period_must_be_a_multiple_of_the_plant_step():
    with pytest.raises(InputError, match="multiple of the plant step"):
        build_arm_diagram(controller_params=PumaControllerParams(period_s=0.005))
