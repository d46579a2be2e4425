#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Sets up, builds and runs exofit's main job on the bundled sample scan.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh --build-dir build
sample=samples/subject_a.ply
build/bin/exofit inspect "$sample"
