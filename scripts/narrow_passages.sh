#!/usr/bin/env bash
# Which doors `mvnplan plan` passes (docs/narrow_passages.md): a 6.4 x 4 m map with a 0.1 m
# wall and one centred door of width w, the wheelchair approaching straight from 2 m in front
# and going 2 m beyond. Prints a Markdown table: door, clearance each side, outcome, query
# time, model time (with the prepared refinement), and the refinement windows used. Usage: scripts/narrow_passages.sh [extra plan flags]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
MVNPLAN_TARGETS=mvnplan source "$root/scripts/setup.sh"
bin="$MVNPLAN_BUILD/app/mvnplan"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
echo "| door (m) | each side (cm) | outcome | query (ms) | model (ms, with the preparation) | refinement windows (cell size, sectors) |"
echo "| --- | --- | --- | --- | --- | --- |"
for w in 0.62 0.70 0.72 0.74 0.76 0.78 0.82 0.86 0.90 1.00; do
  python3 - "$w" > "$work/door.json" <<'PY'
import json, sys
w = float(sys.argv[1])
print(json.dumps({"format": "mvnplan-map/1", "name": f"door-{w}", "bounds": [0, 0, 6.4, 4],
                  "obstacles": [[[3.0, 0], [3.1, 0], [3.1, 2 - w / 2], [3.0, 2 - w / 2]],
                                [[3.0, 2 + w / 2], [3.1, 2 + w / 2], [3.1, 4], [3.0, 4]]]}))
PY
  status=0
  "$bin" plan --map "$work/door.json" --robot "$root/data/wheelchair.json" --start 1.0,2.0,0 --goal 5.0,2.0,0 \
    --out "$work/path.json" "$@" > /dev/null || status=$?
  if [ "$status" -eq 0 ]; then
    "$bin" validate --map "$work/door.json" --robot "$root/data/wheelchair.json" --path "$work/path.json" > /dev/null
  fi
  python3 - "$w" "$work/path.json" <<'PY'
import json, sys
w, doc = float(sys.argv[1]), json.load(open(sys.argv[2]))
st = doc["stats"]
wins = st.get("refinement", {}).get("windows", [])
desc = ", ".join(f"{round(x['resolution'], 4)} m, {x['sectors']}" for x in wins) or "none"
prep = " (prepared)" if any(x.get("prepared") for x in wins) else ""
print(f"| {w:.2f} | {max(0.0, (w - 0.66) / 2) * 100:.0f} | {doc['status']} | {st['time_ms']:.1f} | {st['model_ms']:.1f} | {desc}{prep} |")
PY
done
