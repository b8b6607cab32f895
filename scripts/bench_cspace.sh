#!/usr/bin/env bash
# Configuration-space benchmarks (docs/performance.md, "Configuration space" and "Paper
# construction on codes (section 6.2)"): build time,
# memory, codes against octree leaves on the public maps of data/maps, scaling with the grid side and the
# sector count, and the exact oracle on every map the loaders read. Prints Markdown.
#   bash scripts/bench_cspace.sh [--quick]   (after scripts/setup.sh has built build/)
#   bash scripts/bench_cspace.sh --paper     (only the paper-versus-dilation table)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${MVNPLAN_BUILD:-$root/build}/app/mvnplan"
maps="$root/data/maps"
robot="$root/data/wheelchair.json"
quick="${1:-}"

row() {  # label, then mvnplan cspace arguments
  local label="$1"; shift
  "$bin" cspace --robot "$robot" "$@" | python3 "$root/scripts/cspace_row.py" "$label"
}

paper_table() {
  echo "### Paper construction against dilation (64 sectors, wheelchair; step times in ms)"
  echo
  echo "| map | side | sectors | construction | steps | sort ms | tree ms | codes before fusion | codes | steps CPU ms | build ms | peak MiB |"
  echo "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
  local berlin="$maps/bench-mr/moving_ai_scenarios/Berlin_0_256.map"
  for c in dilation paper; do
    for res in 0.5 0.125 0.0625; do
      "$bin" cspace --robot "$robot" --map "$berlin" --cell-size 0.5 --resolution "$res" --construction "$c" |
        python3 "$root/scripts/cspace_steps_row.py" "Berlin_0_256"
    done
    "$bin" cspace --robot "$robot" --map "$maps/nav2/depot.yaml" --construction "$c" |
      python3 "$root/scripts/cspace_steps_row.py" "nav2 depot"
  done
  echo
}
if [ "$quick" = "--paper" ]; then paper_table; exit 0; fi

header="| map | side | m/cell | sectors | codes | tree nodes | octree leaves | leaves/codes | free % | build ms | peak MiB |"
rule="| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"

echo "### Public maps (64 sectors, wheelchair)"
echo
echo "$header"; echo "$rule"
row "apartment (shipped)" --map "$root/data/apartment.json"
row "nav2 tb3_sandbox" --map "$maps/nav2/tb3_sandbox.yaml"
row "nav2 depot" --map "$maps/nav2/depot.yaml"
row "movingai 8room_000 (1.2 m cells)" --map "$maps/movingai/8room_000.map" --cell-size 1.2 --resolution 0.3
row "bench-mr Berlin_0_256 (0.5 m cells)" --map "$maps/bench-mr/moving_ai_scenarios/Berlin_0_256.map" --cell-size 0.5 --resolution 0.125
echo
echo "### Scaling with the grid side (Berlin_0_256 at 0.5 m cells, 64 sectors)"
echo
echo "$header"; echo "$rule"
for res in 0.5 0.25 0.125 0.0625; do
  row "Berlin_0_256" --map "$maps/bench-mr/moving_ai_scenarios/Berlin_0_256.map" --cell-size 0.5 --resolution "$res"
done
echo
echo "### Scaling with the sector count (nav2 depot, 1024 x 1024 at 0.05 m)"
echo
echo "$header"; echo "$rule"
for n in 16 32 64 128 256; do row "depot" --map "$maps/nav2/depot.yaml" --angles "$n"; done
echo
echo "### The exact oracle on every map the loaders read (16 sectors; codes evenly sampled where many)"
echo
echo "${header% |} | codes checked | violations | blocked voxels with a free centre | oracle s |"
echo "$rule --- | --- | --- | --- |"
limit=2000
[ "$quick" = "--quick" ] && limit=300
for m in nav2/tb3_sandbox.yaml nav2/depot.yaml nav2/map_circular.yaml nav2/smoothers_world.yaml; do
  row "$m" --map "$maps/$m" --angles 16 --check --check-codes "$limit"
done
for m in movingai/arena2.map movingai/8room_000.map bench-mr/moving_ai_scenarios/Berlin_0_256.map bench-mr/moving_ai_scenarios/Denver_1_256.map; do
  row "$m (1.2 m cells)" --map "$maps/$m" --cell-size 1.2 --resolution 0.3 --angles 16 --check --check-codes "$limit"
done
row "apartment (shipped)" --map "$root/data/apartment.json" --angles 16 --check
echo
paper_table
