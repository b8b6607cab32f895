#!/usr/bin/env python3
"""Per query, for planners of a results folder (runs.jsonl of `mvnplan bench`): the length over
the best any planner found on the query (references left out), the rotations and the time to the
first path; then per planner the queries within 1.02x, the worst ratio, the median time and, with
--against, the queries where it turns more than the planner it is compared with and its median
time over that planner's. Prints Markdown.

    scripts/length_table.py docs/results/data mvn+field-guide+exact-pull mvn+exact-pull --against mvn+exact-pull
"""
import argparse
import statistics

from bench_runs import best_lengths, load_runs


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("results", help="results folder (runs.jsonl)")
    ap.add_argument("planners", nargs="+", help="planner ids of the suite")
    ap.add_argument("--against", help="planner id the others are compared with (rotations, time)")
    ap.add_argument("--within", type=float, default=1.02, help="length ratio counted (default 1.02)")
    args = ap.parse_args()
    runs = load_runs(args.results)
    best = best_lengths(runs)
    mine = {p: {} for p in args.planners + ([args.against] if args.against else [])}
    for r in runs:
        if r["planner"] in mine:
            mine[r["planner"]].setdefault((r["map"], r["query"]), []).append(r)

    def first(rs):
        ok = [r for r in rs if r["success"]]
        return min(ok, key=lambda r: r["length_m"]) if ok else None

    keys = [k for k in dict.fromkeys((r["map"], r["query"]) for r in runs) if k in best]
    head = ["map", "query", "best m"]
    for p in args.planners:
        head += [f"{p} length / best", f"{p} rotations", f"{p} first ms"]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for k in keys:
        row = [k[0], str(k[1]), "%.1f" % best[k]]
        for p in args.planners:
            r = first(mine[p].get(k, []))
            row += ["%.3f" % (r["length_m"] / best[k]), str(r["rotations"]), "%.1f" % (1000 * r["time_first_s"])] if r else ["-", "-", "-"]
        print("| " + " | ".join(row) + " |")
    print()
    for p in args.planners:
        ratios, times, more, fewer, base_times = [], [], 0, 0, []
        for k in keys:
            r = first(mine[p].get(k, []))
            if not r:
                continue
            ratios.append(r["length_m"] / best[k])
            times.append(1000 * r["time_first_s"])
            if args.against:
                b = first(mine[args.against].get(k, []))
                if b:
                    more += r["rotations"] > b["rotations"]
                    fewer += r["rotations"] < b["rotations"]
                    base_times.append(1000 * b["time_first_s"])
        line = (f"- `{p}`: {len(ratios)} of {len(keys)} solved, {sum(x <= args.within for x in ratios)} within "
                f"{args.within}x of the best, worst {max(ratios):.3f}, median first path {statistics.median(times):.1f} ms")
        if args.against and p != args.against and base_times:
            line += (f"; against `{args.against}`: more rotations on {more}, fewer on {fewer}, median time "
                     f"{statistics.median(times) / statistics.median(base_times):.2f}x")
        print(line + "." if ratios else f"- `{p}`: nothing solved.")


if __name__ == "__main__":
    main()
