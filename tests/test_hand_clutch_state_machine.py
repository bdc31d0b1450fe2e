"""The finger drive's clutch state machine on its own (ch. 4 "Function", Eq. 1; App. B):
breakaway at τ_break, slip, re-coupling, rewind, reset and the breakaway settling, with no
Drake simulation.

The plant is stood in for by :class:`ToyFinger`: each joint massless, held to its worm
wheel by the same PD lock as the plant's (implicit in the joint's velocity, like SAP's),
against a linear-spring object (a compliant pad) and rigid stops. The worm torque the drive
measures is then exactly the object's spring torque, so the tests can check the drive's
statics against the thesis' Eq. 1 directly.
"""

import math
from dataclasses import replace

import pytest

from hand_drake.hand.clutch_state_machine import (
    ENGAGED, REWINDING, SLIPPING, ClutchDriveConstants, clutch_state_at_rest, step_clutch_drive)
from hand_drake.params.upenn_hand import UPennHandParams
from hand_drake.units import DEG

P = UPennHandParams()
H = 0.875e-3  # the plant step, s
TAU_BREAK = 0.8  # N·m
PAD_STIFFNESS = 200.0  # N·m/rad about the joint: a compliant pad, as the tactile arrays are
# The settling's own tolerance (module docstring): τ1 within 0.5 % of τ_break.
SETTLED = 0.005


def constants(eta=1.0, params=P):
    return ClutchDriveConstants.from_params(params, H, eta, params.breakaway.calibration_k)


class ToyFinger:
    """Two massless joints on the PD lock (stiffness Kp, damping Kd) of the drive's wheels:
    Kp (w − q) + Kd (ẇ − q̇) = k (q − q_object) when pressed on the object (0 when free), with
    q̇ = (q − q_before) / h, and rigid stops at the joint limits."""

    def __init__(self, c, q1, q2, object1=None, object2=None, stiffness=PAD_STIFFNESS):
        self.c = c
        self.q = [q1, q2]
        self.objects = [object1, object2]
        self.stiffness = stiffness

    def step(self, s):
        """The joint state (q1, q2, v1, v2) at the end of a plant step under wheel command
        ``s`` (rad, rad/s)."""
        c = self.c
        lock = ((s.w1, s.w1_dot, c.kp1, c.kd1, c.q1_open, c.q1_closed),
                (s.w2, s.w2_dot, c.kp2, c.kd2, c.q2_open, c.q2_closed))
        v = [0.0, 0.0]
        for i, (w, w_dot, kp, kd, q_open, q_closed) in enumerate(lock):
            before = self.q[i]
            force, compliance = kp * w + kd * w_dot + kd * before / H, kp + kd / H
            q = force / compliance
            obstacle = self.objects[i]
            if obstacle is not None and q > obstacle:
                q = (force + self.stiffness * obstacle) / (compliance + self.stiffness)
            q = min(q_closed, max(q_open, q))
            v[i] = (q - before) / H
            self.q[i] = q
        return self.q[0], self.q[1], v[0], v[1]


def run(c, s, finger, torque, steps):
    """``steps`` updates at motor torque ``torque`` (N·m, or a function of the step index);
    returns the final state and the per-step history of (joint state, new drive state,
    (τ1, τ2) over the step)."""
    history = []
    for n in range(steps):
        joints = finger.step(s)
        s, tau1, tau2 = step_clutch_drive(c, s, *joints, torque(n) if callable(torque) else torque)
        history.append((joints, s, (tau1, tau2)))
    return s, history


def at_rest(c, q1, q2, tau_break=TAU_BREAK):
    """The drive at rest with its wheels at (q1, q2) rad: θ = G2 (q2 − q2_open) and the
    memory s = θ/G1 − (q1 − q1_open) ≥ 0."""
    theta = c.g2 * (q2 - c.q2_open)
    slip = theta / c.g1 - (q1 - c.q1_open)
    assert slip >= 0.0, "a pose the clutch can reach"
    return clutch_state_at_rest(q1, q2, theta, slip, tau_break)


def open_finger(c, tau_break=TAU_BREAK):
    return at_rest(c, c.q1_open, c.q2_open, tau_break)


def close_on_peg(c, steps=400, torque=0.02):
    """Closes from open at ``torque`` with an object at q1 = 0 (joint 1 only): breakaway."""
    finger = ToyFinger(c, c.q1_open, c.q2_open, object1=0.0)
    s, history = run(c, open_finger(c), finger, torque, steps)
    return s, finger, history


def test_free_closing_turns_the_joints_at_the_gear_ratios():
    c = constants()
    s, history = run(c, open_finger(c), ToyFinger(c, c.q1_open, c.q2_open), 0.02, 200)
    assert all(state.mode == ENGAGED for _, state, _ in history)
    (q1, q2, _, _), _, _ = history[-1]
    assert q2 - c.q2_open > 20 * DEG
    # Free closing: Δq1 = θ/G1, Δq2 = θ/G2 (to the lock's lag, under 0.1 %).
    assert (q1 - c.q1_open) / (q2 - c.q2_open) == pytest.approx(c.g2 / c.g1, rel=1e-3)
    assert s.w1 - c.q1_open == pytest.approx(s.theta / c.g1, rel=1e-12)
    assert s.w2 - c.q2_open == pytest.approx(s.theta / c.g2, rel=1e-12)
    assert s.slip == 0.0


def test_breakaway_happens_on_the_first_update_tau1_exceeds_tau_break():
    c = constants()
    _, _, history = close_on_peg(c)
    modes = [state.mode for _, state, _ in history]
    first = modes.index(SLIPPING)
    assert all(m == ENGAGED for m in modes[:first])
    assert all(tau1 <= TAU_BREAK for _, _, (tau1, _) in history[:first])
    assert history[first][2][0] > TAU_BREAK


def test_after_breakaway_tau1_settles_at_tau_break_and_joint_2_closes_on():
    c = constants()
    s, _, history = close_on_peg(c)
    first = next(n for n, (_, state, _) in enumerate(history) if state.mode == SLIPPING)
    q1_contact = next(q[0] for q, _, _ in history if q[0] > 0.0)
    # The settling ends within its budget of updates, with τ1 inside its own tolerance.
    end = next(n for n, (_, state, _) in enumerate(history) if n > first and state.settle_left == 0.0)
    assert end - first <= c.settle_updates
    after = history[end:]
    assert all(state.mode == SLIPPING for _, state, _ in after)
    for _, _, (tau1, _) in after:
        assert tau1 == pytest.approx(TAU_BREAK, rel=SETTLED)
    # Joint 1 stands on the pad (at most its τ_break / k deflection past first contact)
    # while joint 2 goes on closing and the clutch's memory grows.
    for (q1, _, _, _), _, _ in after:
        assert q1_contact - 1e-9 <= q1 <= TAU_BREAK * (1 + SETTLED) / PAD_STIFFNESS
    (_, q2_end, _, _), _, _ = history[-1]
    (_, q2_settled, _, _), _, _ = history[end]
    assert q2_end - q2_settled > 10 * DEG
    assert s.slip > after[0][1].slip > 0.0
    assert s.slip == pytest.approx(s.theta / c.g1 - (s.w1 - c.q1_open), rel=1e-12)


def test_the_settling_never_backs_the_wheel_behind_the_joint():
    """However hard the impact, the settling puts back only the wheel's own overshoot: the
    wheel never goes behind where the joint met the object (no load back-drives it)."""
    c = constants()
    _, _, history = close_on_peg(c, steps=250, torque=P.motor.peak_torque_Nm)
    first = next(n for n, (_, state, _) in enumerate(history) if state.mode == SLIPPING)
    q1_free = max(q[0] for q, _, _ in history[:first] if q[0] <= 0.0)
    assert all(state.w1 >= q1_free for _, state, _ in history[first:])
    assert history[-1][2][0] == pytest.approx(TAU_BREAK, rel=SETTLED)


@pytest.mark.parametrize("eta", [1.0, 0.65])
def test_eq_1_before_and_after_breakaway(eta):
    """Ch. 4, Eq. 1 (η = 1; with η the motor torque is η τ_motor): before breakaway
    τ1/G1 + τ2/G2 = η τ_motor; after it τ1 = τ_break and τ2 = G2 (η τ_motor − τ_break/G1).
    Both links start resting on pads and the motor torque rises slowly (quasi-statics)."""
    c = constants(eta)
    q1, q2 = 10 * DEG, 40 * DEG
    s = at_rest(c, q1, q2)
    finger = ToyFinger(c, q1, q2, object1=q1, object2=q2)
    low = 0.6 * TAU_BREAK / c.g1 / eta  # too little to break away
    s, history = run(c, s, finger, lambda n: low * min(1.0, n / 200), 400)
    tau1, tau2 = history[-1][2]
    assert s.mode == ENGAGED
    assert tau1 / c.g1 + tau2 / c.g2 == pytest.approx(eta * low, rel=0.01)
    high = 2.0 * TAU_BREAK / c.g1 / eta
    s, history = run(c, s, finger, lambda n: low + (high - low) * min(1.0, n / 400), 600)
    tau1, tau2 = history[-1][2]
    assert s.mode == SLIPPING
    assert tau1 == pytest.approx(TAU_BREAK, rel=0.01)
    assert tau2 == pytest.approx(c.g2 * (eta * high - TAU_BREAK / c.g1), rel=0.01)


def test_a_load_on_a_stopped_unpowered_finger_never_turns_the_wheels():
    c = constants(0.65)
    s = at_rest(c, -0.4, 0.4)
    for q1, q2, v1, v2 in ((-0.41, 0.39, -1.0, -1.0), (-0.39, 0.41, 1.0, 1.0)):
        new, tau1, _ = step_clutch_drive(c, s, q1, q2, v1, v2, 0.0)
        assert (new.w1, new.w2, new.theta, new.omega) == (s.w1, s.w2, s.theta, 0.0)
        assert new.mode == ENGAGED
        # The worm holds the load: the lock's torque opposes the deflection.
        assert math.copysign(1.0, tau1) == math.copysign(1.0, s.w1 - q1)


def test_removing_the_object_recouples_joint_1_and_it_closes_on_with_its_memory():
    c = constants()
    s, finger, _ = close_on_peg(c, steps=300)
    assert s.mode == SLIPPING
    slip, q1_held = s.slip, finger.q[0]
    finger.objects[0] = None  # the object shifts away
    s, history = run(c, s, finger, 0.02, 60)
    recoupled = next(n for n, (_, state, _) in enumerate(history) if state.mode == ENGAGED)
    assert history[recoupled][2][0] < c.recouple_fraction * TAU_BREAK
    assert all(state.mode == ENGAGED for _, state, _ in history[recoupled:])
    assert finger.q[0] - q1_held > 5 * DEG
    # Until it has caught up with the motor the joint slips on (the memory grows); re-coupled,
    # the wheel turns with the motor again and the memory no longer changes.
    assert s.slip == pytest.approx(history[recoupled][1].slip, abs=1e-12)
    assert s.slip >= slip > 0.0


def test_opening_rewinds_the_memory_on_the_open_stop_then_reset_sets_k_tau_reset():
    """App. B: opening with memory, joint 1 reaches its open stop first; the pinion screws
    home (REWINDING) until s = 0; then holding both joints on their stops for the dwell sets
    τ_break = k · τ_reset, and keeps it while the motor holds."""
    c = constants(0.65)
    s, finger, _ = close_on_peg(c, steps=600, torque=0.03)
    assert s.slip > 10 * DEG and s.mode == SLIPPING and s.omega > 0.0
    reset_torque = 0.025
    s, history = run(c, s, finger, -reset_torque, 1500)
    modes = [state.mode for _, state, _ in history]
    reverses = next(n for n, (_, state, _) in enumerate(history) if state.omega < 0.0)
    assert all(m == SLIPPING for m in modes[:reverses])
    assert modes[reverses] == ENGAGED, "the motor reverses: the clutch grips"
    rewinding = [n for n, m in enumerate(modes) if m == REWINDING]
    assert rewinding, "the pinion screws home"
    for n in rewinding:
        (q1, _, _, _), _, _ = history[n]
        assert q1 == pytest.approx(c.q1_open, abs=c.open_stop_tolerance), "on joint 1's open stop"
    slips = [history[n][1].slip for n in rewinding]
    assert all(b <= a for a, b in zip(slips, slips[1:])), "the memory only shrinks"
    assert all(m == ENGAGED for m in modes[rewinding[-1] + 1:])
    assert s.slip == 0.0
    assert finger.q[0] == pytest.approx(c.q1_open, abs=c.open_stop_tolerance)
    assert finger.q[1] == pytest.approx(c.q2_open, abs=c.open_stop_tolerance)
    # The amplifier delivers the commanded torque (below the peak): τ_break = k · τ_reset.
    assert s.tau_break == pytest.approx(c.calibration_k * reset_torque, rel=1e-9)
    changed = next(n for n, (_, state, _) in enumerate(history) if state.tau_break != TAU_BREAK)
    held = sum(1 for _, state, _ in history[:changed] if state.reset_dwell > 0.0)
    assert held * H == pytest.approx(c.reset_dwell, abs=1.01 * H), "after the dwell, not before"


def test_the_reset_uses_the_torque_the_amplifier_delivers():
    c = constants(0.65)
    s = open_finger(c)
    finger = ToyFinger(c, c.q1_open, c.q2_open)
    s, _ = run(c, s, finger, -10.0, 100)  # far beyond the peak: clipped to it
    assert s.tau_break == pytest.approx(c.calibration_k * P.motor.peak_torque_Nm, rel=1e-9)
    s, _ = run(c, s, finger, float("nan"), 5)  # no command: the motor is unpowered
    assert s.reset_dwell == 0.0 and s.tau_break == pytest.approx(c.calibration_k * P.motor.peak_torque_Nm)


def test_closing_from_rest_does_not_rewind_or_reset():
    """Closing from the open stops is neither a reset (closing torque) nor a rewind (no
    memory): the state machine stays engaged with τ_break untouched."""
    c = constants(0.65, replace(P, breakaway=replace(P.breakaway, reset_dwell_s=5 * H)))
    s, history = run(c, open_finger(c), ToyFinger(c, c.q1_open, c.q2_open), 0.01, 50)
    assert all(state.mode == ENGAGED and state.tau_break == TAU_BREAK for _, state, _ in history)


def test_the_reset_s_calibration_error_has_the_stated_distribution_over_200_resets():
    """App. B: τ_break is predicted from the reset torque "to within 0.5 %". With σ = 0.005
    each reset (a stay on the open stops that reaches the dwell) sets τ_break = k · τ_reset ·
    (1 + ε), ε drawn anew per reset: over 200 resets the prediction k · τ_reset is off by a
    mean ≈ 0 and a standard deviation within 15 % of 0.5 %; the same seed draws the same
    errors, another finger (or seed) others; σ = 0 gives k · τ_reset exactly."""
    import numpy as np

    from hand_drake.hand.clutch_state_machine import reset_calibration_error

    sigma, reset_torque = 0.005, 0.02

    def resets(std, seed, count):
        c = ClutchDriveConstants.from_params(P, H, 0.65, P.breakaway.calibration_k, calibration_error_std=std,
                                             calibration_seed=seed)
        s = open_finger(c)
        finger = ToyFinger(c, c.q1_open, c.q2_open)
        dwell_steps = int(math.ceil(c.reset_dwell / H)) + 3
        errors = []
        for _ in range(count):
            s = s._replace(preload_free=1.0)  # as after a breakaway: each reset sets the preload anew
            s, _ = run(c, s, finger, -reset_torque, dwell_steps)  # held on the stops: a reset
            predicted = c.calibration_k * reset_torque
            errors.append(s.tau_break / predicted - 1.0)
            s, _ = run(c, s, finger, 0.0, 1)  # let go: the stay ends
            assert s.reset_dwell == 0.0
        return np.array(errors), s

    errors, s = resets(sigma, (0, 0), 200)
    assert s.reset_count == 200
    assert abs(errors.mean()) < 3 * sigma / math.sqrt(200)  # ≈ 0: three standard errors
    assert errors.std(ddof=1) == pytest.approx(sigma, rel=0.15)
    assert len(set(errors.tolist())) == 200, "a new draw per reset"
    np.testing.assert_allclose(errors, [reset_calibration_error(sigma, (0, 0), n) for n in range(1, 201)],
                               rtol=1e-9, atol=1e-12)
    again, _ = resets(sigma, (0, 0), 5)
    np.testing.assert_array_equal(again, errors[:5])  # the same seed: the same errors, bit for bit
    other, _ = resets(sigma, (0, 1), 5)
    assert not np.any(other == errors[:5])  # another finger
    exact, _ = resets(0.0, (0, 0), 3)
    assert np.all(exact == 0.0)  # σ = 0: τ_break = k · τ_reset exactly


def test_after_a_reset_a_lighter_press_keeps_tau_break_and_a_harder_one_raises_it():
    """App. B: pressing open screws the pinion back into the worm until the spring balances
    the torque, so once a reset has ended a lighter press (a position servo holding the
    finger on its stops with a residual torque) cannot unscrew it: τ_break stays; a harder
    press screws it further in; after a breakaway the next reset sets it anew, lower too."""
    c = constants(0.65)
    finger = ToyFinger(c, c.q1_open, c.q2_open)
    dwell_steps = int(math.ceil(c.reset_dwell / H)) + 3
    s, _ = run(c, open_finger(c), finger, -0.02, dwell_steps)
    assert s.tau_break == pytest.approx(c.calibration_k * 0.02, rel=1e-9)
    s, _ = run(c, s, finger, 0.0, 1)  # the reset ends
    s, _ = run(c, s, finger, -1e-5, 3 * dwell_steps)  # a hold's residual torque on the stops
    assert s.tau_break == pytest.approx(c.calibration_k * 0.02, rel=1e-9)
    s, _ = run(c, s, finger, 0.0, 1)
    s, _ = run(c, s, finger, -0.03, dwell_steps)
    assert s.tau_break == pytest.approx(c.calibration_k * 0.03, rel=1e-9)
    s, _ = run(c, s, finger, 0.0, 1)
    assert s.preload_free == 0.0
    # A breakaway on a peg, then opening and a lighter reset: the pinion unscrewed, and
    # screwing home it sets the preload anew.
    peg = ToyFinger(c, c.q1_open, c.q2_open, object1=0.0)
    s, _ = run(c, s, peg, 0.03, 600)
    assert s.slip > 0.5 * DEG and s.preload_free == 1.0
    s, _ = run(c, s, peg, -0.012, 1500)
    assert s.slip == 0.0 and s.tau_break == pytest.approx(c.calibration_k * 0.012, rel=1e-9)
