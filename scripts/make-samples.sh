#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Makes the three committed virtual-subject scans in samples/ (docs/samples.md): for each
# subject, `exofit mannequin` builds the clean body and its truth, then `exofit simulate-scan`
# turns it into a handheld-scanner scan (holes, depth noise, random rigid frame, unit, crops).
#
#   scripts/make-samples.sh [--exofit PATH] [--out DIR]
#
#   --exofit PATH  the built exofit binary (default: build/bin/exofit of this checkout)
#   --out DIR      where to write subject_{a,b,c}.ply and .truth.json (default: samples/)
#
# The commands run inside DIR with bare file names, so the truth files' provenance is the same
# wherever they are made; tests/pipeline/samples_test.cpp regenerates them into a temporary
# folder and compares with the committed ones.
set -euo pipefail

root="$(cd "$(dirname "$0")/.." && pwd)"
exofit="$root/build/bin/exofit"
out="$root/samples"
while [[ $# -gt 0 ]]; do
  case "$1" in
    --exofit) exofit="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    -h|--help) sed -n '3,14p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "make-samples.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
case "$exofit" in /*) ;; *) exofit="$PWD/$exofit" ;; esac
if [[ ! -x "$exofit" ]]; then
  echo "make-samples.sh: no exofit binary at $exofit; build first (README) or pass --exofit" >&2
  exit 2
fi
mkdir -p "$out"
cd "$out"
work="$(mktemp -d "${TMPDIR:-/tmp}/exofit-samples.XXXXXX")"
trap 'rm -rf "$work"' EXIT

# make NAME "MANNEQUIN OPTIONS" "SIMULATE-SCAN OPTIONS": the clean body goes to a scratch folder
# (linked in under a bare name so the scan's provenance names no temporary path), the scan and
# its truth to DIR.
make() {
  local name="$1" body_opts="$2" scan_opts="$3"
  echo "== $name: exofit mannequin $body_opts" >&2
  # shellcheck disable=SC2086
  (cd "$work" && "$exofit" mannequin $body_opts --out "$name.body.ply" \
      --truth "$name.body.truth.json")
  echo "== $name: exofit simulate-scan $scan_opts" >&2
  # shellcheck disable=SC2086
  (cd "$work" && "$exofit" simulate-scan "$name.body.ply" --truth "$name.body.truth.json" \
      $scan_opts --out "$name.ply" --truth-out "$name.truth.json")
  mv -f "$work/$name.ply" "$work/$name.truth.json" .
  rm -f "$work/$name.body.ply" "$work/$name.body.truth.json"
}

# Male 50th percentile, right arm in the protocol's middle pose, scan in millimetres.
make subject_a "--preset male_p50 --side right --pose 35,90,10 --resolution 1 --seed 4" \
  "--spacing 3.8 --noise 1 --units mm --seed 101"
# Female 50th percentile, left arm, another pose inside the protocol, scan in metres.
make subject_b "--preset female_p50 --side left --pose 31,82,4 --resolution 1 --seed 2" \
  "--spacing 3.5 --noise 1 --units m --seed 202"
# Male 95th percentile, right arm near the protocol's upper limits, head and lower torso cropped.
make subject_c "--preset male_p95 --side right --pose 39,98,18 --resolution 1 --seed 3" \
  "--spacing 3.3 --noise 1.5 --crop head,below-chest --units mm --seed 303"

for name in subject_a subject_b subject_c; do
  "$exofit" inspect "$name.ply" >&2
done
