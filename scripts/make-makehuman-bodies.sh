#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Builds COUNT varied, realistic MakeHuman subjects (mesh + truth) for the accuracy study, one
# per seed: OUT_DIR/mh_seedN.ply and OUT_DIR/mh_seedN.truth.json (docs/makehuman.md).
# Usage: scripts/make-makehuman-bodies.sh OUT_DIR [COUNT=30] [FIRST_SEED=1]
# Environment: EXOFIT (default build/bin/exofit), MAKEHUMAN_DIR (default ../shared/data/makehuman-hm08).
set -euo pipefail
if [[ $# -lt 1 ]]; then
  sed -n '3,6p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
fi
# Paths given by the caller are relative to where the script was called from; the defaults to
# the repository root.
out=$(realpath -m "$1")
exofit=${EXOFIT:+$(realpath -m "$EXOFIT")}
assets=${MAKEHUMAN_DIR:+$(realpath -m "$MAKEHUMAN_DIR")}
cd "$(dirname "$0")/.."
count=${2:-30}
first=${3:-1}
exofit=${exofit:-build/bin/exofit}
assets=${assets:-../shared/data/makehuman-hm08}
[[ -x $exofit ]] || { echo "make-makehuman-bodies: $exofit not built (cmake --build build)" >&2; exit 2; }
[[ -d $assets ]] || { echo "make-makehuman-bodies: no MakeHuman assets at $assets" >&2; exit 3; }
mkdir -p "$out"
for ((seed = first; seed < first + count; ++seed)); do
  "$exofit" subject --makehuman "$assets" --random-seed "$seed" --id "mh_seed$seed" \
    --out "$out/mh_seed$seed.ply" --truth "$out/mh_seed$seed.truth.json"
done
echo "make-makehuman-bodies: $count subjects in $out"
