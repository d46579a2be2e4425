#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# End-to-end timing of exofit design (issue 8): per stage and total, on each committed sample,
# a second run (everything reused), a re-run after a one-landmark override, and a large scan.
#   bench/design_bench.sh [BUILD_DIR] [LARGE_SCAN.ply]
# Prints a Markdown table (docs/performance.md); the workspace and parts stages run side by side,
# so their times overlap and the total is less than the sum. The large scan defaults to a mannequin meshed
# at 1.55 mm: about 508 k vertices (0.9 mm gives 1.5 M).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
exofit=$build/bin/exofit
work=$(mktemp -d /tmp/exofit_design_bench.XXXXXX)
trap 'rm -rf "$work"' EXIT

row() {  # label, json file
  python3 - "$1" "$2" <<'PY'
import json, sys
label, path = sys.argv[1], sys.argv[2]
d = json.load(open(path))
t = {s["stage"]: (s["seconds"], s["outcome"]) for s in d["stages"]}
cells = [f'{t[k][0]:.2f}{"" if t[k][1] == "computed" else " (" + t[k][1] + ")"}' for k in
         ("landmarks", "params", "workspace", "parts", "report")]
print(f'| {label} | ' + " | ".join(cells) + f' | **{d["seconds"]:.2f}** | {d["status"]} |')
PY
}

echo "| run | landmarks s | params s | workspace s | parts s | report s | total s | status |"
echo "|---|---|---|---|---|---|---|---|"
for scan in samples/subject_a.ply samples/subject_b.ply samples/subject_c.ply; do
  name=$(basename "${scan%.*}")
  "$exofit" design "$scan" --out "$work/$name" --json --quiet > "$work/$name.first.json" || true
  row "$name, first run" "$work/$name.first.json"
  "$exofit" design "$scan" --out "$work/$name" --json --quiet > "$work/$name.again.json" || true
  row "$name, unchanged re-run" "$work/$name.again.json"
  # Move the wrist centre P8 by 10 mm along the forearm, as a correction in the report would.
  python3 - "$work/$name/landmarks.json" "$work/$name.override.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
lm = d["landmarks"]["P8"]["position_mm"]
el = d["joint_centres_mm"]["elbow"]
v = [a - b for a, b in zip(lm, el)]
n = sum(x * x for x in v) ** 0.5
moved = [a + 10 * x / n for a, x in zip(lm, v)]
json.dump({"schema": "exofit.landmark_overrides", "schema_version": 1, "units": "mm",
           "frame": "scan", "landmarks_mm": {"P8": moved}}, open(sys.argv[2], "w"))
PY
  "$exofit" design "$scan" --out "$work/$name" --override "$work/$name.override.json" --json \
    --quiet > "$work/$name.override.run.json" || true
  row "$name, after moving P8" "$work/$name.override.run.json"
  # Then the sternoclavicular bulge P1 by 5 mm (scan +z) instead: it reaches A1, so most parts.
  python3 - "$work/$name/landmarks.json" "$work/$name.override1.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
p1 = d["landmarks"]["P1"]["position_mm"]
json.dump({"schema": "exofit.landmark_overrides", "schema_version": 1, "units": "mm",
           "frame": "scan", "landmarks_mm": {"P1": [p1[0], p1[1], p1[2] + 5.0]}},
          open(sys.argv[2], "w"))
PY
  "$exofit" design "$scan" --out "$work/$name" --override "$work/$name.override1.json" --json \
    --quiet > "$work/$name.override1.run.json" || true
  row "$name, after moving P1 instead" "$work/$name.override1.run.json"
  "$exofit" design "$scan" --out "$work/$name.ff" --skin fill-first --json --quiet \
    > "$work/$name.ff.json" || true
  row "$name, first run, --skin fill-first" "$work/$name.ff.json"
done
large=${2:-}
if [[ -z "$large" ]]; then
  large=$work/large.ply
  "$exofit" mannequin --preset male_p50 --resolution 1.55 --out "$large" \
    --truth "$work/large.truth.json" > /dev/null
fi
vertices=$("$exofit" inspect "$large" --json | python3 -c 'import json,sys; print(json.load(sys.stdin)["validation"]["vertices"])')
"$exofit" design "$large" --out "$work/large" --json --quiet > "$work/large.json" || true
row "large scan ($vertices vertices), first run" "$work/large.json"
