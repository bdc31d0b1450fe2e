"""The grasp sequencer: runs a grasp program one supervisor tick (28 ms) at a time.

Everything that changes lives in a :class:`SequencerState` of plain data, which the
supervisor keeps in its Drake context (abstract state), so that a cloned context runs the
same program. Each tick the sequencer hands the current step's primitive the latest
:class:`~hand_drake.grasp.observation.Observation`; a primitive sets the arm and hand
commands and, when it is done, returns an :class:`Outcome`. The sequencer then records the
primitive (name, start, end, outcome) and moves on: where the outcome says (``jump_to`` a
label, or ``ends_program``), else to the next step on success, to the step's
``on_failure`` label or to the end (a failed grasp) on failure (Fig. 20).
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field

from hand_drake.control.arm_command import ArmCommand
from hand_drake.control.hand_commands import HandCommand
from hand_drake.control.panic import panic_cause_text
from hand_drake.grasp.observation import Observation
from hand_drake.grasp.primitives import PRIMITIVES
from hand_drake.grasp.program import ABORT, GraspProgram

# Instant primitives (goto, next_approach, closure, finish) may chain within one tick;
# this bounds a program that loops without ever running a timed primitive.
MAX_STEPS_PER_TICK = 16


@dataclass
class PrimitiveRecord:
    """One primitive run: times in s of simulated time."""

    name: str
    t_start: float
    t_end: float
    outcome: str  # "success" | "failure"
    detail: str
    attempt: int
    approach_angle_deg: float
    params: dict = field(default_factory=dict)

    def as_dict(self) -> dict:
        return dict(name=self.name, t_start=self.t_start, t_end=self.t_end, outcome=self.outcome,
                    detail=self.detail, attempt=self.attempt, approach_angle_deg=self.approach_angle_deg,
                    params=dict(self.params))


@dataclass
class SequencerState:
    """Plain-data state of a running program (deep-copyable)."""

    pc: int = 0
    memory: object = None  # the running primitive's memory (its own dataclass); None before it starts
    t_start: float = 0.0
    attempt: int = 1
    approach_angle_deg: float = 0.0
    plan: object = None  # the current ApproachPlan
    planned: object = None  # the current attempt's PlannedApproach (approach_planner)
    planned_motion: object = None  # the ApproachMotion it was checked for
    planned_center_W: tuple | None = None  # ... and the object centre it was planned for (W, m)
    # The planned base direction (deg) the approach angle turns; None before the plan.
    approach_base_deg: float | None = None
    # The object's centre (W, m) as learned from the palm's contacts (object_learning); None:
    # the estimate's. ``near_depth_m``: from the palm's first contact to the centre (m).
    object_center_W: tuple | None = None
    near_depth_m: float | None = None
    palm_met_object: bool = True  # the last reach to palm contact ended on it
    closure: dict | None = None  # the last closure verdict
    # The last approach-angle step (deg) made the way a rejected closure's contacts said
    # (program_flow.NextApproach); None before any.
    taught_turn_deg: float | None = None
    contact_points_H: list = field(default_factory=list)  # sensed contacts of every attempt
    records: list = field(default_factory=list)
    finished: bool = False
    success: bool = False
    reason: str = ""
    arm_command: object = None  # ArmCommand
    hand_command: HandCommand = field(default_factory=HandCommand)
    current_primitive: str = ""  # "" before the first tick and once finished
    # The operator's bench (primitives/await_operator.py): the last request taken, what
    # became of it, and the parameters it gives the step it runs (over the step's own).
    operator_serial: int = 0
    operator_message: str = ""
    step_params: dict = field(default_factory=dict)

    def set_arm(self, command) -> None:
        self.arm_command = command

    def clone(self) -> "SequencerState":
        return copy.deepcopy(self)


class Sequencer:
    """Runs ``program`` with the episode's fixed ``setup`` (a GraspSetup); ``primitives``
    maps the program's primitive names to the objects that run them (default
    :data:`~hand_drake.grasp.primitives.PRIMITIVES`)."""

    def __init__(self, program: GraspProgram, setup, primitives: dict | None = None):
        self.program = program
        self.setup = setup
        self._primitives = PRIMITIVES if primitives is None else primitives

    def initial_state(self, initial_arm_command) -> SequencerState:
        state = SequencerState(approach_angle_deg=float(self.setup.approach_angle_deg))
        state.set_arm(initial_arm_command)
        state.hand_command = self.setup.initial_hand_command()
        return state

    def tick(self, state: SequencerState, obs: Observation) -> None:
        """Advances ``state`` by one supervisor period given the observation."""
        if state.finished:
            return
        if obs.panic:
            self._finish(state, obs, False, f"panic line tripped: {panic_cause_text(obs.panic)}")
            return
        for _ in range(MAX_STEPS_PER_TICK):
            step = self.program.steps[state.pc]
            primitive = self._primitives[step.primitive]
            params = {**step.params, **state.step_params} if state.step_params else step.params
            if state.memory is None:
                state.current_primitive = step.primitive
                state.t_start = obs.time_s
                state.memory = primitive.start(state, self.setup, params, obs)
            outcome = primitive.step(state, self.setup, params, state.memory, obs)
            if outcome is None:
                return
            state.records.append(PrimitiveRecord(
                step.primitive, state.t_start, obs.time_s, "success" if outcome.success else "failure",
                outcome.detail, state.attempt, state.approach_angle_deg, dict(params)))
            state.memory = None
            if step.primitive != "await_operator":
                state.step_params = {}  # the operator's parameters were for this step only
            if outcome.ends_program:
                self._finish(state, obs, outcome.success, outcome.detail)
                return
            if outcome.jump_to is not None:
                state.pc = self.program.index_of(outcome.jump_to)
            elif outcome.success:
                state.pc += 1
                if state.pc >= len(self.program.steps):
                    self._finish(state, obs, True, "program completed")
                    return
            elif step.on_failure == ABORT:
                self._finish(state, obs, False, f"{step.primitive} failed: {outcome.detail}")
                return
            else:
                state.pc = self.program.index_of(step.on_failure)
            if not self._primitives[self.program.steps[state.pc].primitive].instant:
                # A timed primitive starts on the next tick, with a fresh observation.
                return
        self._finish(state, obs, False, f"program looped {MAX_STEPS_PER_TICK} instant steps in one tick")

    def _finish(self, state: SequencerState, obs: Observation, success: bool, reason: str) -> None:
        state.finished, state.success, state.reason = True, success, reason
        state.current_primitive = ""
        if not success:
            # A failed grasp stops the arm where it is and holds the motors where they are
            # (the worms are non-backdrivable, so the fingers stay put).
            state.set_arm(ArmCommand.stop())
            state.hand_command = self.setup.hold_hand_command(obs)
