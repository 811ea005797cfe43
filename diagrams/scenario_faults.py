"""Injected faults of a scenario (``faults:``), for reliability tests:
the F/T reading's dropouts and spikes, the base link's lost packets, a
reference that reads NaN (docs/reliability.md)."""

from dataclasses import dataclass, field

from opspace.diagrams.scenario_parts import (
    ScenarioError,
    _finite,
    _length,
    _nonnegative,
    _positive,
)


@dataclass
class FaultWindow:
    """A time window [start, start + duration) [s]."""

    start: float = 0.0
    duration: float = 0.05

    def validate(self, prefix: str) -> None:
        _nonnegative(f"{prefix}.start", self.start)
        _positive(f"{prefix}.duration", self.duration)


@dataclass
class SensorFault:
    """A fault of the F/T reading: "nan" or "stale" (dropouts) or "spike"
    (the reading plus `wrench`) inside its window."""

    kind: str = "nan"
    start: float = 0.0  # [s]
    duration: float = 0.05  # [s]
    wrench: list[float] = field(default_factory=lambda: [0.0] * 6)  # [N, N m] in S

    def validate(self, prefix: str) -> None:
        if self.kind not in ("nan", "stale", "spike"):
            raise ScenarioError(
                f"{prefix}.kind must be nan, stale or spike, got {self.kind!r}"
            )
        _nonnegative(f"{prefix}.start", self.start)
        _positive(f"{prefix}.duration", self.duration)
        _length(f"{prefix}.wrench", self.wrench, 6)
        for value in self.wrench:
            _finite(f"{prefix}.wrench", value)


@dataclass
class FaultsConfig:
    """Injected faults, for reliability tests (docs/reliability.md)."""

    # Faults of the F/T sensor's reading.
    sensor: list[SensorFault] = field(default_factory=list)
    # Windows in which no packet of the base's link arrives (a velocity-
    # controlled base; its watchdog, base.link.watchdog, stops the base).
    link_loss: list[FaultWindow] = field(default_factory=list)
    # Windows in which the motion reference reads NaN.
    reference_nan: list[FaultWindow] = field(default_factory=list)

    def validate(self, prefix: str) -> None:
        for name in ("sensor", "link_loss", "reference_nan"):
            for i, item in enumerate(getattr(self, name)):
                item.validate(f"{prefix}.{name}[{i}]")

    @property
    def empty(self) -> bool:
        return not (self.sensor or self.link_loss or self.reference_nan)
