#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Sets up, builds and runs exofit's main job on the bundled sample scan: the whole design
# (landmarks, parameters, workspaces and fit, printable parts, report) into out/subject_a/.
#   scripts/run-sample.sh [SAMPLE.ply]   (default samples/subject_a.ply)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh --build-dir build
sample=${1:-samples/subject_a.ply}
out=out/$(basename "${sample%.*}")
status=0
build/bin/exofit design "$sample" --out "$out" || status=$?
# The report is written also when a stage fails (it says where and why).
if [[ -f "$out/report.html" ]]; then
  echo "Report: $PWD/$out/report.html (open it in a browser; it works offline)"
fi
exit "$status"
