"""The timing of the coverage job's moves (analysis/coverage_job.py): every
segment starts and ends at rest, its speed blended in and out by a quintic
smoothstep, and lasts what its length at cruise speed takes, at least its
two ramps."""

__all__ = ["move_duration", "ramp_profile"]


def ramp_profile(t: float, length: float, duration: float,
                 ramp: float) -> tuple[float, float, float]:  # fmt: skip
    """(s, ṡ, s̈) of a rest-to-rest move over ``length`` in ``duration``:
    the speed blended in over ``ramp`` by the quintic smoothstep h(τ) =
    10τ³ − 15τ⁴ + 6τ⁵, cruising at v, blended out; v = length /
    (duration − ramp) (each ramp covers v ramp / 2). Clamped outside
    [0, duration]."""
    if t <= 0.0 or length == 0.0:
        return 0.0, 0.0, 0.0
    if t >= duration:
        return length, 0.0, 0.0
    v = length / (duration - ramp)

    def up(tau):  # distance, speed, acceleration of the ramp up at τ
        return (ramp * v * tau**4 * (2.5 - 3.0 * tau + tau**2),
                v * tau**3 * (10.0 - 15.0 * tau + 6.0 * tau**2),
                v / ramp * 30.0 * tau**2 * (1.0 - tau) ** 2)  # fmt: skip

    if t < ramp:
        return up(t / ramp)
    if t > duration - ramp:
        s, ds, dds = up((duration - t) / ramp)
        return length - s, ds, -dds
    return v * ramp / 2 + v * (t - ramp), v, 0.0


def move_duration(length: float, speed: float, ramp: float) -> float:
    """A move's time at cruise ``speed`` (at least two ramps: a short move
    is all ramp)."""
    return max(length / speed + ramp, 2.0 * ramp)
