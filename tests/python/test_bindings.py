"""Tests of the `mvnplan` Python module (python/, docs/python.md), run by CTest as
python.bindings with PYTHONPATH at the module and MVNPLAN_CLI at the `mvnplan` program.

Each function against the command line: the same messages for bad input (the whole
malformed-input corpus of tests/corpus/), the same plan and path file, the same reports of
validate and simulate, the same configuration-space boxes; the project's independent checker
(tools/check_path.py) accepts the paths; the example runs and writes its picture."""

import json
import math
import os
import re
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import mvnplan

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "data"
CORPUS = ROOT / "tests" / "corpus"
APARTMENT = str(DATA / "apartment.json")
WHEELCHAIR = str(DATA / "wheelchair.json")
CLI = os.environ.get("MVNPLAN_CLI", str(ROOT / "build" / "app" / "mvnplan"))
PYTHON = os.environ.get("MVNPLAN_PYTHON", "/usr/bin/python3")
CHECKER = ROOT / "tools" / "check_path.py"
# Kitchen to bedroom (README), and across the flat through two doors (the smoke suite's first query).
KITCHEN, BEDROOM = "1.5,3.5,0", "3.5,7,180deg"
ACROSS_START, ACROSS_GOAL = (1.2, 1.6, 0.0), (9.5, 4.0, 1.5708)


def cli(*args, check=None):
    """Runs the mvnplan program; returns the CompletedProcess."""
    r = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True, timeout=300)
    if check is not None:
        assert r.returncode == check, r.stderr
    return r


def cli_error(*args):
    """The message of a command line refusing its input (exit 2), without "mvnplan: "."""
    r = cli(*args)
    assert r.returncode == 2, (r.returncode, r.stdout, r.stderr)
    line = r.stderr.strip()
    assert "\n" not in line and line.startswith("mvnplan: "), line
    return line[len("mvnplan: "):]


@pytest.fixture(scope="module")
def world():
    return mvnplan.load_map(APARTMENT)


@pytest.fixture(scope="module")
def robot():
    return mvnplan.load_robot(WHEELCHAIR)


@pytest.fixture(scope="module")
def model(world, robot):
    return mvnplan.Model(world, robot, angles=64)


# ---- loading ----


def test_module_and_registry():
    assert mvnplan.__version__ == "0.1.0"
    names = [p["name"] for p in mvnplan.planners()]
    for name in ("mvn", "mvn-holonomic", "mvn-robust", "ompl", "grid-lower-bound"):
        assert name in names
    mvn = next(p for p in mvnplan.planners() if p["name"] == "mvn")
    assert "turn_cost" in [p["name"] for p in mvn["params"]]
    assert issubclass(mvnplan.InputError, ValueError)


def test_load_every_map_format(world, robot):
    assert world.name == "apartment" and world.bounds == (0.0, 0.0, 12.0, 9.0)
    assert not world.is_grid and world.resolution is None and len(world.obstacles) == 21
    ros = mvnplan.load_map(DATA / "maps" / "nav2" / "tb3_sandbox.yaml")  # os.PathLike
    assert ros.is_grid and ros.resolution == pytest.approx(0.05) and ros.obstacles
    grid = mvnplan.load_map(str(DATA / "maps" / "movingai" / "8room_000.map"), cell_size=1.6)
    assert grid.is_grid and grid.cell_size == 1.6 and grid.resolution == pytest.approx(1.6)
    x0, y0, x1, y1 = grid.bounds
    assert (x1 - x0) / 1.6 == pytest.approx(round((x1 - x0) / 1.6))
    assert robot.name == "wheelchair" and len(robot.footprint) == 6
    assert robot.kinematics == "differential" and robot.odometry["sigma_d"] == 0.02
    assert "apartment" in repr(world) and "wheelchair" in repr(robot)


def test_load_errors_are_the_command_lines(tmp_path):
    bad_map = tmp_path / "bad.json"
    bad_map.write_text('{"format": "mvnplan-map/1", "bounds": [0, 0, 1]}')
    with pytest.raises(mvnplan.InputError) as e:
        mvnplan.load_map(bad_map)
    expected = cli_error("cspace", "--map", bad_map, "--robot", WHEELCHAIR)
    assert str(e.value) == expected and expected.startswith(str(bad_map) + ": ")
    with pytest.raises(ValueError) as e:
        mvnplan.load_map(tmp_path / "missing.yaml")
    assert str(e.value) == cli_error("cspace", "--map", tmp_path / "missing.yaml", "--robot", WHEELCHAIR)
    with pytest.raises(ValueError) as e:
        mvnplan.load_map(DATA / "maps" / "movingai" / "8room_000.map", cell_size=0)
    assert str(e.value) == cli_error("cspace", "--map", DATA / "maps" / "movingai" / "8room_000.map",
                                     "--cell-size", "0", "--robot", WHEELCHAIR)
    bad_robot = tmp_path / "robot.json"
    bad_robot.write_text('{"format": "mvnplan-robot/1", "footprint": [[0, 0], [1, 0], [1, 1], [0.9, 0.1]]}')
    with pytest.raises(ValueError) as e:
        mvnplan.load_robot(bad_robot)
    assert str(e.value) == cli_error("cspace", "--map", APARTMENT, "--robot", bad_robot)
    with pytest.raises(TypeError):
        mvnplan.load_map(42)


def corpus_cases():
    """The malformed-input corpus (tests/corpus/manifest.txt) as (name, args, err, regex)."""
    cases, name, args = [], None, None
    for line in (CORPUS / "manifest.txt").read_text().splitlines():
        if line.startswith("case "):
            name, args = line[5:].strip(), None
        elif line.startswith("run "):
            args = split_args(line[4:])
        elif line.startswith("err~ ") or line.startswith("err "):
            regex = line.startswith("err~ ")
            cases.append((name, args, line[5:] if regex else line[4:], regex))
    return cases


def split_args(text):
    out, cur, quoted, any_ = [], "", False, False
    for c in text:
        if c == "'":
            quoted, any_ = not quoted, True
        elif c == " " and not quoted:
            if any_:
                out.append(cur)
            cur, any_ = "", False
        else:
            cur, any_ = cur + c, True
    if any_:
        out.append(cur)
    return out


# Messages of the option parser (CLI11) and of output files: the module has neither.
CLI_ONLY = ("The following argument", "Could not convert", "is required", "A subcommand", ": output: ",
            "--svg: names the same file")


def run_like_the_cli(args, out_dir):
    """Does in Python what `mvnplan ARGS` does; returns the InputError message, or None."""
    verb, rest = args[0], args[1:]
    opts, params = {}, []
    i = 0
    while i < len(rest):
        flag = rest[i]
        if flag in ("--shortcut", "--reproducible", "--check"):
            opts[flag] = True
            i += 1
            continue
        value = rest[i + 1]
        if flag == "--param":
            params.append(value)
        else:
            opts[flag] = value
        i += 2
    model_kw = {}
    if "--angles" in opts:
        model_kw["angles"] = int(opts["--angles"])
    if "--resolution" in opts:
        model_kw["resolution"] = float(opts["--resolution"])
    if "--construction" in opts:
        model_kw["construction"] = opts["--construction"]
    if "--max-memory" in opts:
        model_kw["max_memory"] = opts["--max-memory"]
    noise = {k.lstrip("-").replace("-", "_"): (opts[k] if k == "--initial-sigma" else float(opts[k]))
             for k in ("--sigma-d", "--sigma-drift", "--sigma-rot", "--initial-sigma") if k in opts}
    try:
        if verb == "plan":
            kw = dict(model_kw, **noise)
            for p in params:
                if "=" not in p or p.startswith("="):
                    pytest.skip("a --param without name=value has no keyword form")
                kw.setdefault("params", {})[p.split("=", 1)[0]] = p.split("=", 1)[1]
            if "--probability" in opts:
                kw["probability"] = float(opts["--probability"])
            if "--refine" in opts:
                kw["refine"] = int(opts["--refine"])
            if "--shortcut" in opts:
                kw["shortcut"] = True
            m = mvnplan.load_map(opts["--map"], cell_size=float(opts.get("--cell-size", 1)))
            r = mvnplan.load_robot(opts["--robot"])
            mvnplan.plan(m, r, opts["--start"], opts["--goal"], planner=opts.get("--planner", "turn-points+mvn+refine"), **kw)
        elif verb == "cspace":
            m = mvnplan.load_map(opts["--map"], cell_size=float(opts.get("--cell-size", 1)))
            r = mvnplan.load_robot(opts["--robot"])
            mvnplan.Model(m, r, **model_kw)
        elif verb in ("validate", "simulate"):
            m = mvnplan.load_map(opts["--map"], cell_size=float(opts.get("--cell-size", 1)))
            r = mvnplan.load_robot(opts["--robot"])
            if verb == "validate":
                mvnplan.validate(m, r, opts["--path"])
            else:
                mvnplan.simulate(m, r, opts["--path"], runs=int(opts.get("--runs", 1000)),
                                 seed=int(opts.get("--seed", 1)), **noise)
        else:
            raise AssertionError(verb)
    except mvnplan.InputError as e:
        return str(e)
    return None


@pytest.mark.parametrize("case", corpus_cases(), ids=lambda c: c[0])
def test_corpus_messages_are_the_command_lines(case, tmp_path):
    """Every corpus case the module can express raises the line the command line prints."""
    name, args, err, regex = case
    if not args or args[0] not in ("plan", "cspace", "validate", "simulate") or any(s in err for s in CLI_ONLY):
        pytest.skip("not a module input (the option parser, output files, another verb)")
    subst = {"{C}": str(CORPUS), "{D}": str(DATA), "{O}": str(tmp_path)}
    args = [re.sub(r"\{[CDO]\}", lambda m: subst[m.group(0)], a) for a in args]
    err = re.sub(r"\{[CDO]\}", lambda m: re.escape(subst[m.group(0)]) if regex else subst[m.group(0)], err)
    message = run_like_the_cli(args, tmp_path)
    assert message is not None, f"{name}: the module accepted what the command line refuses ({err})"
    expected = err[len("mvnplan: "):] if not regex else err
    # The module plans with every planner of the benchmark registry, the command line with the
    # catalog's and mvn-robust.
    expected = expected.replace("(known: mvn, mvn+refine, turn-points, turn-points+mvn, turn-points+mvn+refine, "
                                "mvn-holonomic, mvn-robust, mvn-robust-paper)",
                                "(known: " + ", ".join(p["name"] for p in mvnplan.planners()) + ")")
    if regex:
        assert re.fullmatch(expected, "mvnplan: " + message), message
    else:
        assert message == expected


# ---- the model ----


def test_model(model, world, robot, tmp_path):
    assert model.codes > 1000 and 0 < model.free_fraction < 1 and model.build_ms > 0
    assert model.angles == 64 and model.resolution == 0.05 and model.grid_side == 256
    assert model.map is world and model.robot is robot
    boxes = model.boxes()
    assert boxes.shape[1] == 6 and boxes.shape[0] >= model.codes and boxes.dtype == np.float64
    assert np.all(boxes[:, 0] < boxes[:, 1]) and np.all(boxes[:, 4] < boxes[:, 5])
    assert np.all(boxes[:, 4] >= -math.pi) and np.all(boxes[:, 5] <= math.pi)
    stats = model.statistics()
    assert stats["format"] == "mvnplan-cspace-stats/1" and stats["codes"]["after_fusion"] == model.codes
    assert stats["voxels"]["free_fraction"] == model.free_fraction


def test_model_boxes_are_the_dump(world, robot, tmp_path):
    small = mvnplan.Model(world, robot, angles=8, resolution=0.1)
    dump = tmp_path / "free.json"
    cli("cspace", "--map", APARTMENT, "--robot", WHEELCHAIR, "--angles", 8, "--resolution", 0.1, "--dump", dump,
        check=0)
    boxes = json.loads(dump.read_text())["boxes"]
    assert np.array_equal(small.boxes(), np.array(boxes))  # the same doubles, in the same order


def test_model_errors_are_the_command_lines(world, robot):
    for kw, flags in (({"angles": 12}, ["--angles", "12"]), ({"resolution": 0}, ["--resolution", "0"]),
                      ({"max_memory": "1MiB"}, ["--max-memory", "1MiB"])):
        with pytest.raises(ValueError) as e:
            mvnplan.Model(world, robot, **kw)
        assert str(e.value) == cli_error("cspace", "--map", APARTMENT, "--robot", WHEELCHAIR, *flags)
    with pytest.raises(ValueError, match="--construction"):
        mvnplan.Model(world, robot, construction="fast")


# ---- plan ----


@pytest.mark.parametrize("planner", ["mvn", "mvn-holonomic"])
def test_plan_is_the_command_lines(planner, world, robot, model, tmp_path):
    out = tmp_path / "path.json"
    cli("plan", "--map", APARTMENT, "--robot", WHEELCHAIR, "--start", KITCHEN, "--goal", BEDROOM,
        "--planner", planner, "--out", out, "--reproducible", check=0)
    text = out.read_text()
    r = mvnplan.plan(world, robot, KITCHEN, BEDROOM, planner=planner)
    assert r.status == "solved" and r.solved and r.contract and r.planner == planner
    assert r.to_json(reproducible=True) == text  # byte for byte
    assert r.poses == [tuple(p) for p in json.loads(text)["poses"]]
    assert r.start == (1.5, 3.5, 0.0) and r.goal == (3.5, 7.0, math.pi)
    # Length and rotations as the benchmark harness measures them (docs/python.md).
    assert r.length_m == pytest.approx(r.stats["length_m"]) and 0 < r.rotations <= r.stats["rotations"]
    assert "time_ms" in r.stats and "model_ms" in json.loads(r.to_json())["stats"]
    # The same query on a model built before, with poses as tuples: the same path.
    again = mvnplan.plan(world, robot, (1.5, 3.5, 0.0), (3.5, 7.0, math.pi), planner=planner, model=model)
    assert again.poses == r.poses and again.stats["model_ms"] == model.build_ms


def test_plan_parameters_and_flags(world, robot, model, tmp_path):
    out = tmp_path / "p.json"
    cli("plan", "--map", APARTMENT, "--robot", WHEELCHAIR, "--start", "1.2,1.6,0", "--goal", "9.5,4.0,1.5708",
        "--param", "turn_cost=4", "--param", "smooth=0", "--shortcut", "--planner", "turn-points+mvn", "--angles", "32",
        "--out", out, "--reproducible", check=0)
    r = mvnplan.plan(world, robot, ACROSS_START, ACROSS_GOAL, turn_cost=4, smooth=False, shortcut=True,
                     planner="turn-points+mvn", angles=32)
    assert r.to_json(reproducible=True) == out.read_text()
    r2 = mvnplan.plan(world, robot, ACROSS_START, ACROSS_GOAL, params={"turn_cost": 4, "smooth": 0},
                      shortcut=True, planner="turn-points+mvn", angles=32)
    assert r2.poses == r.poses
    with pytest.raises(ValueError, match="cannot be combined with model="):
        mvnplan.plan(world, robot, ACROSS_START, ACROSS_GOAL, model=model, angles=32)
    other = mvnplan.load_map(APARTMENT)
    with pytest.raises(ValueError, match="another map or robot"):
        mvnplan.plan(other, robot, ACROSS_START, ACROSS_GOAL, model=model)


def test_plan_errors_are_the_command_lines(world, robot, model):
    common = ["plan", "--map", APARTMENT, "--robot", WHEELCHAIR, "--out", "/tmp/never-written.json"]
    cases = [
        (dict(speed=3), ["--start", KITCHEN, "--goal", BEDROOM, "--param", "speed=3"]),
        (dict(turn_cost=-1), ["--start", KITCHEN, "--goal", BEDROOM, "--param", "turn_cost=-1"]),
        (dict(heuristic_weight=500), ["--start", KITCHEN, "--goal", BEDROOM, "--param", "heuristic_weight=500"]),
        (dict(turn_cost="many"), ["--start", KITCHEN, "--goal", BEDROOM, "--param", "turn_cost=many"]),
        (dict(planner="mvn-robust", k_rule=5), ["--start", KITCHEN, "--goal", BEDROOM, "--planner", "mvn-robust",
                                                "--param", "k_rule=5"]),
        (dict(planner="mvn-robust", turn_cost=-2), ["--start", KITCHEN, "--goal", BEDROOM, "--planner",
                                                    "mvn-robust", "--param", "turn_cost=-2"]),
        (dict(probability=1.5), ["--start", KITCHEN, "--goal", BEDROOM, "--probability", "1.5"]),
        (dict(start=(5.06, 4, 0)), ["--start", "5.06,4,0", "--goal", BEDROOM]),
        (dict(start=(1.5, math.nan, 0)), ["--start", "1.5,nan,0", "--goal", BEDROOM]),
        (dict(goal=(3.5, 7)), ["--start", KITCHEN, "--goal", "3.5,7"]),
    ]
    for kw, flags in cases:
        kw = dict(kw)
        start, goal = kw.pop("start", KITCHEN), kw.pop("goal", BEDROOM)
        with pytest.raises(mvnplan.InputError) as e:
            mvnplan.plan(world, robot, start, goal, **kw)
        assert str(e.value) == cli_error(*common, *flags), kw
    assert "--param turn_cost: turn_cost must be a finite number >= 0, got -1" in cli_error(
        *common, "--start", KITCHEN, "--goal", BEDROOM, "--param", "turn_cost=-1")
    with pytest.raises(ValueError, match="unknown planner 'astar' .*grid-lower-bound"):
        mvnplan.plan(world, robot, KITCHEN, BEDROOM, planner="astar")


def test_plan_robust_is_the_command_lines(world, robot, tmp_path):
    out = tmp_path / "robust.json"
    cli("plan", "--map", APARTMENT, "--robot", WHEELCHAIR, "--start", "1.2,1.6,0", "--goal", "9.5,4.0,1.5708",
        "--planner", "mvn-robust", "--out", out, "--reproducible", check=0)
    r = mvnplan.plan(world, robot, "1.2,1.6,0", "9.5,4.0,1.5708", planner="mvn-robust")
    assert r.status == "solved" and r.relocalize and r.stats["claimed_probability"] > 0
    assert r.to_json(reproducible=True) == out.read_text()
    assert "uncertainty" in json.loads(r.to_json())


def test_plan_ompl_and_lower_bound(world, robot):
    tip = mvnplan.plan(world, robot, ACROSS_START, ACROSS_GOAL, planner="ompl", space="turn_in_place",
                       algorithm="RRTConnect", time_limit_s=1.0, seed=1)
    assert tip.status == "solved" and tip.contract and tip.length_m > 8
    assert tip.stats["settings"]["algorithm"] == "RRTConnect" and tip.stats["valid_exact"]
    assert mvnplan.validate(world, robot, tip)["valid"]
    doc = json.loads(tip.to_json())
    assert doc["format"] == "mvnplan-path/1" and doc["status"] == "solved" and len(doc["poses"]) == len(tip.poses)
    rs = mvnplan.plan(world, robot, ACROSS_START, ACROSS_GOAL, planner="ompl", space="reeds_shepp",
                      algorithm="RRTConnect", time_limit_s=1.0, seed=1)
    assert not rs.contract
    if rs.solved:
        assert rs.poses and rs.length_m > 8
    with pytest.raises(ValueError, match="curve samples"):
        rs.to_json()
    bound = mvnplan.plan(world, robot, ACROSS_START, ACROSS_GOAL, planner="grid-lower-bound")
    assert bound.solved and bound.poses == [] and 0 < bound.length_m <= tip.length_m
    with pytest.raises(ValueError, match="length bound"):
        bound.to_json()
    with pytest.raises(ValueError, match="unknown key for planner 'ompl'"):
        mvnplan.plan(world, robot, ACROSS_START, ACROSS_GOAL, planner="ompl", speed=3)
    with pytest.raises(ValueError, match="RRTFast"):
        mvnplan.plan(world, robot, ACROSS_START, ACROSS_GOAL, planner="ompl", algorithm="RRTFast")


# ---- validate, simulate, the independent checker ----


def test_checker_accepts_the_module_path(world, robot, tmp_path):
    r = mvnplan.plan(world, robot, ACROSS_START, ACROSS_GOAL)
    path = tmp_path / "path.json"
    path.write_text(r.to_json())
    if CHECKER.exists():
        run = subprocess.run([PYTHON, str(CHECKER), "--map", APARTMENT, "--robot", WHEELCHAIR, "--path", str(path)],
                             capture_output=True, text=True, timeout=300)
    else:  # the checker is not in this tree: the exact check of the command line meanwhile
        run = subprocess.run([CLI, "validate", "--map", APARTMENT, "--robot", WHEELCHAIR, "--path", str(path)],
                             capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stdout + run.stderr
    assert '"valid": true' in run.stdout


def test_validate_is_the_command_lines(world, robot, tmp_path):
    r = mvnplan.plan(world, robot, KITCHEN, BEDROOM)
    path = tmp_path / "path.json"
    path.write_text(r.to_json())
    printed = json.loads(cli("validate", "--map", APARTMENT, "--robot", WHEELCHAIR, "--path", path, check=0).stdout)
    assert mvnplan.validate(world, robot, str(path)) == printed
    from_text = mvnplan.validate(world, robot, r.to_json())
    assert from_text["path"] == "path_json" and dict(from_text, path=str(path)) == printed
    assert mvnplan.validate(world, robot, r)["valid"]
    # Through a wall: valid False, as the command line reports it (exit 1).
    wall = tmp_path / "wall.json"
    wall.write_text(json.dumps({"format": "mvnplan-path/1", "status": "solved",
                                "poses": [[3.5, 3.8, 0], [5.8, 3.8, 0]]}))
    run = cli("validate", "--map", APARTMENT, "--robot", WHEELCHAIR, "--path", wall, check=1)
    report = mvnplan.validate(world, robot, wall)
    assert report == json.loads(run.stdout) and not report["valid"] and "first_bad_step" in report
    # A malformed path: the command line's message.
    sideways = tmp_path / "sideways.json"
    sideways.write_text('{"format": "mvnplan-path/1", "status": "solved", "poses": [[1, 1, 0], [1, 1.5, 0]]}')
    with pytest.raises(mvnplan.InputError) as e:
        mvnplan.validate(world, robot, sideways)
    assert str(e.value) == cli_error("validate", "--map", APARTMENT, "--robot", WHEELCHAIR, "--path", sideways)


def test_simulate_is_the_command_lines(world, robot, tmp_path):
    r = mvnplan.plan(world, robot, KITCHEN, BEDROOM)
    path = tmp_path / "path.json"
    path.write_text(r.to_json())
    printed = json.loads(cli("simulate", "--map", APARTMENT, "--robot", WHEELCHAIR, "--path", path, "--runs", 300,
                             "--seed", 7, "--sigma-d", 0.05, check=0).stdout)
    report = mvnplan.simulate(world, robot, path, 300, 7, sigma_d=0.05)
    assert report == printed and report["runs"] == 300 and 0 <= report["success_rate"] <= 1
    assert mvnplan.simulate(world, robot, r, runs=300, seed=7, sigma_d=0.05)["successes"] == report["successes"]
    with pytest.raises(ValueError) as e:
        mvnplan.simulate(world, robot, path, runs=0)
    assert str(e.value) == cli_error("simulate", "--map", APARTMENT, "--robot", WHEELCHAIR, "--path", path,
                                     "--runs", 0)


# ---- benchmark results ----


def test_load_results():
    folder = ROOT / "docs" / "results" / "data"
    records = mvnplan.load_results(folder)
    lines = [json.loads(line) for line in (folder / "runs.jsonl").read_text().splitlines() if line]
    assert len(records) == len(lines) > 100
    assert records[0]["map"] == lines[0]["map"] and records[0]["planner"] == lines[0]["planner"]
    assert {"status", "time_total_s", "length_m", "start"} <= set(records[0])
    meta = mvnplan.load_results_meta(folder)
    assert meta["suite_name"] == "default"
    with pytest.raises(ValueError, match="meta.json"):
        mvnplan.load_results(ROOT / "data")
    pd = pytest.importorskip("pandas")
    frame = mvnplan.load_results(folder, as_frame=True)
    assert isinstance(frame, pd.DataFrame) and len(frame) == len(records)
    assert {"start_x", "goal_theta", "planner", "status"} <= set(frame.columns)
    assert frame["start_x"].iloc[0] == records[0]["start"][0]


# ---- the GIL ----


def test_gil_is_released_while_a_model_builds(world, robot):
    """A Python thread keeps running while another builds a model in C++."""
    def spin(seconds):
        n, end = 0, time.perf_counter() + seconds
        while time.perf_counter() < end:
            n += 1
        return n

    rate = spin(0.2) / 0.2  # loops per second with nothing else running
    built = []
    t = threading.Thread(target=lambda: built.append(mvnplan.Model(world, robot, angles=128, resolution=0.03)))
    t0 = time.perf_counter()
    t.start()
    n = 0
    while t.is_alive():
        n += 1
    elapsed = time.perf_counter() - t0
    t.join()
    assert built and elapsed > 0.05, elapsed
    # Held, this thread would make no progress until the build returned.
    assert n > 0.02 * rate * elapsed, (n, rate, elapsed)


# ---- the example ----


def test_example_writes_its_picture(tmp_path):
    png = tmp_path / "compare.png"
    env = dict(os.environ, MPLBACKEND="Agg")
    run = subprocess.run([PYTHON, str(ROOT / "examples" / "python" / "compare.py"), str(png)], capture_output=True,
                         text=True, timeout=300, env=env)
    assert run.returncode == 0, run.stdout + run.stderr
    data = png.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 20000
    for planner in ("mvn", "mvn-holonomic", "ompl"):
        assert planner in run.stdout
    assert "valid" in run.stdout and "INVALID" not in run.stdout
