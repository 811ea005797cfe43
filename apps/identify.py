"""``opspace identify ROBOT [--json]``: the singularity report of chapter 4.

Factors of det J (or of the Binet–Cauchy minors), the singular families with
their rank drops, solutions within the joint limits, singular directions
(zero rows in the DH frames, SVD directions), types, sub-families, the
completeness check of §4.7 and, for the PUMA and the planar arm, the SVD
examples of §4.6.6. See ``opspace.analysis.identification``.
"""

from __future__ import annotations

import argparse
import json
import sys
import time

from opspace.analysis.identification import identify
from opspace.diagrams.robots import get_robot

IDENTIFIABLE = (
    "puma560",
    "pa10",
    "puma7",
    "puma560_xr4000",
    "planar2r",
    "planar3r",
    "planar_rpr",
)


def format_report(report, seconds: float | None = None) -> str:
    d = report.to_dict()
    lines = [
        f"singularity identification: {d['robot']}  (joints {', '.join(d['joints'])})"
    ]
    if seconds is not None:
        lines[0] += f"  [{seconds:.1f} s]"
    lines.append("")
    lines.append("factors s_i(q) (c_i = cos q_i, s_i = sin q_i, c23 = cos(q2 + q3)):")
    for f in d["factors"]:
        lines.append(
            f"  {f['factor']:<48} {'/'.join(f['blocks'])}, from {f['n_sources']} "
            f"determinant(s)/minor(s)"
        )
    lines.append("")
    lines.append("families (minimal condition sets, and where the rank drops further):")
    if not d["families"]:
        lines.append(
            "  none: no set of factors vanishes together within the joint limits"
        )
    for f in d["families"]:
        lines.append(f"  * {f['name']}")
        low, high = f["escape_fraction_range"]
        spread = (
            f"; {low:.2f}-{high:.2f} over {f['type_samples']} points"
            + (", the type changes along the family" if low < 0.5 <= high else "")
            if f["type_samples"] > 1
            else ""
        )
        lines.append(
            f"      rank drop {f['rank_drop']}, {f['type']} "
            f"(escape fraction {f['escape_fraction']:.2f}{spread})"
        )
        if f["exit_share_range"] is not None:
            low, high = f["exit_share_range"]
            lines.append(
                f"      share of ∇s a null motion can change: {low:.2f}-{high:.2f}"
                + (" (null motion keeps s = 0)" if high < 1e-6 else "")
            )
        if f["solutions"]:
            lines.append(f"      within the limits: {'; '.join(f['solutions'])}")
        lines.append(
            f"      sample q [deg, m]: {[round(v, 2) for v in f['sample_q_deg']]}"
        )
        for direction in f["directions"]:
            lines.append(f"      lost: {direction['description']}")
        if f["zero_rows"]:
            lines.append(
                f"      zero rows (eq. 4.21): {len(f['zero_rows'])}, e.g. "
                f"{f['zero_rows'][0]}"
            )
    if d["subfamilies"]:
        lines.append("")
        lines.append(
            "sub-families (a family with more factors of its block, Table 4.2):"
        )
        for f in d["subfamilies"]:
            dirs = "; ".join(x["description"] for x in f["directions"]) or "-"
            lines.append(f"  - {f['name']}: rank drop {f['rank_drop']}; lost {dirs}")
    c = d["completeness_check"]
    if c:
        lines.append("")
        lines.append(
            f"completeness check (§4.7): wrist factor {c['wrist_factor']}, its lost "
            f"direction {c['wrist_direction']}"
        )
        lines.append(
            f"  candidate factors (axes of J21 · that direction): "
            f"{', '.join(c['candidate_factors'])}"
        )
        for r in c["results"]:
            verdict = (
                "SINGULAR, missed by the J_ω condition (coupled singularity)"
                if r["missed_by_J_omega"]
                else "singular, J_ω rank-deficient too"
                if r["J_singular"]
                else "not singular"
            )
            lines.append(
                f"  {' ∧ '.join(x + ' = 0' for x in r['conditions'])}: {verdict}"
            )
    if d["singular_named_poses"]:
        lines.append("")
        lines.append("the robot's named poses that are singular:")
        for pose in d["singular_named_poses"]:
            lines.append(
                f"  {pose['pose']} {pose['q_deg']}: rank drop {pose['rank_drop']}"
            )
            for text in pose["directions"]:
                lines.append(f"      lost: {text}")
    for s in d["svd_examples"]:
        lines.append("")
        lines.append(f"SVD of J rows {s['rows']} at q = {s['q_deg']} deg (§4.6.6):")
        lines.append(f"  σ = {[round(v, 4) for v in s['sigma']]}")
        lines.append(f"  U = {s['U']}")
        lines.append(f"  V = {s['V']}")
    if d["thesis_checks"]:
        lines.append("")
        lines.append(
            "the thesis's statements, checked (rank drop of J, and the directions "
            "the thesis names, at random values of the other joints within the "
            "limits):"
        )
        for c in d["thesis_checks"]:
            found = c["found_rank_drop"]
            if found is None:
                seen = "no configuration within the limits"
            elif found["generic"] == found["max"]:
                seen = f"found {found['generic']} (all {found['samples']} samples)"
            else:
                seen = (
                    f"found {found['generic']} generically, up to {found['max']} "
                    f"({found['samples']} samples)"
                )
            verdict = "agrees " if c["agrees"] else "DIFFERS"
            lines.append(
                f"  {verdict} {c['source']}: {c['statement']}: states "
                f"{c['stated_rank_drop']}, {seen}"
            )
            if c["directions"] and found is not None:
                lines.append(
                    "           lost there: "
                    + "; ".join(
                        f"{d['direction']} at {d['lost_at']}/{found['samples']}"
                        for d in c["directions"]
                    )
                )
    for note in d["notes"]:
        lines.append("")
        lines.append(f"note: {note}")
    return "\n".join(lines)


class _Progress:
    """Stage and elapsed time on stderr: one overwritten line on a terminal,
    a line per stage otherwise (the counters inside a stage only on a
    terminal)."""

    def __init__(self, start: float, stream=None):
        self.start = start
        self.stream = sys.stderr if stream is None else stream
        self.tty = getattr(self.stream, "isatty", lambda: False)()
        self.stage = None
        self.last = 0.0

    def __call__(self, text: str) -> None:
        now = time.perf_counter()
        stage = text.split(":")[0]
        if self.tty:
            if now - self.last < 0.2 and stage == self.stage:
                return
            self.stream.write(f"\r{now - self.start:6.1f} s  {text:<60}")
        elif stage != self.stage:
            self.stream.write(f"{now - self.start:6.1f} s  {stage}\n")
        self.stage, self.last = stage, now
        self.stream.flush()

    def close(self) -> None:
        if self.tty:
            self.stream.write("\r" + " " * 70 + "\r")
            self.stream.flush()


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("robot", help=f"one of: {', '.join(IDENTIFIABLE)}")
    parser.add_argument("--json", action="store_true", help="print the report as JSON")


def main(args: argparse.Namespace) -> int:
    get_robot(args.robot)  # unknown robots: a one-line error
    if args.robot not in IDENTIFIABLE:
        raise ValueError(
            f"identify knows {', '.join(IDENTIFIABLE)}, not '{args.robot}'"
        )
    start = time.perf_counter()
    progress = _Progress(start)
    report = identify(args.robot, progress=progress)
    progress.close()
    seconds = time.perf_counter() - start
    if args.json:
        print(
            json.dumps(
                {**report.to_dict(), "seconds": seconds}, indent=2, ensure_ascii=False
            )
        )
    else:
        print(format_report(report, seconds))
    return 0
