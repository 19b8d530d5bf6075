#!/usr/bin/env bash
# The emitted CUDA kernels (`s2l2 emit --lang cuda`, f64 and f32) compiled with nvcc and run
# on an NVIDIA GPU, one thread per oracle row of tests/data, and compared with the 50-digit
# oracle at the kernels' budgets (f64 <= 4 ulps of scale vs the oracle, f32 <= 4 f32 ulps vs
# the GPU's own f64 at the f32-rounded input; codegen/tests/emit.rs, `assess`). Prints one
# table row per kernel and form and exits non-zero when one is over budget.
#
# STATUS: NOT YET RUN ON A GPU. Written without one (2026-12-17): checked with `bash -n`, and
# `scripts/cuda-check.sh shim` (the same driver compiled as C++ by g++ with a CUDA-free shim,
# every launch run serially on the CPU) passes the same budgets. The first run with nvcc on a
# GPU should record its table and command in docs/accuracy.md.
#
# Usage (from anywhere; DIR defaults to target/cuda-check):
#   scripts/cuda-check.sh [all] [DIR]  cargo, nvcc and a GPU on one machine: every step below
#   scripts/cuda-check.sh prepare DIR  (cargo) write DIR/: the CUDA headers, driver.cu,
#                                      cuda_shim.h and input.txt (the oracle inputs)
#   scripts/cuda-check.sh run DIR      (nvcc and a GPU; no cargo needed) compile DIR/driver.cu,
#                                      run it: DIR/output.txt
#   scripts/cuda-check.sh assess DIR   (cargo) compare DIR/output.txt with the oracle; the table
#   scripts/cuda-check.sh shim [DIR]   (cargo, c++; no GPU) prepare, compile driver.cu as C++
#                                      with cuda_shim.h, run it on the CPU, assess
# A GPU machine without cargo: `prepare` here, copy DIR there, `run` there, copy
# DIR/output.txt back, `assess` here. Extra nvcc flags: NVCC_FLAGS (e.g. "-arch=native").
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
step="${1:-all}"
case "$step" in
  all | prepare | run | assess | shim) shift || true ;;
  *) step=all ;;
esac
dir="${1:-$root/target/cuda-check}"
mkdir -p "$dir"
dir="$(cd "$dir" && pwd)"

cargo_step() { # prepare | assess, through the ignored test that owns the harness
  (cd "$root" && S2L2_CUDA_DIR="$dir" S2L2_CUDA_STEP="$1" S2L2_CUDA_LABEL="${2:-CUDA}" \
    cargo test -q --release -p s2l2-codegen --test emit -- --ignored --exact \
    cuda_kernels_on_an_nvidia_gpu --nocapture)
}

run_nvcc() {
  command -v nvcc >/dev/null || { echo "cuda-check: nvcc not found" >&2; exit 1; }
  nvcc --version | tail -n 2
  if command -v nvidia-smi >/dev/null; then
    nvidia-smi --query-gpu=name,driver_version --format=csv,noheader
  fi
  # shellcheck disable=SC2086 # NVCC_FLAGS is a list of flags
  nvcc -O2 ${NVCC_FLAGS:-} -o "$dir/driver" "$dir/driver.cu"
  "$dir/driver" "$dir/input.txt" >"$dir/output.txt"
  echo "cuda-check: $(wc -l <"$dir/output.txt") result lines in $dir/output.txt"
}

run_shim() {
  c++ -std=c++14 -Wall -Werror -O1 -DS2L2_CUDA_SHIM -x c++ -o "$dir/driver_shim" "$dir/driver.cu"
  "$dir/driver_shim" "$dir/input.txt" >"$dir/output.txt"
}

case "$step" in
  prepare) cargo_step prepare ;;
  run) run_nvcc ;;
  assess) cargo_step assess ;;
  shim)
    cargo_step prepare
    run_shim
    cargo_step assess "CUDA driver as C++ with the CPU shim (no GPU)"
    ;;
  all)
    cargo_step prepare
    run_nvcc
    cargo_step assess "CUDA on the GPU (nvcc)"
    ;;
esac
