#!/usr/bin/env python3
"""The comparison's targets per map from a results folder (runs.jsonl of `mvnplan bench`), for
the MVN planners named on the command line (default: mvn and turn-points+mvn+refine) against
the fastest RRTConnect (RS-, TIP-, Dubins-) and every OMPL planner. Prints Markdown.

    scripts/comparison_targets.py docs/results/data [planner ...]
"""
import statistics
import sys

from bench_runs import best_lengths, load_runs


def med(v, fmt="%.1f"):
    return fmt % statistics.median(v) if v else "-"


def main(folder, mine):
    runs = load_runs(folder)
    ompl = sorted({r["planner"] for r in runs if r["kind"] == "ompl"})
    best = best_lengths(runs)
    anyone = set(best)
    maps = list(dict.fromkeys(r["map"] for r in runs))
    head = ["map", "queries some planner solved"]
    for p in mine:
        head += [f"{p} solved", f"{p} first ms", f"{p} length / best", f"{p} rotations"]
    head += ["fastest RRTConnect first ms", "OMPL solved runs", "OMPL length / best", "OMPL rotations"]
    print("| " + " | ".join(head) + " |")
    print("|" + " --- |" * len(head))
    for m in maps:
        solvable = sorted(q for (mm, q) in anyone if mm == m)
        row = [m, str(len(solvable))]
        for p in mine:
            ok = [r for r in runs if r["map"] == m and r["planner"] == p and r["success"]]
            row += [f"{len({r['query'] for r in ok})}/{len(solvable)}",
                    med([r["time_first_s"] * 1000 for r in ok]),
                    med([r["length_m"] / best[(m, r["query"])] for r in ok], "%.3f"),
                    med([r["rotations"] for r in ok], "%.0f")]
        fastest = []
        for p in ("RS-RRTConnect", "TIP-RRTConnect", "Dubins-RRTConnect"):
            t = [r["time_first_s"] * 1000 for r in runs if r["map"] == m and r["planner"] == p and r["success"]]
            if t:
                fastest.append((statistics.median(t), p))
        o = [r for r in runs if r["map"] == m and r["planner"] in ompl]
        ok = [r for r in o if r["success"]]
        row += [("%.1f (%s)" % min(fastest)) if fastest else "-", f"{len(ok)}/{len(o)}",
                med([r["length_m"] / best[(m, r["query"])] for r in ok], "%.3f"), med([r["rotations"] for r in ok], "%.0f")]
        print("| " + " | ".join(row) + " |")


if __name__ == "__main__":
    args = sys.argv[1:]
    folder = args[0] if args else "docs/results/data"
    main(folder, args[1:] or ["mvn", "turn-points+mvn+refine"])
