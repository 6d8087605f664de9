#!/usr/bin/env bash
# Installs every Debian package trajfuse needs. Idempotent: when all packages
# are present it does nothing (no apt-get update, no network).
set -euo pipefail

PACKAGES=(
  # toolchain
  g++ make cmake git ninja-build
  # libraries (architecture.md, "Dependencies")
  libeigen3-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev
  googletest libgtest-dev libgmock-dev libbenchmark-dev
  # compact samples files (samples.jsonl.zst): zstd streams
  libzstd-dev
  # simulation: libsumo, netgenerate, netconvert
  sumo sumo-tools
  # the second-language forward-pass check and Python tests use Debian's python3
  python3 python3-numpy python3-pytest
  # the Python module (python/, docs/python.md) builds with pybind11 against Debian's python3
  pybind11-dev python3-dev
  # the libFuzzer targets (tests/fuzz, make fuzz): clang and its fuzzer/sanitizer runtimes
  clang libclang-rt-14-dev
  # compiler cache for developers' incremental builds (Makefile uses it when present)
  ccache
  # the Slurm integration test (tests/slurm) starts a one-node cluster of its own
  slurm-wlm munge
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "install-deps: installing ${missing[*]}" >&2
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}" >/dev/null
