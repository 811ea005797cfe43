"""What a stage of the controller stack is, and the builder it joins through.

A **stage** is one optional part of the controller stack (the references,
the singularity handler, the virtual joints, the posture target, the base
interface, the velocity servo, the injected faults: ``diagrams/stages/``),
one module that owns everything that is its own (STYLE.md 15):

* its scenario section(s): :attr:`Stage.sections`, fields of ``Scenario``
  made from this list (``diagrams/scenario.py``);
* what it needs of the other sections and of the robot's model:
  :meth:`Stage.validate`, called once at load;
* how it joins the stack: :meth:`Stage.plan` (before any system is added:
  options such as the number of virtual joints), :meth:`Stage.before_controller`
  (between the references and the controller: it may replace the reference
  the controller tracks and feed the controller's optional inputs) and
  :meth:`Stage.after_controller` (around the controller's outputs);
* what it logs: :attr:`Stage.logs`, (log name, exported stack port);
* its figures and pictures: :meth:`Stage.metrics`, :meth:`Stage.plots`.

``diagrams/stages/__init__.py`` lists the stages in the order they join; the
scenario, ``make_controller_stack``, the runner's loggers, ``compute_metrics``
and the plot writer loop over that list. docs/architecture.md ("How a stage
joins") walks through a small one.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from pathlib import Path

    from opspace.diagrams.run_data import RunData


@dataclass
class Plain:
    """No handling method: the plain OSF (``handling: !Plain {}``, the
    default)."""

    def validate(self, prefix: str) -> None:
        del prefix


@dataclass(frozen=True)
class Section:
    """A scenario section a stage owns: its key, its type (a dataclass or a
    tagged union of dataclasses) and its default (``None``: absent unless the
    scenario gives it, the stage then inactive; else a factory)."""

    key: str
    type: Any
    default_factory: Any = None


@dataclass
class StackBuilder:
    """What the stages share while the controller stack is built.

    Attributes:
        builder: the stack's DiagramBuilder.
        scenario: the (validated) scenario.
        model: (plant, context): the controller's own model of the robot.
        X_WT0, q0: the tool's initial pose and the robot's initial q.
        reference: the motion reference object (``evaluate(t)``), set by the
            references stage's plan; a later plan may wrap it (faults).
        reference_source: the system whose ``X_WT_desired``,
            ``V_WT_desired``, ``A_WT_desired`` the controller tracks.
        force_reference: the system with ``F_desired``.
        force_steps: the force schedule [(t, wrench)] a stage's plan puts in
            place of the scenario's ``force:`` (the coverage job's lift-offs
            and re-landings); None: the scenario's.
        tare_windows: (start, duration) windows a stage's plan adds to the
            scenario's ``tare:`` (the coverage job's re-tares in free air).
        controller: the OperationalSpaceController, once added.
        controller_options: extra keyword arguments of the controller
            (``num_virtual_joints``).
        controller_inputs: (source port, controller input name) pairs that
            the controller gets when it is added.
        state_inputs: input ports that read ``robot.state``.
        wrench_input: the input port that reads the F/T reading
            (``ft_sensor.wrench_measured``); default the controller's.
        outputs: (port, exported name) pairs.
        command: the (port, exported name) of the robot's command; default
            the controller's ``generalized_force`` as ``robot.actuation``.
        command_indices: the generalized velocities the logged command
            covers (default all; the arm's with a velocity-controlled base).
        control: "torque" or "velocity" (every joint velocity controlled).
        systems: every system a stage added, by name (and the coverage
            job's plan, ``coverage_job``: its base target and the progress line
            read it).
        initializers: functions (root context, x) that put a stage's
            systems in their initial state (after the station's): at the
            scenario's initial joint positions when x is None, else from the
            robot's state x = [q; v].
    """

    builder: Any
    scenario: Any
    model: tuple
    X_WT0: Any
    q0: Any
    reference: Any = None
    reference_source: Any = None
    force_reference: Any = None
    force_steps: list | None = None
    tare_windows: list = field(default_factory=list)
    controller: Any = None
    controller_options: dict = field(default_factory=dict)
    controller_inputs: list = field(default_factory=list)
    state_inputs: list = field(default_factory=list)
    wrench_input: Any = None
    outputs: list = field(default_factory=list)
    command: tuple | None = None
    command_indices: Any = None
    control: str = "torque"
    systems: dict = field(default_factory=dict)
    initializers: list = field(default_factory=list)

    @property
    def task(self):
        return self.scenario.task

    @property
    def plant(self):
        """The controller's model plant."""
        return self.model[0]

    def add(self, name: str, system):
        """Adds ``system`` to the stack under ``name``; returns it."""
        self.systems[name] = self.builder.AddNamedSystem(name, system)
        return self.systems[name]

    def connect(self, source, sink, names) -> None:
        """Connects the outputs ``names`` of ``source`` to the inputs of the
        same names of ``sink``."""
        for name in names:
            self.builder.Connect(source.GetOutputPort(name), sink.GetInputPort(name))


class Stage:
    """A stage of the controller stack (see the module docstring). Every
    hook does nothing by default; a stage overrides what it needs."""

    #: The stage's name (plots, messages).
    name: str = ""
    #: The scenario sections it owns.
    sections: tuple[Section, ...] = ()
    #: (log name, exported stack port) it logs when active.
    logs: tuple[tuple[str, str], ...] = ()
    #: Which of those are functions of the time at the tick (not state
    #: outputs computed at the tick before): aligned as the references.
    reference_logs: tuple[str, ...] = ()
    #: A singularity-handling method's variant of the scenario's
    #: ``handling:`` section (a tagged union of every method's): the stage
    #: is active when the scenario selects it.
    handling_variant: type | None = None

    def active(self, scenario) -> bool:
        """Whether the scenario has this stage: its first section given (a
        handling method: its variant selected)."""
        if self.handling_variant is not None:
            return isinstance(scenario.handling, self.handling_variant)
        return getattr(scenario, self.sections[0].key) is not None

    def validate(self, scenario, model) -> None:
        """What this stage needs of the other sections and of the robot's
        model (a finalized plant of ``scenario.robot``); raises ConfigError.
        Each section's own fields are checked by its ``validate(prefix)``."""

    def plan(self, stack: StackBuilder) -> None:
        """Before any system is added."""

    def before_controller(self, stack: StackBuilder) -> None:
        """Between the references and the controller."""

    def after_controller(self, stack: StackBuilder) -> None:
        """Around the controller's outputs."""

    def metrics(self, run: RunData) -> dict:
        """This stage's figures of a run (its series into ``run.series``):
        :meth:`series`, then :meth:`figures` of :meth:`columns`. A stage
        that overrides it has no figures in streaming form."""
        self.series(run)
        return self.figures(self.columns(run), run)

    @property
    def streams(self) -> bool:
        """Whether its figures come in streaming form: :meth:`columns` of
        the run's spans end to end give :meth:`figures` what the whole
        run's would (the run's figures then at every control tick while its
        logs are decimated, ``runner._Decimator``)."""
        return type(self).metrics is Stage.metrics

    def series(self, run: RunData) -> None:
        """Its series of a run (for the plots) into ``run.series``."""

    def columns(self, run: RunData) -> dict:
        """Its per-sample columns of a run or of a span of one (a span's
        ``run.before``: the span before's last sample, or None): arrays
        along the samples, which the spans' give end to end."""
        del run
        return {}

    #: How :meth:`figures` reduces each of its columns (``np.max``,
    #: ``np.sum``, ...): a streamed run's columns are folded to one value
    #: each as they come (:meth:`fold`), so that they do not grow with it.
    folds: dict = {}

    def fold(self, columns: dict) -> dict:
        """``columns`` (its own, of some spans of a run) folded: each in
        :attr:`folds` to its reduction (one value, which :meth:`figures`
        reduces with the next spans' as the samples it stands for); the
        others as they are."""
        return {k: np.atleast_1d(self.folds[k](v)) if k in self.folds and v.size
                else v for k, v in columns.items()}  # fmt: skip

    def figures(self, columns: dict, run: RunData) -> dict:
        """Its figures from :meth:`columns` (the whole run's, or its spans'
        end to end; ``run``: the run, its ``t`` every sample's)."""
        del columns, run
        return {}

    def plots(self, out_dir: Path, run: RunData, title: str) -> None:
        """This stage's pictures of a run."""


def handling_method_alone(scenario, name: str) -> None:
    """A handling method is one at a time: not with the chapter 5 handler
    or the virtual joints (which are methods of their own)."""
    from opspace.analysis.validation import ConfigError

    for section in ("singularity_handler", "virtual_joints"):
        if getattr(scenario, section) is not None:
            raise ConfigError(
                f"handling: !{name} and {section} are two handling methods: choose one"
            )


__all__ = ["Plain", "Section", "Stage", "StackBuilder", "handling_method_alone"]
