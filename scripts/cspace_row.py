#!/usr/bin/python3
"""One Markdown table row from `mvnplan cspace` JSON on stdin (scripts/bench_cspace.sh)."""
import json
import sys

d = json.load(sys.stdin)
t = d["time_ms"]
codes = d["codes"]["after_fusion"]
cells = [sys.argv[1], d["grid"]["side"], "%g" % d["grid"]["resolution"], d["sectors"], codes, d["tree_nodes"],
         d["octree_leaves"], "%.1f" % (d["octree_leaves"] / max(1, codes)), "%.1f" % (100 * d["voxels"]["free_fraction"]),
         "%.0f" % t["build_total"], "%.0f" % d["peak_memory_mib"]]
o = d.get("oracle")
if o is not None:
    cells += ["%d/%d" % (o["codes_checked"], o["codes"]), o["violations"],
              "%.1f %%" % (100 * o["over_approximation"]), "%.1f" % (o["time_ms"] / 1000)]
print("| " + " | ".join(str(c) for c in cells) + " |")
