#!/usr/bin/env python3
"""Per-map tables of a results folder (runs.jsonl of `mvnplan bench`) for docs/comparison.md:
for every planner, queries solved, the median time to the first path, the median length against
the best length any planner found on the query, the median rotations, and how its failures
ended (status counts); with --robust, instead the robust planners per map (queries solved, how
the others ended, the median Monte Carlo success rate of their paths, beside plain `mvn`'s).
Prints Markdown.

    scripts/comparison_tables.py docs/results/data [--robust]
"""
import collections
import statistics
import sys

from bench_runs import best_lengths, load_runs


def main(folder):
    runs = load_runs(folder)
    best = best_lengths(runs)
    planners = list(dict.fromkeys(r["planner"] for r in runs))
    maps = list(dict.fromkeys(r["map"] for r in runs))
    print("| map | planner | queries solved | first path ms (median) | length / best (median; worst) "
          "| rotations (median) | not solved: status (count) |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for m in maps:
        for p in planners:
            mine = [r for r in runs if r["map"] == m and r["planner"] == p]
            if not mine or mine[0]["reference"]:
                continue
            queries = sorted({r["query"] for r in mine})
            solved_q = sorted({r["query"] for r in mine if r["success"]})
            ok = [r for r in mine if r["success"]]
            t = [r["time_first_s"] * 1000 for r in ok if r["time_first_s"] is not None]
            ratio = [r["length_m"] / best[(m, r["query"])] for r in ok if r["length_m"] and (m, r["query"]) in best]
            rot = [r["rotations"] for r in ok]
            fails = collections.Counter(r["status"] for r in mine if not r["success"])

            def med(v, f):
                return f % statistics.median(v) if v else "-"

            worst = ("%.3f" % max(ratio)) if ratio else "-"
            print(f"| {m} | {p} | {len(solved_q)}/{len(queries)} | {med(t, '%.1f')} | {med(ratio, '%.3f')}; {worst} "
                  f"| {med(rot, '%.0f')} | {', '.join(f'{k} ({v})' for k, v in sorted(fails.items())) or '-'} |")


ROBUST = ["mvn-robust-paper", "mvn-robust", "mvn-robust+monte-carlo-placement"]


def robust(folder):
    runs = load_runs(folder)
    present = [p for p in ROBUST if any(r["planner"] == p for r in runs)]
    maps = list(dict.fromkeys(r["map"] for r in runs))

    def mc(rs):
        v = [r["mc_rate"] for r in rs if r["success"] and r.get("mc_rate") is not None]
        return "%.2f" % statistics.median(v) if v else "-"

    print("| map | mvn Monte Carlo (median) | " + " | ".join(f"{p}: solved, Monte Carlo (median)" for p in present) + " |")
    print("| --- | --- | " + " | ".join("---" for _ in present) + " |")
    for m in maps:
        cells = [mc([r for r in runs if r["map"] == m and r["planner"] == "mvn"])]
        for p in present:
            mine = [r for r in runs if r["map"] == m and r["planner"] == p]
            solved = [r for r in mine if r["success"]]
            fails = collections.Counter(r["status"] for r in mine if not r["success"])
            cell = f"{len({r['query'] for r in solved})}/{len({r['query'] for r in mine})}"
            if fails:
                cell += " (" + ", ".join(f"{k} {v}" for k, v in sorted(fails.items())) + ")"
            if solved:
                cell += ", " + mc(solved)
            cells.append(cell)
        print(f"| {m} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    args = [a for a in sys.argv[1:] if a != "--robust"]
    folder = args[0] if args else "docs/results/data"
    robust(folder) if "--robust" in sys.argv[1:] else main(folder)
