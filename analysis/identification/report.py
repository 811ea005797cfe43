"""The text of the chapter-4 report: the one place it is written (``opspace
identify`` prints it; docs/reports/ hold it for every robot)."""

from __future__ import annotations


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
