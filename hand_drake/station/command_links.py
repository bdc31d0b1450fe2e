"""How the supervisor's commands reach the PUMA controller and the hand servo (App. C, Fig. 27).

App. C: the VAXstation talks to the PC/AT and to the PUMA controller "by means of parallel
programmed I/O. There is no need to synchronize machines, because all communication is
buffered or DMA". Phase-locked (the default), the supervisor's state outputs are wired
straight to the receivers, which read them at their own ticks. Free-running
(``rates: {free_running: true}``), each command goes through a buffer: a ``ZeroOrderHold``
on the receiver's clock, which latches the supervisor's latest command at the receiver's
tick; the receiver, updating at that same instant, reads what the buffer held before, so
the command reaches it one buffer (one receiver tick) later.
"""

from __future__ import annotations

from pydrake.common.value import AbstractValue
from pydrake.systems.primitives import ZeroOrderHold

from hand_drake.control.arm_command import ArmCommand
from hand_drake.station.clocks import StationClocks


def connect_commands(builder, supervisor, controller, hand_systems, clocks: StationClocks) -> dict:
    """Connects ``supervisor``'s ``arm_command`` to ``controller`` and its ``servo_mode``
    and ``servo_setpoint`` to the hand (``hand_systems.inputs``), directly, or through
    buffers named ``buffer <signal>`` when ``clocks.free_running``. Returns the buffers by
    signal (empty when phase-locked); :func:`latch_buffers` at the initial conditions, so
    that they hold the supervisor's first commands from t = 0."""
    links = (("arm_command", controller.GetInputPort("arm_command"), clocks.puma_controller),
             ("servo_mode", hand_systems.inputs["servo_mode"], clocks.hand_servo),
             ("servo_setpoint", hand_systems.inputs["servo_setpoint"], clocks.hand_servo))
    buffers = {}
    for signal, destination, clock in links:
        source = supervisor.GetOutputPort(signal)
        if not clocks.free_running:
            builder.Connect(source, destination)
            continue
        model = AbstractValue.Make(ArmCommand.stop()) if signal == "arm_command" else source.size()
        buffer = builder.AddNamedSystem(f"buffer {signal}", ZeroOrderHold(clock.tick_period_s, model, clock.offset_s))
        builder.Connect(source, buffer.get_input_port())
        builder.Connect(buffer.get_output_port(), destination)
        buffers[signal] = buffer
    return buffers


def latch_buffers(buffers: dict, root_context) -> None:
    """Sets each buffer's held value (in the diagram's ``root_context``) to its input now
    (pydrake 1.51 does not bind ``ZeroOrderHold.LatchInputPortToState``)."""
    for signal, buffer in buffers.items():
        context = buffer.GetMyMutableContextFromRoot(root_context)
        value = buffer.get_input_port().Eval(context)
        if signal == "arm_command":
            context.get_mutable_abstract_state(0).set_value(value)
        else:
            context.get_mutable_discrete_state(0).SetFromVector(value)
