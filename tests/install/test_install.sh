#!/usr/bin/env bash
# Installs trajfuse_predictor from a build tree into a fresh prefix, then
# configures, builds and runs tests/install/consumer against that prefix alone.
# Usage: test_install.sh CMAKE BUILD_DIR WORK_DIR CXX_COMPILER
set -euo pipefail
cmake_bin=$1 build_dir=$2 work=$3 cxx=$4
here=$(cd "$(dirname "$0")" && pwd)

rm -rf "$work"
mkdir -p "$work"
# Each step logs to a file; on failure the log is shown.
step() { local log=$1; shift; "$@" >"$work/$log" 2>&1 || { cat "$work/$log" >&2; echo "test_install: failed: $*" >&2; exit 1; }; }

step install.log "$cmake_bin" --install "$build_dir" --prefix "$work/prefix" --component trajfuse_predictor

# The package is for library users: it must not ask for the CLI's, the tests' or the simulator's dependencies.
# (comments aside: the config's own comment says what it does not need).
if cat "$work"/prefix/lib*/cmake/trajfuse/*.cmake | grep -v '^[[:space:]]*#' | grep -i -E 'CLI11|GTest|SUMO'; then
  echo "test_install: the installed package config names CLI11, GTest or SUMO" >&2
  exit 1
fi

# Disabling those packages proves the consumer configures without them.
step configure.log "$cmake_bin" -S "$here/consumer" -B "$work/build" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DCMAKE_DISABLE_FIND_PACKAGE_CLI11=ON -DCMAKE_DISABLE_FIND_PACKAGE_GTest=ON \
  -DCMAKE_DISABLE_FIND_PACKAGE_SUMO=ON
step build.log "$cmake_bin" --build "$work/build"
"$work/build/consumer"
