#!/usr/bin/python3
"""Two MVN planners and one OMPL planner on the embedded apartment, each path checked exactly.

Plans the wheelchair (data/wheelchair.json) across the apartment (data/apartment.json) with
mvn (paper 7.2-7.4), mvn-holonomic (7.1) and OMPL's RRTConnect in the turn-in-place space,
validates each path with the exact (CGAL) check, and draws the map, the paths and a bar chart
of the times into one PNG (docs/python.md).

    PYTHONPATH=build/python python3 examples/python/compare.py [out/compare.png]

Exit status 0 when every planner found a path and every path is valid, 1 otherwise.
"""

import argparse
import math
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Polygon  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
try:
    import mvnplan
except ImportError:  # run from the repository without PYTHONPATH: the build folder's module
    sys.path.insert(0, str(ROOT / "build" / "python"))
    import mvnplan

START = (3.5, 7.0, math.radians(180))  # the bedroom, facing west
GOAL = (10.5, 3.0, math.radians(-90))   # across the flat, by the east wall, facing south
PLANNERS = [
    # label, plan() arguments, colour
    ("mvn", dict(planner="mvn"), "#e66100"),
    ("mvn-holonomic", dict(planner="mvn-holonomic"), "#5e3c99"),
    ("ompl RRTConnect (turn in place)",
     dict(planner="ompl", space="turn_in_place", algorithm="RRTConnect", time_limit_s=1.0, seed=1), "#1b9e77"),
]


def footprint_at(robot, pose):
    x, y, t = pose
    c, s = math.cos(t), math.sin(t)
    return [(x + c * u - s * v, y + s * u + c * v) for u, v in robot.footprint]


def draw_map(ax, world, robot, runs):
    x0, y0, x1, y1 = world.bounds
    ax.add_patch(Polygon([(x0, y0), (x1, y0), (x1, y1), (x0, y1)], closed=True, fill=False, lw=1.2, ec="#333"))
    for ring in world.obstacles:
        ax.add_patch(Polygon(ring, closed=True, fc="#9a9a9a", ec="#555", lw=0.6))
    ax.add_patch(Polygon(footprint_at(robot, START), closed=True, fc="#2a2", alpha=0.30, ec="#161", lw=1.2))
    ax.add_patch(Polygon(footprint_at(robot, GOAL), closed=True, fc="#c22", alpha=0.30, ec="#811", lw=1.2))
    xs, ys = zip(*footprint_at(robot, START))
    ax.text(min(xs) - 0.1, (min(ys) + max(ys)) / 2, "start", fontsize=9, color="#161", ha="right", va="center")
    xs, ys = zip(*footprint_at(robot, GOAL))
    ax.text((min(xs) + max(xs)) / 2, min(ys) - 0.12, "goal", fontsize=9, color="#811", ha="center", va="top")
    for label, result, check, colour in runs:
        if not result.poses:
            continue
        xs = [p[0] for p in result.poses]
        ys = [p[1] for p in result.poses]
        verdict = "valid" if check["valid"] else "INVALID"
        ax.plot(xs, ys, "-", color=colour, lw=2.2, alpha=0.9, solid_capstyle="round",
                label=f"{label}: {result.length_m:.1f} m, {result.rotations} rotations, {verdict}")
        # Where the robot turns in place.
        turns = [p for p, q in zip(result.poses, result.poses[1:]) if math.hypot(q[0] - p[0], q[1] - p[1]) < 1e-6]
        ax.plot([p[0] for p in turns], [p[1] for p in turns], "o", color=colour, ms=3.5)
    ax.set_xlim(x0 - 0.2, x1 + 0.2)
    ax.set_ylim(y0 - 0.2, y1 + 0.2)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    deg = lambda t: f"{math.degrees(t):.0f}\N{DEGREE SIGN}"  # noqa: E731
    ax.set_title(f"{world.name}, {robot.name}: ({START[0]:g}, {START[1]:g}, {deg(START[2])}) to "
                 f"({GOAL[0]:g}, {GOAL[1]:g}, {deg(GOAL[2])}), every path checked exactly", fontsize=10.5)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=1, fontsize=9, frameon=False)


def draw_times(ax, model, runs):
    labels, times, colours = [], [], []
    labels.append(f"MVN model build\n({model.codes} codes, {model.angles} sectors)")
    times.append(model.build_ms)
    colours.append("#999")
    for label, result, _, colour in runs:
        labels.append(label.replace(" (", "\n("))
        times.append(result.stats["time_ms"])
        colours.append(colour)
    ys = list(range(len(labels)))[::-1]
    bars = ax.barh(ys, times, color=colours, height=0.6)
    bars[0].set_hatch("//")
    bars[0].set_edgecolor("#777")
    ax.set_yticks(ys)
    ax.set_yticklabels(labels, fontsize=8.5)
    ax.set_xscale("log")
    ax.set_xlim(min(times) / 3, max(times) * 6)
    for y, t in zip(ys, times):
        ax.text(t * 1.15, y, f"{t:.0f} ms" if t >= 10 else f"{t:.1f} ms", va="center", fontsize=8.5)
    ax.set_xlabel("wall-clock time (ms, log scale)")
    ax.set_title("planning time per query", fontsize=11)
    ax.grid(axis="x", which="both", alpha=0.25)
    ax.set_axisbelow(True)
    ax.text(0.0, -0.16, "MVN planners: the query, on the model built once for both.\n"
            "OMPL: setup, solve (1 s limit, seed 1) and simplification.", transform=ax.transAxes, fontsize=8.5,
            color="#555", va="top")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", nargs="?", default="out/compare.png", help="the PNG to write (default out/compare.png)")
    ap.add_argument("--data", default=str(ROOT / "data"), help="folder of apartment.json and wheelchair.json")
    args = ap.parse_args()

    world = mvnplan.load_map(Path(args.data) / "apartment.json")
    robot = mvnplan.load_robot(Path(args.data) / "wheelchair.json")
    model = mvnplan.Model(world, robot, angles=64)  # shared by both MVN planners
    print(f"model: {model.codes} codes, free fraction {model.free_fraction:.3f}, built in {model.build_ms:.0f} ms")
    runs, ok = [], True
    for label, kwargs, colour in PLANNERS:
        uses_model = kwargs["planner"].startswith("mvn")
        result = mvnplan.plan(world, robot, START, GOAL, model=model if uses_model else None, **kwargs)
        check = mvnplan.validate(world, robot, result) if result.solved else {"valid": False}
        ok = ok and result.solved and check["valid"]
        length = f"{result.length_m:.2f} m" if result.length_m is not None else "-"
        print(f"{label}: {result.status}, {length}, {result.rotations} rotations, "
              f"{result.stats['time_ms']:.1f} ms, {'valid' if check['valid'] else 'INVALID'}")
        runs.append((label, result, check, colour))

    fig, (ax_map, ax_time) = plt.subplots(1, 2, figsize=(12.5, 5.8), gridspec_kw={"width_ratios": [1.7, 1]})
    draw_map(ax_map, world, robot, runs)
    draw_times(ax_time, model, runs)
    fig.tight_layout()
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=90)
    print(f"-> {out}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
