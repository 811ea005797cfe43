"""What a live session runs: the scenario of ``opspace live`` for a
handling method (the reference steered, the force held, the scenario's own
handling replaced by the method's), and the methods a scenario offers."""

from __future__ import annotations

from opspace.analysis.validation import ConfigError

#: The methods a session switches between: (button label, scenario YAML).
METHODS = {
    "plain": ("plain OSF", ""),
    "dls": ("damped least squares", "handling: !DampedLeastSquares {}"),
    "svd": ("SVD filtering", "handling: !SingularValueFilter {}"),
    "blended": ("blended (sai2-like)", "handling: !Blended {}"),
    "qp": ("QP (OSQP)", "handling: !RobustQp {}"),
    "diffik": ("Drake DiffIK + IDC", "handling: !DrakeDiffIk {}"),
    "handler_R4": ("handler 0R4", "singularity_handler: {singular_frame: predefined}"),
    "handler_U": ("handler U^T", "singularity_handler: {singular_frame: svd}"),
    "virtual": ("virtual joints", None),  # the suite's four virtual joints
}
LIVE_ROBOTS = ("puma560", "puma560_xr4000")


def method_text(method: str) -> str:
    """The scenario YAML of ``method`` (the virtual joints: the suite's)."""
    from opspace.apps import compare_suite

    text = METHODS[method][1]
    return compare_suite.METHODS["virtual"] if text is None else text


def live_scenario(name: str | None, method: str = "plain"):
    """The scenario of a session: ``name`` (default: the PUMA alone at its
    home pose, no contact) with its reference steered (``!Steered``), its
    force held at the value its schedule ends on (``!Held``), its coverage
    job (if any) off, its own handling (handler, virtual joints, method)
    replaced by ``method``'s settings, and a duration that does not end the
    session."""
    from opspace.diagrams.scenario import load_scenario

    base = load_scenario(name or "free_motion")
    if base.robot not in LIVE_ROBOTS:
        raise ConfigError(
            f"robot '{base.robot}' has no live controls (the target "
            f"sliders steer a 6-DoF tool: {', '.join(LIVE_ROBOTS)})"
        )
    if base.velocity_servo is not None:
        raise ConfigError("a velocity servo on every joint has no live "
                          "controls (they blend torque commands)")  # fmt: skip
    wrench = [float(v) for v in base.force.schedule(base.duration)[-1][1]]
    text = (
        f"duration: 7200.0\ntrajectory: !Steered {{}}\n"
        f"force: !Held {{wrench: {wrench}}}\n"
        "singularity_handler: null\nvirtual_joints: null\nhandling: !Plain {}\n"
    )
    if base.coverage is not None:
        # the steered target replaces the coverage job's path (the base
        # then held where it starts by the posture)
        text += "coverage: null\n"
    if base.tare is not None:
        # The force is held from the first tick: there is no free-air window
        # to tare in, so a session's sensor has its noise but no offset.
        zeros = [0.0] * 6
        text += (f"tare: null\nsensor: {{bias: {zeros}, drift_rate: {zeros}, "
                 f"drift_std: {zeros}}}\n")  # fmt: skip
    if name is None:
        text += "initial: {pose: home}\n"
    method_yaml = method_text(method)
    if method_yaml:
        text += "---\n" + method_yaml
    return load_scenario(name or "free_motion", text)


def live_methods(name: str | None) -> list[str]:
    """The methods a session of ``name`` offers: those whose settings the
    scenario takes (the QP and DiffIK refuse a mobile base), less the
    handler on a robot other than the PUMA alone (its default regions are
    the arm's own factors; the 9-joint robot's handler is configured in its
    scenario, as canopy_wrist_crossing's)."""
    robot = live_scenario(name).robot
    methods = []
    for method in METHODS:
        if method.startswith("handler") and robot != "puma560":
            continue
        try:
            live_scenario(name, method)
        except ConfigError:
            continue
        methods.append(method)
    return methods


__all__ = ["LIVE_ROBOTS", "METHODS", "live_methods", "live_scenario", "method_text"]
