#!/usr/bin/env python3
"""The robust planner per map and query from a results folder of `mvnplan bench` (runs.jsonl):
robust time against the plain plan inside the same call, relocalisations (now, in an earlier
results folder when given, and what a simple rule would use), length overhead, the claim and the
harness's independent Monte Carlo. Prints Markdown; with --svg, draws the robust time and the
relocalisations against the route's length (one mark per query, solved or not).

    scripts/robust_table.py RESULTS [--before OLD_RESULTS] [--planner mvn-robust] [--svg OUT.svg]

The rule's count is read off the returned path: one relocalisation at every intermediate position
where it turns (a drive ends and a rotation follows), the goal's arrival excepted.
"""
import argparse
import json
import math
import statistics


def load(folder, planner):
    out = {}
    for line in open(f"{folder}/runs.jsonl"):
        r = json.loads(line)
        if r["planner"] == planner:
            out[(r["map"], r["query"])] = r
    return out


def is_rotation(a, b):
    return math.hypot(b[0] - a[0], b[1] - a[1]) <= 1e-9


def turn_positions(path):
    """Intermediate positions where a drive ends and a rotation follows (the goal's arrival excepted)."""
    poses = path or []
    if len(poses) < 3:
        return 0
    arrival = len(poses) - 1
    while arrival > 0 and is_rotation(poses[arrival - 1], poses[arrival]):
        arrival -= 1
    n = 0
    for i in range(1, arrival):
        if not is_rotation(poses[i - 1], poses[i]) and is_rotation(poses[i], poses[i + 1]):
            n += 1
    return n


def path_poses(r):
    """The returned path's poses (the record's `path`)."""
    p = r.get("path")
    return [tuple(q[:3]) for q in p] if isinstance(p, list) else None


def svg(rows, out):
    w, h, pad = 760, 300, 50
    xs = [r["length"] for r in rows if r["length"]]
    xmax = max(xs) * 1.05 if xs else 1
    panels = [("robust time (s)", "time_s", max([r["time_s"] for r in rows] + [1]) * 1.1),
              ("relocalisations added", "relocs", max([r["relocs"] or 0 for r in rows] + [1]) * 1.1)]
    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{2 * h}" font-family="sans-serif" font-size="11">',
             '<rect width="100%" height="100%" fill="white"/>']
    for k, (label, key, ymax) in enumerate(panels):
        y0 = k * h
        parts.append(f'<line x1="{pad}" y1="{y0 + h - pad}" x2="{w - 10}" y2="{y0 + h - pad}" stroke="black"/>')
        parts.append(f'<line x1="{pad}" y1="{y0 + 10}" x2="{pad}" y2="{y0 + h - pad}" stroke="black"/>')
        parts.append(f'<text x="{w / 2}" y="{y0 + h - 15}" text-anchor="middle">route length (m, the plain path)</text>')
        parts.append(f'<text x="12" y="{y0 + h / 2}" transform="rotate(-90 12 {y0 + h / 2})" text-anchor="middle">{label}</text>')
        for t in range(6):
            xv = xmax * t / 5
            px = pad + (w - pad - 10) * t / 5
            parts.append(f'<text x="{px}" y="{y0 + h - pad + 14}" text-anchor="middle">{xv:.0f}</text>')
            yv = ymax * t / 5
            py = y0 + h - pad - (h - pad - 10) * t / 5
            parts.append(f'<text x="{pad - 4}" y="{py + 4}" text-anchor="end">{yv:.3g}</text>')
        for r in rows:
            if not r["length"] or r[key] is None:
                continue
            px = pad + (w - pad - 10) * r["length"] / xmax
            py = y0 + h - pad - (h - pad - 10) * r[key] / ymax
            if r["solved"]:
                parts.append(f'<circle cx="{px:.1f}" cy="{py:.1f}" r="4" fill="#1f77b4"><title>{r["map"]} q{r["query"]}</title></circle>')
            else:
                parts.append(f'<path d="M{px - 4:.1f},{py - 4:.1f}L{px + 4:.1f},{py + 4:.1f}M{px - 4:.1f},{py + 4:.1f}L{px + 4:.1f},{py - 4:.1f}" '
                             f'stroke="#d62728" stroke-width="2"><title>{r["map"]} q{r["query"]}: {r["status"]}</title></path>')
    parts.append(f'<text x="{w - 12}" y="20" text-anchor="end">circles: solved (certified); crosses: not solved (incomplete, timeout)</text>')
    parts.append("</svg>")
    open(out, "w").write("\n".join(parts) + "\n")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("results")
    ap.add_argument("--before")
    ap.add_argument("--planner", default="mvn-robust")
    ap.add_argument("--svg")
    a = ap.parse_args()
    now = load(a.results, a.planner)
    before = load(a.before, a.planner) if a.before else {}
    print("| map | query | route m | status | robust ms | plain ms (in the call) | ratio | relocalisations (before) "
          "| relocalisations | one per turn (rule) | length overhead | claim | certificate | harness Monte Carlo (95 %) |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    rows = []
    for (m, q), r in now.items():
        rb = r.get("robust") or {}
        length = rb.get("plain_length_m")
        plain_ms = (rb.get("plain_time_s") or 0) * 1000
        t_ms = (r.get("time_total_s") or 0) * 1000
        old = before.get((m, q))
        old_relocs = "-"
        if old is not None:
            ob = old.get("robust") or {}
            old_relocs = f'{ob.get("relocalisations_added", "-")}' + ("" if old["success"] else f' ({old["status"]})')
        relocs = rb.get("relocalisations_added") if r["success"] else None
        poses = path_poses(r) if r["success"] else None
        rule = turn_positions(poses) if poses else None
        overhead = (r["length_m"] / length - 1) * 100 if r["success"] and length else None
        cert = f'{rb.get("certificate_successes", 0)}/{rb.get("certificate_runs", 0)}' if rb else "-"
        mc = f'{r["mc_rate"]:.3f} [{r["mc_lo"]:.3f}, {r["mc_hi"]:.3f}]' if r.get("mc_runs") else "-"
        claim = f'{rb.get("claimed_probability", 0):.3f}' if r["success"] else "-"
        print(f'| {m} | {q} | {length:.1f} | {r["status"]} | {t_ms:.0f} | {plain_ms:.1f} | '
              f'{(t_ms / plain_ms if plain_ms else float("nan")):.0f}x | {old_relocs} | {relocs if relocs is not None else "-"} | '
              f'{rule if rule is not None else "-"} | {"-" if overhead is None else f"{overhead:.1f} %"} | {claim} | {cert} | {mc} |'
              if length else f'| {m} | {q} | - | {r["status"]} | {t_ms:.0f} | - | - | {old_relocs} | - | - | - | - | - | - |')
        rows.append({"map": m, "query": q, "length": length, "time_s": t_ms / 1000, "relocs": relocs,
                     "solved": r["success"], "status": r["status"]})
    solved = [r for r in rows if r["solved"]]
    if solved:
        print(f"\nSolved {len(solved)} of {len(rows)}; robust time median {statistics.median(r['time_s'] for r in solved):.2f} s, "
              f"largest {max(r['time_s'] for r in rows):.2f} s.")
    if a.svg:
        svg(rows, a.svg)


if __name__ == "__main__":
    main()
