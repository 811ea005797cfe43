"""BaseVelocityInterface: the link from the arm's controller to the
velocity-controlled base (thesis §8.2–8.3).

.. pydrake_system::

    name: BaseVelocityInterface
    input_ports:
    - velocity_command
    output_ports:
    - base_velocity_command

The controller computes δq for every joint at the arm's rate (Table 8.1);
the base's computer takes its part at its own, slower rate (default 200 Hz,
§8.2) over a TCP/IP link (§8.3). So: at each tick t_k = k T_b of the base's
clock the base part of δq is sampled; that sample reaches the base's servo
at t_k + delay and is held until the next one arrives. The output is the
command the servo sees: the latest sample with t_k ≤ t − delay (zero before
the first arrives).

The samples in flight are the system's discrete state (a ring of the last
ones and their stamps), so that a delay longer than T_b works.

**Lost packets and the watchdog.** Inside a loss window (an injected fault)
no sample is sent. The base's side stops the base, as a watchdog would, when
the latest sample it holds is more than ``watchdog`` seconds older than it
should be (t − delay − stamp > watchdog): the output is then zero until a
new sample arrives.
"""

import math
from dataclasses import dataclass

import numpy as np
from pydrake.systems.framework import LeafSystem

from opspace.analysis.faults import in_window
from opspace.analysis.validation import ConfigError


@dataclass
class BaseLinkConfig:
    """The base's computer and the link to it (§8.2–8.3)."""

    # The base's command rate [Hz] (§8.2: "e.g. 200 Hz").
    rate: float = 200.0
    # Latency of the TCP/IP link [s]. The thesis gives none; 4 ms is a
    # plausible round trip on a dedicated 100 Mbit/s link with two PCs'
    # network stacks in it (stated, not measured).
    delay: float = 0.004
    # The base stops when no new command has arrived for this long [s]
    # (beyond the link's delay); 0 turns the watchdog off.
    watchdog: float = 0.05

    def validate(self, prefix: str = "base.link") -> None:
        if not (math.isfinite(self.rate) and 0 < self.rate <= 10000):
            raise ConfigError(
                f"{prefix}.rate must be in (0, 10000] Hz, got {self.rate}"
            )
        if not (math.isfinite(self.delay) and 0 <= self.delay <= 1.0):
            raise ConfigError(f"{prefix}.delay must be in [0, 1] s, got {self.delay}")
        if not (math.isfinite(self.watchdog) and 0 <= self.watchdog <= 10.0):
            raise ConfigError(
                f"{prefix}.watchdog must be in [0, 10] s, got {self.watchdog}"
            )


class BaseVelocityInterface(LeafSystem):
    """See the module docstring.

    Args:
        num_velocities: n, the size of the controller's δq.
        base_indices: the entries of δq that belong to the base, in order.
        config: a :class:`BaseLinkConfig`.
        loss_windows: objects with ``start``, ``duration``: no packet is
            sent inside them (injected faults).
    """

    def __init__(self, num_velocities: int, base_indices, config: BaseLinkConfig,
                 loss_windows=()):  # fmt: skip
        super().__init__()
        self._losses = list(loss_windows)
        self._config = config
        self._indices = np.asarray(base_indices, dtype=int)
        self._k = k = self._indices.size
        self._period = 1.0 / config.rate
        # Slots enough for every sample still in flight, plus the one held.
        self._slots = int(math.ceil(config.delay / self._period)) + 2
        self._input = self.DeclareVectorInputPort("velocity_command", num_velocities)
        # [stamp, command...] per slot; stamps -inf mark empty slots.
        initial = np.zeros(self._slots * (1 + k))
        initial[:: 1 + k] = -np.inf
        self._ring = self.DeclareDiscreteState(initial)
        self._next = self.DeclareDiscreteState(1)  # the slot the next sample takes
        self.DeclareVectorOutputPort("base_velocity_command", k, self._calc_output)
        self.DeclarePeriodicDiscreteUpdateEvent(
            period_sec=self._period, offset_sec=0.0, update=self._sample
        )

    @property
    def config(self) -> BaseLinkConfig:
        return self._config

    @property
    def period(self) -> float:
        """T_b, the base's clock period [s]."""
        return self._period

    def _sample(self, context, discrete_state) -> None:
        if in_window(context.get_time(), self._losses) >= 0:
            return  # the packet is lost
        k = self._k
        ring = discrete_state.get_mutable_value(self._ring)
        slot = int(context.get_discrete_state(self._next).GetAtIndex(0))
        row = slot * (1 + k)
        ring[row] = context.get_time()
        ring[row + 1 : row + 1 + k] = self._input.Eval(context)[self._indices]
        discrete_state.get_mutable_value(self._next)[0] = (slot + 1) % self._slots

    def _calc_output(self, context, output) -> None:
        k, t = self._k, context.get_time()
        ring = context.get_discrete_state(self._ring).value()
        # A sample is delivered once its stamp is `delay` old (to 1 ns, so
        # that a delay of exactly n periods lands on the base's tick); the
        # latest delivered is the first slot with the largest such stamp
        # (an empty slot's -inf counts as delivered: it reads zero). Plain
        # floats over the few slots (numpy's calls cost 40 µs a tick here).
        threshold = t - self._config.delay + 1e-9
        latest, newest = -1, -math.inf
        for slot, stamp in enumerate(ring[:: 1 + k].tolist()):
            if stamp <= threshold and (latest < 0 or stamp > newest):
                latest, newest = slot, stamp
        if latest < 0:
            output.SetFromVector(np.zeros(k))
            return
        watchdog = self._config.watchdog
        # Stale by more than the watchdog (beyond one base period of hold).
        age = t - self._config.delay - newest
        if watchdog > 0 and age > watchdog + self._period + 1e-9:
            output.SetFromVector(np.zeros(k))
            return
        row = latest * (1 + k)
        output.SetFromVector(ring[row + 1 : row + 1 + k])
