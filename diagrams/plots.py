"""The PNG plots of a run: tracking error, force, joint speeds, torques."""

from __future__ import annotations

from pathlib import Path

import numpy as np

AXES = ("x", "y", "z")


def _subplots(*args, figsize=None, **kwargs):
    """A figure and its axes, without pyplot: no global backend, no state
    (the plots render the same from the command line, a worker or a
    notebook, whose own backend is left alone). matplotlib is imported
    here, at the first plot: a command that plots nothing (``--version``,
    a bad input, a run without plots) does not wait for it (~1 s)."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize)
    return fig, fig.subplots(*args, **kwargs)


def _save(fig, path: Path) -> Path:
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    return path


def plot_tracking(out: Path, t, e_p_T, e_o_T, title: str) -> Path:
    fig, (a1, a2) = _subplots(2, 1, figsize=(8, 6), sharex=True)
    for i, name in enumerate(AXES):
        a1.plot(t, 1e3 * e_p_T[i], label=f"{name} (tool)")
        a2.plot(t, e_o_T[i], label=f"dφ {name} (tool)")
    a1.set_ylabel("position error [mm]")
    a2.set_ylabel("orientation error dφ [rad]")
    a2.set_xlabel("time [s]")
    a1.set_title(f"{title}: tracking error on the motion axes")
    for a in (a1, a2):
        a.grid(True, alpha=0.3)
        a.legend(loc="upper right", fontsize=8)
    return _save(fig, out / "tracking_error.png")


def plot_force(out: Path, t, F_desired_T, f_true_T, f_measured_T, axes, title) -> Path:
    names = ("fx", "fy", "fz", "mx", "my", "mz")
    units = ("N", "N", "N", "N m", "N m", "N m")
    fig, plots = _subplots(
        len(axes), 1, figsize=(8, 2.6 * len(axes) + 0.6), sharex=True, squeeze=False
    )
    for a, i in zip(plots[:, 0], axes, strict=True):
        a.plot(t, f_measured_T[i], color="0.7", lw=0.8, label="measured (filtered)")
        a.plot(t, f_true_T[i], color="C0", label="true contact")
        a.plot(t, F_desired_T[i], "k--", lw=1.2, label="desired")
        a.set_ylabel(f"{names[i]} on the surface [{units[i]}]")
        a.grid(True, alpha=0.3)
        a.legend(loc="lower right", fontsize=8)
    plots[0, 0].set_title(f"{title}: contact wrench in the tool frame")
    plots[-1, 0].set_xlabel("time [s]")
    return _save(fig, out / "force.png")


def plot_joint_speeds(out: Path, t, v, names, title) -> Path:
    fig, a = _subplots(figsize=(8, 4))
    for i, name in enumerate(names):
        a.plot(t, v[i], label=name)
    a.set_xlabel("time [s]")
    a.set_ylabel("joint speed [rad/s, m/s]")
    a.set_title(f"{title}: joint speeds")
    a.grid(True, alpha=0.3)
    a.legend(loc="upper right", fontsize=8, ncol=3)
    return _save(fig, out / "joint_speeds.png")


def plot_torques(out: Path, t, tau, limits, names, title) -> Path:
    fig, plots = _subplots(
        len(names), 1, figsize=(8, 1.5 * len(names) + 0.6), sharex=True, squeeze=False
    )
    for a, i in zip(plots[:, 0], range(len(names)), strict=True):
        a.plot(t, tau[i], lw=1.0)
        if np.isfinite(limits[i]):
            a.axhline(limits[i], color="r", lw=0.8, ls=":")
            a.axhline(-limits[i], color="r", lw=0.8, ls=":")
        a.set_ylabel(f"{names[i]}\n[N m]", fontsize=8)
        a.grid(True, alpha=0.3)
    plots[0, 0].set_title(f"{title}: commanded torques (dotted: effort limits)")
    plots[-1, 0].set_xlabel("time [s]")
    return _save(fig, out / "torques.png")


def plot_singularities(out: Path, t, s, thresholds, inside, names, title) -> Path:
    """s_i(q) with ±s0_i (dashed) and the region membership (shaded)."""
    fig, plots = _subplots(
        len(names), 1, figsize=(8, 1.8 * len(names) + 0.6), sharex=True, squeeze=False
    )
    for a, i in zip(plots[:, 0], range(len(names)), strict=True):
        a.plot(t, s[i], lw=1.2, label=f"s_{names[i]}(q)")
        for sign in (1, -1):
            a.axhline(sign * thresholds[i], color="r", lw=0.8, ls="--")
        low, high = a.get_ylim()
        a.fill_between(t, low, high, where=inside[i] > 0.5, color="orange",
                       alpha=0.25, lw=0, label="in the region")  # fmt: skip
        a.set_ylim(low, high)
        a.set_ylabel(names[i], fontsize=9)
        a.grid(True, alpha=0.3)
        a.legend(loc="upper right", fontsize=8)
    plots[0, 0].set_title(f"{title}: singularity factors (dashed: ±s0)")
    plots[-1, 0].set_xlabel("time [s]")
    return _save(fig, out / "singularities.png")


def plot_base(out: Path, t, base_q, base_v, base_command, title) -> Path:
    """The base's path in the plane, and its velocity against the command
    its servo got (after the link)."""
    fig, (a1, a2) = _subplots(1, 2, figsize=(11, 4.2))
    a1.plot(base_q[0], base_q[1], lw=1.2)
    a1.plot(base_q[0, 0], base_q[1, 0], "go", label="start")
    a1.set_xlabel("base x [m]")
    a1.set_ylabel("base y [m]")
    a1.set_aspect("equal", adjustable="datalim")
    a1.grid(True, alpha=0.3)
    a1.legend(fontsize=8)
    a1.set_title(f"{title}: the base's path")
    for i, name in enumerate(("x", "y")):
        a2.plot(t, base_command[i], lw=1.0, ls="--", label=f"commanded v{name}")
        a2.plot(t, base_v[i], lw=1.0, label=f"v{name}")
    a2.set_xlabel("time [s]")
    a2.set_ylabel("base velocity [m/s]")
    a2.grid(True, alpha=0.3)
    a2.legend(fontsize=8)
    a2.set_title("servo: command (after the link) and velocity")
    return _save(fig, out / "base.png")


def plot_canopy(out: Path, canopy, p_WT, f_normal, in_contact, title) -> Path:
    """The polished path on the canopy (top view), coloured by the contact
    force, over the canopy's height map."""
    a, b, _ = canopy.semi_axes
    cx, cy = canopy.center_W[:2]
    xs = np.linspace(cx - a, cx + a, 240)
    ys = np.linspace(cy - b, cy + b, 120)
    X, Y = np.meshgrid(xs, ys)
    Z = canopy.height(X, Y)
    fig, ax = _subplots(figsize=(10, 4.8))
    ax.contourf(X, Y, Z, levels=12, cmap="Greys", alpha=0.5)
    ax.contour(X, Y, Z, levels=12, colors="grey", linewidths=0.3)
    f = f_normal[in_contact]
    low, high = np.percentile(f, [1, 99]) if f.size else (0.0, 1.0)
    path = ax.scatter(p_WT[0, in_contact], p_WT[1, in_contact], c=f, s=2,
                      cmap="viridis", vmin=low, vmax=high)  # fmt: skip
    fig.colorbar(path, ax=ax, label="normal force [N] (1st-99th percentile)")
    ax.set_aspect("equal")
    ax.set_xlabel("world x [m]")
    ax.set_ylabel("world y [m]")
    ax.set_title(f"{title}: the polished path (in contact), by contact force")
    return _save(fig, out / "canopy_path.png")


def plot_coverage(out: Path, canopy, X, Y, dwell, title) -> Path:
    """The coverage map (top view): how long the pad covered each cm² of
    the canopy (log scale), the cells it missed in red."""
    a, b, _ = canopy.semi_axes
    fig, ax = _subplots(figsize=(10, 4.8))
    missed = dwell <= 0
    ax.scatter(X[missed], Y[missed], c="tab:red", s=6, marker="s", lw=0,
               label=f"missed ({100 * missed.mean():.0f} % of the cells)")  # fmt: skip
    if (~missed).any():
        shown = ax.scatter(X[~missed], Y[~missed], c=np.log10(dwell[~missed]), s=6,
                           marker="s", lw=0, cmap="viridis")  # fmt: skip
        fig.colorbar(shown, ax=ax, label="log10 dwell per cm² [s]")
    ax.set_xlim(canopy.center_W[0] - a, canopy.center_W[0] + a)
    ax.set_ylim(canopy.center_W[1] - b, canopy.center_W[1] + b)
    ax.set_aspect("equal")
    ax.set_xlabel("world x [m]")
    ax.set_ylabel("world y [m]")
    ax.legend(fontsize=8, loc="upper right", markerscale=3)
    ax.set_title(f"{title}: coverage (the rim steeper than 80° not counted)")
    return _save(fig, out / "coverage.png")


def plot_det_J(out: Path, t, det, title, *, arm_only: bool = True) -> Path:
    """det J of the arm alone on the base (Fig. 8.8's middle plot), or of
    the robot's task Jacobian (Fig. 7.12's bottom plot)."""
    fig, ax = _subplots(figsize=(8, 3))
    keep = np.isfinite(det)
    ax.plot(t[keep], det[keep], lw=1.0)
    ax.axhline(0.0, color="r", lw=0.8, ls=":")
    ax.set_xlabel("time [s]")
    which = "the arm's 6 × 6 Jacobian" if arm_only else "the task Jacobian J"
    ax.set_ylabel("det J (arm alone)" if arm_only else "det J")
    ax.set_title(f"{title}: determinant of {which}")
    ax.grid(True, alpha=0.3)
    return _save(fig, out / ("det_J_arm.png" if arm_only else "det_J.png"))


def plot_normal_angle(out: Path, t, angle_deg, in_contact, limit_deg, title) -> Path:
    """The angle between the tool axis and the surface normal while the pad
    touches (the canopy's 3° criterion dashed)."""
    fig, ax = _subplots(figsize=(8, 3))
    shown = np.where(np.asarray(in_contact, bool), angle_deg, np.nan)
    ax.plot(t, shown, lw=1.0)
    ax.axhline(limit_deg, color="r", lw=0.8, ls="--", label=f"{limit_deg:g}°")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("tool axis off the normal [deg]")
    ax.set_title(f"{title}: tool axis against the surface normal (in contact)")
    ax.legend(loc="upper right", fontsize=8)
    ax.grid(True, alpha=0.3)
    return _save(fig, out / "normal_angle.png")


def plot_virtual(out: Path, t, q_v, names, kinds, title) -> Path:
    """The virtual joints' simulated displacements (ch. 7): prismatic in mm,
    revolute in mrad."""
    fig, ax = _subplots(figsize=(8, 3.5))
    for row, name, kind in zip(q_v, names, kinds, strict=True):
        unit = "mm" if kind == "prismatic" else "mrad"
        ax.plot(t, 1e3 * row, lw=1.0, label=f"{name} [{unit}]")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("q_v [mm, mrad]")
    ax.set_title(f"{title}: virtual joint displacements")
    ax.legend(loc="best", fontsize=8)
    ax.grid(True, alpha=0.3)
    return _save(fig, out / "virtual_joints.png")


def plot_blend_weights(out: Path, t, alpha, title) -> Path:
    """The blended strategy's weight per direction (1: the task law, 0: the
    joint strategy), the linear block's and the angular block's."""
    fig, ax = _subplots(figsize=(8, 3))
    for i in range(alpha.shape[0]):
        kind = "v" if i < 3 else "ω"
        ax.plot(t, alpha[i], lw=1.0, label=f"α {kind}{i % 3 + 1}")
    ax.set_ylim(-0.05, 1.05)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("weight α [-]")
    ax.set_title(f"{title}: blended weights per SVD direction")
    ax.legend(loc="lower left", fontsize=8, ncol=6)
    ax.grid(True, alpha=0.3)
    return _save(fig, out / "blend_weights.png")


def plot_coverage_job(out: Path, outline, jig_center, jig_size, job, base_xy,
                      pad_xy, base_radius: float, clearance: float,
                      title: str) -> Path:  # fmt: skip
    """The coverage job seen from above: the canopy's outline and its jig,
    the planned path of the pad (grey) and where it polished (blue), the
    base's path (red) with its footprint drawn 200 times over the run, and its
    least clearance."""
    from matplotlib.patches import Circle, Rectangle

    fig, ax = _subplots(figsize=(10, 6))
    ax.fill(*np.asarray(outline).T, color="0.85", label="canopy outline")
    corner = np.asarray(jig_center) - np.asarray(jig_size) / 2
    ax.add_patch(Rectangle(corner, *jig_size, fill=False, hatch="//", ec="0.4",
                           label="jig"))  # fmt: skip
    planned = np.array([s.pad_from for s in job.segments] + [job.segments[-1].pad_to])
    ax.plot(*planned.T, color="0.5", lw=0.8, label="the pad's planned path")
    ax.plot(*pad_xy, ".", color="tab:blue", ms=0.5, label="the pad in contact")
    ax.plot(*base_xy, color="tab:red", lw=1.2, label="the base's centre")
    step = max(base_xy.shape[1] // 200, 1)
    for x, y in base_xy[:, ::step].T:
        ax.add_patch(Circle((x, y), base_radius, fill=False, ec="tab:red",
                            lw=0.3, alpha=0.4))  # fmt: skip
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.set_xlabel("world x [m]")
    ax.set_ylabel("world y [m]")
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    ax.set_title(f"{title}: the job from above (the base's least clearance "
                 f"{1e3 * clearance:.0f} mm)", fontsize=10)  # fmt: skip
    return _save(fig, out / "coverage_job.png")
