"""The lab bench: the station live in Meshcat, its primitives issued one at a time from
buttons in the viewer's controls panel (issue 14, item 4; App. C's HCCL operator).

:class:`BenchSession` runs a station built with ``operator=True``
(:func:`hand_drake.station.builder.build_station`): its supervisor runs
:func:`hand_drake.grasp.operator.operator_program`, so every click goes through the same
sequencer, primitives and supervisor as a grasp program. Each supervisor period the session
advances the simulation (at ``realtime_rate``), reads the buttons' click counts and turns a
new click into an :class:`~hand_drake.grasp.primitives.await_operator.OperatorRequest` on
the supervisor's ``operator_request`` input; what became of it (the primitive's outcome, or
the refusal and its reason) is printed and shown under the status label in the viewer
(``/hand_drake/bench/message``).

Controls: one button per primitive (``BENCH_LABELS``), "run the whole program", "put the
object back"; sliders for τ_break (the next reset's, N·m), the approach angle (the next
approach's, deg) and the squeeze's tendon torque (N·m).
"""

from __future__ import annotations

import signal
import tempfile
import threading

from pydrake.geometry import Mesh, Rgba
from pydrake.math import RigidTransform
from pydrake.multibody.math import SpatialVelocity

from hand_drake.grasp.operator import BENCH_LABELS, PROGRAM
from hand_drake.grasp.primitives.await_operator import OperatorRequest
from hand_drake.station.hand_state_display import PREFIX, label_pose_W
from hand_drake.station.text_label import write_label_mesh

PROGRAM_BUTTON = "run the whole program"
PUT_BACK_BUTTON = "put the object back"
BREAK_SLIDER = "τ_break (N·m)"
ANGLE_SLIDER = "approach angle (deg)"
SQUEEZE_SLIDER = "squeeze τ2 (N·m)"
MESSAGE_PATH = f"{PREFIX}/bench/message"
_QUIET = ("await_operator", "goto", "plan")  # records not worth telling the operator


class BenchSession:
    def __init__(self, station, meshcat, *, realtime_rate: float = 1.0, out=print):
        self.station, self.meshcat, self.out = station, meshcat, out
        self.period_s = station.scenario.rates.supervisor_period_s
        self.simulator = station.create_simulator()
        self.simulator.set_target_realtime_rate(realtime_rate)
        self.root = self.simulator.get_mutable_context()
        self._request_port = station.diagram.GetInputPort("supervisor.operator_request")
        self._serial = 0
        self._request_port.FixValue(self.root, OperatorRequest())
        self._supervisor_context = station.supervisor.GetMyContextFromRoot(self.root)
        self._buttons = {label: label for label in BENCH_LABELS if label != PROGRAM}
        self._buttons[PROGRAM_BUTTON] = PROGRAM
        for name in (*self._buttons, PUT_BACK_BUTTON):
            meshcat.AddButton(name)
        self._clicks = {name: 0 for name in (*self._buttons, PUT_BACK_BUTTON)}
        meshcat.AddSlider(BREAK_SLIDER, 0.1, 2.0, 0.05, station.break_torque_Nm)
        meshcat.AddSlider(ANGLE_SLIDER, -90.0, 90.0, 5.0, station.scenario.program.approach_angle_deg)
        meshcat.AddSlider(SQUEEZE_SLIDER, 0.2, 4.0, 0.1, 1.2)
        o, top = station.scenario.object, station.scenario.table.top_center_xyz_m[2]
        self._X_WM = label_pose_W(o.xy_m, top) @ RigidTransform([0.0, 0.0, -0.05])
        self._records_seen = 0
        self._message_seen = ""
        self.simulator.Initialize()
        self.show("click a primitive (reset first)")

    # --- what the operator sees ------------------------------------------------------
    def show(self, text: str) -> None:
        """Prints ``text`` and shows it under the status label."""
        self.out(f"{self.root.get_time():7.2f} s  {text}")
        with tempfile.TemporaryDirectory(prefix="hand_drake_bench_") as directory:
            obj = write_label_mesh(text, directory, "message", height_m=0.03)
            self.meshcat.SetObject(MESSAGE_PATH, Mesh(str(obj)), Rgba(1, 1, 1, 1))
        self.meshcat.SetTransform(MESSAGE_PATH, self._X_WM)

    @property
    def sequencer_state(self):
        return self.station.supervisor.sequencer_state(self._supervisor_context)

    # --- what the operator does -------------------------------------------------------
    def click(self, name: str) -> None:
        """What a click on button ``name`` does (the buttons call this too)."""
        if name == PUT_BACK_BUTTON:
            self.put_object_back()
            return
        seq = self.sequencer_state
        label = self._buttons[name]
        if seq.finished:
            self.show(f"refused: the program has ended ({seq.reason})")
            return
        if seq.current_primitive != "await_operator":
            self.show(f"refused: {label}: {seq.current_primitive or 'the plan'} is still running")
            return
        params = {"reset": (("break_torque_Nm", self.meshcat.GetSliderValue(BREAK_SLIDER)),),
                  "squeeze": (("tendon_torque_Nm", self.meshcat.GetSliderValue(SQUEEZE_SLIDER)),)}.get(label, ())
        angle = self.meshcat.GetSliderValue(ANGLE_SLIDER) if label in ("approach", PROGRAM) else None
        self._serial += 1
        self._request_port.FixValue(self.root, OperatorRequest(self._serial, label, params, angle))

    def put_object_back(self) -> None:
        station = self.station
        if station.object_body is None:
            self.show("there is no object")
            return
        plant_context = station.plant.GetMyMutableContextFromRoot(self.root)
        station.plant.SetFreeBodyPose(plant_context, station.object_body, station.X_WO_initial)
        station.plant.SetFreeBodySpatialVelocity(plant_context, station.object_body, SpatialVelocity.Zero())
        self.show("object put back")

    # --- the loop ------------------------------------------------------------------------
    def step(self) -> None:
        """One supervisor period: the clicks, then the simulation, then what happened."""
        for name in self._clicks:
            count = self.meshcat.GetButtonClicks(name)
            if count > self._clicks[name]:
                self._clicks[name] = count
                self.click(name)
        self.simulator.AdvanceTo(self.root.get_time() + self.period_s)
        seq = self.sequencer_state
        for record in seq.records[self._records_seen:]:
            if record.name not in _QUIET:
                self.show(f"{record.name}: {record.outcome}: {record.detail}")
        self._records_seen = len(seq.records)
        if seq.operator_message != self._message_seen:
            self._message_seen = seq.operator_message
            if seq.operator_message.startswith("refused"):
                self.show(seq.operator_message)

    def run(self, until_s: float | None = None, ready=None) -> str | None:
        """Steps until ``until_s`` of simulated time (None: until Ctrl-C or SIGTERM);
        ``ready()`` is called once the signals are caught (a Ctrl-C before then, in a
        process started with SIGINT ignored, would be lost).

        Returns the name of the signal that stopped it ("SIGINT", "SIGTERM"), or None.
        The signals are caught here, in the main thread, even when the process started
        with SIGINT ignored (a job started in the background of a non-interactive shell
        inherits that, and Python then never raises KeyboardInterrupt); the handler only
        notes the signal, so the bench stops after the supervisor period being simulated
        (28 ms simulated, well under a second of wall time even at 0.1× real time),
        whatever primitive is running. A second signal interrupts at once."""
        stop = []

        def note(signum, _frame):
            if stop:
                raise KeyboardInterrupt
            stop.append(signal.Signals(signum).name)

        handled = (signal.SIGINT, signal.SIGTERM)
        main = threading.current_thread() is threading.main_thread()
        previous = {s: signal.signal(s, note) for s in handled} if main else {}
        try:
            if ready is not None:
                ready()
            while not stop and (until_s is None or self.root.get_time() < until_s - 1e-9):
                self.step()
        except KeyboardInterrupt:
            stop.append("SIGINT")
        finally:
            for s, handler in previous.items():
                signal.signal(s, handler)
        return stop[0] if stop else None
