#!/usr/bin/python3
"""Tests of tools/check_path.py, the project's independent path checker (docs/checker.md).

Run:  /usr/bin/python3 -m unittest discover -s tools -p 'test_*.py'
  or  /usr/bin/python3 tools/test_check_path.py

Every case writes its own maps, robots and paths into a temporary folder and runs the
checker through its main() in this process (class AsAProgram runs it as a separate
program, the way users and the C++ tests call it); a few call its functions directly
(the Wilson interval, the enclosure of a rotation). Fixed seeds.
"""

import contextlib
import io
import json
import math
import os
import subprocess
import sys
import tempfile
import unittest

try:
    import numpy as np
    import shapely  # noqa: F401
except ImportError:  # another interpreter (a virtualenv's python3): re-run with the system's
    if __name__ == "__main__" and os.path.realpath(sys.executable) != os.path.realpath("/usr/bin/python3") \
            and os.access("/usr/bin/python3", os.X_OK):
        os.execv("/usr/bin/python3", ["/usr/bin/python3", os.path.abspath(__file__)] + sys.argv[1:])
    raise

HERE = os.path.dirname(os.path.abspath(__file__))
CHECKER = os.path.join(HERE, "check_path.py")
sys.path.insert(0, HERE)
sys.dont_write_bytecode = True  # no __pycache__ in the work tree
import check_path  # noqa: E402  (the module under test, for the direct checks)

# A 1 m x 0.5 m box robot with P at its centre (corner radius sqrt(0.5^2 + 0.25^2)).
BOX = [[-0.5, -0.25], [0.5, -0.25], [0.5, 0.25], [-0.5, 0.25]]
CORNER = math.hypot(0.5, 0.25)
ODOMETRY = {"sigma_d": 0.02, "sigma_drift": 0.0349, "sigma_rot": 0.0349, "initial_sigma": [0.01, 0.01, 0.0175]}
# A 0.2 m square robot for the small grid maps.
SQUARE = [[-0.1, -0.1], [0.1, -0.1], [0.1, 0.1], [-0.1, 0.1]]


def wall(x0, x1, y0, y1):
    return [[x0, y0], [x1, y0], [x1, y1], [x0, y1]]


class Case(unittest.TestCase):
    def setUp(self):
        self._tmp = tempfile.TemporaryDirectory(prefix="check_path_test_")
        self.dir = self._tmp.name

    def tearDown(self):
        self._tmp.cleanup()

    # -- files ---------------------------------------------------------------------------
    def file(self, name, content):
        path = os.path.join(self.dir, name)
        mode = "wb" if isinstance(content, bytes) else "w"
        with open(path, mode) as f:
            f.write(content if isinstance(content, (str, bytes)) else json.dumps(content))
        return path

    def polygon_map(self, obstacles, bounds=(0, 0, 10, 10), name="map.json"):
        return self.file(name, {"format": "mvnplan-map/1", "name": "t", "bounds": list(bounds), "obstacles": obstacles})

    def robot(self, footprint=BOX, odometry=ODOMETRY, name="robot.json"):
        doc = {"format": "mvnplan-robot/1", "name": "r", "footprint": footprint}
        if odometry is not None:
            doc["odometry"] = odometry
        return self.file(name, doc)

    def path(self, poses, name="path.json", **extra):
        doc = {"format": "mvnplan-path/1", "status": "solved", "poses": poses}
        doc.update(extra)
        return self.file(name, doc)

    # -- running -------------------------------------------------------------------------
    # Run as a program (the way users and the C++ tests call it) or, faster, in this
    # process through check_path.main (same code path after the interpreter starts).
    subprocess_runs = False

    def check(self, mapf, robotf, pathf, *args):
        argv = ["--map", mapf, "--robot", robotf, "--path", pathf, *map(str, args)]
        if self.subprocess_runs:
            r = subprocess.run(["/usr/bin/python3", CHECKER, *argv], capture_output=True, text=True, timeout=120)
            rc, out, err = r.returncode, r.stdout, r.stderr
        else:
            o, e = io.StringIO(), io.StringIO()
            with contextlib.redirect_stdout(o), contextlib.redirect_stderr(e):
                rc = check_path.main(argv)
            out, err = o.getvalue(), e.getvalue()
        lines = out.splitlines()
        self.assertEqual(len(lines), 1, f"expected one line of JSON on stdout, got {out!r} / {err!r}")
        return rc, json.loads(lines[0]), out, err

    def assertValid(self, mapf, robotf, pathf, *args):
        rc, rep, out, err = self.check(mapf, robotf, pathf, *args)
        self.assertEqual(rc, 0, out + err)
        self.assertIs(rep["valid"], True, out)
        self.assertIn('"valid": true', out)
        return rep

    def assertInvalid(self, mapf, robotf, pathf, *args, step=None, words=()):
        rc, rep, out, err = self.check(mapf, robotf, pathf, *args)
        self.assertEqual(rc, 1, out + err)
        self.assertIs(rep["valid"], False, out)
        self.assertIn("error", rep)
        if step is not None:
            self.assertIn(f"step {step} ", rep["error"])
            self.assertEqual(rep.get("first_bad_step"), step, out)
        for w in words:
            self.assertIn(w, rep["error"])
        return rep

    def assertMalformed(self, mapf, robotf, pathf, source, *words, args=()):
        rc, rep, out, err = self.check(mapf, robotf, pathf, *args)
        self.assertEqual(rc, 2, out + err)
        self.assertIs(rep["valid"], False)
        lines = err.splitlines()
        self.assertEqual(len(lines), 1, f"one line on stderr expected, got {err!r}")
        self.assertTrue(lines[0].startswith(os.path.basename(source) + ":") or lines[0].startswith(source + ":"),
                        f"{lines[0]!r} should name {source}")
        for w in words:
            self.assertIn(w, lines[0])
        self.assertEqual(rep["error"], lines[0])
        return lines[0]


class PathRules(Case):
    """Valid paths, collisions, the motion rules, start and goal."""

    def setUp(self):
        super().setUp()
        # an open room with one box obstacle at x in [6, 7], y in [4, 6]
        self.map = self.polygon_map([wall(6, 7, 4, 6)])
        self.rob = self.robot()

    def test_valid_path_with_drives_and_rotations(self):
        p = self.path([[1, 2, 0], [4, 2, 0], [4, 2, math.pi / 2], [4, 8, math.pi / 2], [4, 8, 0], [8, 8, 0]])
        rep = self.assertValid(self.map, self.rob, p)
        self.assertEqual(rep["steps"], 5)
        self.assertEqual(rep["drives"], 3)
        self.assertEqual(rep["rotations"], 2)
        self.assertAlmostEqual(rep["length_m"], 3 + 6 + 4, places=9)
        self.assertAlmostEqual(rep["rotation_rad"], math.pi, places=9)
        # nearest approach: the drive along x = 4 (robot x in [3.75, 4.25]) vs nothing;
        # the drive along y = 8 passes the box top (y = 6) at 1.75 m; the walls: y = 8 + 0.25
        # leaves 1.75 to y = 10; x = 1 - 0.5 = 0.5 to x = 0
        self.assertAlmostEqual(rep["min_clearance_m"], 0.5, places=6)

    def test_colliding_drive(self):
        p = self.path([[1, 5, 0], [4, 5, 0], [9, 5, 0]])
        self.assertInvalid(self.map, self.rob, p, step=1, words=("drive", "collides"))

    def test_colliding_rotation_with_free_end_poses(self):
        # The robot at (5, 5) faces +x: its front reaches x = 5.5; facing +y it reaches
        # x = 5.25. Turning, a corner sweeps out to x = 5 + 0.559: a wall at x = 5.53
        # is hit only during the turn.
        m = self.polygon_map([wall(5.53, 9, 0.5, 9.5)], name="m2.json")
        for a, b in ((0, math.pi / 2), (math.pi / 2, 0)):
            ends = [self.path([[5, 5, t]], name=f"pose{t}.json") for t in (a, b)]
            for e in ends:
                self.assertValid(m, self.rob, e)
            p = self.path([[5, 5, a], [5, 5, b]])
            self.assertInvalid(m, self.rob, p, step=0, words=("rotation",))
        # with the wall 1 mm beyond the corner's circle the turn is free
        m3 = self.polygon_map([wall(5 + CORNER + 1e-3, 9, 0.5, 9.5)], name="m3.json")
        rep = self.assertValid(m3, self.rob, self.path([[5, 5, 0], [5, 5, math.pi / 2]]))
        self.assertAlmostEqual(rep["min_clearance_m"], 1e-3, delta=2e-7)

    def test_rotation_penetrating_by_a_micrometre_is_caught(self):
        # The corner's arc pokes 1e-6 m into a wall: the swept overlap is about
        # (4/3) sqrt(2 r d) d = 1.4e-9 m^2 >= 1e-9, a collision. A checker that samples the
        # turn would miss it; the enclosure does not.
        m = self.polygon_map([wall(5 + CORNER - 1e-6, 9, 0.5, 9.5)], name="m4.json")
        for e in ([[5, 5, -1.0]], [[5, 5, 0.2]]):
            self.assertValid(m, self.rob, self.path(e, name="end.json"))
        self.assertInvalid(m, self.rob, self.path([[5, 5, -1.0], [5, 5, 0.2]]), step=0)
        # 1e-8 m: overlap about 1.4e-12 m^2, touching
        m5 = self.polygon_map([wall(5 + CORNER - 1e-8, 9, 0.5, 9.5)], name="m5.json")
        self.assertValid(m5, self.rob, self.path([[5, 5, -1.0], [5, 5, 0.2]]))

    def test_touching_a_wall_exactly_is_allowed(self):
        # the robot's side slides along the obstacle's bottom edge (y = 4), then the map's
        # bottom boundary (y = 0), and the start pose's back touches the left boundary
        m = self.polygon_map([wall(2, 8, 4, 6)], name="m6.json")
        self.assertValid(m, self.rob, self.path([[1, 3.75, 0], [9, 3.75, 0]], name="a.json"))
        self.assertValid(m, self.rob, self.path([[0.5, 0.25, 0], [9.5, 0.25, 0]], name="b.json"))
        # a rotation whose corner circle is tangent to a wall
        m7 = self.polygon_map([wall(5 + CORNER, 9, 0.5, 9.5)], name="m7.json")
        self.assertValid(m7, self.rob, self.path([[5, 5, -1.0], [5, 5, 0.2]], name="c.json"))
        # 0.1 mm inside: a collision
        m8 = self.polygon_map([wall(2, 8, 3.9999, 6)], name="m8.json")
        self.assertInvalid(m8, self.rob, self.path([[1, 3.75, 0], [9, 3.75, 0]], name="d.json"), step=0)

    def test_leaving_the_bounds(self):
        self.assertInvalid(self.map, self.rob, self.path([[1, 1, 0], [9.6, 1, 0]]), step=0,
                           words=("leaves the map",))
        self.assertInvalid(self.map, self.rob, self.path([[0.4, 1, 0]], name="p0.json"), words=("poses[0]",))
        # far away (doubles cannot tell the footprint's vertices apart there: no area)
        for k, far in enumerate(([[1e300, 5, 0]], [[5, 1e17, 0], [5, 1e17, 1.0]], [[50, 50, 0]])):
            self.assertInvalid(self.map, self.rob, self.path(far, name=f"far{k}.json"), words=("poses[0]",))
        # a rotation whose corners swing out of the map
        self.assertInvalid(self.map, self.rob, self.path([[1, 0.3, 0], [1, 0.3, 1.0]], name="r.json"), step=0)

    def test_sideways_step(self):
        self.assertInvalid(self.map, self.rob, self.path([[1, 1, 0], [2, 1, 0], [3, 1.1, 0]]), step=1,
                           words=("sideways",))

    def test_backward_step(self):
        self.assertInvalid(self.map, self.rob, self.path([[3, 1, 0], [2, 1, 0]]), step=0, words=("backward",))

    def test_turning_while_driving(self):
        self.assertInvalid(self.map, self.rob, self.path([[1, 1, 0], [1, 1, 0.5], [2, 1.5, 0.6]]), step=1,
                           words=("turns",))

    def test_tolerances_of_the_motion_rules(self):
        # within 1e-6 m / 1e-6 rad: same position, same heading
        p = self.path([[1, 1, 0], [3, 1 + 5e-7, 5e-7], [3 + 5e-7, 1, 1.0]])
        rep = self.assertValid(self.map, self.rob, p)
        self.assertEqual((rep["drives"], rep["rotations"]), (1, 1))
        self.assertInvalid(self.map, self.rob, self.path([[1, 1, 0], [3, 1, 3e-6]], name="t.json"), step=0)

    def test_identical_consecutive_poses_are_a_zero_step(self):
        p = self.path([[1, 1, 0], [1, 1, 0], [3, 1, 0], [3, 1, 0]])
        rep = self.assertValid(self.map, self.rob, p)
        self.assertEqual((rep["zero_steps"], rep["drives"], rep["rotations"]), (2, 1, 0))

    def test_half_turn_and_wrapping(self):
        p = self.path([[2, 2, 3.0], [2, 2, -3.0], [2, 2, math.pi], [2, 2, 0.0]])
        rep = self.assertValid(self.map, self.rob, p)
        # 3.0 -> -3.0 is +0.283 the short way, -3.0 -> pi is -0.142, pi -> 0 is pi
        self.assertAlmostEqual(rep["rotation_rad"], (2 * math.pi - 6) + (math.pi - 3) + math.pi, places=9)

    def test_start_and_goal(self):
        p = self.path([[1, 2, 0], [4, 2, 0], [4, 2, math.pi / 2]])
        self.assertValid(self.map, self.rob, p, "--start", "1,2,0", "--goal", "4,2,90deg", "--goal-tol", "1e-9")
        rep = self.assertInvalid(self.map, self.rob, p, "--goal", "4,2.01,90deg")
        self.assertAlmostEqual(rep["goal_error"], 0.01, places=9)
        self.assertNotIn("start_error", rep)
        rep = self.assertInvalid(self.map, self.rob, p, "--start", "1,2,0.1", "--goal-tol", "0.05")
        self.assertAlmostEqual(rep["start_error"], 0.1, places=9)
        # a negative coordinate is a value, not an option
        m = self.polygon_map([], bounds=(-5, -5, 5, 5), name="neg.json")
        q = self.path([[-2, -1, 0], [1, -1, 0]], name="neg_path.json")
        self.assertValid(m, self.rob, q, "--start", "-2,-1,0", "--goal", "1,-1,0deg")

    def test_status_no_path(self):
        p = self.file("np.json", {"format": "mvnplan-path/1", "status": "no_path", "poses": []})
        rc, rep, out, _ = self.check(self.map, self.rob, p)
        self.assertEqual(rc, 1)
        self.assertIs(rep["valid"], False)
        self.assertIn("no_path", rep["error"])

    def test_non_convex_obstacle(self):
        # a U-shaped obstacle: the cavity is free, its walls are not
        u = [[3, 3], [7, 3], [7, 7], [6, 7], [6, 4], [4, 4], [4, 7], [3, 7]]
        m = self.polygon_map([u], name="u.json")
        self.assertValid(m, self.rob, self.path([[5, 5, math.pi / 2], [5, 6.5, math.pi / 2], [5, 9.5, math.pi / 2]],
                                                 name="in.json"))
        self.assertInvalid(m, self.rob, self.path([[5, 5, 0], [5.8, 5, 0]], name="out.json"), step=0)


class MapFormats(Case):
    """One 2 m x 1 m layout in every map format: 20 x 10 cells of 0.1 m; an obstacle in
    the top right (x 1.4-1.6, y 0.6-1.0), unknown cells top left (x 0.4-0.6, y 0.8-1.0),
    206-gray (free) cells on the low corridor (x 0.8-1.0, y 0.2-0.4)."""

    W, H = 20, 10

    def layout(self):
        """Pixel values, image row 0 at the top."""
        img = np.full((self.H, self.W), 254, dtype=np.int64)
        img[0:4, 14:16] = 0      # rows 0-3 = y in [0.6, 1.0]
        img[0:2, 4:6] = 205      # unknown
        img[6:8, 8:10] = 206     # free, just below the unknown gray
        return img

    def paths(self, ox=0.0, oy=0.0):
        def p(name, poses):
            return self.path([[x + ox, y + oy, t] for x, y, t in poses], name=name)
        return {
            "low": p("low.json", [[0.2, 0.3, 0], [1.8, 0.3, 0]]),          # free (crosses the 206 cells)
            "high": p("high.json", [[0.2, 0.75, 0], [1.8, 0.75, 0]]),      # hits the obstacle
            "hit": p("hit.json", [[1.0, 0.7, 0], [1.8, 0.7, 0]]),          # hits the obstacle only
            "touch": p("touch.json", [[0.9, 0.5, 0], [1.8, 0.5, 0]]),      # touches the obstacle's bottom
            "unknown": p("unknown.json", [[0.15, 0.9, 0], [1.0, 0.9, 0]]),  # crosses the unknown cells
            "top": p("top.json", [[0.7, 0.9, 0], [1.25, 0.9, 0]]),         # touches the top boundary only
        }

    def expect(self, mapf, ox=0.0, oy=0.0, args=()):
        rob = self.robot(SQUARE, name="square.json")
        ps = self.paths(ox, oy)
        for name in ("low", "touch", "top"):
            with self.subTest(path=name):
                self.assertValid(mapf, rob, ps[name], *args)
        for name in ("high", "hit", "unknown"):
            with self.subTest(path=name):
                self.assertInvalid(mapf, rob, ps[name], *args, step=0)

    def pgm(self, img, binary=True, maxval=255):
        h, w = img.shape
        if binary:
            dt = np.uint8 if maxval < 256 else ">u2"
            return f"P5\n# a comment\n{w} {h}\n{maxval}\n".encode() + img.astype(dt).tobytes()
        rows = "\n".join(" ".join(str(v) for v in r) for r in img)
        return f"P2\n{w} {h} # size\n{maxval}\n# pixels\n{rows}\n".encode()

    def yaml(self, image, negate=0, origin=(0.0, 0.0), name="map.yaml", free="0.196"):
        return self.file(name, f"image: {image}\nresolution: 0.1\norigin: [{origin[0]}, {origin[1]}, 0.0]\n"
                               f"negate: {negate}\noccupied_thresh: 0.65\nfree_thresh: {free}\nmode: trinary\n")

    def test_polygon_json(self):
        m = self.polygon_map([wall(1.4, 1.6, 0.6, 1.0), wall(0.4, 0.6, 0.8, 1.0)], bounds=(0, 0, 2, 1))
        self.expect(m)

    def test_ros_pgm_p5_with_origin(self):
        self.file("m.pgm", self.pgm(self.layout()))
        self.expect(self.yaml("m.pgm", origin=(-3.5, 2.25)), ox=-3.5, oy=2.25)

    def test_ros_pgm_p2_negate_and_16_bit(self):
        self.file("a.pgm", self.pgm(255 - self.layout(), binary=False))
        self.expect(self.yaml("a.pgm", negate=1, name="a.yaml"))
        self.file("b.pgm", self.pgm(self.layout() * 257, maxval=65535))
        self.expect(self.yaml("b.pgm", name="b.yaml"))

    def test_ros_png_gray_rgb_alpha_16_bit(self):
        from PIL import Image
        img = self.layout()
        Image.fromarray(img.astype(np.uint8), "L").save(os.path.join(self.dir, "g.png"))
        self.expect(self.yaml("g.png", name="g.yaml"))
        rgb = np.stack([img, img, img], axis=2)
        rgb[img == 254] = [250, 255, 245]  # tinted free background: mean 250
        rgb[img == 0] = [255, 0, 0]        # a red obstacle: mean 85, p = 0.667, occupied
        rgb[6:8, 0:2] = [255, 250, 253]    # a coloured free pixel: mean 252.7
        Image.fromarray(rgb.astype(np.uint8), "RGB").save(os.path.join(self.dir, "c.png"))
        self.expect(self.yaml("c.png", name="c.yaml"))
        Image.fromarray((img * 257).astype(np.uint16)).save(os.path.join(self.dir, "w.png"))
        self.expect(self.yaml("w.png", name="w.yaml"))
        Image.fromarray(img.astype(np.uint8), "L").convert("P").save(os.path.join(self.dir, "p.png"))
        self.expect(self.yaml("p.png", name="p.yaml"))

    def test_ros_png_alpha_as_nav2_map_server(self):
        # nav2 map_server, trinary mode: the brightness is the mean of R, G, B and the
        # opacity, so an opaque 205 gray (mean 217.5, p = 0.147) is FREE and a faint pixel
        # darkens; scale mode: a pixel not fully opaque is unknown (blocks), 205 blocks.
        from PIL import Image
        img = self.layout()
        alpha = np.full(img.shape, 255)
        alpha[6:8, 12:14] = 254  # on the low corridor: (3 x 254 + 254) / 4 = 254, free in trinary
        rgba = np.stack([img, img, img, alpha], axis=2).astype(np.uint8)
        Image.fromarray(rgba, "RGBA").save(os.path.join(self.dir, "a.png"))
        Image.fromarray(rgba[:, :, [0, 3]], "LA").save(os.path.join(self.dir, "la.png"))
        rob = self.robot(SQUARE, name="square.json")
        ps = self.paths()
        for image in ("a.png", "la.png"):
            with self.subTest(image=image):
                tri = self.file(f"{image}.tri.yaml", f"image: {image}\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\n"
                                                      "occupied_thresh: 0.65\nfree_thresh: 0.196\n")
                sca = self.file(f"{image}.sca.yaml", f"image: {image}\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\n"
                                                      "occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: scale\n")
                self.assertValid(tri, rob, ps["low"])
                self.assertValid(tri, rob, ps["unknown"])
                self.assertInvalid(tri, rob, ps["hit"], step=0)
                self.assertInvalid(sca, rob, ps["low"], step=0)
                self.assertInvalid(sca, rob, ps["unknown"], step=0)
                self.assertValid(sca, rob, ps["touch"])

    def test_ros_thresholds(self):
        # free_thresh 0.193: 206 (p = 0.192) stays free, 205 (p = 0.196) blocks
        self.file("m.pgm", self.pgm(self.layout()))
        self.expect(self.yaml("m.pgm", free="0.193"))
        # free_thresh 0.19: the 206 cells now block the low corridor
        rob = self.robot(SQUARE, name="square.json")
        self.assertInvalid(self.yaml("m.pgm", free="0.19", name="t.yaml"), rob, self.paths()["low"], step=0)

    def test_movingai_with_crlf_and_cell_size(self):
        img = self.layout()
        chars = np.where(img == 0, "@", np.where(img == 205, "T", "."))
        chars[6:8, 8:10] = "G"
        chars[9, 0] = "S"
        rows = ["".join(r) for r in chars]
        # cell size 0.5: everything scaled by 5
        self.file("m.map", "\r\n".join(["type octile", f"height {self.H}", f"width {self.W}", "map"] + rows) + "\r\n")
        rob = self.robot([[x * 5, y * 5] for x, y in SQUARE], name="big.json")
        for name, poses, ok in (("low", [[1, 1.5, 0], [9, 1.5, 0]], True), ("touch", [[4.5, 2.5, 0], [9, 2.5, 0]], True),
                                ("high", [[1, 3.75, 0], [9, 3.75, 0]], False),
                                ("unknown", [[0.75, 4.5, 0], [5, 4.5, 0]], False)):
            with self.subTest(path=name):
                p = self.path(poses, name=f"mai_{name}.json")
                if ok:
                    self.assertValid(os.path.join(self.dir, "m.map"), rob, p, "--cell", "0.5")
                else:
                    self.assertInvalid(os.path.join(self.dir, "m.map"), rob, p, "--cell", "0.5", step=0)

    def test_big_grid_map_is_fast(self):
        # 1000 x 1000 cells with 3000 scattered blocked pixels and 200 boxes
        rng = np.random.default_rng(5)
        img = np.full((1000, 1000), 254, dtype=np.int64)
        for _ in range(200):
            x, y = rng.integers(0, 960, 2)
            w, h = rng.integers(3, 40, 2)
            img[y:y + h, x:x + w] = 0
        img.flat[rng.integers(0, 10 ** 6, 3000)] = 0
        img[480:520, :] = 254  # a free corridor across, y in [24, 26] m
        self.file("big.pgm", self.pgm(img))
        m = self.file("big.yaml", "image: big.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n"
                                  "occupied_thresh: 0.65\nfree_thresh: 0.196\n")
        rob = self.robot(SQUARE, name="sq.json")
        poses = [[1.0, 25.0, 0]]
        for k in range(20):
            x = 1.0 + 2.4 * (k + 1)
            poses += [[x, 25.0, 0], [x, 25.0, math.pi / 2 if k % 2 else -math.pi / 2], [x, 25.0, 0]]
        import time
        t = time.time()
        self.assertValid(m, rob, self.path(poses))
        self.assertLess(time.time() - t, 30)


class MalformedInput(Case):
    def setUp(self):
        super().setUp()
        self.map = self.polygon_map([])
        self.rob = self.robot()
        self.good = self.path([[1, 1, 0], [2, 1, 0]], name="good.json")

    def test_path_files(self):
        cases = [
            ("p1.json", '{"format": "mvnplan-path/1", "status": "solved", "poses": [[1, 1, 0], [2, 1]]}',
             ("poses[1]", "expected [x, y, theta] numbers")),
            ("p2.json", '{"format": "mvnplan-path/1", "status": "solved", "poses": [[1, 1, 0], [2, 1, "0"]]}',
             ("poses[1]",)),
            ("p3.json", '{"format": "mvnplan-path/1", "status": "solved", "poses": [[1, 1, 0],', ("malformed JSON", "line")),
            ("p4.json", '{"format": "mvnplan-map/1", "status": "solved", "poses": []}', ("key 'format'", "mvnplan-path/1")),
            ("p5.json", '{"format": "mvnplan-path/1", "status": "done", "poses": []}', ("key 'status'",)),
            ("p6.json", '{"format": "mvnplan-path/1", "status": "solved", "poses": []}', ("key 'poses'", "at least one")),
            ("p7.json", '{"format": "mvnplan-path/1", "status": "solved", "poses": [[1, 1, 0]], "relocalize": [3]}',
             ("relocalize[0]", "outside the path")),
            ("p8.json", '{"format": "mvnplan-path/1", "status": "solved", "poses": [[1, 1, 0]], '
                        '"uncertainty": {"probability": 1.5}}', ("uncertainty.probability",)),
            ("p9.json", '{"format": "mvnplan-path/1", "status": "solved", "poses": [[1, 1, NaN]]}', ("malformed JSON",)),
            ("p10.json", '{"format": "mvnplan-path/1", "status": "solved", "poses": [[1, 1, 1e999]]}', ("malformed JSON",)),
            ("p11.json", "", ("is empty",)),
            ("p12.json", '{"format": "mvnplan-path/1", "status": "solved", "poses": [[1, 1, 0]], '
                         '"uncertainty": {"sigma_d": -1}}', ("uncertainty.sigma_d", "negative")),
        ]
        for name, text, words in cases:
            with self.subTest(file=name):
                p = self.file(name, text)
                self.assertMalformed(self.map, self.rob, p, p, *words)
        missing = os.path.join(self.dir, "missing.json")
        self.assertMalformed(self.map, self.rob, missing, missing, "no such file")

    def test_map_files(self):
        cases = [
            ("m1.json", {"format": "mvnplan-map/1", "bounds": [0, 0, 10], "obstacles": []}, ("key 'bounds'",)),
            ("m2.json", {"format": "mvnplan-map/1", "bounds": [0, 0, 10, 10], "obstacles": [[[0, 0], [1, 1], [1, 0], [0, 1]]]},
             ("obstacles[0]", "not simple")),
            ("m3.json", {"format": "mvnplan-map/1", "bounds": [0, 0, 10, 10], "obstacles": [[[0, 0], [1, 1]]]},
             ("obstacles[0]", "at least 3")),
            ("m4.json", {"format": "mvnplan-map/1", "bounds": [10, 0, 0, 10], "obstacles": []}, ("xmin < xmax",)),
            ("m5.json", {"format": "mvnplan-map/1", "bounds": [0, 0, 10, 10], "obstacles": [[[0, 0], [1, "a"], [1, 1]]]},
             ("obstacles[0][1][1]", "expected a number")),
            ("m6.map", "type octile\nheight 2\nwidth 3\nmap\n...\n..\n", ("line 6", "width 3")),
            ("m7.map", "type octile\nheight 2\nwidth 3\nmap\n...\n", ("expected 2 rows",)),
            ("m8.yaml", "image: x.pgm\nresolution: 0.05\norigin: [0, 0, 0.5]\nnegate: 0\noccupied_thresh: 0.65\n"
                        "free_thresh: 0.2\n", ("origin[2]", "yaw")),
            ("m9.yaml", "image: x.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\n",
             ("key 'free_thresh'", "missing")),
            ("m10.yaml", "image: x.pgm\nresolution: [0.05\n", ("malformed YAML",)),
            ("m11.txt", "hello", ("unknown map format",)),
        ]
        for name, content, words in cases:
            with self.subTest(file=name):
                m = self.file(name, content)
                self.assertMalformed(m, self.rob, self.good, m, *words)
        # a broken image is named itself
        self.file("short.pgm", b"P5\n4 4\n255\n" + bytes(10))
        y = self.file("img.yaml", "image: short.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n"
                                  "occupied_thresh: 0.65\nfree_thresh: 0.2\n")
        self.assertMalformed(y, self.rob, self.good, os.path.join(self.dir, "short.pgm"), "pixel data", "truncated")

    def test_robot_files(self):
        cases = [
            ("r1.json", [[0, 0], [1, 0], [0.5, 0.2], [1, 1], [0, 1]], ("footprint", "not convex")),
            ("r2.json", [[0, 0], [1, 0], [2, 0]], ("footprint", "collinear")),
            ("r3.json", [[0, 0], [1, 0], [1, 1], [0, 0]], ("footprint", "coincide")),
            ("r4.json", [[0, 0], [1, 1], [1, 0], [0, 1]], ("footprint",)),
            ("r5.json", [[0, 0], [1, 0]], ("footprint", "at least 3")),
        ]
        for name, fp, words in cases:
            with self.subTest(file=name):
                r = self.robot(fp, name=name)
                self.assertMalformed(self.map, r, self.good, r, *words)
        r = self.file("r6.json", {"format": "mvnplan-robot/1", "footprint": BOX, "odometry": {"sigma_d": -0.1}})
        self.assertMalformed(self.map, r, self.good, r, "odometry.sigma_d")

    def test_command_line(self):
        line = self.assertMalformed(self.map, self.rob, self.good, "command line", "--start", args=("--start", "1,2"))
        self.assertIn("3 comma-separated", line)
        self.assertMalformed(self.map, self.rob, self.good, "command line", "--goal", args=("--goal", "1,2,east"))
        self.assertMalformed(self.map, self.rob, self.good, "command line", "--mc", args=("--mc", "-1"))


class MonteCarlo(Case):
    def test_wilson_interval_against_known_values(self):
        # Wilson (1927) score interval, z = 1.959964: 8/10 -> [0.4902, 0.9433]; 0/10 ->
        # [0, 0.2775]; 10/10 -> [0.7225, 1]; 50/100 -> [0.4038, 0.5962].
        for (k, n), (lo, hi) in (((8, 10), (0.49016, 0.94332)), ((0, 10), (0.0, 0.27753)),
                                 ((10, 10), (0.72247, 1.0)), ((50, 100), (0.40383, 0.59617))):
            got = check_path.wilson95(k, n)
            self.assertAlmostEqual(got[0], lo, places=5)
            self.assertAlmostEqual(got[1], hi, places=5)
        # the closed form, at a few more points
        z = 1.959963984540054
        for k, n in ((1, 3), (37, 91), (999, 1000)):
            p = k / n
            c = (p + z * z / (2 * n)) / (1 + z * z / n)
            h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
            self.assertAlmostEqual(check_path.wilson95(k, n)[0], c - h, places=12)
            self.assertAlmostEqual(check_path.wilson95(k, n)[1], c + h, places=12)

    def test_odometry_step_model(self):
        # a 0.12 m drive is 3 steps of 0.04 m; each: distance + sigma_d sqrt(0.04) z,
        # heading + sigma_drift sqrt(0.04) z', position along the mid-step heading
        self.assertEqual([check_path.drive_steps(d) for d in (0.01, 0.05, 0.0500001, 0.12, 1.0)], [1, 1, 2, 3, 20])
        zd = np.array([[0.5], [-1.0], [2.0]])
        zt = np.array([[1.0], [0.3], [-0.7]])
        got = check_path.odometry_drive(np.array([[1.0, 2.0, 0.3]]), 0.12, 0.02, 0.05, zd, zt)
        x, y, t = 1.0, 2.0, 0.3
        for k in range(3):
            dd = 0.04 + 0.02 * 0.2 * zd[k, 0]
            dt = 0.05 * 0.2 * zt[k, 0]
            x, y, t = x + dd * math.cos(t + dt / 2), y + dd * math.sin(t + dt / 2), t + dt
            np.testing.assert_allclose(got[k + 1, 0], [x, y, t], rtol=0, atol=1e-15)

    def mc(self, mapf, robotf, pathf, runs, seed=1):
        rc, rep, out, err = self.check(mapf, robotf, pathf, "--mc", runs, "--seed", seed)
        self.assertIn("monte_carlo", rep, out + err)
        mc = rep["monte_carlo"]
        self.assertEqual(mc["runs"], runs)
        self.assertAlmostEqual(mc["rate"], mc["successes"] / runs)
        self.assertEqual(mc["wilson95"], check_path.wilson95(mc["successes"], runs))
        return rc, rep, mc

    def test_straight_path_in_an_open_map_always_succeeds(self):
        m = self.polygon_map([], bounds=(0, 0, 20, 20))
        p = self.path([[5, 10, 0], [15, 10, 0], [15, 10, 1.5]])
        rc, rep, mc = self.mc(m, self.robot(), p, 300)
        self.assertEqual(rc, 0)
        self.assertEqual(mc["rate"], 1.0)
        self.assertEqual(mc["wilson95"][1], 1.0)
        self.assertEqual(mc["claimed"], 0)
        self.assertEqual(mc["noise_source"], "robot odometry")
        # a claim of 0.98 is confirmed by 300 successes out of 300 (lower bound 0.9874)
        p2 = self.path([[5, 10, 0], [15, 10, 0]], name="claim.json",
                       uncertainty=dict(ODOMETRY, probability=0.98))
        rc, rep, mc = self.mc(m, self.robot(), p2, 300)
        self.assertEqual((rc, mc["holds"], mc["confirmed"]), (0, True, True))
        self.assertEqual(mc["noise_source"], "path uncertainty")

    def squeeze(self):
        # a 0.56 m door (robot 0.5 m wide) at x = 6, reached after 5 m of open-loop driving
        return self.polygon_map([wall(6, 6.2, 0, 4.72), wall(6, 6.2, 5.28, 10)])

    def test_squeezed_past_an_obstacle_with_large_noise(self):
        m = self.squeeze()
        rob = self.robot()
        p = self.path([[1, 5, 0], [9, 5, 0]], uncertainty={"probability": 0.95, "sigma_d": 0.02, "sigma_drift": 0.05,
                                                           "sigma_rot": 0.05, "initial_sigma": [0.02, 0.02, 0.02]})
        self.assertValid(m, rob, p)  # the nominal path is free
        rc, rep, mc = self.mc(m, rob, p, 400)
        self.assertLess(mc["rate"], 0.6)
        self.assertGreater(mc["rate"], 0.0)
        # the claim of 0.95 is refuted: exit 1, valid stays true
        self.assertFalse(mc["holds"])
        self.assertEqual(rc, 1)
        self.assertIs(rep["valid"], True)
        # no noise at all: every run is the nominal path
        p0 = self.path([[1, 5, 0], [9, 5, 0]], name="quiet.json", uncertainty={"probability": 0.5})
        rc, rep, mc = self.mc(m, rob, p0, 50)
        self.assertEqual((rc, mc["successes"]), (0, 50))

    def test_drift_and_distance_noise(self):
        m = self.squeeze()
        rob = self.robot()
        # heading drift alone (0.05 rad per sqrt(m)) sends most runs into the door's frame
        p = self.path([[1, 5, 0], [9, 5, 0]], uncertainty={"probability": 0, "sigma_drift": 0.05})
        _, _, mc = self.mc(m, rob, p, 300)
        self.assertLess(mc["rate"], 0.5)
        # distance noise alone: stopping 2 cm short of a wall after 4 m (sigma 0.04 m)
        # overshoots in about 31 % of the runs
        w = self.polygon_map([wall(5.52, 6, 0, 10)], name="stop.json")
        q = self.path([[1, 5, 0], [5, 5, 0]], name="stop_path.json", uncertainty={"probability": 0, "sigma_d": 0.02})
        _, _, mc = self.mc(w, rob, q, 400)
        self.assertGreater(mc["rate"], 0.55)
        self.assertLess(mc["rate"], 0.8)

    def test_relocalisation_raises_the_rate(self):
        # two doors; the second, 7 m after the start, is usually missed after open-loop
        # drift, unless the robot re-localises at x = 7 just before it
        m = self.polygon_map([wall(3, 3.2, 0, 4.6), wall(3, 3.2, 5.4, 10), wall(8, 8.2, 0, 4.6), wall(8, 8.2, 5.4, 10)])
        rob = self.robot()
        poses = [[1, 5, 0], [7, 5, 0], [9.4, 5, 0]]
        unc = {"probability": 0.0, "sigma_d": 0.02, "sigma_drift": 0.06, "sigma_rot": 0.03,
               "initial_sigma": [0.02, 0.02, 0.02]}
        plain = self.path(poses, name="plain.json", uncertainty=unc)
        reloc = self.path(poses, name="reloc.json", uncertainty=unc, relocalize=[0, 1])
        _, _, a = self.mc(m, rob, plain, 400, seed=3)
        _, _, b = self.mc(m, rob, reloc, 400, seed=3)
        self.assertGreater(b["rate"], a["rate"] + 0.15, (a, b))
        self.assertLess(a["wilson95"][1], b["wilson95"][0])

    def test_rotation_noise_matters(self):
        # turn left by 90 degrees, then drive 6 m through a 0.56 m door 3 m ahead: without
        # noise every run passes; heading noise of the turn alone (sigma_rot sqrt(pi/2)
        # = 0.125 rad) sends most runs into the wall
        m = self.polygon_map([wall(0, 4.72, 5, 5.2), wall(5.28, 10, 5, 5.2)])
        rob = self.robot()
        poses = [[5, 2, 0], [5, 2, math.pi / 2], [5, 8, math.pi / 2]]
        p = self.path(poses, uncertainty={"probability": 0})
        self.assertValid(m, rob, p)
        _, _, quiet = self.mc(m, rob, p, 100)
        self.assertEqual(quiet["rate"], 1.0)
        q = self.path(poses, name="noisy.json", uncertainty={"probability": 0, "sigma_rot": 0.1})
        _, _, noisy = self.mc(m, rob, q, 300)
        self.assertLess(noisy["rate"], 0.5)

    def test_same_seed_same_answer(self):
        m = self.squeeze()
        p = self.path([[1, 5, 0], [9, 5, 0]], uncertainty={"probability": 0.5, "sigma_drift": 0.05,
                                                           "initial_sigma": [0.02, 0.02, 0.02]})
        a = self.check(m, self.robot(), p, "--mc", 100, "--seed", 9)[2]
        b = self.check(m, self.robot(), p, "--mc", 100, "--seed", 9)[2]
        self.assertEqual(a, b)


class Enclosure(unittest.TestCase):
    """The rotation enclosure (direct calls, no files): every turned footprint lies inside
    it, and every point of it lies within the bulge bound of some turned footprint."""

    def test_contains_and_is_tight(self):
        from shapely.geometry import MultiPoint, Point, Polygon
        from shapely.ops import unary_union
        rng = np.random.default_rng(2)
        for trial in range(6):
            # a random convex footprint; P inside it, or (odd trials) possibly outside
            ang = np.sort(rng.uniform(0, 2 * math.pi, 7))
            fp = np.stack([np.cos(ang) * rng.uniform(0.3, 0.8), np.sin(ang) * rng.uniform(0.3, 0.8)], axis=1)
            fp = np.asarray(MultiPoint([tuple(q) for q in fp]).convex_hull.exterior.coords)[:-1]
            fp = fp + (rng.uniform(-0.6, 0.6, 2) if trial % 2 else 0)
            if np.sum(fp[:, 0] * np.roll(fp[:, 1], -1) - np.roll(fp[:, 0], -1) * fp[:, 1]) < 0:
                fp = fp[::-1]
            e = check_path.Engine(check_path.MapData("empty", "polygon", (-5, -5, 5, 5), [], {}), fp)
            a, b = -0.3, -0.3 + e.d_min * 4 ** 2
            one = np.zeros(1)
            pts, _ = e.rotation_piece_regions(one, one, one, one, np.array([a]), np.array([b]))
            enc = unary_union([MultiPoint([tuple(q) for q in r]).convex_hull for r in pts] +
                              [Polygon(e.footprint_regions(0, 0, a)[0][0])])
            ts = np.linspace(a, b, 101)
            copies = [Polygon(r) for r in e.footprint_regions(np.zeros_like(ts), np.zeros_like(ts), ts)[0]]
            for c in copies:
                self.assertLess(c.difference(enc).area, 1e-13)
            bulge = e.r_max * (1 / math.cos((b - a) / 2) - 1)
            step = e.r_max * (1 - math.cos((b - a) / 200))  # sampling of the turn
            for r in pts:
                for q in r[:6]:
                    d = min(c.distance(Point(q)) for c in copies)
                    self.assertLess(d, bulge + step + 1e-12)
            self.assertLess(bulge, 1.01 * 256 * check_path.BULGE)  # 16 d_min wide: 16^2 x the finest bulge


class RotationEngine(unittest.TestCase):
    """Engine.rotations directly: what the enclosure must catch and what it must not."""

    def engine(self, obstacles):
        m = check_path.MapData("t", "polygon", (0, 0, 10, 10), [np.array(o, dtype=float) for o in obstacles], {})
        return check_path.Engine(m, np.array(BOX, dtype=float))

    def turn(self, e, t0, dt):
        five = np.array([5.0])
        return e.rotations(five, five, five, five, np.array([t0]), np.array([dt]))[0]

    def test_obstacle_under_the_robot(self):
        # a small block wholly inside the footprint, far from every edge: only the footprint
        # at the start heading (the anchor of the enclosure) sees it
        e = self.engine([[[4.95, 4.95], [5.05, 4.95], [5.05, 5.05], [4.95, 5.05]]])
        self.assertGreaterEqual(self.turn(e, 0.0, 0.01), check_path.AREA_EPS)

    def test_no_notch_filling_near_an_edge(self):
        # a 0.05 rad turn sweeps the top edge (0.25 m from P) out to 0.25 / cos(0.025) =
        # 0.250078 m at the middle heading; an obstacle's tip at 0.25015 m there is free.
        # A hull of the whole edge over a piece of width w would reach 0.25 + 0.5 w / 2.
        # (A blunt tip: a sharp one 28 micrometres deep overlaps by less than 1e-9 m^2.)
        s = 0.025
        for r, free in ((0.25015, True), (0.25005, False)):
            x, y = 5 + r * math.cos(math.pi / 2 + s), 5 + r * math.sin(math.pi / 2 + s)
            e = self.engine([[[x, y], [x + 0.3, y + 0.05], [x - 0.3, y + 0.05]]])
            got = self.turn(e, 0.0, 0.05)
            if free:
                self.assertEqual(got, 0.0)
            else:
                self.assertGreaterEqual(got, check_path.AREA_EPS)


class AsAProgram(Case):
    """The executable itself: shebang, exit status, one JSON line, one stderr line."""
    subprocess_runs = True

    def test_exit_status_and_output(self):
        self.assertTrue(os.access(CHECKER, os.X_OK))
        with open(CHECKER) as f:
            self.assertEqual(f.readline().strip(), "#!/usr/bin/python3")
        m = self.polygon_map([wall(6, 7, 4, 6)])
        rob = self.robot()
        self.assertValid(m, rob, self.path([[1, 2, 0], [4, 2, 0], [4, 2, 1.0]], name="ok.json"), "--mc", 20)
        self.assertInvalid(m, rob, self.path([[1, 5, 0], [9, 5, 0]], name="bad.json"), step=0)
        p = self.file("broken.json", '{"format": "mvnplan-path/1", "status": "solved", "poses": [[1, 1]]}')
        self.assertMalformed(m, rob, p, p, "poses[0]", "expected [x, y, theta] numbers")


if __name__ == "__main__":
    unittest.main()
