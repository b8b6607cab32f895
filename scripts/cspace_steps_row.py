#!/usr/bin/python3
"""One Markdown table row of per-step times from `mvnplan cspace` JSON on stdin
(scripts/bench_cspace.sh, "Paper construction on codes"): the construction's steps with
their method and time in ms, the codes before and after fusion, the CPU time of the steps (all
threads), the build time and the peak resident memory."""
import json
import sys

d = json.load(sys.stdin)
steps = d["steps"]
order = ["c_space", "contour", "robot_model", "track", "complement", "fusion", "dilation", "coding"]
parts = []
for name in order:
    if name in steps:
        s = steps[name]
        parts.append("%s %.0f (%s)" % (name, s["wall_ms"], s["method"]))
t = d["time_ms"]
cells = [sys.argv[1], d["grid"]["side"], d["sectors"], d["construction"], "; ".join(parts),
         "%.0f" % t.get("sort", 0), "%.0f" % t.get("tree", 0), d["codes"]["before_fusion"], d["codes"]["after_fusion"],
         "%.0f" % sum(s["cpu_ms"] for s in steps.values()), "%.0f" % t["build_total"], "%.0f" % d["peak_memory_mib"]]
print("| " + " | ".join(str(c) for c in cells) + " |")
