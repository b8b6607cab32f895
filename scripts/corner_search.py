#!/usr/bin/env python3
"""The shortest exactly free path with a given number of rotations, over a grid of corners.

A forward path start -> C1 -> X -> goal (rotations on the spot at the start, C1, X and the
goal: four) for every C1 of --first and every X on the grid --box at --step, each rotation
taken the short way and the long way round; every candidate is written as a mvnplan-path/1
file and checked by tools/check_path.py (the project's independent checker), and the shortest
valid one is printed. docs/comparison.md uses it to bound what four rotations can do on
apartment_02 query 0:

    scripts/corner_search.py --map data/generated/apartment_02.json --robot data/wheelchair.json \\
        --start 1.067,5.683,-0.4546 --goal 7.648,1.516,0.7156 \\
        --first-box 2.5,4.55,2.75,4.8 --first-step 0.05 --box 7.5,4.25,8.3,4.61 --step 0.04
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
CHECKER = os.path.join(HERE, "..", "tools", "check_path.py")


def pair(text, n):
    try:
        v = [float(x) for x in text.split(",")]
    except ValueError:
        v = []
    if len(v) != n:
        raise argparse.ArgumentTypeError("expected %d comma-separated numbers, got %r" % (n, text))
    return v


def rotate(out, x, y, a, b, long_way):
    """Rotation steps from heading a to b at (x, y), each at most a quarter turn."""
    d = math.atan2(math.sin(b - a), math.cos(b - a))
    if long_way and d != 0.0:
        d = d - 2 * math.pi if d > 0 else d + 2 * math.pi
    n = max(1, math.ceil(abs(d) / (math.pi / 2) - 1e-12))
    for s in range(1, n + 1):
        out.append([x, y, a + d * s / n])


def candidate(start, goal, corners, long_ways):
    pts = [start[:2]] + corners + [goal[:2]]
    poses = [list(start)]
    h = start[2]
    for i, (a, b) in enumerate(zip(pts, pts[1:])):
        phi = math.atan2(b[1] - a[1], b[0] - a[0])
        rotate(poses, a[0], a[1], h, phi, long_ways[i])
        poses.append([b[0], b[1], phi])
        h = phi
    rotate(poses, goal[0], goal[1], h, goal[2], long_ways[-1])
    return poses


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--map", required=True)
    ap.add_argument("--robot", required=True)
    ap.add_argument("--cell", type=float, default=None, help="cell size of a MovingAI map, m")
    ap.add_argument("--start", required=True, type=lambda t: pair(t, 3))
    ap.add_argument("--goal", required=True, type=lambda t: pair(t, 3))
    ap.add_argument("--first", action="append", default=[], type=lambda t: pair(t, 2),
                    help="x,y of a first corner (repeat for more)")
    ap.add_argument("--first-box", type=lambda t: pair(t, 4), default=None,
                    help="xmin,ymin,xmax,ymax: first corners on this grid too (at --first-step)")
    ap.add_argument("--first-step", type=float, default=0.05)
    ap.add_argument("--box", required=True, type=lambda t: pair(t, 4), help="xmin,ymin,xmax,ymax of the second corner")
    ap.add_argument("--step", type=float, default=0.02)
    args = ap.parse_args()
    if args.step <= 0 or args.first_step <= 0:
        print("corner_search.py: --step and --first-step must be positive", file=sys.stderr)
        return 2
    if args.first_box is not None:
        fx0, fy0, fx1, fy1 = args.first_box
        for i in range(int(round((fx1 - fx0) / args.first_step)) + 1):
            for j in range(int(round((fy1 - fy0) / args.first_step)) + 1):
                args.first.append([fx0 + i * args.first_step, fy0 + j * args.first_step])
    if not args.first:
        print("corner_search.py: give --first or --first-box", file=sys.stderr)
        return 2
    x0, y0, x1, y1 = args.box
    nx, ny = int(round((x1 - x0) / args.step)) + 1, int(round((y1 - y0) / args.step)) + 1
    with tempfile.TemporaryDirectory() as tmp:
        files, lengths = [], {}
        for c1 in args.first:
            for i in range(nx):
                for j in range(ny):
                    x = [x0 + i * args.step, y0 + j * args.step]
                    for long_x in (False, True):
                        for long_goal in (False, True):
                            poses = candidate(args.start, args.goal, [c1, x], [False, False, long_x, long_goal])
                            f = os.path.join(tmp, "c%06d.json" % len(files))
                            with open(f, "w") as out:
                                json.dump({"format": "mvnplan-path/1", "status": "solved", "poses": poses}, out)
                            files.append(f)
                            lengths[f] = (c1, x)
        listing = os.path.join(tmp, "list.txt")
        with open(listing, "w") as out:
            out.write("\n".join(files) + "\n")
        cmd = [sys.executable, CHECKER, "--map", args.map, "--robot", args.robot, "--paths-from", listing]
        if args.cell is not None:
            cmd += ["--cell", str(args.cell)]
        run = subprocess.run(cmd, capture_output=True, text=True)
        if run.returncode not in (0, 1):
            print(run.stderr.strip(), file=sys.stderr)
            return 2
        verdicts = [json.loads(line) for line in run.stdout.splitlines() if line.strip()]
    valid = sorted((v["length_m"], v["path"]) for v in verdicts if v.get("valid"))
    print("candidates %d, exactly free %d" % (len(verdicts), len(valid)))
    if valid:
        length, path = valid[0]
        c1, x = lengths[path]
        print("shortest free: %.3f m (first corner %.3f,%.3f, second corner %.3f,%.3f)" % (length, c1[0], c1[1], x[0], x[1]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
