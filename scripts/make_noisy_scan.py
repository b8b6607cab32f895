#!/usr/bin/python3
"""Writes a generated office floor as a SLAM-like occupancy map (map_server YAML + PGM).

    make_noisy_scan.py OUT_STEM [--seed S] [--width M] [--height M] [--resolution R]

What a laser SLAM map of an office looks like, made reproducibly from a seed: a grid of rooms
along a corridor, walls 0.10-0.20 m thick whose edges wander by a pixel or two, doors of
0.80-1.10 m (some half-open leaves narrowing them), furniture blocks, isolated speckles of
false obstacles, unknown (205) beyond the outer walls and in a few unobserved pockets, and
the usual 254 / 0 / 205 levels of map_server's trinary files. Used by the real-maps suite
(harness/suites/real_maps.json) and documented in docs/comparison.md; needs python3-numpy.
"""
import argparse
import os
import sys

import numpy as np

FREE, OCC, UNKNOWN = 254, 0, 205


def wall(img, rng, x0, y0, x1, y1, thick_px):
    """An axis-aligned wall from (x0, y0) to (x1, y1) in pixels whose edges wander."""
    h, w = img.shape
    if y0 == y1:  # horizontal
        for x in range(min(x0, x1), max(x0, x1) + 1):
            jitter = int(rng.integers(-1, 2)) if rng.random() < 0.35 else 0
            a = max(0, y0 - thick_px // 2 + jitter)
            b = min(h, y0 + (thick_px + 1) // 2 + jitter)
            if 0 <= x < w:
                img[a:b, x] = OCC
    else:  # vertical
        for y in range(min(y0, y1), max(y0, y1) + 1):
            jitter = int(rng.integers(-1, 2)) if rng.random() < 0.35 else 0
            a = max(0, x0 - thick_px // 2 + jitter)
            b = min(w, x0 + (thick_px + 1) // 2 + jitter)
            if 0 <= y < h:
                img[y, a:b] = OCC


def make(seed, width_m, height_m, res):
    rng = np.random.default_rng(seed)
    w, h = int(round(width_m / res)), int(round(height_m / res))
    img = np.full((h, w), UNKNOWN, dtype=np.uint8)
    m = int(0.6 / res)  # margin of unknown around the building
    img[m:h - m, m:w - m] = FREE
    px = lambda metres: int(round(metres / res))
    thick = lambda: px(rng.uniform(0.10, 0.20))
    # Outer walls.
    for (x0, y0, x1, y1) in ((m, m, w - m, m), (m, h - m, w - m, h - m), (m, m, m, h - m), (w - m, m, w - m, h - m)):
        wall(img, rng, x0, y0, x1, y1, thick())
    # A corridor across the middle, rooms above and below it.
    cy = h // 2
    corridor = px(rng.uniform(1.6, 2.2))
    top, bottom = cy - corridor // 2, cy + corridor // 2
    wall(img, rng, m, top, w - m, top, thick())
    wall(img, rng, m, bottom, w - m, bottom, thick())
    x = m
    doors = []
    while x < w - m - px(3.0):
        room = px(rng.uniform(3.0, 5.0))
        nx = min(x + room, w - m)
        for (ya, yb, yd) in ((m, top, top), (bottom, h - m, bottom)):
            if nx < w - m:
                wall(img, rng, nx, ya, nx, yb, thick())
            # The door into the corridor: 0.80-1.10 m, cut through the wall with wandering jambs.
            door = px(rng.uniform(0.80, 1.10))
            dx = int(rng.integers(x + px(0.4), max(x + px(0.5), nx - door - px(0.4))))
            span = px(0.25)
            img[yd - span:yd + span + 1, dx:dx + door] = FREE
            for jamb in (dx - 1, dx + door):
                if rng.random() < 0.5 and 0 <= jamb < w:
                    img[yd - span:yd + span + 1, jamb] = OCC
            if rng.random() < 0.3:  # a half-open door leaf narrows it by 5-15 cm
                leaf = px(rng.uniform(0.05, 0.15))
                img[yd - span:yd + span + 1, dx:dx + leaf] = OCC
            doors.append((dx, yd, door))
            # Furniture: a few blocks inside the room, clear of the door.
            for _ in range(int(rng.integers(1, 4))):
                bw, bh = px(rng.uniform(0.4, 1.4)), px(rng.uniform(0.4, 1.0))
                bx = int(rng.integers(x + px(0.5), max(x + px(0.6), nx - bw - px(0.3))))
                lo, hi = (ya + px(0.5), yb - bh - px(1.2)) if yd == yb else (ya + px(1.2), yb - bh - px(0.5))
                if hi > lo:
                    by = int(rng.integers(lo, hi))
                    img[by:by + bh, bx:bx + bw] = OCC
            # An unobserved pocket behind furniture, now and then.
            if rng.random() < 0.3:
                ux, uy = int(rng.integers(x + px(0.3), max(x + px(0.4), nx - px(0.8)))), int(rng.integers(ya + px(0.3), max(ya + px(0.4), yb - px(0.8))))
                img[uy:uy + px(0.5), ux:ux + px(0.5)] = UNKNOWN
        x = nx
    # Speckles: isolated false returns in free space (single pixels, some of 2x2).
    free = np.argwhere(img == FREE)
    for k in rng.choice(len(free), size=max(1, len(free) // 4000), replace=False):
        y, x = free[k]
        s = 1 if rng.random() < 0.7 else 2
        img[y:y + s, x:x + s] = OCC
    return img


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out_stem", help="writes OUT_STEM.pgm and OUT_STEM.yaml")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--width", type=float, default=24.0, help="metres")
    ap.add_argument("--height", type=float, default=14.0, help="metres")
    ap.add_argument("--resolution", type=float, default=0.05, help="metres per pixel")
    a = ap.parse_args(argv)
    if not (a.width > 4 and a.height > 6 and 0.01 <= a.resolution <= 0.2):
        print(f"make_noisy_scan.py: command line: size or resolution out of range", file=sys.stderr)
        return 2
    img = make(a.seed, a.width, a.height, a.resolution)
    h, w = img.shape
    stem = os.path.basename(a.out_stem)
    with open(a.out_stem + ".pgm", "wb") as f:
        f.write(b"P5\n# mvnplan generated scan, seed %d\n%d %d\n255\n" % (a.seed, w, h))
        f.write(img.tobytes())
    with open(a.out_stem + ".yaml", "w") as f:
        f.write(f"image: {stem}.pgm\nmode: trinary\nresolution: {a.resolution}\norigin: [0.0, 0.0, 0]\n"
                f"negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.25\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
