"""BaseVelocityInterface (the link to the base), BaseVelocityServo (the
XR4000's servo), and the mobile manipulator's controller and station."""

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, VectorLogSink

from opspace.diagrams.controller_stack import controller_model
from opspace.diagrams.runner import build_run, collect_logs, simulate
from opspace.diagrams.scenario import load_scenario
from opspace.systems.base_velocity_interface import (
    BaseLinkConfig,
    BaseVelocityInterface,
)
from opspace.systems.base_velocity_servo import BaseServoConfig, BaseVelocityServo


def _link_response(rate, delay, t_step, duration=0.1):
    from pydrake.systems.primitives import TrajectorySource
    from pydrake.trajectories import PiecewisePolynomial

    builder = DiagramBuilder()
    times = [0.0, t_step, t_step + 1e-12, duration + 1.0]
    values = np.zeros((9, 4))
    values[:3, 2:] = np.array([[1.0], [2.0], [3.0]])
    source = builder.AddSystem(
        TrajectorySource(PiecewisePolynomial.FirstOrderHold(times, values))
    )
    dut = builder.AddSystem(
        BaseVelocityInterface(9, [0, 1, 2], BaseLinkConfig(rate=rate, delay=delay))
    )
    builder.Connect(source.get_output_port(), dut.GetInputPort("velocity_command"))
    sink = builder.AddSystem(VectorLogSink(3, 1e-4))
    builder.Connect(dut.GetOutputPort("base_velocity_command"), sink.get_input_port())
    diagram = builder.Build()
    simulator = Simulator(diagram)
    simulator.AdvanceTo(duration)
    log = sink.FindLog(simulator.get_context())
    return log.sample_times(), log.data()


@pytest.mark.parametrize("rate, delay", [(200.0, 0.004), (200.0, 0.012), (50.0, 0.0)])
def test_a_step_arrives_after_the_delay_on_the_base_clock_and_is_held(rate, delay):
    t_step = 0.0123  # between two ticks of the base's clock
    t, y = _link_response(rate, delay, t_step)
    period = 1.0 / rate
    first_tick = np.ceil(t_step / period) * period  # the sample that sees it
    arrival = first_tick + delay
    changed = t[np.argmax(y[0] > 0.5)]
    assert changed == pytest.approx(arrival, abs=1.5e-4)
    np.testing.assert_array_equal(y[:, t < arrival - 2e-4], 0.0)
    after = t > arrival + 2e-4
    expected = np.broadcast_to([[1.0], [2.0], [3.0]], y[:, after].shape)
    np.testing.assert_allclose(y[:, after], expected)


@pytest.mark.parametrize(
    "rate, delay, watchdog",
    [(100.0, 0.004, 0.1), (200.0, 0.012, 0.1), (100.0, 0.004, 0.0)],
)
def test_the_first_sample_arrives_no_earlier_than_the_others(rate, delay, watchdog):
    """A command there from t = 0: the servo sees zero until the sample of
    t = 0 is ``delay`` old (the slots still empty at the start do not
    make the first sample arrive early; they did, by up to the delay), with
    a watchdog or without one."""
    builder = DiagramBuilder()
    source = builder.AddSystem(ConstantVectorSource(np.arange(1.0, 10.0)))
    dut = builder.AddSystem(
        BaseVelocityInterface(9, [0, 1, 2], BaseLinkConfig(rate=rate, delay=delay,
                                                           watchdog=watchdog))
    )  # fmt: skip
    builder.Connect(source.get_output_port(), dut.GetInputPort("velocity_command"))
    sink = builder.AddSystem(VectorLogSink(3, 1e-4))
    builder.Connect(dut.GetOutputPort("base_velocity_command"), sink.get_input_port())
    simulator = Simulator(builder.Build())
    simulator.AdvanceTo(3 * delay)
    log = sink.FindLog(simulator.get_context())
    t, y = log.sample_times(), log.data()
    np.testing.assert_array_equal(y[:, t < delay - 2e-4], 0.0)
    after = t > delay + 2e-4
    expected = np.broadcast_to([[1.0], [2.0], [3.0]], y[:, after].shape)
    np.testing.assert_array_equal(y[:, after], expected)


def test_between_samples_the_command_is_held():
    """A ramp in δq reaches the servo as a staircase on the base's clock."""
    from pydrake.systems.primitives import TrajectorySource
    from pydrake.trajectories import PiecewisePolynomial

    builder = DiagramBuilder()
    values = np.zeros((9, 2))
    values[0, 1] = 1.0
    ramp = PiecewisePolynomial.FirstOrderHold([0.0, 1.0], values)
    source = builder.AddSystem(TrajectorySource(ramp))
    dut = builder.AddSystem(
        BaseVelocityInterface(9, [0, 1, 2], BaseLinkConfig(rate=100.0, delay=0.0))
    )
    builder.Connect(source.get_output_port(), dut.GetInputPort("velocity_command"))
    sink = builder.AddSystem(VectorLogSink(3, 1e-3))
    builder.Connect(dut.GetOutputPort("base_velocity_command"), sink.get_input_port())
    simulator = Simulator(builder.Build())
    simulator.AdvanceTo(0.1)
    log = sink.FindLog(simulator.get_context())
    t, y = log.sample_times(), log.data()[0]
    # The last sample taken strictly before t: a sample taken at t_k is seen
    # by whatever reads at t_k only after the updates of t_k (Drake's
    # discrete semantics; a servo updating at t_k uses it at its next tick).
    expected = np.maximum(np.ceil(t / 0.01 - 1e-9) - 1, 0) * 0.01
    np.testing.assert_allclose(y, expected, atol=1e-9)


def _servo_run(command, duration, config=None, mass=170.0, speed_limits=None):
    """The servo driving a free body of one translational joint."""
    from pydrake.multibody.plant import MultibodyPlant
    from pydrake.multibody.tree import PrismaticJoint, SpatialInertia, UnitInertia

    builder = DiagramBuilder()
    plant = builder.AddSystem(MultibodyPlant(0.001))
    plant.mutable_gravity_field().set_gravity_vector([0.0, 0.0, 0.0])
    bodies = []
    parent = plant.world_body()
    for i, axis in enumerate(np.eye(3)):
        body = plant.AddRigidBody(
            f"b{i}", SpatialInertia(mass, np.zeros(3), UnitInertia.SolidSphere(0.1))
        )
        joint = plant.AddJoint(
            PrismaticJoint(f"j{i}", parent.body_frame(), body.body_frame(), axis)
        )
        plant.AddJointActuator(f"a{i}", joint)
        parent = body
        bodies.append(body)
    plant.Finalize()
    dut = builder.AddSystem(
        BaseVelocityServo(3, 3, [0, 1, 2], [600.0, 600.0, 600.0],
                          config or BaseServoConfig(), speed_limits)
    )  # fmt: skip
    source = builder.AddSystem(ConstantVectorSource(command))
    builder.Connect(source.get_output_port(), dut.GetInputPort("velocity_command"))
    builder.Connect(plant.get_state_output_port(), dut.GetInputPort("state"))
    builder.Connect(dut.GetOutputPort("generalized_force"),
                    plant.get_actuation_input_port())  # fmt: skip
    sink = builder.AddSystem(VectorLogSink(6, 1e-3))
    builder.Connect(plant.get_state_output_port(), sink.get_input_port())
    force = builder.AddSystem(VectorLogSink(3, 1e-3))
    builder.Connect(dut.GetOutputPort("generalized_force"), force.get_input_port())
    simulator = Simulator(builder.Build())
    simulator.AdvanceTo(duration)
    context = simulator.get_context()
    return sink.FindLog(context), force.FindLog(context)


def test_the_servo_tracks_a_constant_velocity_within_its_limits():
    command = np.array([0.5, -0.3, 0.2])
    # three chained 50 kg bodies: the joints move 150, 100 and 50 kg, what
    # the servo's estimate says
    config = BaseServoConfig(mass_estimate=[150.0, 100.0, 50.0])
    state, force = _servo_run(command, 2.0, config, mass=50.0)
    v = state.data()[3:]
    t = state.sample_times()
    late = v[:, t > 1.5]
    np.testing.assert_allclose(late, np.broadcast_to(command[:, None], late.shape),
                               atol=1e-3)  # fmt: skip
    a = np.diff(v, axis=1) / np.diff(t)
    limit = np.array(config.acceleration_limit)
    # the bodies accelerate no faster than the servo's limits, and reach them
    peak = np.abs(a).max(axis=1)
    assert (peak <= limit * 1.001).all() and (peak >= limit * 0.999).all()
    assert np.abs(force.data()).max() <= 600.0 + 1e-9


def test_the_servo_respects_its_force_limit():
    """A heavy body: the force saturates at F_max and the body still gets
    there, later."""
    config = BaseServoConfig(mass_estimate=[1000.0, 1000.0, 1000.0])
    state, force = _servo_run(np.array([0.5, 0.0, 0.0]), 3.0, config, mass=1000.0)
    assert np.abs(force.data()[0]).max() == pytest.approx(600.0)
    assert state.data()[3, -1] == pytest.approx(0.5, abs=2e-3)


def test_the_servo_drives_no_faster_than_the_top_speeds_the_direction_kept():
    """Sent (3, -4) m/s and 5 rad/s with top speeds 1 m/s and 2 rad/s, the
    base drives at (0.6, -0.8) m/s (1 m/s in the same direction) and 2
    rad/s; a command within them is untouched."""
    config = BaseServoConfig(mass_estimate=[150.0, 100.0, 50.0])
    limits = [1.0, 1.0, 2.0]
    state, _ = _servo_run(np.array([3.0, -4.0, 5.0]), 3.0, config, mass=50.0,
                          speed_limits=limits)  # fmt: skip
    late = state.data()[3:, state.sample_times() > 2.5]
    expected = np.array([0.6, -0.8, 2.0])
    np.testing.assert_allclose(late, np.broadcast_to(expected[:, None], late.shape),
                               atol=1e-3)  # fmt: skip
    state, _ = _servo_run(np.array([0.5, -0.8, -1.5]), 3.0, config, mass=50.0,
                          speed_limits=limits)  # fmt: skip
    late = state.data()[3:, state.sample_times() > 2.5]
    np.testing.assert_allclose(late[:, -1], [0.5, -0.8, -1.5], atol=1e-3)


def test_a_command_within_the_top_speeds_passes_bit_for_bit():
    """limit_speed: within the limits (at them, −0.0, tiny) the very same
    floats; beyond, the planar speed at the limit in the same direction;
    NaN stays NaN; an infinite component points the command along it."""
    from opspace.systems.base_velocity_servo import limit_speed

    v_max = np.array([1.0, 1.0, 2.0])
    rng = np.random.default_rng(3)
    inside = [np.array([-0.0, 0.0, -0.0]), np.array([1.0, 0.0, 2.0]),
              np.array([0.0, -1.0, -2.0]), np.array([0.6, -0.8, 1e-300])]  # fmt: skip
    for _ in range(200):
        c = rng.uniform(-1, 1, 3) * [0.7, 0.7, 2.0]
        inside.append(c)
    for c in inside:
        got = limit_speed(c, v_max)
        assert got.tobytes() == c.tobytes(), c  # (the sign of −0.0 too)
    for _ in range(200):
        c = rng.normal(0, 5, 3)
        got = limit_speed(c, v_max)
        planar = np.hypot(*c[:2])
        if planar > 1.0:
            assert np.hypot(*got[:2]) == pytest.approx(1.0)
            np.testing.assert_allclose(got[:2] * planar, c[:2], rtol=1e-12)
        assert abs(got[2]) <= 2.0 and (abs(c[2]) > 2.0 or got[2] == c[2])
    nan = limit_speed(np.array([np.nan, 0.5, np.nan]), v_max)
    assert np.isnan(nan[0]) and np.isnan(nan[2])
    np.testing.assert_array_equal(limit_speed(np.array([np.inf, 3.0, -np.inf]), v_max),
                                  [1.0, 0.0, -2.0])  # fmt: skip


def test_the_servos_update_is_its_docstrings_vector_form_bit_for_bit():
    """The update (plain floats per axis) against the module docstring's
    vector form written here in numpy: the same doubles (the sign of zero
    too) over random states, commands and integrals, with saturated axes,
    NaN and infinite commands, NaN states and integrals; the x axis's
    and θ axes' force limits (100 N, 20 N m) below m̂ a_max (255 N, 33 N m),
    so that both clips act there."""
    from opspace.systems.base_velocity_servo import limit_speed

    config = BaseServoConfig()
    v_max, F_max = np.array([1.0, 1.0, 2.0]), np.array([100.0, 400.0, 20.0])
    servo = BaseVelocityServo(9, 9, [0, 1, 2], F_max, config, v_max)
    context, update = servo.CreateDefaultContext(), servo.AllocateDiscreteVariables()
    kv, ki = np.array(config.kv), np.array(config.ki)
    a_max, m = np.array(config.acceleration_limit), np.array(config.mass_estimate)
    rng = np.random.default_rng(11)
    saturated_F = np.zeros(3, bool)
    for k in range(600):
        command = rng.normal(size=3) * rng.choice([0.01, 0.5, 3.0])
        if k % 37 == 0:
            command[k % 3] = np.nan
        if k % 41 == 0:
            command[k % 3] = -np.inf
        x = rng.normal(size=18) * 0.3
        integral = rng.normal(size=3) * rng.choice([0.0, 0.1, 100.0])
        if k % 43 == 0:
            x[9 + k % 3] = np.nan
        if k % 47 == 0:
            integral[k % 3] = np.nan
        servo.GetInputPort("velocity_command").FixValue(context, command)
        servo.GetInputPort("state").FixValue(context, x)
        context.SetDiscreteState(1, integral)
        servo._update(context, update)
        error = limit_speed(command, v_max) - x[9:12]
        a = np.clip(kv * error + ki * integral, -a_max, a_max)
        F = np.clip(m * a, -F_max, F_max)
        free = (np.abs(m * a) < F_max) & (np.abs(a) < a_max)
        expected = np.concatenate([F, integral + free * servo._period * error])
        got = np.concatenate([update.get_vector(i).value() for i in (0, 1)])
        assert got.tobytes() == expected.tobytes(), (k, got, expected)
        saturated_F |= np.abs(m * a) > F_max
    assert saturated_F[[0, 2]].all()  # (the force clip acted on x and θ)


def test_the_xr4000s_servo_takes_its_top_speeds_from_the_model():
    """The station's servo limits the command to the base joints' velocity
    limits of models/xr4000.urdf (1.0 m/s, 1.0 m/s, 2.0 rad/s)."""
    run = build_run(load_scenario("base_ellipse_slow", "duration: 0.1"))
    servo = run.station.diagram.GetSubsystemByName("base_servo")
    np.testing.assert_array_equal(servo.speed_limits, [1.0, 1.0, 2.0])
    with pytest.raises(ValueError, match="speed_limits"):
        BaseVelocityServo(3, 3, [0, 1, 2], [1.0] * 3, BaseServoConfig(), [1, 0, 1])


def test_the_controllers_base_inertia_is_diagonal_and_the_plants_is_not():
    scenario = load_scenario("base_ellipse_slow")
    run = build_run(scenario)
    controller = run.stack.controller
    plant, context = controller_model(scenario)
    q = plant.GetPositions(context).copy()
    q[3:] = np.radians([10, -40, 130, 20, 40, 10])
    x = np.concatenate([q, np.zeros(9)])
    true_plant = run.station.plant
    true_context = true_plant.CreateDefaultContext()
    true_plant.SetPositions(true_context, q)
    M_true = true_plant.CalcMassMatrix(true_context)
    assert np.abs(M_true[:3, 3:]).max() > 0.1  # base-arm coupling exists
    assert np.abs(M_true[0, 1:3]).max() > 0.1 or np.abs(M_true[1, 2]) > 0.1
    # the controller's A as its law uses it: read back through the law's
    # diagonal option on the same state
    from opspace.analysis import task_space as ts

    plant.SetPositionsAndVelocities(context, x)
    A = ts.mass_matrix(plant, context)
    diagonal = controller._diagonal
    np.testing.assert_array_equal(diagonal, [0, 1, 2])
    A_used = A.copy()
    d = A_used[diagonal, diagonal].copy()
    A_used[diagonal, :] = 0.0
    A_used[:, diagonal] = 0.0
    A_used[diagonal, diagonal] = d
    # the controller's update applies exactly this: compare its torque with
    # the law evaluated on A_used (and not on A)
    dut_context = controller.CreateDefaultContext()
    from pydrake.math import RigidTransform

    controller.GetInputPort("estimated_state").FixValue(dut_context, x)
    plant.SetPositions(context, q)
    X = plant.GetFrameByName("tool").CalcPoseInWorld(context)
    controller.GetInputPort("X_WT_desired").FixValue(
        dut_context, RigidTransform(X.rotation(), X.translation() + [0.001, 0, 0])
    )
    for name in ("V_WT_desired", "A_WT_desired", "F_desired", "wrench_measured"):
        controller.GetInputPort(name).FixValue(dut_context, np.zeros(6))
    controller.GetInputPort("posture_desired").FixValue(
        dut_context, np.concatenate([q, np.zeros(9)])
    )
    tau = controller.GetOutputPort("generalized_force").Eval(
        _updated(controller, dut_context)
    )
    from opspace.analysis.osf import compute_osf

    J = ts.jacobian(plant, context, plant.GetFrameByName("tool"))
    g = ts.gravity_vector(plant, context)
    kp = scenario.controller.natural_frequency**2
    f_star = -kp * np.array([-0.001, 0, 0, 0, 0, 0])
    args = (J, np.zeros(6), None, np.zeros(9), g, f_star, np.zeros(6), np.zeros(9))
    with_diag = compute_osf(*args[:2], A_used, *args[3:]).tau
    with_full = compute_osf(*args[:2], A, *args[3:]).tau
    np.testing.assert_allclose(tau, with_diag, atol=1e-6)
    assert np.abs(with_full - with_diag).max() > 1e-2


def _updated(system, context):
    context.SetDiscreteState(system.EvalUniquePeriodicDiscreteUpdate(context))
    return context


def test_no_torque_reaches_the_base_joints():
    """In a run with the velocity-controlled base, the plant's actuation on
    base_x, base_y, base_theta is the servo's force and nothing of the
    controller's τ: with the servo's output zeroed the base gets zero."""
    scenario = load_scenario("base_ellipse_fast", "duration: 0.3")
    run = build_run(scenario)
    station = run.station.diagram
    assert not station.HasInputPort("robot.actuation")
    assert station.GetInputPort("arm.actuation").size() == 6
    stack = run.stack.diagram
    assert stack.GetOutputPort("arm.actuation").size() == 6
    outcome = simulate(run, 0.3)
    context = outcome.simulator.get_context()
    plant = run.plant
    u = plant.get_actuation_input_port().Eval(plant.GetMyContextFromRoot(context))
    servo = station.GetSubsystemByName("base_servo")
    F = servo.GetOutputPort("generalized_force").Eval(
        servo.GetMyContextFromRoot(context)
    )
    np.testing.assert_array_equal(u[:3], F)
    tau = stack.GetOutputPort("robot.actuation").Eval(
        stack.GetMyContextFromRoot(context)
    )
    np.testing.assert_array_equal(u[3:], tau[3:])
    logs = collect_logs(run, outcome.simulator)
    assert logs["tau"].shape[0] == 6 and "base_command" in logs
