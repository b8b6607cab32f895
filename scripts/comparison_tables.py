#!/usr/bin/env python3
"""Per-map tables of a results folder (runs.jsonl of `mvnplan bench`) for docs/comparison.md:
for every planner, queries solved, the median time to the first path, the median length against
the best length any planner found on the query, the median rotations, and how its failures
ended (status counts). Prints Markdown.

    scripts/comparison_tables.py docs/results/data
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


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "docs/results/data")
