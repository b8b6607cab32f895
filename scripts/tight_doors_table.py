#!/usr/bin/python3
"""Prints the tight-door table of docs/narrow_passages.md from a results folder of
harness/suites/tight_doors.json: per query, each planner's time to its first solution
(median over its runs, RRTConnect's over its solved runs) and path length over the shortest
any planner found; then the medians over the queries every planner solved, per door class
(6-10 cm and 4 cm each side), and the model build times.

    tight_doors_table.py RESULTS_DIR [--reference ID]...

A --reference planner (e.g. TIP-RRTstar-5s) counts for the best length and gets its columns,
but the medians are over the queries every other planner solved.
"""
import collections
import json
import statistics
import sys


def main():
    args = sys.argv[1:]
    references = []
    while len(args) >= 2 and args[-2] == "--reference":
        references.append(args[-1])
        args = args[:-2]
    if len(args) != 1 or args[0].startswith("-"):
        sys.exit("usage: tight_doors_table.py RESULTS_DIR [--reference ID]...")
    sys.argv = [sys.argv[0], args[0]]
    try:
        runs = [json.loads(line) for line in open(sys.argv[1] + "/runs.jsonl")]
    except (OSError, ValueError) as e:
        sys.exit("tight_doors_table.py: %s/runs.jsonl: %s" % (sys.argv[1], e))
    planners = []
    for r in runs:
        if not r.get("reference") and r["planner"] not in planners:
            planners.append(r["planner"])
    by = collections.defaultdict(lambda: collections.defaultdict(list))
    for r in runs:
        if r["planner"] in planners:
            by[(r["map"], r["query"])][r["planner"]].append(r)
    print("| map | query | " + " | ".join("%s ms (solved)" % p for p in planners) + " | " +
          " | ".join("%s length / best" % p for p in planners) + " |")
    print("|---|---|" + "---|" * (2 * len(planners)))
    ratios = collections.defaultdict(list)
    classes = collections.defaultdict(lambda: collections.defaultdict(list))
    turns = collections.defaultdict(int)  # planner -> rotations summed over the queries all solved
    model = collections.defaultdict(dict)  # planner -> map -> model (and preparation) ms
    for key in sorted(by):
        cells, times, lengths = [], {}, {}
        for p in planners:
            solved = [r for r in by[key].get(p, []) if r["status"] == "solved" and r.get("length_m")]
            if solved:
                lengths[p] = statistics.median(r["length_m"] for r in solved)
        best = min(min(r["length_m"] for r in by[key][p] if r["status"] == "solved" and r.get("length_m"))
                   for p in lengths) if lengths else None
        for p in planners:
            rs = by[key].get(p, [])
            ok = [r["time_first_s"] * 1000 for r in rs if r["status"] == "solved"]
            if ok:
                times[p] = statistics.median(ok)
                cells.append("%.1f (%d/%d)" % (times[p], len(ok), len(rs)))
            else:
                cells.append("- (0/%d)" % len(rs))
        for p in planners:
            if p in lengths:
                ratios[p].append(lengths[p] / best)
                cells.append("%.3f" % (lengths[p] / best))
            else:
                cells.append("-")
        print("| %s | %d | %s |" % (key[0], key[1], " | ".join(cells)))
        for p in planners:
            for r in by[key].get(p, []):
                if r.get("model_ms") is not None and r.get("kind") != "ompl":
                    model[p][key[0]] = max(model[p].get(key[0], 0.0), r["model_ms"])
        compared = [p for p in planners if p not in references]
        if all(p in times for p in compared):
            door = "4 cm" if key[0].startswith("tight4cm") else "6-10 cm"
            for p in compared:
                classes[door][p].append(times[p])
                rs = [r["rotations"] for r in by[key][p] if r["status"] == "solved" and r.get("rotations") is not None]
                turns[p] += statistics.median(rs) if rs else 0
    print()
    compared = [p for p in planners if p not in references]
    print("| doors (each side) | queries solved by all%s | " % (" but the reference" if references else "") +
          " | ".join("%s median ms" % p for p in compared) + " |")
    print("|---|---|" + "---|" * len(compared))
    for door in sorted(classes):
        n = len(classes[door][compared[0]])
        print("| %s | %d | %s |" % (door, n, " | ".join("%.1f" % statistics.median(classes[door][p]) for p in compared)))
    print()
    print("Length / best (the shortest path any planner of the suite found on the query; a planner's "
          "median over its runs), median and worst: " +
          ", ".join("%s %.3f, %.3f" % (p, statistics.median(ratios[p]), max(ratios[p])) for p in planners if ratios[p]) + ".")
    print()
    print("Rotations in place (maximal runs; a planner's median over its runs), summed over the same queries: " +
          ", ".join("%s %g" % (p, turns[p]) for p in compared) + ".")
    print()
    print("Model build (with the preparation where made), median over the maps: " +
          ", ".join("%s %.0f ms" % (p, statistics.median(model[p].values())) for p in planners if model[p]) + ".")


if __name__ == "__main__":
    main()
