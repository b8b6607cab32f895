#!/usr/bin/python3
"""check_path.py - the project's own independent checker of mvnplan-path/1 files.

It decides, with its own geometry (Shapely/GEOS and numpy; no code shared with the
C++ libraries), whether a path is valid for a robot on a map under the project's
contract, and optionally estimates by Monte Carlo how often an open-loop execution
under the odometry noise model touches nothing. It works on any path file in the
format, e.g. one written by another planner.

Usage:
    tools/check_path.py --map MAP --robot ROBOT.json --path PATH.json
                        [--cell S] [--mc N] [--seed S]
                        [--start x,y,theta] [--goal x,y,theta] [--goal-tol T]

    --map       *.json polygon map, *.yaml/*.yml ROS map_server map (PGM/PNG image),
                or *.map MovingAI grid (chosen by the extension)
    --robot     mvnplan-robot/1 file (convex footprint, odometry)
    --path      mvnplan-path/1 file
    --cell      cell size in metres of a MovingAI map (default 1.0)
    --mc N      Monte Carlo runs (default 0: none); noise model = the path's
                `uncertainty` object, else the robot's `odometry` block
    --seed S    seed of the Monte Carlo generator (default 1)
    --start, --goal  the pose the path must start / end at (theta may carry `deg`)
    --goal-tol  tolerance of --start/--goal, metres and radians (default 1e-3)

Output: one JSON object on stdout (json.dumps, default separators), e.g.
    {"valid": true, "steps": 4, "drives": 2, "rotations": 2, ...}
Exit status: 0 valid (and, with --mc and a claimed probability, the claim holds);
1 invalid path, refuted claim or status not "solved"; 2 unreadable or malformed
input (one line on stderr: FILE: PLACE: PROBLEM); 3 internal error (a bug).

Semantics, tolerances, the Monte Carlo model and the limits: docs/checker.md.
Needs python3-shapely, python3-numpy, python3-yaml, python3-pil (Debian packages).
"""

import argparse
import json
import math
import os
import re
import sys
import warnings
from fractions import Fraction

warnings.filterwarnings("ignore", module="shapely")
warnings.filterwarnings("ignore", category=RuntimeWarning)  # overflows are handled as blocked
warnings.filterwarnings("ignore", message=".*STRtree.*")

try:
    import numpy as np
    from shapely.geometry import Polygon, box
    from shapely.strtree import STRtree
except ImportError as exc:  # pragma: no cover - depends on the machine
    # started by another interpreter (a virtualenv's python3): use the system's, which has
    # the Debian packages
    if __name__ == "__main__" and os.path.realpath(sys.executable) != os.path.realpath("/usr/bin/python3") \
            and os.access("/usr/bin/python3", os.X_OK) and not os.environ.get("CHECK_PATH_REEXEC"):
        os.environ["CHECK_PATH_REEXEC"] = "1"
        os.execv("/usr/bin/python3", ["/usr/bin/python3", os.path.abspath(__file__)] + sys.argv[1:])
    print(json.dumps({"valid": False, "error": f"check_path.py: import: needs numpy and Shapely ({exc})"}))
    print(f"check_path.py: import: needs numpy and Shapely (python3-numpy, python3-shapely): {exc}", file=sys.stderr)
    sys.exit(2)

# ----------------------------------------------------------------------------------------
# Tolerances (docs/checker.md, "Tolerances").

SAME_POS = 1e-6    # m: positions this close count as unchanged (as mvnplan validate)
SAME_ANG = 1e-6    # rad: headings this close count as unchanged
AREA_EPS = 1e-9    # m^2: an overlap below this is touching, not a collision
BULGE = 1e-7       # m: largest outward excess of a rotation enclosure over the true sweep
MC_STEP = 0.05     # m: the longest odometry step of a drive in the noise model
MAX_PIECE_VERTICES = 16  # convex obstacle pieces are split to at most this many vertices
Z95 = 1.959963984540054  # the 97.5 % quantile of the standard normal distribution

# The contract's example odometry, used for keys a robot file leaves out.
DEFAULT_ODOMETRY = {"sigma_d": 0.02, "sigma_drift": 0.0349, "sigma_rot": 0.0349,
                    "initial_sigma": [0.01, 0.01, 0.0175]}


class InputError(Exception):
    """Unreadable or malformed input: SOURCE: PLACE: PROBLEM (exit 2)."""

    def __init__(self, source, place, problem):
        super().__init__(f"{source}: {place}: {problem}")


def one_line(text):
    """The message as one printable line (line breaks and control characters escaped)."""
    out = []
    for ch in text:
        if ch in "\r\n\t":
            out.append(" ")
        elif ord(ch) < 32 or ord(ch) == 127 or 0xDC80 <= ord(ch) <= 0xDCFF:
            out.append("\\x%02x" % (ord(ch) & 0xFF))
        else:
            out.append(ch)
    return "".join(out)


def wrap(a):
    """Angle wrapped to (-pi, pi]."""
    a = math.remainder(a, 2 * math.pi)
    return a + 2 * math.pi if a <= -math.pi else a


def fmt(v):
    return repr(float(v)) if isinstance(v, float) else str(v)


# ----------------------------------------------------------------------------------------
# Reading files.

def read_bytes(path, source):
    if not os.path.exists(path):
        raise InputError(source, "file", "cannot open: no such file")
    if os.path.isdir(path):
        raise InputError(source, "file", "is a directory, not a file")
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError as e:
        raise InputError(source, "file", f"cannot open: {e.strerror}") from None
    if not data:
        raise InputError(source, "file", "is empty")
    return data


def read_text(path, source):
    data = read_bytes(path, source)
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as e:
        raise InputError(source, "file", f"is not UTF-8 text (byte {e.start})") from None


def kind(v):
    if v is None:
        return "null"
    if isinstance(v, bool):
        return "a boolean"
    if isinstance(v, (int, float)):
        return "a number"
    if isinstance(v, str):
        return "a string"
    if isinstance(v, list):
        return f"an array of {len(v)} elements"
    if isinstance(v, dict):
        return "an object"
    return type(v).__name__


def load_json(path, source):
    text = read_text(path, source)

    def bad_constant(name):
        raise ValueError(f"non-finite number {name}")

    def parse_float(s):
        v = float(s)
        if not math.isfinite(v):
            raise ValueError(f"number overflow parsing '{s}'")
        return v

    try:
        return json.loads(text, parse_constant=bad_constant, parse_float=parse_float)
    except json.JSONDecodeError as e:
        raise InputError(source, f"line {e.lineno}, column {e.colno}", f"malformed JSON: {e.msg}") from None
    except (ValueError, RecursionError) as e:
        raise InputError(source, "JSON", f"malformed JSON: {e}") from None


def is_number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def number(v, source, place):
    if not is_number(v):
        raise InputError(source, place, f"expected a number, got {kind(v)}")
    try:
        f = float(v)
    except OverflowError:
        raise InputError(source, place, "number too large") from None
    if not math.isfinite(f):
        raise InputError(source, place, f"must be a finite number, got {v}")
    return f


def require(obj, key, source):
    if key not in obj:
        raise InputError(source, f"key '{key}'", "is missing")
    return obj[key]


def check_format(doc, expected, source):
    if not isinstance(doc, dict):
        raise InputError(source, "top level", f"expected an object, got {kind(doc)}")
    fmt_ = require(doc, "format", source)
    if fmt_ != expected:
        got = f"'{fmt_}'" if isinstance(fmt_, str) else kind(fmt_)
        raise InputError(source, "key 'format'", f"expected '{expected}', got {got}")


def point_list(v, source, place, what="polygon"):
    if not isinstance(v, list):
        raise InputError(source, place, f"expected a {what} [[x, y], ...], got {kind(v)}")
    pts = []
    for k, p in enumerate(v):
        if not isinstance(p, list) or len(p) != 2:
            raise InputError(source, f"{place}[{k}]", f"expected a point [x, y], got {kind(p)}")
        pts.append((number(p[0], source, f"{place}[{k}][0]"), number(p[1], source, f"{place}[{k}][1]")))
    if len(pts) < 3:
        raise InputError(source, place, f"a polygon needs at least 3 vertices, got {len(pts)}")
    return pts


def exact(v):
    """The exact rational of a float's shortest decimal (0.1 -> 1/10)."""
    return Fraction(repr(float(v)))


def exact_cross(o, a, b):
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


# ----------------------------------------------------------------------------------------
# Maps. A map is its bounds (everything outside blocks) and a list of convex pieces
# whose union is the blocked area inside (obstacles; blocked grid cells merged into
# rectangles). Pieces are counter-clockwise vertex arrays.

class MapData:
    def __init__(self, name, kind_, bounds, pieces, info):
        self.name = name
        self.kind = kind_
        self.bounds = bounds          # (xmin, ymin, xmax, ymax)
        self.pieces = pieces          # list of (k, 2) float arrays, convex, CCW
        self.info = info              # dict for the report


def convex_pieces_of(poly_pts):
    """Convex pieces (CCW arrays) whose union contains the simple polygon and lies
    within it up to rounding: the polygon itself if convex, else its vertical slab
    decomposition (inside a slab without vertices, each part is a trapezoid)."""
    poly = Polygon(poly_pts)
    hull = poly.convex_hull
    scale = max(1.0, poly.area)
    if hull.area - poly.area <= 1e-12 * scale:
        return [ccw_array(hull)]
    xs = sorted(set(float(x) for x, _ in poly_pts))
    y0, y1 = poly.bounds[1] - 1.0, poly.bounds[3] + 1.0
    out = []
    total = 0.0
    for xa, xb in zip(xs[:-1], xs[1:]):
        part = poly.intersection(box(xa, y0, xb, y1))
        for g in getattr(part, "geoms", [part]):
            if g.geom_type == "Polygon" and g.area > 0:
                total += g.area
                out.append(ccw_array(g.convex_hull))
    if abs(total - poly.area) > 1e-9 * scale:  # pragma: no cover - a GEOS surprise
        raise RuntimeError("slab decomposition lost area")
    return out


def ccw_array(geom):
    """Vertices of a convex shapely polygon, CCW, without the closing point or collinear ones."""
    pts = np.asarray(geom.exterior.coords, dtype=float)[:-1]
    area2 = np.sum(pts[:, 0] * np.roll(pts[:, 1], -1) - np.roll(pts[:, 0], -1) * pts[:, 1])
    if area2 < 0:
        pts = pts[::-1]
    keep = []
    n = len(pts)
    for k in range(n):
        o, a, b = pts[k - 1], pts[k], pts[(k + 1) % n]
        if (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]) != 0:
            keep.append(a)
    return np.array(keep if len(keep) >= 3 else pts, dtype=float)


def split_convex(pts, limit=MAX_PIECE_VERTICES):
    """A convex polygon cut by chords from vertex 0 into convex pieces of <= limit vertices."""
    n = len(pts)
    if n <= limit:
        return [pts]
    out = []
    k = 1
    while k < n - 1:
        end = min(n - 1, k + limit - 2)
        out.append(np.vstack([pts[0:1], pts[k:end + 1]]))
        k = end
    return out


def load_polygon_map(path, source):
    doc = load_json(path, source)
    check_format(doc, "mvnplan-map/1", source)
    name = doc.get("name", os.path.splitext(os.path.basename(path))[0])
    b = require(doc, "bounds", source)
    if not isinstance(b, list) or len(b) != 4:
        raise InputError(source, "key 'bounds'", f"expected [xmin, ymin, xmax, ymax], got {kind(b)}")
    bounds = tuple(number(b[k], source, f"bounds[{k}]") for k in range(4))
    if not (bounds[0] < bounds[2] and bounds[1] < bounds[3]):
        raise InputError(source, "key 'bounds'",
                         f"must be [xmin, ymin, xmax, ymax] with xmin < xmax and ymin < ymax, got {list(bounds)}")
    obs = require(doc, "obstacles", source)
    if not isinstance(obs, list):
        raise InputError(source, "key 'obstacles'", f"expected an array of polygons, got {kind(obs)}")
    pieces = []
    for k, o in enumerate(obs):
        place = f"obstacles[{k}]"
        pts = point_list(o, source, place)
        n = len(pts)
        for v in range(n):
            if exact(pts[v][0]) == exact(pts[(v + 1) % n][0]) and exact(pts[v][1]) == exact(pts[(v + 1) % n][1]):
                raise InputError(source, place, f"vertices {v} and {(v + 1) % n} coincide at ({fmt(pts[v][0])}, {fmt(pts[v][1])})")
        ex = [(exact(x), exact(y)) for x, y in pts]
        if all(exact_cross(ex[0], ex[1], ex[j]) == 0 for j in range(2, n)):
            raise InputError(source, place, "degenerate polygon: all vertices are collinear (zero area)")
        poly = Polygon(pts)
        if not poly.is_valid or poly.area <= 0:
            raise InputError(source, place, "polygon is not simple: two of its edges cross, touch or overlap")
        for piece in convex_pieces_of(pts):
            pieces.extend(split_convex(piece))
    info = {"kind": "polygon", "obstacles": len(obs)}
    return MapData(str(name), "polygon", bounds, pieces, info)


def grid_rectangles(blocked, ox, oy, res):
    """Blocked cells (blocked[j, i], j = 0 the BOTTOM row) merged into rectangles: the
    runs of each row, then runs repeated unchanged in the next rows. Returns (R, 4) arrays
    of (x0, y0, x1, y1) and the cell ranges."""
    h, w = blocked.shape
    open_runs = {}   # (i0, i1) -> [j0, j1)
    done = []
    for j in range(h):
        row = blocked[j]
        if row.any():
            d = np.diff(np.concatenate(([0], row.view(np.int8), [0])))
            starts = np.flatnonzero(d == 1)
            ends = np.flatnonzero(d == -1)
            runs = set(zip(starts.tolist(), ends.tolist()))
        else:
            runs = set()
        for key in list(open_runs):
            if key not in runs:
                done.append((key[0], open_runs.pop(key), key[1], j))
        for key in runs:
            if key not in open_runs:
                open_runs[key] = j
    for key, j0 in open_runs.items():
        done.append((key[0], j0, key[1], h))
    cells = np.array(done, dtype=np.int64).reshape(-1, 4)
    rects = np.empty((len(cells), 4))
    rects[:, 0] = ox + cells[:, 0] * res
    rects[:, 1] = oy + cells[:, 1] * res
    rects[:, 2] = ox + cells[:, 2] * res
    rects[:, 3] = oy + cells[:, 3] * res
    return rects, cells


def grid_map(name, kind_, blocked, ox, oy, res, info):
    h, w = blocked.shape
    rects, _ = grid_rectangles(blocked, ox, oy, res)
    pieces = [np.array([[r[0], r[1]], [r[2], r[1]], [r[2], r[3]], [r[0], r[3]]]) for r in rects]
    bounds = (ox, oy, ox + w * res, oy + h * res)
    info = dict(info, width=int(w), height=int(h), resolution=res, blocked_cells=int(blocked.sum()),
                rectangles=len(pieces))
    m = MapData(name, kind_, bounds, pieces, info)
    m.rects = rects
    return m


MAX_SIDE = 65536
MAX_CELLS = 1 << 26


def check_size(source, place, w, h):
    if w < 1 or h < 1 or w > MAX_SIDE or h > MAX_SIDE or w * h > MAX_CELLS:
        raise InputError(source, place, f"size {w} x {h} is not supported (limit {MAX_SIDE} per side and {MAX_CELLS} cells)")


def load_movingai(path, source, cell):
    text = read_text(path, source)
    lines = text.split("\n")
    lines = [ln[:-1] if ln.endswith("\r") else ln for ln in lines]
    width = height = None
    k = 0
    saw_map = False
    while k < len(lines):
        line = lines[k]
        if not line.strip():
            k += 1
            continue
        fields = line.split()
        if fields == ["map"]:
            saw_map = True
            k += 1
            break
        if len(fields) != 2:
            raise InputError(source, f"line {k + 1}", f"expected a header line 'type|height|width VALUE' or 'map', got '{line}'")
        key, val = fields
        if key == "type":
            k += 1
            continue
        if key not in ("height", "width"):
            raise InputError(source, f"line {k + 1}", f"unknown header key '{key}'")
        if not re.fullmatch(r"[0-9]+", val) or int(val) < 1:
            raise InputError(source, f"line {k + 1}", f"{key} must be a positive integer, got '{val}'")
        if key == "height":
            height = int(val)
        else:
            width = int(val)
        k += 1
    if not saw_map:
        raise InputError(source, "header", "no 'map' line (not a MovingAI .map file?)")
    if height is None:
        raise InputError(source, "header", "no 'height' line")
    if width is None:
        raise InputError(source, "header", "no 'width' line")
    check_size(source, "header", width, height)
    rows = []
    while k < len(lines) and len(rows) < height:
        line = lines[k]
        if not line.strip() and all(not x.strip() for x in lines[k:]):
            break
        if len(line) != width:
            raise InputError(source, f"line {k + 1}",
                             f"map row {len(rows)} has {len(line)} characters, expected width {width}")
        rows.append(line)
        k += 1
    if len(rows) < height:
        raise InputError(source, "map rows", f"expected {height} rows, found {len(rows)} (file ends)")
    for j in range(k, len(lines)):
        if lines[j].strip():
            raise InputError(source, f"line {j + 1}", f"more map rows than the height {height}")
    raw = np.frombuffer("".join(rows).encode("utf-8", "surrogateescape"), dtype=np.uint8)
    if raw.size != width * height:  # non-ASCII characters: decode per character
        chars = np.array([[c for c in r] for r in rows])
        free = (chars == ".") | (chars == "G") | (chars == "S")
    else:
        grid = raw.reshape(height, width)
        free = (grid == ord(".")) | (grid == ord("G")) | (grid == ord("S"))
    blocked = ~free[::-1]  # file row 0 is the top
    name = os.path.splitext(os.path.basename(path))[0]
    return grid_map(name, "movingai", np.ascontiguousarray(blocked), 0.0, 0.0, cell,
                    {"kind": "movingai", "cell": cell})


def parse_pgm(data, source):
    """PGM P5/P2 -> (uint32 H x W array, maxval)."""
    if len(data) < 2 or data[0:1] != b"P" or data[1:2] not in (b"5", b"2"):
        raise InputError(source, "header", "not a PGM file (expected magic P5 or P2)")
    binary = data[1:2] == b"5"
    pos = 2
    space = b" \t\n\r\v\f"

    def skip():
        nonlocal pos
        while pos < len(data):
            c = data[pos:pos + 1]
            if c in space and c:
                pos += 1
            elif c == b"#":
                while pos < len(data) and data[pos:pos + 1] not in (b"\n", b"\r"):
                    pos += 1
            else:
                break

    def token(name):
        nonlocal pos
        skip()
        start = pos
        while pos < len(data) and 48 <= data[pos] <= 57:
            pos += 1
        if pos == start or pos - start > 9 or (pos < len(data) and data[pos:pos + 1] not in space and data[pos:pos + 1] != b"#"):
            raise InputError(source, "header", f"expected the {name} as a decimal number" + (" (file ends)" if pos >= len(data) else ""))
        return int(data[start:pos])

    w, h, maxval = token("width"), token("height"), token("maxval")
    check_size(source, "header", w, h)
    if not 1 <= maxval <= 65535:
        raise InputError(source, "header", f"maxval must be in [1, 65535], got {maxval}")
    count = w * h
    if binary:
        if pos >= len(data) or data[pos:pos + 1] not in space:
            raise InputError(source, "header", "expected one whitespace character after maxval")
        pos += 1
        bps = 1 if maxval < 256 else 2
        need = count * bps
        have = len(data) - pos
        if have < need:
            raise InputError(source, "pixel data", f"truncated: expected {need} bytes for {w} x {h} pixels, found {have}")
        dt = np.uint8 if bps == 1 else ">u2"
        pix = np.frombuffer(data, dtype=dt, count=count, offset=pos).astype(np.uint32)
    else:
        body = re.sub(rb"#[^\n\r]*", b" ", data[pos:])  # comments may appear anywhere
        toks = body.split()
        if len(toks) < count:
            raise InputError(source, "pixel data", f"truncated: expected {count} values, found {len(toks)}")
        try:
            pix = np.array([int(t) for t in toks[:count]], dtype=np.int64)
        except ValueError:
            bad = next(i for i, t in enumerate(toks[:count]) if not t.isdigit())
            raise InputError(source, f"pixel {bad}", f"expected a value in [0, {maxval}]") from None
        pix = pix.astype(np.uint32)
    over = np.flatnonzero(pix > maxval)
    if over.size:
        raise InputError(source, f"pixel {int(over[0])}", f"value {int(pix[over[0]])} exceeds maxval {maxval}")
    return pix.reshape(h, w), maxval


def parse_png(path, source):
    """PNG -> (v, maxval, alpha, alpha_max): v the sum R + G + B of a pixel (a gray pixel
    counts as R = G = B), maxval 3 x the channel maximum, so that v / maxval is
    map_server's mean of the colour channels; alpha (0 transparent .. alpha_max opaque)
    when the image has an alpha channel or a tRNS chunk, else None. Pillow reads 16-bit
    gray at 16 bits; 16-bit colour and gray + alpha images arrive as 8-bit."""
    try:
        from PIL import Image
    except ImportError:  # pragma: no cover
        raise InputError(source, "PNG", "needs Pillow (python3-pil) to read PNG images") from None
    try:
        with Image.open(path) as im:
            if im.width > MAX_SIDE or im.height > MAX_SIDE or im.width * im.height > MAX_CELLS:
                check_size(source, "PNG header", im.width, im.height)
            im.load()
            mode = im.mode
            trns = "transparency" in im.info
            if mode == "1":
                im, mode = im.convert("L"), "L"
            if mode in ("I", "I;16", "I;16B", "I;16L"):
                g = np.asarray(im, dtype=np.int64)
                if g.size and (g.min() < 0 or g.max() > 65535):
                    raise InputError(source, "PNG data", "sample values outside 0..65535")
                return (3 * g).astype(np.int64), 3 * 65535, None, 0
            if mode == "L" and not trns:
                return 3 * np.asarray(im, dtype=np.int64), 765, None, 0
            if mode in ("L", "LA"):
                la = np.asarray(im.convert("LA"), dtype=np.int64)
                return 3 * la[:, :, 0], 765, la[:, :, 1], 255
            if mode in ("P", "PA", "RGB", "RGBA"):
                has_alpha = mode in ("PA", "RGBA") or trns
                a = np.asarray(im.convert("RGBA" if has_alpha else "RGB"), dtype=np.int64)
                v = a[:, :, 0] + a[:, :, 1] + a[:, :, 2]
                return v, 765, (a[:, :, 3] if has_alpha else None), 255
            raise InputError(source, "PNG header", f"unsupported pixel layout (mode {mode})")
    except InputError:
        raise
    except Exception as e:  # Pillow raises many kinds
        raise InputError(source, "PNG data", f"cannot decode: {one_line(str(e))}") from None


def yaml_kind(v):
    if isinstance(v, dict):
        return "a mapping"
    if isinstance(v, list):
        return "a list"
    if v is None:
        return "nothing"
    return f"'{v}'"


def load_ros_map(path, source):
    import yaml
    text = read_text(path, source)
    try:
        root = yaml.safe_load(text)
    except yaml.MarkedYAMLError as e:
        mark = e.problem_mark or e.context_mark
        place = f"line {mark.line + 1}, column {mark.column + 1}" if mark else "YAML"
        raise InputError(source, place, f"malformed YAML: {e.problem or e.context}") from None
    except yaml.YAMLError as e:
        raise InputError(source, "YAML", f"malformed YAML: {one_line(str(e))}") from None
    if not isinstance(root, dict):
        raise InputError(source, "top level", f"expected a mapping with keys image, resolution, origin, ..., got {yaml_kind(root)}")

    def req(key):
        if key not in root or root[key] is None:
            raise InputError(source, f"key '{key}'", "is missing")
        return root[key]

    def ynum(v, place):
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise InputError(source, place, f"expected a number, got {yaml_kind(v)}")
        f = float(v)
        if not math.isfinite(f):
            raise InputError(source, place, f"must be a finite number, got '{v}'")
        return f

    image = req("image")
    if not isinstance(image, str) or not image:
        raise InputError(source, "key 'image'", f"expected the image file name, got {yaml_kind(image)}")
    res = ynum(req("resolution"), "key 'resolution'")
    if not res > 0:
        raise InputError(source, "key 'resolution'", f"must be a positive number of metres per pixel, got {fmt(res)}")
    origin = req("origin")
    if not isinstance(origin, list) or not 2 <= len(origin) <= 3:
        raise InputError(source, "key 'origin'", f"expected [x, y, yaw], got {yaml_kind(origin)}")
    ox = ynum(origin[0], "origin[0]")
    oy = ynum(origin[1], "origin[1]")
    yaw = ynum(origin[2], "origin[2]") if len(origin) == 3 else 0.0
    if yaw != 0.0:
        raise InputError(source, "origin[2]", f"a rotated map (yaw {fmt(yaw)} rad) is not supported; only yaw 0")
    neg = req("negate")
    if neg in (0, 1) and not isinstance(neg, float):
        negate = bool(neg)
    elif neg in ("0", "1"):
        negate = neg == "1"
    else:
        raise InputError(source, "key 'negate'", f"must be 0 or 1, got {yaml_kind(neg)}")
    thresh = {}
    for key in ("occupied_thresh", "free_thresh"):
        v = ynum(req(key), f"key '{key}'")
        if not 0.0 <= v <= 1.0:
            raise InputError(source, f"key '{key}'", f"must be in [0, 1], got {fmt(v)}")
        thresh[key] = v
    mode = root.get("mode")
    scale_mode = mode == "scale"  # map_server's default is trinary
    if mode is not None:
        if mode == "raw":
            raise InputError(source, "key 'mode'", "mode 'raw' is not supported (use trinary or scale)")
        if mode not in ("trinary", "scale"):
            raise InputError(source, "key 'mode'", f"expected trinary or scale, got {yaml_kind(mode)}")
    img_path = image if os.path.isabs(image) else os.path.join(os.path.dirname(path), image)
    img_source = img_path
    data = read_bytes(img_path, img_source)
    alpha, alpha_max = None, 0
    if data[:2] in (b"P5", b"P2"):
        pix, maxval = parse_pgm(data, img_source)
    elif data[:8] == b"\x89PNG\r\n\x1a\n":
        pix, maxval, alpha, alpha_max = parse_png(img_path, img_source)
    else:
        raise InputError(img_source, "header", "not a PGM (P5 or P2) or PNG image")
    check_size(img_source, "header", pix.shape[1], pix.shape[0])
    # As nav2 map_server: the brightness is the mean of R, G, B and, in trinary mode, of
    # the alpha (opacity) too; in scale mode a pixel not fully opaque is unknown.
    v = pix.astype(np.float64)
    if alpha is not None and not scale_mode:
        v = v + alpha
        maxval = maxval + alpha_max
    p = v / maxval if negate else (maxval - v) / maxval
    free = p < thresh["free_thresh"]
    if alpha is not None and scale_mode:
        free &= alpha == alpha_max
    blocked = np.ascontiguousarray(~free[::-1])  # image row 0 is the top
    name = os.path.splitext(os.path.basename(path))[0]
    return grid_map(name, "ros", blocked, ox, oy, res,
                    {"kind": "ros", "free_thresh": thresh["free_thresh"], "negate": negate})


def load_map(path, source, cell):
    ext = os.path.splitext(path)[1].lower()
    if ext == ".json":
        return load_polygon_map(path, source)
    if ext in (".yaml", ".yml"):
        return load_ros_map(path, source)
    if ext == ".map":
        return load_movingai(path, source, cell)
    raise InputError(source, "file name", f"unknown map format '{ext or '(no extension)'}'; expected .json (polygon map), "
                     ".yaml/.yml (ROS map_server) or .map (MovingAI)")


# ----------------------------------------------------------------------------------------
# Robot.

def load_robot(path, source):
    doc = load_json(path, source)
    check_format(doc, "mvnplan-robot/1", source)
    pts = point_list(require(doc, "footprint", source), source, "footprint", "footprint")
    if len(pts) > 1024:
        raise InputError(source, "footprint", f"has {len(pts)} vertices, more than the limit of 1024")
    ex = [(exact(x), exact(y)) for x, y in pts]
    n = len(ex)
    seen = {}
    for k, p in enumerate(ex):
        if p in seen:
            raise InputError(source, "footprint", f"degenerate footprint: vertices {seen[p]} and {k} coincide at ({fmt(pts[k][0])}, {fmt(pts[k][1])})")
        seen[p] = k
    if all(exact_cross(ex[0], ex[1], ex[j]) == 0 for j in range(2, n)):
        raise InputError(source, "footprint", "degenerate footprint: all vertices are collinear (zero area)")
    area2 = sum(ex[k][0] * ex[(k + 1) % n][1] - ex[(k + 1) % n][0] * ex[k][1] for k in range(n))
    order = list(range(n)) if area2 > 0 else list(range(n))[::-1]
    if not Polygon(pts).is_valid or area2 == 0:
        raise InputError(source, "footprint", "footprint is not a simple polygon: two of its edges cross or touch")
    keep = []
    for k in range(n):
        o, a, b = ex[order[k - 1]], ex[order[k]], ex[order[(k + 1) % n]]
        c = exact_cross(o, a, b)
        if c < 0:
            i = order[k]
            raise InputError(source, "footprint", f"footprint is not convex: reflex vertex {i} at ({fmt(pts[i][0])}, {fmt(pts[i][1])})")
        if c > 0:
            keep.append(pts[order[k]])
    odo = dict(DEFAULT_ODOMETRY)
    odo_given = "odometry" in doc
    if odo_given:
        o = doc["odometry"]
        if not isinstance(o, dict):
            raise InputError(source, "odometry", f"expected an object, got {kind(o)}")
        odo = read_noise(o, source, "odometry", DEFAULT_ODOMETRY)
    return np.array(keep, dtype=float), odo, odo_given


def read_noise(o, source, place, fallback):
    out = {}
    for key in ("sigma_d", "sigma_drift", "sigma_rot"):
        if key in o:
            v = number(o[key], source, f"{place}.{key}")
            if v < 0:
                raise InputError(source, f"{place}.{key}", f"must not be negative, got {fmt(v)}")
            out[key] = v
        else:
            out[key] = fallback[key]
    if "initial_sigma" in o:
        s = o["initial_sigma"]
        if not isinstance(s, list) or len(s) != 3:
            raise InputError(source, f"{place}.initial_sigma", f"expected [sigma_x, sigma_y, sigma_theta], got {kind(s)}")
        vals = []
        for k in range(3):
            v = number(s[k], source, f"{place}.initial_sigma[{k}]")
            if v < 0:
                raise InputError(source, f"{place}.initial_sigma[{k}]", f"must not be negative, got {fmt(v)}")
            vals.append(v)
        out["initial_sigma"] = vals
    else:
        out["initial_sigma"] = list(fallback["initial_sigma"])
    return out


# ----------------------------------------------------------------------------------------
# Path.

class PathDoc:
    pass


def load_path(path, source):
    doc = load_json(path, source)
    check_format(doc, "mvnplan-path/1", source)
    p = PathDoc()
    status = require(doc, "status", source)
    if not isinstance(status, str):
        raise InputError(source, "key 'status'", f"expected a string, got {kind(status)}")
    if status not in ("solved", "no_path"):
        raise InputError(source, "key 'status'", f"expected 'solved' or 'no_path', got '{status}'")
    p.status = status
    poses = require(doc, "poses", source)
    if not isinstance(poses, list):
        raise InputError(source, "key 'poses'", f"expected an array of [x, y, theta], got {kind(poses)}")
    out = []
    for i, q in enumerate(poses):
        place = f"poses[{i}]"
        if not isinstance(q, list) or len(q) != 3 or not all(is_number(v) for v in q):
            raise InputError(source, place, f"expected [x, y, theta] numbers, got {kind(q) if not isinstance(q, list) or len(q) != 3 else 'a non-number inside'}")
        out.append(tuple(number(q[k], source, f"{place}[{k}]") for k in range(3)))
    if status == "solved" and not out:
        raise InputError(source, "key 'poses'", "a solved path needs at least one pose")
    p.poses = out
    p.relocalize = []
    if "relocalize" in doc:
        r = doc["relocalize"]
        if not isinstance(r, list):
            raise InputError(source, "key 'relocalize'", f"expected an array of pose indices, got {kind(r)}")
        for k, v in enumerate(r):
            place = f"relocalize[{k}]"
            if isinstance(v, bool) or not (isinstance(v, int) or (isinstance(v, float) and v.is_integer())):
                raise InputError(source, place, f"expected an integer pose index, got {kind(v)}")
            v = int(v)
            if not 0 <= v < len(out):
                raise InputError(source, place, f"pose index {v} is outside the path (poses 0 to {len(out) - 1})")
            p.relocalize.append(v)
    p.uncertainty = None
    if "uncertainty" in doc:
        u = doc["uncertainty"]
        if not isinstance(u, dict):
            raise InputError(source, "key 'uncertainty'", f"expected an object, got {kind(u)}")
        zero = {"sigma_d": 0.0, "sigma_drift": 0.0, "sigma_rot": 0.0, "initial_sigma": [0.0, 0.0, 0.0]}
        unc = read_noise(u, source, "uncertainty", zero)
        prob = 0.0
        if "probability" in u:
            prob = number(u["probability"], source, "uncertainty.probability")
            if not 0.0 <= prob <= 1.0:
                raise InputError(source, "uncertainty.probability", f"must be in [0, 1], got {fmt(prob)}")
        unc["probability"] = prob
        p.uncertainty = unc
    return p


# ----------------------------------------------------------------------------------------
# The geometry engine.
#
# Every test asks: for a convex region C (the convex hull of a set of points) what is an
# upper bound of the area of C outside the bounds plus the areas of C ∩ piece over all
# pieces? Most regions are far from everything: a coarse occupancy grid of the pieces'
# bounding boxes (a summed-area table) proves them clear at once. The others are paired
# with the pieces whose bounding boxes they overlap, pairs separated along an axis
# (the region's natural edge normals or the piece's edge normals) are dropped, and only
# the remaining pairs get an exact overlap area from GEOS.

def hull_of(pts):
    """The convex hull (a shapely geometry) of points (K, 2), K >= 3. A ring through the
    points, valid or not, is built from the array at once; GEOS's hull uses only its
    coordinates."""
    pts = np.ascontiguousarray(pts, dtype=float)
    return Polygon(pts).convex_hull


class Engine:
    def __init__(self, mapdata, footprint):
        self.map = mapdata
        self.fp = np.asarray(footprint, dtype=float)
        self.n = len(self.fp)
        xmin, ymin, xmax, ymax = mapdata.bounds
        self.bounds = (xmin, ymin, xmax, ymax)
        self.bounds_box = box(xmin, ymin, xmax, ymax)
        self._polys = {}
        self._tree = None
        fp = self.fp
        self.fp_r = np.hypot(fp[:, 0], fp[:, 1])
        self.fp_phi = np.arctan2(fp[:, 1], fp[:, 0])
        e = np.roll(fp, -1, axis=0) - fp
        self.fp_normal_phi = np.arctan2(-e[:, 0], e[:, 1])  # outward normal angle of edge k (CCW)
        self.r_max = float(self.fp_r.max())
        self.diameter = float(np.hypot(*(fp[:, None, :] - fp[None, :, :]).transpose(2, 0, 1)).max())
        self._sub_edges()
        self._pieces()
        self._grids()
        # Finest rotation piece: r (1/cos(d/2) - 1) <= BULGE for every vertex.
        self.d_min = 2 * math.acos(1.0 / (1.0 + BULGE / max(self.r_max, 1e-12)))
        k = 0
        while self.d_min * 4 ** (k + 1) <= 0.3:
            k += 1
        self.levels = k  # level 0 pieces are d_min * 4**k wide, the finest d_min

    # -- setup ---------------------------------------------------------------------------
    def _sub_edges(self):
        """The footprint's edges, each cut at the foot of the perpendicular from P when
        that lies inside it, so that the distance to P is monotone along every piece."""
        subs = []
        fp = self.fp
        for k in range(self.n):
            a, b = fp[k], fp[(k + 1) % self.n]
            e = b - a
            t = -float(np.dot(a, e)) / float(np.dot(e, e))
            if 1e-12 < t < 1 - 1e-12:
                f = a + t * e
                subs.append((a, f, k))
                subs.append((f, b, k))
            else:
                subs.append((a, b, k))
        self.sub_u = np.array([s[0] for s in subs])
        self.sub_w = np.array([s[1] for s in subs])
        self.sub_u_r = np.hypot(self.sub_u[:, 0], self.sub_u[:, 1])
        self.sub_u_phi = np.arctan2(self.sub_u[:, 1], self.sub_u[:, 0])
        self.sub_w_r = np.hypot(self.sub_w[:, 0], self.sub_w[:, 1])
        self.sub_w_phi = np.arctan2(self.sub_w[:, 1], self.sub_w[:, 0])
        self.sub_nphi = self.fp_normal_phi[[s[2] for s in subs]]
        self.S = len(subs)

    def _pieces(self):
        pieces = self.map.pieces
        P = len(pieces)
        self.P = P
        kmax = max([len(p) for p in pieces] + [3])
        pv = np.zeros((P, kmax, 2))
        pn = np.zeros((P, kmax, 2))
        for i, p in enumerate(pieces):
            k = len(p)
            pv[i, :k] = p
            pv[i, k:] = p[-1]
            e = np.roll(p, -1, axis=0) - p
            ln = np.hypot(e[:, 0], e[:, 1])
            nn = np.stack([e[:, 1] / ln, -e[:, 0] / ln], axis=1)
            pn[i, :k] = nn
            pn[i, k:] = nn[-1]
        self.pv, self.pn = pv, pn
        if P:
            proj = np.einsum("pkd,pjd->pkj", pn, pv)  # piece p projected on its own normal k
            self.p_self_min = proj.min(axis=2)
            self.p_self_max = proj.max(axis=2)
            self.pbb = np.stack([pv[:, :, 0].min(1), pv[:, :, 1].min(1), pv[:, :, 0].max(1), pv[:, :, 1].max(1)], axis=1)
        else:
            self.p_self_min = self.p_self_max = np.zeros((0, kmax))
            self.pbb = np.zeros((0, 4))

    def _grids(self):
        xmin, ymin, xmax, ymax = self.bounds
        ext = max(xmax - xmin, ymax - ymin)
        # Fine occupancy grid of the pieces' bounding boxes (the quick "surely clear").
        hf = ext / 2048
        if getattr(self.map, "rects", None) is not None:
            hf = max(hf, self.map.info["resolution"])
        self.gx0, self.gy0, self.hf = xmin, ymin, hf
        nx = int(math.ceil((xmax - xmin) / hf)) + 1
        ny = int(math.ceil((ymax - ymin) / hf)) + 1
        self.fnx, self.fny = nx, ny
        diff = np.zeros((ny + 1, nx + 1), dtype=np.int64)
        if self.P:
            i0, j0 = self._fcell(self.pbb[:, 0], self.pbb[:, 1])
            i1, j1 = self._fcell(self.pbb[:, 2], self.pbb[:, 3])
            np.add.at(diff, (j0, i0), 1)
            np.add.at(diff, (j0, i1 + 1), -1)
            np.add.at(diff, (j1 + 1, i0), -1)
            np.add.at(diff, (j1 + 1, i1 + 1), 1)
        touched = (np.cumsum(np.cumsum(diff, axis=0), axis=1)[:ny, :nx] > 0).astype(np.int32)
        sat = np.zeros((ny + 1, nx + 1), dtype=np.int32)
        sat[1:, 1:] = np.cumsum(np.cumsum(touched, axis=0), axis=1)
        self.sat = sat
        # Coarse buckets listing the pieces whose bounding box meets them (candidates).
        hc = max(ext / 512, self.diameter / 2, 1e-9)
        self.hc = hc
        self.cnx = int(math.ceil((xmax - xmin) / hc)) + 1
        self.cny = int(math.ceil((ymax - ymin) / hc)) + 1
        if self.P:
            i0, j0 = self._ccell(self.pbb[:, 0], self.pbb[:, 1])
            i1, j1 = self._ccell(self.pbb[:, 2], self.pbb[:, 3])
            cnt = (i1 - i0 + 1) * (j1 - j0 + 1)
            pid = np.repeat(np.arange(self.P), cnt)
            off = np.arange(cnt.sum()) - np.repeat(np.cumsum(cnt) - cnt, cnt)
            wdt = np.repeat(i1 - i0 + 1, cnt)
            bi = np.repeat(i0, cnt) + off % wdt
            bj = np.repeat(j0, cnt) + off // wdt
            bid = bj * self.cnx + bi
            order = np.argsort(bid, kind="stable")
            self.b_items = pid[order]
            counts = np.bincount(bid, minlength=self.cnx * self.cny)
        else:
            self.b_items = np.zeros(0, dtype=np.int64)
            counts = np.zeros(self.cnx * self.cny, dtype=np.int64)
        self.b_count = counts
        self.b_start = np.cumsum(counts) - counts

    def _fcell(self, x, y):
        i = np.clip(np.floor((np.asarray(x) - self.gx0) / self.hf), 0, self.fnx - 1).astype(np.int64)
        j = np.clip(np.floor((np.asarray(y) - self.gy0) / self.hf), 0, self.fny - 1).astype(np.int64)
        return i, j

    def _ccell(self, x, y):
        i = np.clip(np.floor((np.asarray(x) - self.gx0) / self.hc), 0, self.cnx - 1).astype(np.int64)
        j = np.clip(np.floor((np.asarray(y) - self.gy0) / self.hc), 0, self.cny - 1).astype(np.int64)
        return i, j

    def piece_poly(self, p):
        g = self._polys.get(p)
        if g is None:
            g = Polygon(self.map.pieces[p])
            self._polys[p] = g
        return g

    # -- classification of convex regions -----------------------------------------------
    def classify(self, pts, axes):
        """pts (M, K, 2): region m is the convex hull of pts[m]; axes (M, J, 2): unit
        directions to try as separating axes (besides the pieces' own edge normals).
        Returns (clear (M,) bool, outside (M,) bool, pairs (Q, 2) int [region, piece])
        where regions not clear need overlap_areas()."""
        M = pts.shape[0]
        xmin, ymin, xmax, ymax = self.bounds
        lo = pts.min(axis=1)
        hi = pts.max(axis=1)
        outside = (lo[:, 0] < xmin) | (lo[:, 1] < ymin) | (hi[:, 0] > xmax) | (hi[:, 1] > ymax)
        outside |= ~np.isfinite(lo).all(axis=1) | ~np.isfinite(hi).all(axis=1)  # overflowed: blocked
        clear = ~outside
        if self.P == 0:
            return clear, outside, np.zeros((0, 2), dtype=np.int64)
        i0, j0 = self._fcell(lo[:, 0], lo[:, 1])
        i1, j1 = self._fcell(hi[:, 0], hi[:, 1])
        s = self.sat
        hits = s[j1 + 1, i1 + 1] - s[j0, i1 + 1] - s[j1 + 1, i0] + s[j0, i0]
        near = np.flatnonzero(hits > 0)
        if near.size == 0:
            return clear, outside, np.zeros((0, 2), dtype=np.int64)
        found = []
        for c in range(0, near.size, 1000):
            ids = near[c:c + 1000]
            pr = self._candidates(ids, lo[ids], hi[ids])
            if pr.size:
                found.append(self._sat_filter(pts, axes, pr))
        pairs = np.concatenate(found) if found else np.zeros((0, 2), dtype=np.int64)
        undecided = np.zeros(M, dtype=bool)
        undecided[pairs[:, 0]] = True
        clear = clear & ~undecided
        return clear, outside, pairs

    def _candidates(self, ids, lo, hi):
        i0, j0 = self._ccell(lo[:, 0], lo[:, 1])
        i1, j1 = self._ccell(hi[:, 0], hi[:, 1])
        cnt = (i1 - i0 + 1) * (j1 - j0 + 1)
        reg = np.repeat(np.arange(len(ids)), cnt)
        off = np.arange(cnt.sum()) - np.repeat(np.cumsum(cnt) - cnt, cnt)
        wdt = np.repeat(i1 - i0 + 1, cnt)
        bid = (np.repeat(j0, cnt) + off // wdt) * self.cnx + np.repeat(i0, cnt) + off % wdt
        n = self.b_count[bid]
        tot = int(n.sum())
        if tot == 0:
            return np.zeros((0, 2), dtype=np.int64)
        reg2 = np.repeat(reg, n)
        start = np.repeat(self.b_start[bid], n)
        k = np.arange(tot) - np.repeat(np.cumsum(n) - n, n)
        piece = self.b_items[start + k]
        key = np.unique(reg2 * self.P + piece)
        r = key // self.P
        p = key % self.P
        # bounding boxes overlapping with positive area (touching boxes: no overlap area)
        b = self.pbb[p]
        ok = (lo[r, 0] < b[:, 2]) & (b[:, 0] < hi[r, 0]) & (lo[r, 1] < b[:, 3]) & (b[:, 1] < hi[r, 1])
        return np.stack([ids[r[ok]], p[ok]], axis=1)

    def _sat_filter(self, pts, axes, pairs, chunk=4000):
        keep = []
        for c in range(0, len(pairs), chunk):
            pr = pairs[c:c + chunk]
            m, p = pr[:, 0], pr[:, 1]
            R = pts[m]            # (Q, K, 2)
            A = axes[m]           # (Q, J, 2)
            V = self.pv[p]        # (Q, Kp, 2)
            N = self.pn[p]        # (Q, Kp, 2)
            ra = np.einsum("qjd,qkd->qjk", A, R)
            va = np.einsum("qjd,qkd->qjk", A, V)
            sep = ((ra.max(2) <= va.min(2)) | (va.max(2) <= ra.min(2))).any(1)
            rn = np.einsum("qjd,qkd->qjk", N, R)
            sep |= ((rn.max(2) <= self.p_self_min[p]) | (self.p_self_max[p] <= rn.min(2))).any(1)
            keep.append(pr[~sep])
        return np.concatenate(keep) if keep else np.zeros((0, 2), dtype=np.int64)

    def overlap_areas(self, pts, outside, pairs, regions=None, motion=None, msum=None, combine="sum"):
        """Exact (GEOS) overlap area of undecided regions: the area outside the bounds plus
        the overlap with each paired piece. Returns {region: area}.

        motion (region -> motion id) and msum (array over motion ids, updated in place)
        accumulate the areas per motion, by sum (the pieces of one rotation) or max (each
        region a motion of its own, the motion id naming the run it belongs to); regions of
        a motion whose msum reached AREA_EPS are skipped (it has failed already)."""
        by_region = {}
        for m, p in pairs.tolist():
            by_region.setdefault(m, []).append(p)
        todo = set(by_region) | set(np.flatnonzero(outside).tolist())
        if regions is not None:
            todo &= set(int(r) for r in regions)
        out = {}
        for m in sorted(todo):
            g = None if motion is None else int(motion[m])
            if g is not None and msum[g] >= AREA_EPS:
                continue
            q = pts[m]
            if not np.isfinite(q).all() or (outside[m] and (
                    q[:, 0].min() >= self.bounds[2] or q[:, 0].max() <= self.bounds[0] or
                    q[:, 1].min() >= self.bounds[3] or q[:, 1].max() <= self.bounds[1])):
                # wholly outside the map (at any distance: far away, doubles may no longer
                # tell the footprint's vertices apart), or overflowed: blocked
                a = math.inf
            else:
                hull = hull_of(pts[m])
                a = 0.0
            if a == 0.0 and hull.area > 0:
                if outside[m]:
                    a += hull.difference(self.bounds_box).area
                for p in by_region.get(m, ()):
                    a += hull.intersection(self.piece_poly(p)).area
            out[m] = a
            if g is not None:
                msum[g] = msum[g] + a if combine == "sum" else max(msum[g], a)
        return out

    def region_overlaps(self, pts, axes):
        """Overlap area of each region (0 for the clear ones)."""
        clear, outside, pairs = self.classify(pts, axes)
        area = np.zeros(len(pts))
        if not clear.all():
            for m, a in self.overlap_areas(pts, outside, pairs).items():
                area[m] = a
        return area

    def failing_owners(self, pts, axes, owner, failed):
        """Marks failed[owner[m]] for every region m (each a motion of its own) whose
        overlap area reaches AREA_EPS; regions of owners already failed are skipped."""
        clear, outside, pairs = self.classify(pts, axes)
        if clear.all():
            return
        msum = np.where(failed, np.inf, 0.0)
        self.overlap_areas(pts, outside, pairs, motion=owner, msum=msum, combine="max")
        failed |= msum >= AREA_EPS

    # -- regions of the motions ----------------------------------------------------------
    def footprint_regions(self, x, y, th):
        """The footprint at poses (arrays): points (M, n, 2), axes (M, n, 2)."""
        x, y, th = (np.atleast_1d(np.asarray(v, dtype=float)) for v in (x, y, th))
        ang = th[:, None] + self.fp_phi[None, :]
        pts = np.stack([x[:, None] + self.fp_r * np.cos(ang), y[:, None] + self.fp_r * np.sin(ang)], axis=2)
        na = th[:, None] + self.fp_normal_phi[None, :]
        axes = np.stack([np.cos(na), np.sin(na)], axis=2)
        return pts, axes

    def step_regions(self, ax, ay, at, bx, by, bt):
        """The motion from pose a to pose b with the heading changing linearly with the
        position (a straight drive when at == bt; an odometry step of the noise model):
        every footprint vertex stays inside (segment a-b) + (the triangle enclosing its arc
        from at to bt: the two end points and the tangents' intersection), so the convex
        hull of those points, placed at a and at b, contains the swept area."""
        ax, ay, at, bx, by, bt = (np.atleast_1d(np.asarray(v, dtype=float)) for v in (ax, ay, at, bx, by, bt))
        d = bt - at
        mid = (at + bt) / 2
        c = 1.0 / np.cos(np.minimum(np.abs(d), 3.0) / 2)
        r, ph = self.fp_r[None, :], self.fp_phi[None, :]
        ang = [at[:, None] + ph, bt[:, None] + ph, mid[:, None] + ph]
        rad = [r, r, r * c[:, None]]
        local_x = np.concatenate([rr * np.cos(aa) for rr, aa in zip(rad, ang)], axis=1)
        local_y = np.concatenate([rr * np.sin(aa) for rr, aa in zip(rad, ang)], axis=1)
        pts = np.concatenate([np.stack([ax[:, None] + local_x, ay[:, None] + local_y], axis=2),
                              np.stack([bx[:, None] + local_x, by[:, None] + local_y], axis=2)], axis=1)
        na = np.concatenate([at[:, None] + self.fp_normal_phi, bt[:, None] + self.fp_normal_phi, mid[:, None] + ph,
                             np.arctan2(by - ay, bx - ax)[:, None] + math.pi / 2], axis=1)
        axes = np.stack([np.cos(na), np.sin(na)], axis=2)
        return pts, axes

    def rotation_piece_regions(self, ax, ay, bx, by, alpha, beta):
        """For rotation pieces [alpha, beta] (arrays, beta - alpha small) about P at a (and
        b, which differs from a by at most SAME_POS), one region per sub-edge: the hull of
        the sub-edge at alpha and at beta and the tangent intersections of its end points'
        arcs. Returns points (Q*S, K, 2), axes (Q*S, J, 2), ordered piece-major."""
        Q = len(alpha)
        S = self.S
        d = beta - alpha
        mid = (alpha + beta) / 2
        c = 1.0 / np.cos(d / 2)
        al, be, mi = alpha[:, None], beta[:, None], mid[:, None]
        ur, uph, wr, wph = self.sub_u_r[None, :], self.sub_u_phi[None, :], self.sub_w_r[None, :], self.sub_w_phi[None, :]
        cc = c[:, None]
        angs = [al + uph, be + uph, mi + uph, al + wph, be + wph, mi + wph]
        rads = [ur, ur, ur * cc, wr, wr, wr * cc]
        lx = np.stack([np.broadcast_to(rr * np.cos(aa), (Q, S)) for rr, aa in zip(rads, angs)], axis=2)  # (Q, S, 6)
        ly = np.stack([np.broadcast_to(rr * np.sin(aa), (Q, S)) for rr, aa in zip(rads, angs)], axis=2)
        pa = np.stack([ax[:, None, None] + lx, ay[:, None, None] + ly], axis=3)
        pb = np.stack([bx[:, None, None] + lx, by[:, None, None] + ly], axis=3)
        pts = np.concatenate([pa, pb], axis=2).reshape(Q * S, 12, 2)
        nph = self.sub_nphi[None, :]
        axang = np.stack([np.broadcast_to(a, (Q, S)) for a in
                          (al + nph, be + nph, al + uph, be + uph, mi + uph, al + wph, be + wph, mi + wph,
                           np.broadcast_to(np.arctan2(by - ay, bx - ax)[:, None] + math.pi / 2, (Q, S)))], axis=2)
        axes = np.stack([np.cos(axang), np.sin(axang)], axis=3).reshape(Q * S, 9, 2)
        return pts, axes

    def disc_regions(self, ax, ay, bx, by):
        """Octagons around P at a and b containing the disc of radius r_max: the footprint
        at every heading."""
        R = self.r_max * (1 + 1e-9) / math.cos(math.pi / 8) + 1e-12
        k = np.arange(8) * (math.pi / 4) + math.pi / 8
        ox, oy = R * np.cos(k), R * np.sin(k)
        pts = np.concatenate([np.stack([ax[:, None] + ox, ay[:, None] + oy], axis=2),
                              np.stack([bx[:, None] + ox, by[:, None] + oy], axis=2)], axis=1)
        na = np.arange(8) * (math.pi / 4)
        axes = np.broadcast_to(np.stack([np.cos(na), np.sin(na)], axis=1), (len(ax), 8, 2))
        return pts, np.ascontiguousarray(axes)

    # -- motion checks (vectorised over many motions) ------------------------------------
    def rotations(self, ax, ay, bx, by, t0, dt):
        """Upper bounds of the overlap area of rotations in place (arrays): the footprint
        turning about P from heading t0 by dt (signed), P at a (b within SAME_POS of a is
        covered too). A result >= AREA_EPS means the rotation collides (or may, by at most
        BULGE); the evaluation of a rotation stops once its bound reached AREA_EPS.

        Enclosure: the footprint at t0 plus, over pieces of the turn, the hull of each
        sub-edge at both ends of the piece and the tangents' intersections of its end
        points' arcs (a point covered during the turn but not at t0 crossed the moving
        boundary). Pieces are refined by four where they are not clear, down to d_min,
        where the enclosure exceeds the sweep by at most BULGE."""
        ax, ay, bx, by, t0, dt = (np.atleast_1d(np.asarray(v, dtype=float)) for v in (ax, ay, bx, by, t0, dt))
        J = len(ax)
        total = np.zeros(J)
        pts, axes = self.footprint_regions(ax, ay, t0)
        clear, outside, pairs = self.classify(pts, axes)
        if not clear.all():
            self.overlap_areas(pts, outside, pairs, motion=np.arange(J), msum=total)
        pts, axes = self.disc_regions(ax, ay, bx, by)
        clear, _, _ = self.classify(pts, axes)
        active = np.flatnonzero(~clear & (total < AREA_EPS))
        if active.size == 0:
            return total
        lo = np.minimum(t0, t0 + dt)
        hi = np.maximum(t0, t0 + dt)
        width0 = self.d_min * 4 ** self.levels
        counts = np.maximum(1, np.ceil((hi[active] - lo[active]) / width0 - 1e-9).astype(np.int64))
        job = np.repeat(active, counts)
        k = np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts, counts)
        w = (hi[job] - lo[job]) / np.repeat(counts, counts)
        alpha = lo[job] + k * w
        beta = np.where(k == np.repeat(counts, counts) - 1, hi[job], alpha + w)
        S = self.S
        while job.size:
            finest = (beta - alpha) <= self.d_min * (1 + 1e-9)
            pts, axes = self.rotation_piece_regions(ax[job], ay[job], bx[job], by[job], alpha, beta)
            clear, outside, pairs = self.classify(pts, axes)
            piece_clear = clear.reshape(-1, S).all(axis=1)
            # Finest pieces that are not clear: exact areas, summed per rotation.
            fin = np.flatnonzero(finest & ~piece_clear)
            if fin.size:
                regs = (fin[:, None] * S + np.arange(S)[None, :]).ravel()
                self.overlap_areas(pts, outside, pairs, regions=regs, motion=np.repeat(job, S), msum=total)
            rest = np.flatnonzero(~finest & ~piece_clear & (total[job] < AREA_EPS))
            if rest.size:
                # The footprint at the piece's middle heading lies inside the sweep: if it
                # overlaps by AREA_EPS or more, the rotation surely collides.
                j = job[rest]
                cp, ca = self.footprint_regions(ax[j], ay[j], (alpha[rest] + beta[rest]) / 2)
                a = self.region_overlaps(cp, ca)
                hit = a >= AREA_EPS
                np.maximum.at(total, j[hit], a[hit])
                rest = rest[total[job[rest]] < AREA_EPS]
            if rest.size == 0:
                break
            q = np.tile(np.arange(4), rest.size)
            w = np.repeat((beta[rest] - alpha[rest]) / 4, 4)
            b0 = np.repeat(beta[rest], 4)
            alpha = np.repeat(alpha[rest], 4) + q * w
            beta = np.where(q == 3, b0, alpha + w)
            job = np.repeat(job[rest], 4)
        return total

    # -- clearance ----------------------------------------------------------------------
    def tree(self):
        if self._tree is None:
            geoms = [self.piece_poly(p) for p in range(self.P)]
            self._tree_geoms = geoms
            self._tree = STRtree(geoms) if geoms else None
        return self._tree

    def clearance(self, pts):
        """Distance from the convex hull of pts (K, 2) to the blocked area (pieces and the
        outside of the bounds)."""
        xmin, ymin, xmax, ymax = self.bounds
        db = float(min((pts[:, 0] - xmin).min(), (xmax - pts[:, 0]).min(), (pts[:, 1] - ymin).min(), (ymax - pts[:, 1]).min()))
        if db <= 0:
            return 0.0
        tree = self.tree()
        if tree is None:
            return db
        hull = hull_of(pts)
        near = tree.nearest(hull)
        return min(db, hull.distance(near)) if near is not None else db


# ----------------------------------------------------------------------------------------
# The path check.

def classify_steps(poses):
    """The motions between consecutive poses, by the contract's rules with mvnplan's
    tolerances. Returns a list of (i, kind, amount) with kind 'zero', 'rotate' (amount:
    wrapped turn) or 'drive' (amount: distance along the heading), or raises ValueError
    (i, reason) at the first step that is none of them."""
    out = []
    for i in range(len(poses) - 1):
        (x0, y0, t0), (x1, y1, t1) = poses[i], poses[i + 1]
        dx, dy = x1 - x0, y1 - y0
        d = math.hypot(dx, dy)
        turn = wrap(t1 - t0)
        if d <= SAME_POS and abs(turn) <= SAME_ANG:
            out.append((i, "zero", 0.0))
        elif d <= SAME_POS:
            out.append((i, "rotate", turn))
        else:
            if abs(turn) > SAME_ANG:
                raise ValueError(i, f"moves {d:.9g} m and turns {turn:.9g} rad at once (turning while driving)")
            along = dx * math.cos(t0) + dy * math.sin(t0)
            lateral = -dx * math.sin(t0) + dy * math.cos(t0)
            if abs(lateral) > max(SAME_POS, 1e-6 * d):
                raise ValueError(i, f"steps {lateral:.9g} m sideways (not along the heading)")
            if along <= 0:
                raise ValueError(i, f"moves {-along:.9g} m backward")
            out.append((i, "drive", along))
    return out


def overlap_text(a, at_least=False):
    if not math.isfinite(a):
        return "wholly outside the map"
    return f"overlap {'>= ' if at_least else ''}{a:.3g} m^2"


def check_nominal(engine, poses, steps, want_clearance=True):
    """Checks the nominal path; returns a report dict."""
    rep = {"valid": True}
    x, y, t = poses[0]
    pts, axes = engine.footprint_regions(x, y, t)
    a0 = engine.region_overlaps(pts, axes)[0]
    if a0 >= AREA_EPS:
        return {"valid": False, "error": f"poses[0]: the start pose collides or leaves the map ({overlap_text(a0)})",
                "first_bad_step": 0}
    translations = [s for s in steps if s[1] != "rotate"]
    rotations = [s for s in steps if s[1] == "rotate"]
    bad = []
    if translations:
        idx = np.array([s[0] for s in translations])
        P = np.array(poses)
        pts, axes = engine.step_regions(P[idx, 0], P[idx, 1], P[idx, 2], P[idx + 1, 0], P[idx + 1, 1], P[idx + 1, 2])
        area = engine.region_overlaps(pts, axes)
        for s, a in zip(translations, area):
            if a >= AREA_EPS:
                what = "the straight drive" if s[1] == "drive" else "the (zero) step"
                bad.append((s[0], f"{what} collides or leaves the map ({overlap_text(a)})"))
    if rotations:
        idx = np.array([s[0] for s in rotations])
        P = np.array(poses)
        tot = engine.rotations(P[idx, 0], P[idx, 1], P[idx + 1, 0], P[idx + 1, 1], P[idx, 2],
                               np.array([s[2] for s in rotations]))
        for s, a in zip(rotations, tot):
            if a >= AREA_EPS:
                bad.append((s[0], f"the rotation in place by {s[2]:.9g} rad collides or leaves the map "
                                  f"({overlap_text(a, at_least=True)})"))
    if bad:
        i, why = min(bad)
        return {"valid": False, "error": f"step {i} (poses[{i}] -> poses[{i + 1}]): {why}", "first_bad_step": i}
    if want_clearance:
        rep["min_clearance_m"] = nominal_clearance(engine, poses, steps)
    return rep


def nominal_clearance(engine, poses, steps):
    """The smallest distance between the blocked area and the swept footprint: exact for
    poses and drives, a lower bound within BULGE for rotations."""
    x, y, t = poses[0]
    best = engine.clearance(engine.footprint_regions(x, y, t)[0][0])
    for i, kind_, amount in steps:
        (x0, y0, t0), (x1, y1, t1) = poses[i], poses[i + 1]
        if kind_ != "rotate":
            pts, _ = engine.step_regions(x0, y0, t0, x1, y1, t1)
            best = min(best, engine.clearance(pts[0]))
            continue
        # Branch and bound over the rotation's pieces: a piece's enclosure is at most its
        # bulge farther out than the true sweep, so only pieces whose enclosure is nearer
        # than the best upper bound found need splitting.
        disc, _ = engine.disc_regions(np.array([x0]), np.array([y0]), np.array([x1]), np.array([y1]))
        if engine.clearance(disc[0]) >= best:
            continue  # the whole turn stays inside a disc that is farther away
        lo, hi = min(t0, t0 + amount), max(t0, t0 + amount)
        n = max(1, int(math.ceil((hi - lo) / 0.25)))
        pieces = [(lo + (hi - lo) * k / n, lo + (hi - lo) * (k + 1) / n) for k in range(n)]
        upper = best
        lower = math.inf
        while pieces:
            nxt = []
            for a, b in pieces:
                pts, _ = engine.rotation_piece_regions(np.array([x0]), np.array([y0]), np.array([x1]), np.array([y1]),
                                                       np.array([a]), np.array([b]))
                e = min(engine.clearance(p) for p in pts)
                bulge = engine.r_max * (1 / math.cos((b - a) / 2) - 1)
                upper = min(upper, e + bulge)
                if e >= upper:
                    continue
                if b - a <= engine.d_min * (1 + 1e-9):
                    lower = min(lower, e)
                else:
                    nxt.extend([(a + (b - a) * q / 4, a + (b - a) * (q + 1) / 4) for q in range(4)])
            pieces = [pc for pc in nxt]
        best = min(best, lower, upper)
    return best


# ----------------------------------------------------------------------------------------
# Monte Carlo (docs/checker.md, "Monte Carlo").

def wilson95(successes, runs):
    """The 95 % Wilson score interval; exactly 0 / 1 at the ends when k = 0 / k = n."""
    if runs == 0:
        return [0.0, 1.0]
    n = float(runs)
    p = successes / n
    z2 = Z95 * Z95
    denom = 1 + z2 / n
    centre = (p + z2 / (2 * n)) / denom
    half = Z95 * math.sqrt(p * (1 - p) / n + z2 / (4 * n * n)) / denom
    lo = 0.0 if successes == 0 else max(0.0, centre - half)
    hi = 1.0 if successes == runs else min(1.0, centre + half)
    return [lo, hi]


def drive_steps(d):
    """The number of equal odometry steps (each at most MC_STEP long) of a drive of d m."""
    return max(1, int(math.ceil(d / MC_STEP - 1e-12)))


def odometry_drive(cur, d, sigma_d, sigma_drift, z_d, z_t):
    """The poses (n + 1, N, 3) of N executions of a commanded straight drive of d metres
    from the poses cur (N, 3), in n = drive_steps(d) steps of delta = d / n: step k adds
    sigma_d sqrt(delta) z_d[k] to the distance and dth = sigma_drift sqrt(delta) z_t[k] to
    the heading, and the position advances along the mid-step heading theta + dth / 2."""
    n = drive_steps(d)
    delta = d / n
    dd = delta + sigma_d * math.sqrt(delta) * np.asarray(z_d)
    dth = sigma_drift * math.sqrt(delta) * np.asarray(z_t)
    path = np.empty((n + 1,) + np.shape(cur))
    path[0] = cur
    for k in range(n):
        h = path[k, :, 2] + dth[k] / 2
        path[k + 1, :, 0] = path[k, :, 0] + dd[k] * np.cos(h)
        path[k + 1, :, 1] = path[k, :, 1] + dd[k] * np.sin(h)
        path[k + 1, :, 2] = path[k, :, 2] + dth[k]
    return path


def monte_carlo(engine, poses, steps, relocalize, noise, runs, seed):
    rng = np.random.default_rng(seed)
    N = runs
    nominal = np.array(poses, dtype=float)
    init = np.array(noise["initial_sigma"], dtype=float)
    sd, sdr, sr = noise["sigma_d"], noise["sigma_drift"], noise["sigma_rot"]
    prims = [s for s in steps if s[1] != "zero"]
    resets = sorted(r for r in relocalize if r > 0)
    xmin, ymin, xmax, ymax = engine.bounds
    longest = math.hypot(xmax - xmin, ymax - ymin) + 2 * engine.r_max + 1.0

    def draw(k):
        return nominal[k][None, :] + rng.standard_normal((N, 3)) * init[None, :]

    cur = draw(0)
    failed = np.zeros(N, dtype=bool)
    pts, axes = engine.footprint_regions(cur[:, 0], cur[:, 1], cur[:, 2])
    engine.failing_owners(pts, axes, np.arange(N), failed)
    rot_jobs = []
    last_start = 0
    for i, kind_, amount in prims:
        # a relocalisation at a pose reached since the previous primitive started
        if any(last_start < r <= i for r in resets):
            cur = draw(i)
        last_start = i
        if kind_ == "rotate":
            turn = amount + sr * math.sqrt(abs(amount)) * rng.standard_normal(N)
            rot_jobs.append((cur[:, 0].copy(), cur[:, 1].copy(), cur[:, 2].copy(), turn))
            cur = cur.copy()
            cur[:, 2] += turn
            continue
        if amount > longest:
            # longer than the map can hold: every run leaves it (and simulating it could
            # need any amount of memory)
            failed[:] = True
            cur = cur.copy()
            cur[:, 0] += amount * np.cos(cur[:, 2])
            cur[:, 1] += amount * np.sin(cur[:, 2])
            continue
        n = drive_steps(amount)
        rows = max(1, 2_000_000 // n)  # runs per block: at most ~2e6 odometry steps at once
        end = np.empty_like(cur)
        for r0 in range(0, N, rows):
            blk = np.arange(r0, min(N, r0 + rows))
            path = odometry_drive(cur[blk], amount, sd, sdr, rng.standard_normal((n, blk.size)),
                                  rng.standard_normal((n, blk.size)))
            end[blk] = path[n]
            live = np.flatnonzero(~failed[blk])
            if live.size == 0:
                continue
            a = path[:-1][:, live].reshape(-1, 3)
            b = path[1:][:, live].reshape(-1, 3)
            run_of = np.tile(blk[live], n)
            for c in range(0, len(a), 5000):
                sl = slice(c, c + 5000)
                keep = ~failed[run_of[sl]]
                if not keep.any():
                    continue
                aa, bb, rr = a[sl][keep], b[sl][keep], run_of[sl][keep]
                pts, axes = engine.step_regions(aa[:, 0], aa[:, 1], aa[:, 2], bb[:, 0], bb[:, 1], bb[:, 2])
                engine.failing_owners(pts, axes, rr, failed)
        cur = end
    for x, y, t, turn in rot_jobs:
        alive = np.flatnonzero(~failed)
        if alive.size == 0:
            break
        for c in range(0, alive.size, 500):
            sel = alive[c:c + 500]
            tot = engine.rotations(x[sel], y[sel], x[sel], y[sel], t[sel], turn[sel])
            failed[sel[tot >= AREA_EPS]] = True
    successes = int(N - failed.sum())
    return successes


# ----------------------------------------------------------------------------------------
# Command line.

class Parser(argparse.ArgumentParser):
    def error(self, message):
        raise InputError("command line", "arguments", message)


def parse_pose(text, flag):
    parts = text.split(",")
    if len(parts) != 3:
        raise InputError("command line", flag, f"expected 3 comma-separated numbers x,y,theta, got '{text}'")
    vals = []
    for k, s in enumerate(parts):
        s = s.strip()
        deg = k == 2 and s.endswith("deg")
        if deg:
            s = s[:-3]
        try:
            v = float(s)
        except ValueError:
            raise InputError("command line", flag, f"'{parts[k]}' is not a finite number") from None
        if not math.isfinite(v):
            raise InputError("command line", flag, f"'{parts[k]}' is not a finite number")
        vals.append(math.radians(v) if deg else v)
    return vals


def run(argv):
    ap = Parser(prog="check_path.py", description="Independent checker of mvnplan-path/1 files (docs/checker.md).")
    ap.add_argument("--map", required=True)
    ap.add_argument("--robot", required=True)
    ap.add_argument("--path")
    ap.add_argument("--paths-from", help="a file listing path files, one per line: each is checked against the "
                    "same map and robot, one JSON object per line on stdout, in order")
    ap.add_argument("--cell", type=float, default=1.0, help="cell size in m for MovingAI maps")
    ap.add_argument("--mc", type=int, default=0, help="Monte Carlo runs")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--start", help="x,y,theta the path must start at")
    ap.add_argument("--goal", help="x,y,theta the path must end at")
    ap.add_argument("--goal-tol", type=float, default=1e-3, help="m and rad")
    # A value starting with '-' (a negative x: --start -1.5,2,0) is a value, not an option.
    valued = {"--map", "--robot", "--path", "--paths-from", "--cell", "--mc", "--seed", "--start", "--goal", "--goal-tol"}
    glued = []
    k = 0
    while k < len(argv):
        if argv[k] in valued and k + 1 < len(argv) and argv[k + 1].startswith("-") and argv[k + 1] not in valued:
            glued.append(argv[k] + "=" + argv[k + 1])
            k += 2
        else:
            glued.append(argv[k])
            k += 1
    a = ap.parse_args(glued)
    if not (math.isfinite(a.cell) and a.cell > 0):
        raise InputError("command line", "--cell", f"must be a positive finite number of metres, got {a.cell}")
    if not 0 <= a.mc <= 10_000_000:
        raise InputError("command line", "--mc", f"must be between 0 and 10000000, got {a.mc}")
    if a.seed < 0:
        raise InputError("command line", "--seed", f"must not be negative, got {a.seed}")
    if not (math.isfinite(a.goal_tol) and a.goal_tol >= 0):
        raise InputError("command line", "--goal-tol", f"must be a non-negative number, got {a.goal_tol}")
    start = parse_pose(a.start, "--start") if a.start else None
    goal = parse_pose(a.goal, "--goal") if a.goal else None
    if (a.path is None) == (a.paths_from is None):
        raise InputError("command line", "--path", "give exactly one of --path FILE and --paths-from LIST")

    mapdata = load_map(a.map, a.map, a.cell)
    footprint, odo, _ = load_robot(a.robot, a.robot)
    if a.path is not None:
        return check_one(a, start, goal, mapdata, footprint, odo, a.path)
    try:
        with open(a.paths_from, encoding="utf-8") as f:
            files = [line.strip() for line in f if line.strip()]
    except OSError as e:
        raise InputError(a.paths_from, "file", f"cannot be read ({e.strerror})") from None
    reports, worst = [], 0
    for name in files:
        try:
            rep, status = check_one(a, start, goal, mapdata, footprint, odo, name)
        except InputError as e:
            rep, status = {"valid": False, "error": one_line(str(e))}, 2
        rep["path"] = name
        reports.append(rep)
        worst = max(worst, status)
    return reports, worst


_ENGINES = {}


def check_one(a, start, goal, mapdata, footprint, odo, path_file):
    """The report and exit status of one path file against the loaded map and robot."""
    path = load_path(path_file, path_file)
    if path.status != "solved":
        return {"valid": False, "error": f"status is '{path.status}'", "steps": max(0, len(path.poses) - 1)}, 1

    poses = path.poses
    rep = {"valid": True}
    try:
        steps = classify_steps(poses)
    except ValueError as e:
        i, why = e.args
        return {"valid": False, "error": f"step {i} (poses[{i}] -> poses[{i + 1}]): {why}; version 1 allows only "
                "a rotation in place or a straight forward drive", "first_bad_step": i,
                "steps": len(poses) - 1}, 1
    engine = _ENGINES.get(id(mapdata))
    if engine is None:  # built once for all the paths of a --paths-from list
        engine = _ENGINES[id(mapdata)] = Engine(mapdata, footprint)
    rep["steps"] = len(poses) - 1
    rep["drives"] = sum(1 for s in steps if s[1] == "drive")
    rep["rotations"] = sum(1 for s in steps if s[1] == "rotate")
    rep["zero_steps"] = sum(1 for s in steps if s[1] == "zero")
    rep["length_m"] = sum(s[2] for s in steps if s[1] == "drive")
    rep["rotation_rad"] = sum(abs(s[2]) for s in steps if s[1] == "rotate")
    nominal = check_nominal(engine, poses, steps)
    rep.update({k: v for k, v in nominal.items() if k != "valid"})
    rep["valid"] = nominal["valid"]
    if not rep["valid"]:
        rep = {"valid": False, "error": rep.pop("error"), **rep}
    for name, want, got in (("start", start, poses[0]), ("goal", goal, poses[-1])):
        if want is None:
            continue
        err = max(math.hypot(want[0] - got[0], want[1] - got[1]), abs(wrap(want[2] - got[2])))
        if err > a.goal_tol:
            msg = (f"the path {'starts' if name == 'start' else 'ends'} at ({got[0]:.9g}, {got[1]:.9g}, {got[2]:.9g}), "
                   f"not within {a.goal_tol:g} of the {name} ({want[0]:.9g}, {want[1]:.9g}, {want[2]:.9g})")
            if rep["valid"]:
                rep = {"valid": False, "error": msg, **{k: v for k, v in rep.items() if k != "valid"}}
            rep[f"{name}_error"] = err
    status = 0 if rep["valid"] else 1
    if a.mc > 0:
        if path.uncertainty is not None:
            noise = {k: path.uncertainty[k] for k in ("sigma_d", "sigma_drift", "sigma_rot", "initial_sigma")}
            claimed = path.uncertainty["probability"]
            source = "path uncertainty"
        else:
            noise, claimed, source = odo, 0.0, "robot odometry"
        k = monte_carlo(engine, poses, steps, path.relocalize, noise, a.mc, a.seed)
        lo, hi = wilson95(k, a.mc)
        rep["monte_carlo"] = {"runs": a.mc, "successes": k, "rate": k / a.mc, "wilson95": [lo, hi],
                              "claimed": claimed, "holds": hi >= claimed, "confirmed": lo >= claimed,
                              "seed": a.seed, "noise_source": source, "noise": noise}
        if not rep["monte_carlo"]["holds"]:
            status = 1
    return rep, status


def main(argv=None):
    try:
        rep, status = run(sys.argv[1:] if argv is None else argv)
        if isinstance(rep, list):  # --paths-from: one line per path file
            for r in rep:
                print(json.dumps(r))
            return status
    except InputError as e:
        line = one_line(str(e))
        print(json.dumps({"valid": False, "error": line}))
        print(line, file=sys.stderr)
        return 2
    except MemoryError:
        print(json.dumps({"valid": False, "error": "internal error: out of memory"}))
        print("check_path.py: internal error: out of memory", file=sys.stderr)
        return 3
    except Exception as e:  # a bug: never let it pass for a verdict (exit 1) or bad input (2)
        line = one_line(f"check_path.py: internal error: {type(e).__name__}: {e}")
        print(json.dumps({"valid": False, "error": line}))
        print(line, file=sys.stderr)
        return 3
    print(json.dumps(rep))
    return status


if __name__ == "__main__":
    sys.exit(main())
