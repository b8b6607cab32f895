#!/usr/bin/env python3
"""The certificate's sequential design (robust/src/planner.cpp, certify_runs) against the even
design it replaced: for each design the looks (runs in all, most failures that still certify at
p = 0.9) and the expected runs of one test on a path of true success q, by exact binomial sums
(the certificate's own Clopper-Pearson bounds; the futility stop of the last look left out, as
it only shortens both designs alike). With --successes FILE, also the expected runs summed over
the success rates listed in FILE (one per line, e.g. the robust MC column of robust_bench).

    scripts/certificate_design.py [--p 0.9] [--runs 1000] [--successes FILE]

Designs (each test's error alpha is its share of kCertificateError = 2.5 %):
  even:  alpha = 2.5 %/4 (four tests), 5 looks at alpha/5 each, after n0, 2 n0, 4 n0, 8 n0, runs;
  now:   the first round's test at 5/8 of 2.5 %, 8 looks, the first at alpha/2 and the others at
         alpha/14, after n0, 1.5 n0, 1.5^2 n0, ..., runs (n0 the fewest runs that can certify
         at the first look's error).
"""
import argparse
import math
import statistics
import sys
from functools import lru_cache


def tail_at_least(k, n, p):
    """P(X >= k) for X ~ Binomial(n, p)."""
    return sum(math.comb(n, i) * p**i * (1 - p) ** (n - i) for i in range(k, n + 1))


@lru_cache(maxsize=None)
def lower_bound(successes, runs, alpha):
    """The one-sided Clopper-Pearson lower bound of the success probability at error alpha."""
    if successes == 0:
        return 0.0
    lo, hi = 0.0, 1.0
    for _ in range(60):
        mid = (lo + hi) / 2
        if tail_at_least(successes, runs, mid) > alpha:
            hi = mid
        else:
            lo = mid
    return lo


def fewest(p, alpha):
    return math.ceil(math.log(alpha) / math.log(p) - 1e-9)


def looks(errors, growth, p, runs):
    """[(runs in all, most failures that certify)] of a design."""
    n0 = fewest(p, errors[0])
    out = []
    for i, alpha in enumerate(errors):
        n = runs if i == len(errors) - 1 else min(runs, int(round(n0 * growth**i)))
        most = -1
        while most + 1 <= n and lower_bound(n - (most + 1), n, alpha) >= p:
            most += 1
        out.append((n, most))
    return out


def expected_runs(design, q):
    """Expected runs of one test, and the chance it certifies, on a path of true success q."""
    alive = {0: 1.0}  # failures so far -> probability, among tests still running
    made = 0
    expected = 0.0
    certified = 0.0
    for n, most in design:
        grown = {}
        m = n - made
        for k, pr in alive.items():
            for j in range(m + 1):
                pj = math.comb(m, j) * (1 - q) ** j * q ** (m - j)
                if pj > 1e-14:
                    grown[k + j] = grown.get(k + j, 0.0) + pr * pj
        expected += sum(alive.values()) * m
        alive = {}
        for k, pr in grown.items():
            if k <= most:
                certified += pr
            else:
                alive[k] = pr
        made = n
    return expected, certified


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--p", type=float, default=0.9)
    ap.add_argument("--runs", type=int, default=1000)
    ap.add_argument("--successes")
    a = ap.parse_args()
    qs = []
    if a.successes:
        try:
            with open(a.successes) as f:
                for number, line in enumerate(f, 1):
                    if line.strip():
                        try:
                            q = float(line)
                        except ValueError:
                            raise ValueError(f"line {number}: {line.strip()!r} is not a number") from None
                        if not 0 <= q <= 1:
                            raise ValueError(f"line {number}: {q} is not a success rate in [0, 1]")
                        qs.append(min(q, 0.9999))
        except (OSError, ValueError) as e:
            print(f"{a.successes}: {e}", file=sys.stderr)
            sys.exit(2)
        if not qs:
            print(f"{a.successes}: no success rates", file=sys.stderr)
            sys.exit(2)
    error = 0.025
    even = [error / 4 / 5] * 5
    test = error * 5 / 8
    now = [test / 2] + [test / 2 / 7] * 7
    designs = {"even (5 looks, doubling)": looks(even, 2.0, a.p, a.runs), "now (8 looks, x1.5)": looks(now, 1.5, a.p, a.runs)}
    for name, d in designs.items():
        print(f"{name}: looks (runs, most failures) {d}")
    rates = [0.93, 0.945, 0.95, 0.96, 0.97, 0.98, 0.99, 1.0]
    print()
    print("| true success q | " + " | ".join(f"{name}: expected runs" for name in designs) + " |")
    print("| --- | " + " | ".join("---" for _ in designs) + " |")
    for q in rates:
        print(f"| {q} | " + " | ".join(f"{expected_runs(d, q)[0]:.0f}" for d in designs.values()) + " |")
    if qs:
        print()
        for name, d in designs.items():
            e = [expected_runs(d, q)[0] for q in qs]
            print(f"{name}: over {len(qs)} paths, {sum(e):.0f} runs expected in all, median {statistics.median(e):.0f}")
        # Other designs of the first round's test: its share of the budget, the first look's
        # share of the test's error, the growth and the number of looks.
        print()
        print("| round share | first look share | growth | looks | runs expected in all | median per path |")
        print("| --- | --- | --- | --- | --- | --- |")
        for share in (1 / 4, 1 / 2, 5 / 8):
            for first in (0.2, 0.5, 0.7):
                for growth, count in ((1.5, 7), (1.5, 8), (1.5, 9), (1.7, 7), (2.0, 5), (2.0, 6)):
                    t = error * share
                    errors = [t * first] + [t * (1 - first) / (count - 1)] * (count - 1)
                    d = looks(errors, growth, a.p, a.runs)
                    e = [expected_runs(d, q)[0] for q in qs]
                    print(f"| {share:.3f} | {first} | {growth} | {count} | {sum(e):.0f} | {statistics.median(e):.0f} |")


if __name__ == "__main__":
    main()
