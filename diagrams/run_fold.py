"""A run's figures folded into running accumulators as the columns come
(:class:`FoldedFigures`), so that the memory a run's figures take does not
grow with the run: the streamed figures' reduction
(:mod:`opspace.diagrams.run_stream`), equal to the batch one's
(``run_metrics.reduce_figures`` of the whole run's columns; the tests hold
the two to 1e-12, tests/diagrams/test_run_fold.py).

Every figure is a maximum, a sum, a count or a first time over the samples
a mask selects. The masks are the batch functions of
:mod:`opspace.analysis.metrics` applied to the columns kept (the tail),
given what the samples folded before them leave them (the first contact,
the last change of the force reference, the force reference's last sample,
the pressing run open at the fold: whether and when it landed). One mask is
not causal: ``planned_pressing`` takes back the samples of a planned
lift-off's ramp down once the reference reaches zero, so a sample is final
only once the reference has stopped falling after it: a fold keeps the
samples from the last one into which no pressing row fell (the ramp down
under way, a second or so, stays; a reference that falls for long, or is
NaN, keeps its samples until it stops).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from opspace.analysis import metrics as mx
from opspace.diagrams.run_metrics import run_warnings, speed_figures


def _max(acc, values):
    """The running maximum (``ndarray.max``'s: a NaN stays NaN), None while
    no value came."""
    if values.size == 0:
        return acc
    top = values.max()
    return top if acc is None else np.maximum(acc, top)


def _min(acc, values):
    if values.size == 0:
        return acc
    low = values.min()
    return low if acc is None else np.minimum(acc, low)


@dataclass
class _Pressing:
    """A pressing mask's context at a fold (``mx.pressing_runs`` of some
    rows of the force reference): the last folded sample's pressing, and
    whether (and when) the run open there landed."""

    rows: tuple
    pressing: bool | None = None  # None: nothing folded yet
    landed: float | None = None
    last_t: float = 0.0
    missed: int = 0  # pressing runs ended without contact
    lost: bool = False  # off the surface where it was meant to press, settled


class FoldedFigures:
    """The accumulators of ``run_metrics.reduce_figures``' figures: fed the
    columns of ``run_metrics.derive`` (:meth:`fold`, oldest first), they
    give back the samples not yet final; :meth:`figures` reduces them."""

    def __init__(self, scenario, station):
        self._scenario, self._station = scenario, station
        self._m = scenario.metrics
        sigma = np.asarray(scenario.controller.motion_axes)
        self._force = 0 in sigma
        self._axes = np.nonzero(1 - sigma)[0]
        self._canopy = station.canopy is not None
        self.n = 0  # samples folded
        self.t_end = None
        # the running figures (None: no sample yet), and their counts
        none = ("p_max o_max v_max ratio_max ratio_at det_min far_max off_t "
                "err_max meas_max "
                "err2_max d_max angle_max angle_settled_max over last_out "
                "over_max settling_max").split()  # fmt: skip
        counts = ("n_valid n_over n_off n_settled n_contact n_contact_band n_window "
                  "n_window_band n_settled2 n_polished d_n steps").split()  # fmt: skip
        a = dict.fromkeys(none) | dict.fromkeys(counts, 0)
        a.update(p_sq=0.0, d_sq=0.0, finite=True)
        self._a = a
        self._first = None  # the first contact's time
        self._F_prev = None  # the force reference's last folded sample
        self._last_change = None  # the time it last changed (folded)
        self._step = None  # the open step: (tc, target, sign)
        self._press = _Pressing(tuple(int(i) for i in self._axes[self._axes < 3]))
        self._press2 = _Pressing((2,))  # the canopy's (its normal force)
        # the rows whose walk-backs a fold must not cut (both masks')
        rows = set(self._press.rows) | set(self._press2.rows if self._canopy else ())
        self._rows = sorted(rows)

    # -- folding -------------------------------------------------------------

    def fold(self, columns: dict, final: bool = False) -> dict:
        """Fold the final samples of ``columns`` (the tail a fold before
        gave back, and the samples after it, end to end); returns the rest,
        to be given back with the next samples. ``final``: the run ended
        (every sample is final)."""
        t = columns.get("t")
        if t is None or t.size == 0:
            return columns
        n = t.size
        if self._force:
            in_contact = columns["in_contact"]
            if self._first is None and in_contact.any():
                self._first = float(t[np.argmax(in_contact)])
        m = n if final else self._final_count(columns)
        if m == 0:
            return columns
        self._fold_plain(columns, m)
        if self._force:
            self._fold_force(columns, m)
        self.n += m
        self.t_end = float(t[m - 1])
        if final:
            self._close_step()
        return {k: v[..., m:].copy() for k, v in columns.items()}

    def _final_count(self, columns) -> int:
        """How many of the samples are final: those before the last sample
        where none of the pressing rows fell (``planned_pressing``'s
        walk-back from a later ramp down to zero stops there, and the next
        window's own walk-back cannot take back its first sample). Before
        the first contact too: the first contact's sample itself can be
        taken back (an approach run that then missed its landing)."""
        n = columns["t"].size
        if not self._force:
            return n
        rows = self._rows
        if not rows:
            return n - 1
        F = columns["F_desired"][rows]
        shift = 0
        if self._F_prev is not None:
            F, shift = np.hstack([self._F_prev[rows, None], F]), 1
        held = np.all(F[:, :-1] <= F[:, 1:], axis=0)  # no row fell into it
        cuts = np.flatnonzero(held) + 1 - shift  # (window indices)
        return int(cuts[-1]) if cuts.size else 0

    def _fold_plain(self, c, m) -> None:
        a = self._a
        norm_p, norm_o = c["norm_p"][:m], c["norm_o"][:m]
        valid = np.isfinite(norm_p)
        a["n_valid"] += int(np.count_nonzero(valid))
        a["p_max"] = _max(a["p_max"], norm_p[valid])
        a["p_sq"] += float(np.sum(norm_p[valid] ** 2))
        a["o_max"] = _max(a["o_max"], norm_o[valid])
        a["v_max"] = _max(a["v_max"], c["v_max"][:m])
        ratio = c["v_ratio"][:m]
        a["n_over"] += int(np.count_nonzero(ratio > 1.0))
        if m:  # the joint of the first largest (or first NaN), as batch's
            k, prev = int(np.argmax(ratio)), a["ratio_max"]
            top = ratio[k]
            if prev is None or top > prev or (np.isnan(top) and not np.isnan(prev)):
                a["ratio_at"] = int(c["v_ratio_at"][k])
            a["ratio_max"] = _max(prev, ratio)
        a["finite"] = a["finite"] and bool(c["finite"][:m].all())
        if "det_J_arm" in c:
            det = c["det_J_arm"][:m]
            a["det_min"] = _min(a["det_min"], np.abs(det[np.isfinite(det)]))
        if "off" in c:
            off = c["off"][:m]
            if a["off_t"] is None and off.any():
                a["off_t"] = float(c["t"][np.argmax(off)])
            a["n_off"] += int(np.count_nonzero(off))
        if "far" in c:
            far = c["far"][:m]
            a["far_max"] = _max(a["far_max"], far[np.isfinite(far)])

    def _fold_force(self, c, m) -> None:
        a, ms, axes = self._a, self._m, self._axes
        t, F, f = c["t"], c["F_desired"], c["f_true_T"]
        in_contact = c["in_contact"]
        # the settled mask (after first contact, outside each change's window)
        differs = np.any(F[:, 1:] != F[:, :-1], axis=0)
        if self._F_prev is not None:
            differs = np.r_[np.any(F[:, 0] != self._F_prev), differs]
        else:
            differs = np.r_[False, differs]
        changes = t[differs]
        if self._last_change is not None:
            changes = np.r_[self._last_change, changes]
        first = np.inf if self._first is None else self._first
        settled = mx.settled_mask(t, changes, first, ms.settle_time)[:m]
        error = np.abs(F[axes] - f[axes]).max(axis=0)[:m]
        a["err_max"] = _max(a["err_max"], error[settled])
        a["n_settled"] += int(np.count_nonzero(settled))
        if "f_meas_T" in c:
            measured = np.abs(F[axes] - c["f_meas_T"][axes]).max(axis=0)[:m]
            a["meas_max"] = _max(a["meas_max"], measured[settled])
        ic = in_contact[:m]
        a["n_contact"] += int(np.count_nonzero(ic))
        a["n_contact_band"] += int(np.count_nonzero(error[ic] <= ms.force_band))
        self._landing(self._press, t, F, in_contact, m)
        if self._canopy:
            landed2 = self._landing(self._press2, t, F, in_contact, m)
            error2 = np.abs(f[2] - F[2])[:m]
            window = landed2 & ic
            in_band = error2 <= ms.force_band
            a["n_window"] += int(np.count_nonzero(window))
            a["n_window_band"] += int(np.count_nonzero(in_band[window]))
            a["err2_max"] = _max(a["err2_max"], error2[landed2])
            a["n_settled2"] += int(np.count_nonzero(landed2))
            a["n_polished"] += int(np.count_nonzero(ic[landed2] & in_band[landed2]))
            d = c["d"][:m]
            d = d[window & np.isfinite(d)]
            a["d_max"] = _max(a["d_max"], d)
            a["d_sq"] += float(np.sum(d**2))
            a["d_n"] += d.size
        else:
            landed2 = None
        if "angle" in c:
            angle = c["angle"][:m]
            keep = ic & np.isfinite(angle)
            a["angle_max"] = _max(a["angle_max"], angle[keep])
            if landed2 is not None:
                a["angle_settled_max"] = _max(
                    a["angle_settled_max"], angle[keep & landed2]
                )
        self._fold_steps(t[:m], F[:, :m], f[:, :m])
        if differs[:m].any():
            self._last_change = float(t[:m][differs[:m]][-1])
        self._F_prev = F[:, m - 1].copy()

    def _landing(self, press: _Pressing, t, F, in_contact, m) -> np.ndarray:
        """The folded samples' ``mx.landing_settled_mask`` (of
        ``mx.pressing_runs`` of ``press.rows``), counting the pressing runs
        that ended without a landing and the settled samples off the
        surface; ``press`` carried to the samples after ``m``."""
        n = t.size
        pressing = np.zeros(n, dtype=bool)
        for r in press.rows:
            pressing |= mx.planned_pressing(F[r])
        if self._first is None:  # (the approach: one run with the landing)
            pressing[:] = True
        elif self._first >= t[0]:
            pressing[: int(np.argmax(t >= self._first))] = True
        ctx = press.pressing is not None
        if ctx:  # the last folded sample: its run's landing, if it landed
            landed = press.landed is not None
            t_ext = np.r_[press.landed if landed else press.last_t, t]
            p_ext = np.r_[press.pressing, pressing]
            c_ext = np.r_[press.pressing and landed, in_contact]
        else:
            t_ext, p_ext, c_ext = t, pressing, np.asarray(in_contact, bool)
        mask = mx.landing_settled_mask(t_ext, p_ext, c_ext, self._m.settle_time)
        k = int(ctx)
        settled = mask[k : k + m]
        press.lost = press.lost or bool(np.any(~in_contact[:m] & settled))
        # the runs over the folded samples: those ended before the last folded
        # sample's counted, the one open there carried
        end = k + m  # ext samples folded
        edges = np.flatnonzero(np.diff(np.r_[0, p_ext[:end].astype(int), 0]))
        starts, ends = edges[::2], edges[1::2]
        for a, b in zip(starts, ends, strict=True):
            if b < end:
                press.missed += int(not c_ext[a:b].any())
        press.pressing = bool(p_ext[end - 1])
        press.landed, press.last_t = None, float(t_ext[end - 1])
        if press.pressing:
            a = int(starts[-1])
            touching = np.flatnonzero(c_ext[a:end])
            if touching.size:
                press.landed = float(t_ext[a + touching[0]])
        return settled

    def _fold_steps(self, t, F, f) -> None:
        """The reference's steps (``mx.force_figures``): each jump of more
        than the band after first contact, its overshoot and settling time
        over the samples until the next jump."""
        axes, band = self._axes, self._m.force_band
        Fa, fa = F[axes], f[axes]
        prev = None if self._F_prev is None else self._F_prev[axes]
        jump = np.zeros(t.size, dtype=bool)
        jump[1:] = np.abs(np.diff(Fa, axis=1)).max(axis=0) > band
        if prev is not None:
            jump[0] = np.abs(Fa[:, 0] - prev).max() > band
        cuts = [0, *np.flatnonzero(jump).tolist(), t.size]
        for lo, hi in zip(cuts[:-1], cuts[1:], strict=True):
            if jump[lo] and hi > lo:
                self._close_step()
                tc = float(t[lo])
                if self._first is not None and tc >= self._first:
                    before = Fa[:, lo - 1] if lo else prev
                    target = Fa[:, lo].copy()
                    self._step = (tc, target, np.sign(target - before))
            if self._step is None or hi <= lo:
                continue
            tc, target, sign = self._step
            win = fa[:, lo:hi]
            signed = (win - target[:, None]) * sign[:, None]
            self._a["over"] = _max(self._a["over"], signed)
            outside = np.flatnonzero(np.abs(win - target[:, None]).max(axis=0) > band)
            if outside.size:
                self._a["last_out"] = float(t[lo + outside[-1]])

    def _close_step(self) -> None:
        if self._step is None:
            return
        a, tc = self._a, self._step[0]
        overshoot = float(max(a["over"], 0.0))
        settling = a["last_out"] - tc if a["last_out"] is not None else 0.0
        a["over_max"] = (
            overshoot if a["over_max"] is None else max(a["over_max"], overshoot)
        )
        a["settling_max"] = (
            settling if a["settling_max"] is None else max(a["settling_max"], settling)
        )
        a["steps"] += 1
        self._step, a["over"], a["last_out"] = None, None, None

    # -- the figures -----------------------------------------------------------

    def figures(self, grid, torque, fractions, stage_figures, columns) -> dict:
        """``run_metrics.reduce_figures``' figures, in its order, of the
        samples folded (after the last :meth:`fold`, ``final``): ``columns``
        the last fold's (for which columns the run had)."""
        a = self._a
        if a["n_valid"]:
            metrics = {
                "position_error_max_m": float(a["p_max"]),
                "position_error_rms_m": float(np.sqrt(a["p_sq"] / a["n_valid"])),
                "orientation_error_max_rad": float(a["o_max"]),
            }
        else:
            metrics = mx.pose_figures(np.full(1, np.nan), np.full(1, np.nan))
        metrics["joint_speed_max_rad_s"] = float(a["v_max"])
        metrics.update(speed_figures(a["ratio_max"], a["n_over"], self.n))
        metrics.update(torque)
        if self._force:
            metrics.update(self._contact_figures(grid, metrics, columns))
        for figures in stage_figures():
            metrics.update(figures)
        if "det_J_arm" in columns:
            det = a["det_min"]
            metrics["det_J_arm_min_abs"] = None if det is None else float(det)
        metrics["simulated_time_s"] = self.t_end
        metrics["saturated_fraction"], metrics["safe_mode_fraction"] = fractions
        metrics["non_finite_state"] = not a["finite"]
        far = None if a["far_max"] is None else float(a["far_max"])
        path = (a["off_t"], a["n_off"] / max(self.n, 1), far)
        metrics["warnings"] = run_warnings(
            self._scenario,
            self._station.plant,
            metrics,
            path=path,
            speed_at=a["ratio_at"],
        )
        return metrics

    def _contact_figures(self, grid, metrics, columns) -> dict:
        a = self._a
        if not a["n_contact"]:
            out = {"contact_lost": True, "first_contact_s": None}
        else:
            press = self._press
            missed = press.missed + int(press.pressing and press.landed is None)
            out = {
                "first_contact_s": self._first,
                "contact_lost": press.lost or missed > 0,
                "force_error_settled_max_N": (
                    float(a["err_max"]) if a["n_settled"] else None
                ),
                "force_in_band_fraction": a["n_contact_band"] / a["n_contact"],
            }
            if "f_meas_T" in columns and a["n_settled"]:
                out["force_error_measured_settled_max_N"] = float(a["meas_max"])
            if a["steps"]:
                out["force_step_overshoot_max_N"] = a["over_max"]
                out["force_step_settling_time_max_s"] = a["settling_max"]
                out["force_step_count"] = a["steps"]
        if self._canopy:
            out.update(self._canopy_figures(grid, metrics))
        if "angle" in columns:
            top = a["angle_max"]
            out["tool_normal_angle_max_deg"] = None if top is None else float(top)
            if self._canopy and a["n_contact"]:
                top = a["angle_settled_max"]
                out["tool_normal_angle_settled_max_deg"] = (
                    None if top is None else float(top)
                )
        return out

    def _canopy_figures(self, grid, metrics) -> dict:
        a = self._a
        out = {}
        if a["n_contact"]:
            settled = a["n_settled2"]
            out["normal_force_in_band_fraction"] = (
                a["n_window_band"] / a["n_window"] if a["n_window"] else None
            )
            out["normal_force_error_settled_max_N"] = (
                float(a["err2_max"]) if settled else None
            )
            out["path_polished_in_band_fraction"] = (
                a["n_polished"] / settled if settled else None
            )
            out["canopy_coverage_fraction"] = grid.fraction()
            out.update(self._path_deviation())
            for band, share in grid.by_slope().items():
                out[f"canopy_coverage_slope_{band}_fraction"] = share
        else:
            out["canopy_coverage_fraction"] = 0.0
            out.update(self._path_deviation())
        out["tangential_error_max_m"] = metrics["position_error_max_m"]
        return out

    def _path_deviation(self) -> dict:
        a = self._a
        if not a["d_n"]:
            return {"path_deviation_max_m": None, "path_deviation_rms_m": None}
        return {
            "path_deviation_max_m": float(a["d_max"]),
            "path_deviation_rms_m": float(np.sqrt(a["d_sq"] / a["d_n"])),
        }


__all__ = ["FoldedFigures"]
