"""The figures of a run (``metrics.json``), computed from its logs.

Every function takes plain arrays (time along the last axis, as Drake's
``VectorLog.data()``), so that the numbers can be recomputed from ``log.npz``
(a run logged at every tick; with ``log_period`` the figures are every
tick's, streamed as the run went, and ``log.npz`` keeps every N-th tick).
The keys and their meaning are the table of ``DESIGN.md`` (SI units, in the
key's name); scenario-specific keys are documented in ``docs/metrics.md``.
"""

from __future__ import annotations

import numpy as np


def tool_pose_errors(p_WT, R_WT, X_desired, motion_axes, task_rows=None) -> dict:
    """Position and orientation errors on the axes under motion control.

    Args:
        p_WT: 3×N actual tool positions (world).
        R_WT: N actual tool orientations (3×3 arrays).
        X_desired: 7×N desired poses [x y z qw qx qy qz].
        motion_axes: six 0/1 flags per tool axis (1 = motion control).
        task_rows: six 0/1 flags per world axis [vx vy vz ωx ωy ωz] that
            the task controls (None: all); the others count as no error.

    Returns:
        e_p_W, e_o_W (3×N, m and rad, dφ of 2.46) in the world on the task's
        rows; e_p_T, e_o_T, the same in the tool frame with the force axes
        zeroed; norm_p, norm_o, their norms per sample; and the three
        figures of :func:`pose_figures`.
    """
    sigma = np.asarray(motion_axes, dtype=float)
    rows = np.ones(6) if task_rows is None else np.asarray(task_rows, dtype=float)
    R = np.asarray(R_WT, dtype=float).reshape(-1, 3, 3)  # N × 3 × 3
    X_desired = np.asarray(X_desired, dtype=float)
    # a reference (or a state) that read NaN: no error there
    bad = ~(np.isfinite(X_desired).all(axis=0) & np.isfinite(p_WT).all(axis=0))
    with np.errstate(invalid="ignore"):  # (the bad samples: NaN below)
        R_d = _rotations_of_quaternions(np.where(bad, 1.0, X_desired[3:]))
        e_p_W = rows[:3, None] * (p_WT - X_desired[:3])
        # dφ = -½ vee(R_d Rᵀ - R R_dᵀ) (2.46, task_space.orientation_error)
        M = np.einsum("kij,klj->kil", R_d, R)
        e_o_W = -0.5 * np.stack([M[:, 2, 1] - M[:, 1, 2], M[:, 0, 2] - M[:, 2, 0],
                                 M[:, 1, 0] - M[:, 0, 1]])  # fmt: skip
        e_o_W *= rows[3:, None]
        e_p = sigma[:3, None] * np.einsum("kji,jk->ik", R, e_p_W)  # Rᵀ e
        e_o = sigma[3:, None] * np.einsum("kji,jk->ik", R, e_o_W)
    for e in (e_p_W, e_o_W, e_p, e_o):
        e[:, bad] = np.nan
    series = {"e_p_W": e_p_W, "e_o_W": e_o_W, "e_p_T": e_p, "e_o_T": e_o,
              "norm_p": np.linalg.norm(e_p, axis=0),
              "norm_o": np.linalg.norm(e_o, axis=0)}  # fmt: skip
    return series | pose_figures(series["norm_p"], series["norm_o"])


def pose_figures(norm_p, norm_o) -> dict:
    """position_error_max_m, position_error_rms_m, orientation_error_max_rad
    of the per-sample error norms (NaN where the sample had no reference:
    left out; None when no sample had one)."""
    valid = np.isfinite(norm_p)
    if not valid.any():
        return {"position_error_max_m": None, "position_error_rms_m": None,
                "orientation_error_max_rad": None}  # fmt: skip
    norm_p, norm_o = norm_p[valid], norm_o[valid]
    return {
        "position_error_max_m": float(norm_p.max()),
        "position_error_rms_m": float(np.sqrt(np.mean(norm_p**2))),
        "orientation_error_max_rad": float(norm_o.max()),
    }


def _rotations_of_quaternions(q) -> np.ndarray:
    """N × 3 × 3 rotation matrices of the 4 × N quaternions [w x y z]
    (normalised first), the matrix Drake's RotationMatrix(Quaternion) makes."""
    w, x, y, z = np.asarray(q, float) / np.linalg.norm(q, axis=0)
    R = np.empty((w.size, 3, 3))
    R[:, 0, 0] = 1 - 2 * (y * y + z * z)
    R[:, 0, 1] = 2 * (x * y - w * z)
    R[:, 0, 2] = 2 * (x * z + w * y)
    R[:, 1, 0] = 2 * (x * y + w * z)
    R[:, 1, 1] = 1 - 2 * (x * x + z * z)
    R[:, 1, 2] = 2 * (y * z - w * x)
    R[:, 2, 0] = 2 * (x * z - w * y)
    R[:, 2, 1] = 2 * (y * z + w * x)
    R[:, 2, 2] = 1 - 2 * (x * x + y * y)
    return R


def per_tick_jumps(tau) -> np.ndarray:
    """Each tick's largest change of τ (any joint) from the tick before:
    ``tau`` (joints × ticks, at least two)."""
    return np.abs(np.diff(tau, axis=1)).max(axis=0)


def torque_figures(tau, per_tick=None, abs_max=None, jumps=None) -> dict:
    """Largest |τ|, the largest change of τ between two control ticks, and
    the 99th percentile over ticks of a tick's largest change (any joint):
    a smooth arm has both small; one that chatters has a p99 near its max,
    one kicked once a max far above its p99. ``tau`` is sampled every tick;
    from decimated logs, ``abs_max`` and either ``per_tick`` (each tick's
    largest change) or ``jumps`` (their max and p99) are the figures the
    run kept from every tick."""
    top = float(np.abs(tau).max()) if abs_max is None else float(abs_max)
    if jumps is None:
        if per_tick is None:
            per_tick = per_tick_jumps(tau) if tau.shape[1] > 1 else np.zeros(1)
        jumps = (per_tick.max(), np.percentile(per_tick, 99))
    return {
        "torque_max_Nm": top,
        "torque_jump_max_Nm": float(jumps[0]),
        "torque_jump_p99_Nm": float(jumps[1]),
    }


class Largest:
    """The ``k`` largest of the values added, and how many came: their
    maximum, and a high percentile of them all as ``np.percentile`` gives
    it (its linear method), while at most 2k values are held, whatever
    their number (a run's per-tick figures; :meth:`percentile` needs k over
    the share of the values above it, plus two)."""

    def __init__(self, k: int):
        self.k, self.n = int(k), 0
        self._top = np.empty(0)
        self._nan = False

    def add(self, values) -> None:
        values = np.asarray(values, float).ravel()
        self.n += values.size
        self._nan = self._nan or bool(np.isnan(values).any())
        top = np.concatenate([self._top, values[~np.isnan(values)]])
        if top.size > 2 * self.k:
            top = np.partition(top, top.size - self.k)[-self.k :]
        self._top = top

    def max(self) -> float:
        return np.nan if self._nan else float(self._top.max())

    def percentile(self, q: float) -> float:
        if self._nan:
            return np.nan
        top = np.sort(self._top)
        quantile = q / 100.0
        index = (self.n - 1) * quantile  # (numpy's, its linear method)
        below = int(np.floor(index))
        gamma = index - below
        base = self.n - top.size  # the values not held: the smallest
        # (of those held, only the k largest are surely the k largest of all)
        if self.n - below > self.k:
            raise ValueError(f"the {q}th percentile of {self.n} values needs more "
                             f"than the {self.k} largest kept")  # fmt: skip
        a = top[below - base]
        b = top[min(below + 1, self.n - 1) - base]
        return float(b - (b - a) * (1 - gamma) if gamma >= 0.5 else a + (b - a) * gamma)


def path_deviations(p_WT, p_desired) -> np.ndarray:
    """The pad's deviation from the planned path in the world's x–y (what a
    ruler on the part measures, whatever the controller's axes): the
    horizontal distance between the tool point and the reference's point at
    the same sample [m]."""
    return np.linalg.norm(np.asarray(p_WT)[:2] - np.asarray(p_desired)[:2], axis=0)


def path_deviation_figures(d, mask) -> dict:
    """Max and RMS of the :func:`path_deviations` ``d`` over the samples of
    ``mask`` (None where it selects none, or a sample is not finite)."""
    d = np.asarray(d, float)
    d = d[np.asarray(mask, dtype=bool) & np.isfinite(d)]
    if not d.size:
        return {"path_deviation_max_m": None, "path_deviation_rms_m": None}
    return {"path_deviation_max_m": float(d.max()),
            "path_deviation_rms_m": float(np.sqrt(np.mean(d**2)))}  # fmt: skip


def settled_mask(t, change_times, first_contact, settle_time) -> np.ndarray:
    """True where t is after first contact and outside every settling window
    [tc, tc + settle_time) of the change times tc. (The windows have one
    length: t is in one iff it is in the window of the last change at or
    before it.)"""
    t = np.asarray(t, float)
    mask = t >= first_contact + settle_time
    changes = np.sort(np.asarray(change_times, float))
    if changes.size:
        last = np.searchsorted(changes, t, side="right") - 1
        inside = (last >= 0) & (t < changes[np.maximum(last, 0)] + settle_time)
        mask &= ~inside
    return mask


def planned_pressing(F_d) -> np.ndarray:
    """Where the force reference ``F_d`` (N samples, along the pressing
    axis) asks the pad to press: F_d > 0, less a planned lift-off's ramp
    down (the samples over which F_d falls, without rising, to zero or
    below: the pad may leave the surface before the reference reaches
    zero)."""
    F_d = np.asarray(F_d, float)
    pressing = F_d > 0
    for k in np.flatnonzero(~pressing[1:] & pressing[:-1]) + 1:
        j = k - 1  # back over the ramp down: each sample below the one before
        while j > 0 and F_d[j - 1] > F_d[j]:
            pressing[j] = False
            j -= 1
    return pressing


def landing_settled_mask(t, pressing, in_contact, settle_time) -> np.ndarray:
    """True where the pad is meant to press and has settled: in each run of
    ``pressing`` samples (the force reference pushing; between them the
    planned free air of a lift-off and its re-tare), from the first sample
    in contact plus ``settle_time`` to the run's end. With one landing and
    the reference pushing from then on: t ≥ first contact + settle_time."""
    t, pressing = np.asarray(t, float), np.asarray(pressing, bool)
    in_contact = np.asarray(in_contact, bool)
    mask = np.zeros(t.shape, dtype=bool)
    edges = np.flatnonzero(np.diff(np.r_[0, pressing.astype(int), 0]))
    for start, end in zip(edges[::2], edges[1::2], strict=True):
        touching = np.flatnonzero(in_contact[start:end])
        if touching.size:
            landed = t[start + touching[0]]
            mask[start:end] = t[start:end] >= landed + settle_time
    return mask


def pressing_runs(F_d, in_contact) -> np.ndarray:
    """Where the pad is meant to press: :func:`planned_pressing` of each row
    of ``F_d`` (one or more force axes, k × N or N), any of them, and
    everything before the first contact (the approach is one run with the
    landing)."""
    F_d = np.atleast_2d(np.asarray(F_d, float))
    pressing = np.zeros(F_d.shape[1], dtype=bool)
    for row in F_d:
        pressing |= planned_pressing(row)
    pressing[: int(np.argmax(in_contact))] = True
    return pressing


def settled_after_landings(t, F_d, in_contact, settle_time) -> np.ndarray:
    """:func:`landing_settled_mask` of :func:`pressing_runs`: after each
    landing's settle window, outside the planned lift-offs."""
    pressing = pressing_runs(F_d, in_contact)
    return landing_settled_mask(t, pressing, in_contact, settle_time)


def missed_landings(pressing, in_contact) -> int:
    """The runs of ``pressing`` samples with no sample in contact (a pad
    that did not land again after a planned lift-off)."""
    pressing, in_contact = np.asarray(pressing, bool), np.asarray(in_contact, bool)
    edges = np.flatnonzero(np.diff(np.r_[0, pressing.astype(int), 0]))
    return sum(not in_contact[a:b].any()
               for a, b in zip(edges[::2], edges[1::2], strict=True))  # fmt: skip


def force_figures(
    t,
    f_contact_T,
    F_desired_T,
    motion_axes,
    *,
    settle_time: float,
    band: float,
    contact_threshold: float,
    f_measured_T=None,
) -> dict:
    """Force-control figures on the axes under force control.

    Args:
        t: N times [s].
        f_contact_T: 6×N true wrench the tool exerts on the environment, in T.
        F_desired_T: 6×N desired wrench, in T.
        motion_axes: six 0/1 flags (0 = force control).
        settle_time: window after each reference change and first contact [s].
        band: half-width of the in-band test [N].
        contact_threshold: contact is on while |f| exceeds this [N].
        f_measured_T: 6×N measured wrench in T (optional, for the sensor's
            own error figure).
    """
    axes = np.nonzero(1 - np.asarray(motion_axes))[0]
    out: dict = {}
    if axes.size == 0:
        return out
    force_norm = np.linalg.norm(f_contact_T[:3], axis=0)
    in_contact = force_norm > contact_threshold
    if not np.any(in_contact):
        out.update(contact_lost=True, first_contact_s=None)
        return out
    first = float(t[np.argmax(in_contact)])
    changes = t[1:][np.any(F_desired_T[:, 1:] != F_desired_T[:, :-1], axis=0)]
    mask = settled_mask(t, changes, first, settle_time)
    error = np.abs(F_desired_T[axes] - f_contact_T[axes]).max(axis=0)
    after = t >= first
    # lost: off the surface where it was meant to press and had settled
    # (not in a planned lift-off: the reference not pushing along any axis)
    forces = F_desired_T[axes[axes < 3]]  # the forces (as the law's free-air test)
    pressing = pressing_runs(forces, in_contact)
    lost = bool(np.any(~in_contact[landing_settled_mask(t, pressing, in_contact,
                                                        settle_time)]))  # fmt: skip
    # and a landing after a lift-off that never touched down
    lost = lost or missed_landings(pressing, in_contact) > 0
    out.update(
        first_contact_s=first,
        contact_lost=lost,
        force_error_settled_max_N=float(error[mask].max()) if mask.any() else None,
        force_in_band_fraction=float(np.mean(error[after & in_contact] <= band)),
    )
    if f_measured_T is not None and mask.any():
        measured_error = np.abs(F_desired_T[axes] - f_measured_T[axes]).max(axis=0)
        out["force_error_measured_settled_max_N"] = float(measured_error[mask].max())
    # Step figures: each jump of the reference after first contact (a change
    # of more than the band in one sample; a ramp has none, and then the
    # figures are absent).
    step = np.abs(np.diff(F_desired_T[axes], axis=1)).max(axis=0) > band
    jumps = [float(tc) for tc in t[1:][step]]
    overshoots, settling = [], []
    for tc in jumps:
        if tc < first:
            continue
        k0 = int(np.searchsorted(t, tc))
        before = F_desired_T[axes, k0 - 1]
        target = F_desired_T[axes, k0]
        delta = target - before
        nxt = [c for c in jumps if c > tc]
        end = nxt[0] if nxt else t[-1] + 1.0
        window = (t >= tc) & (t < end)
        f_win = f_contact_T[axes][:, window]
        signed = (f_win - target[:, None]) * np.sign(delta)[:, None]
        overshoots.append(float(max(signed.max(), 0.0)))
        err_win = np.abs(f_win - target[:, None]).max(axis=0)
        outside = np.nonzero(err_win > band)[0]
        t_win = t[window]
        settling.append(float(t_win[outside[-1]] - tc) if outside.size else 0.0)
    if overshoots:
        out["force_step_overshoot_max_N"] = max(overshoots)
        out["force_step_settling_time_max_s"] = max(settling)
        out["force_step_count"] = len(overshoots)
    return out


def tool_normal_angles_deg(R_WT, normals_W) -> np.ndarray:
    """Angle between the tool's z axis and the inward surface normal (-n) at
    every sample [deg]: ``R_WT`` N rotations (3×3), ``normals_W`` N unit
    normals (N × 3)."""
    z = np.asarray(R_WT, float).reshape(-1, 3, 3)[:, :, 2]
    n = np.asarray(normals_W, float)
    if n.ndim != 2 or n.shape[1] != 3 or len(n) != len(z):
        raise ValueError(f"{len(z)} rotations: the normals must be {len(z)} × 3, "
                         f"got {n.shape}")  # fmt: skip
    cosine = -(z[:, 0] * n[:, 0] + z[:, 1] * n[:, 1] + z[:, 2] * n[:, 2])
    return np.degrees(np.arccos(np.clip(cosine, -1.0, 1.0)))


def tool_normal_angle_max_deg(R_WT, normals_W, in_contact,
                              angles=None) -> float | None:  # fmt: skip
    """Largest angle between the tool's z axis and the inward surface normal
    (-n) while in contact [deg] (``angles``: those of
    :func:`tool_normal_angles_deg`, when already computed)."""
    in_contact = np.asarray(in_contact, dtype=bool)
    if angles is None:
        angles = tool_normal_angles_deg(R_WT, normals_W)
    angles = angles[in_contact]
    angles = angles[np.isfinite(angles)]  # (no normal off the canopy's footprint)
    return float(angles.max()) if angles.size else None


def handler_figures(t, s, thresholds, inside, e_p_T, e_o_T, window=0.05) -> dict:
    """The singularity handler's figures (docs/metrics.md).

    Args:
        t: N sample times [s].
        s: k × N factor values s_i(q).
        thresholds: k thresholds s0_i.
        inside: k × N region membership (0/1, the handler's, with its
            hysteresis).
        e_p_T, e_o_T: 3 × N position [m] and orientation [rad] errors.
        window: how long after a region exit the error jump is read [s].

    Returns:
        final_position_error_m, final_orientation_error_rad (the last
        sample); singular_region_time_s (time inside any region);
        region_boundary_crossings (how often |s_i| crosses s0_i, summed over
        the singularities); exit_error_jump_m (the largest
        |e_p(t) − e_p(t_exit)| within ``window`` after an exit, 0 without
        exits); exits (their count).
    """
    t = np.asarray(t, float)
    s = np.atleast_2d(np.asarray(s, float))
    inside = np.atleast_2d(np.asarray(inside, float)) > 0.5
    dt = np.diff(t, append=t[-1]) if t.size else t
    crossings = 0
    for row, s0 in zip(s, thresholds, strict=True):
        outside = np.abs(row) > s0
        crossings += int(np.count_nonzero(outside[1:] != outside[:-1]))
    jump = 0.0
    exits = 0
    for row in inside:
        for k in np.nonzero(row[:-1] & ~row[1:])[0] + 1:
            exits += 1
            after = (t > t[k]) & (t <= t[k] + window)
            if after.any():
                d = np.linalg.norm(e_p_T[:, after] - e_p_T[:, [k]], axis=0)
                jump = max(jump, float(d.max()))
    return {
        "final_position_error_m": float(np.linalg.norm(e_p_T[:, -1])),
        "final_orientation_error_rad": float(np.linalg.norm(e_o_T[:, -1])),
        "singular_region_time_s": float(np.sum(dt[inside.any(axis=0)])),
        "region_boundary_crossings": crossings,
        "exit_error_jump_m": jump,
        "region_exits": exits,
    }


def after_exit_errors(t, det_J, e_p, e_o, relative: float = 1e-3) -> dict:
    """The tracking error after the run's last pass near a singularity: the
    samples after the last one where |det J| < ``relative`` × max |det J|
    (NaN samples of det J are skipped). Keys ``exit_time_s`` (None: never
    near), ``position_error_max_after_exit_m``,
    ``orientation_error_max_after_exit_rad`` (over the whole run when never
    near)."""
    det = np.abs(np.asarray(det_J, dtype=float))
    valid = np.isfinite(det)
    if not valid.any():
        return {}
    near = valid & (det < relative * det[valid].max())
    start, exit_time = 0, None
    if near.any():
        last = int(np.flatnonzero(near)[-1])
        start, exit_time = last + 1, float(t[last])
    norm_p = np.linalg.norm(e_p[:, start:], axis=0)
    norm_o = np.linalg.norm(e_o[:, start:], axis=0)
    return {
        "exit_time_s": exit_time,
        "position_error_max_after_exit_m": float(norm_p.max()) if norm_p.size else 0.0,
        "orientation_error_max_after_exit_rad": (
            float(norm_o.max()) if norm_o.size else 0.0
        ),
    }
