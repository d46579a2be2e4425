#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Sets up, builds (warnings as errors) and runs every test, then repeats the default suite
# in a Debug build with AddressSanitizer and UndefinedBehaviorSanitizer. This is what CI runs.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh --build-dir build --werror
ctest --test-dir build --output-on-failure -j2
scripts/setup.sh --build-dir build-asan --werror --sanitize
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --test-dir build-asan --output-on-failure -j2 -LE slow
