#!/usr/bin/python3
"""Writes generated apartments (mvnplan-map/1 polygon maps) and start/goal queries for them.

    make_apartment.py OUT_DIR [--seed S] [--maps N] [--queries Q] [--robot data/wheelchair.json]
                      [--doors LO,HI] [--name PREFIX]

Each apartment, reproducible from the seed: outer walls around a flat of 9-12 m x 7-9 m, split
into 4-5 rooms by interior walls 0.12 m thick; every interior wall has one door of random width
0.95-1.30 m (`--doors LO,HI` sets the range; so every room is reachable), placed at least 0.35 m from the walls it meets; one or
two furniture blocks per room against a wall, kept 1.2 m away from the doors. Queries: start and
goal poses in two different rooms, the robot's footprint 0.10 m clear of every obstacle and of
the bounds (a conservative test: the obstacles are grown by squares of the margin), random
headings. Writes OUT_DIR/PREFIX_NN.json (PREFIX: `--name`, default apartment) and OUT_DIR/queries.json ({"map name": [[start, goal],
...]}, poses [x, y, theta]). Needs python3-numpy.
"""
import argparse
import json
import math
import os
import sys

import numpy as np

WALL = 0.12
OUTER = 0.15
MARGIN = 0.10


def rect(x0, y0, x1, y1):
    return [[round(x0, 4), round(y0, 4)], [round(x1, 4), round(y0, 4)], [round(x1, 4), round(y1, 4)],
            [round(x0, 4), round(y1, 4)]]


DOORS = (0.95, 1.30)


def wall_with_door(rng, vertical, at, lo, hi, doors):
    """Wall pieces along [lo, hi] at x = at (vertical) or y = at, with one door."""
    width = float(rng.uniform(*DOORS))
    a = float(rng.uniform(lo + 0.35, hi - 0.35 - width))
    b = a + width
    doors.append((at, 0.5 * (a + b)) if vertical else (0.5 * (a + b), at))
    pieces = []
    for s, e in ((lo, a), (b, hi)):
        if e - s > 1e-6:
            pieces.append(rect(at, s, at + WALL, e) if vertical else rect(s, at, e, at + WALL))
    return pieces


def make_map(rng, index, prefix="apartment"):
    w = float(np.round(rng.uniform(9.0, 12.0), 2))
    h = float(np.round(rng.uniform(7.0, 9.0), 2))
    obstacles = [rect(0, 0, w, OUTER), rect(0, h - OUTER, w, h), rect(0, OUTER, OUTER, h - OUTER),
                 rect(w - OUTER, OUTER, w, h - OUTER)]
    doors = []
    rooms = []  # (x0, y0, x1, y1) free interiors
    # One vertical wall, each side split by a horizontal wall; the larger side maybe once more.
    xa = float(rng.uniform(0.4, 0.6) * w)
    obstacles += wall_with_door(rng, True, xa, OUTER, h - OUTER, doors)
    sides = [(OUTER, xa), (xa + WALL, w - OUTER)]
    big = int(np.argmax([s[1] - s[0] for s in sides]))
    for k, (x0, x1) in enumerate(sides):
        ya = float(rng.uniform(0.4, 0.6) * h)
        obstacles += wall_with_door(rng, False, ya, x0, x1, doors)
        lower, upper = (x0, OUTER, x1, ya), (x0, ya + WALL, x1, h - OUTER)
        if k == big and x1 - x0 > 5.0:
            # Split the taller of its two rooms by a second vertical wall.
            r = lower if lower[3] - lower[1] >= upper[3] - upper[1] else upper
            xb = float(rng.uniform(0.45, 0.55) * (x1 - x0) + x0)
            obstacles += wall_with_door(rng, True, xb, r[1], r[3], doors)
            other = upper if r is lower else lower
            rooms += [other, (r[0], r[1], xb, r[3]), (xb + WALL, r[1], r[2], r[3])]
        else:
            rooms += [lower, upper]
    # Furniture: blocks against a wall, away from the doors.
    for (x0, y0, x1, y1) in rooms:
        for _ in range(int(rng.integers(1, 3))):
            for _attempt in range(20):
                fw, fd = float(rng.uniform(0.6, 1.6)), float(rng.uniform(0.4, 0.7))
                side = int(rng.integers(4))
                if side in (0, 1):  # south / north wall
                    if x1 - x0 < fw + 0.2:
                        continue
                    a = float(rng.uniform(x0, x1 - fw))
                    box = (a, y0, a + fw, y0 + fd) if side == 0 else (a, y1 - fd, a + fw, y1)
                else:
                    if y1 - y0 < fw + 0.2:
                        continue
                    a = float(rng.uniform(y0, y1 - fw))
                    box = (x0, a, x0 + fd, a + fw) if side == 2 else (x1 - fd, a, x1, a + fw)
                if any(max(box[0] - dx, dx - box[2], box[1] - dy, dy - box[3], 0.0) < 1.2 for dx, dy in doors):
                    continue
                obstacles.append(rect(*box))
                break
    name = "%s_%02d" % (prefix, index)
    return {"format": "mvnplan-map/1", "name": name, "bounds": [0, 0, w, h], "obstacles": obstacles}, rooms


def footprint_free(fp, pose, obstacles, bounds):
    x, y, th = pose
    c, s = math.cos(th), math.sin(th)
    pts = np.array([[x + c * px - s * py, y + s * px + c * py] for px, py in fp])
    if (pts[:, 0].min() < bounds[0] + MARGIN or pts[:, 1].min() < bounds[1] + MARGIN or
            pts[:, 0].max() > bounds[2] - MARGIN or pts[:, 1].max() > bounds[3] - MARGIN):
        return False
    for ob in obstacles:
        o = np.array(ob, dtype=float)
        o0, o1 = o.min(axis=0) - MARGIN, o.max(axis=0) + MARGIN  # the grown box (obstacles are boxes)
        box = np.array([[o0[0], o0[1]], [o1[0], o0[1]], [o1[0], o1[1]], [o0[0], o1[1]]])
        separated = False
        for poly in (pts, box):  # separating axis test of two convex polygons
            for k in range(len(poly)):
                e = poly[(k + 1) % len(poly)] - poly[k]
                n = np.array([-e[1], e[0]])
                a, b = pts @ n, box @ n
                if a.max() < b.min() or b.max() < a.min():
                    separated = True
                    break
            if separated:
                break
        if not separated:
            return False
    return True


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--maps", type=int, default=4)
    ap.add_argument("--queries", type=int, default=5)
    ap.add_argument("--robot", default=os.path.join(os.path.dirname(__file__), "..", "data", "wheelchair.json"))
    ap.add_argument("--doors", default="0.95,1.30", help="door widths LO,HI in metres")
    ap.add_argument("--name", default="apartment", help="map name prefix")
    args = ap.parse_args()
    global DOORS
    try:
        lo, hi = (float(v) for v in args.doors.split(","))
    except ValueError:
        sys.exit("make_apartment.py: --doors must be LO,HI in metres, got %r" % args.doors)
    if not 0 < lo <= hi:
        sys.exit("make_apartment.py: --doors needs 0 < LO <= HI, got %r" % args.doors)
    DOORS = (lo, hi)
    rng = np.random.default_rng(args.seed)
    with open(args.robot) as f:
        fp = json.load(f)["footprint"]
    os.makedirs(args.out, exist_ok=True)
    queries = {}
    for m in range(args.maps):
        doc, rooms = make_map(rng, m, args.name)
        qs = []
        tries = 0
        while len(qs) < args.queries:
            tries += 1
            if tries > 100000:
                sys.exit("make_apartment.py: no free poses in %s" % doc["name"])
            ra, rb = rng.choice(len(rooms), size=2, replace=False)
            pair = []
            for r in (rooms[ra], rooms[rb]):
                for _ in range(200):
                    pose = [round(float(rng.uniform(r[0], r[2])), 3), round(float(rng.uniform(r[1], r[3])), 3),
                            round(float(rng.uniform(-math.pi, math.pi)), 4)]
                    if footprint_free(fp, pose, doc["obstacles"], doc["bounds"]):
                        pair.append(pose)
                        break
            if len(pair) == 2:
                qs.append(pair)
        path = os.path.join(args.out, doc["name"] + ".json")
        with open(path, "w") as f:
            json.dump(doc, f, indent=1)
            f.write("\n")
        queries[doc["name"]] = qs
    with open(os.path.join(args.out, "queries.json"), "w") as f:
        json.dump(queries, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
