"""Stage 4: singular directions: the zero-row search of eq. 4.21, the left
singular vectors of J_v, J_ω and J for σ = 0 (§3.2.2, §4.6.4, §4.6.6), and
their description in the DH frames (axes, lines through the wrist point,
coupled rotation-translation)."""

from __future__ import annotations

import numpy as np

from opspace.analysis import task_space as ts
from opspace.analysis.identification.model import AXIS, Direction, Identifier


def _describe_vector(u_W, frames_R, kind, tol=1e-6):
    """('along y of {1} (= z of {2})', frame, axis) if u is (±) an axis of one
    or more of the frames."""
    matches = []
    for name, R in frames_R:
        local = R.T @ u_W
        k = int(np.argmax(np.abs(local)))
        if abs(abs(local[k]) - 1.0) < tol:
            matches.append((name, k))
    if not matches:
        return None
    verb = "translation along" if kind == "translation" else "rotation about"
    (name, k), rest = matches[0], matches[1:]
    text = f"{verb} {AXIS[k]} of {{{short_name(name)}}}"
    if rest:
        text += (
            " (= "
            + ", ".join(f"{AXIS[j]} of {{{short_name(n)}}}" for n, j in rest)
            + ")"
        )
    return text, name, k


def short_name(frame_name: str) -> str:
    for prefix in ("link", "dh"):
        if frame_name.startswith(prefix) and frame_name[len(prefix) :].isdigit():
            return frame_name[len(prefix) :]
    return frame_name


def singular_directions(
    ident: Identifier, q: np.ndarray, tol=1e-7
) -> tuple[list[Direction], list[str]]:
    """The lost directions at q: zero rows of ⁱJ (4.21) and the left singular
    vectors for σ = 0 of J_v, J_ω and J, described in the DH frames."""
    spec, plant = ident.spec, ident.plant
    plant.SetPositions(ident.context, q)
    frames = [f for f in spec.dh_frames if plant.HasFrameNamed(f)] or [
        plant.world_frame().name()
    ]
    frames_R = [
        (f, plant.GetFrameByName(f).CalcPoseInWorld(ident.context).rotation().matrix())
        for f in frames
    ]
    J = ident.J(q)
    names = ("vx", "vy", "vz", "ωx", "ωy", "ωz")
    zero_rows = []
    for name, R in frames_R:
        Ji = ts.rotation_to_6d(R.T) @ J
        for r in ident.rows:
            if np.linalg.norm(Ji[r]) < max(1e-9, tol):
                kind = "translation along" if r < 3 else "rotation about"
                zero_rows.append(
                    f"row {names[r]} of ⁱJ, i = {short_name(name)}: "
                    f"{kind} {AXIS[r % 3]} of {{{short_name(name)}}}"
                )
    directions: list[Direction] = []
    p_W = (
        plant.GetFrameByName(spec.wrist_frame)
        .CalcPoseInWorld(ident.context)
        .translation()
    )
    rows_v = [r for r in ident.rows if r < 3]
    rows_w = [r for r in ident.rows if r >= 3]
    for rows, kind in ((rows_v, "translation"), (rows_w, "rotation")):
        if not rows:
            continue
        sub = J[rows]
        U, S, _ = np.linalg.svd(sub)
        S_full = np.zeros(len(rows))
        S_full[: len(S)] = S
        lost = [k for k in range(len(rows)) if S_full[k] < tol * max(S_full[0], 1.0)]
        if not lost:
            continue
        B = np.zeros((3, len(lost)))
        B[[r % 3 for r in rows]] = U[:, lost]
        directions += _describe_subspace(B, frames_R, kind, p_W, plant, ident, frames)
    # Left null vectors of the whole task J: coupled directions.
    Jt = J[ident.rows]
    U, S, _ = np.linalg.svd(Jt)
    S_full = np.zeros(len(ident.rows))
    S_full[: len(S)] = S
    for k in range(len(ident.rows)):
        if S_full[k] < tol * max(S_full[0], 1.0):
            u6 = np.zeros(6)
            u6[ident.rows] = U[:, k]
            found = _describe_coupled(u6, frames_R)
            if found:
                text, frame, axis = found
                directions.append(
                    Direction("coupled", [float(x) for x in u6], text, frame, axis)
                )
    return directions, zero_rows


def _describe_subspace(B, frames_R, kind, p_W, plant, ident, frames) -> list[Direction]:
    """Directions for a lost subspace with orthonormal basis B (3×d): frame
    axes that lie in it (all d from one frame if possible), else B's columns."""
    d = B.shape[1]
    if d == 1:
        u = B[:, 0]
        found = _describe_vector(u, frames_R, kind)
        if found is None and kind == "translation":
            found = _describe_line(u, p_W, plant, ident, frames)
        text, frame, axis = found or (
            f"{kind} along {np.round(u, 4).tolist()} (world)",
            None,
            None,
        )
        return [Direction(kind, [float(x) for x in u], text, frame, axis)]
    verb = "translation along" if kind == "translation" else "rotation about"
    spans = []
    for name, R in frames_R:
        inside = [k for k in range(3) if np.linalg.norm(B.T @ R[:, k]) > 1 - 1e-6]
        if len(inside) >= d:
            spans.append((name, R, inside[:d]))
    if spans:
        name, R, axes = spans[0]
        also = "; ".join(
            " and ".join(f"{AXIS[k]} of {{{short_name(n)}}}" for k in ax)
            for n, _, ax in spans[1:]
        )
        suffix = f" (the lost {kind}s are also {also})" if also else ""
        return [
            Direction(
                kind,
                [float(x) for x in R[:, k]],
                f"{verb} {AXIS[k]} of {{{short_name(name)}}}" + suffix,
                name,
                k,
            )
            for k in axes
        ]
    return [
        Direction(
            kind,
            [float(x) for x in B[:, k]],
            f"{kind} along {np.round(B[:, k], 4).tolist()} (world)",
        )
        for k in range(d)
    ]


def _describe_line(u, p_W, plant, ident, frames) -> str | None:
    """'along the line from the origin of {i} to the wrist point' (§4.6.2)."""
    for name in frames:
        o = plant.GetFrameByName(name).CalcPoseInWorld(ident.context).translation()
        d = p_W - o
        if np.linalg.norm(d) > 1e-6 and abs(abs(u @ d) / np.linalg.norm(d) - 1) < 1e-6:
            return (
                f"translation along the line from the origin of {{{short_name(name)}}} "
                "to the wrist point: x of the thesis's frame {B} (eq. 4.19-4.20)",
                name,
                -1,
            )
    return None


def _describe_coupled(u6, frames_R) -> tuple | None:
    """A left-null vector of J that mixes translation and rotation (§4.5,
    eq. 4.14), written in the frames where its rotational part lies along one
    axis (the simplest first: where the translational part does too)."""
    if np.linalg.norm(u6[:3]) < 1e-6 or np.linalg.norm(u6[3:]) < 1e-6:
        return None
    found = []
    for name, R in frames_R:
        local = ts.rotation_to_6d(R.T) @ u6
        w = local[3:] / np.linalg.norm(local[3:])
        k = int(np.argmax(np.abs(w)))
        if abs(abs(w[k]) - 1) > 1e-6:
            continue
        v = local[:3]
        axes = [i for i in range(3) if abs(v[i]) > 1e-6 * np.linalg.norm(u6)]
        if len(axes) == 1:
            second = f"translation along {AXIS[axes[0]]} of {{{short_name(name)}}}"
        else:
            unit = np.round(v / np.linalg.norm(v), 4).tolist()
            second = f"translation along {unit} in {{{short_name(name)}}}"
        found.append(
            (
                len(axes) == 1,
                name,
                k,
                f"rotation about {AXIS[k]} of {{{short_name(name)}}} with {second}",
            )
        )
    if not found:
        return None
    found.sort(key=lambda item: not item[0])  # single-axis translations first
    simple = [f for f in found if f[0]]
    best = found[0]
    text = "coupled: " + best[3]
    others = [f[3] for f in (simple[1:] if simple else [])]
    if others:
        text += " (= " + "; ".join(others) + ")"
    return text, best[1], best[2]
