#!/usr/bin/env bash
# The project's test command (README; .ci/run calls exactly this): installs what is missing,
# configures and builds Release into build/ with 2 jobs, and runs every test with ctest inside a
# loopback-only network namespace (DDS traffic never leaves 127.0.0.0/8). Non-zero exit on any
# failure.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
build_dir="${RDOGM_BUILD_DIR:-build}"
jobs="${RDOGM_JOBS:-2}"

echo "== bootstrap"
if [ "$(id -u)" -eq 0 ]; then
  bash scripts/bootstrap.sh
else
  bash scripts/bootstrap.sh || { echo "test.sh: packages are missing; run scripts/bootstrap.sh as root" >&2; exit 1; }
fi

echo "== configure ($build_dir)"
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release -DRDOGM_SKIP_DIRS= >/dev/null

echo "== build (-j$jobs)"
cmake --build "$build_dir" -j"$jobs"

echo "== test (loopback-only network namespace)"
cd "$build_dir"
bash "$root/scripts/netns.sh" ctest --output-on-failure -j"$jobs" --timeout 900
