#!/usr/bin/env bash
# One entry point for a fresh Debian 12 machine: install what is missing, build (Release), then
#   run   -> the main job on its embedded default config
#   test  -> the whole ctest suite
#   build -> stop after building
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
BUILD=${FISHRL_BUILD_DIR:-$ROOT/build}
what=${1:-build}
shift || true

PACKAGES=(build-essential cmake ccache pkg-config git
  libtorch-dev libopenblas0-pthread libeigen3-dev
  libzmq3-dev cppzmq-dev protobuf-compiler libprotobuf-dev
  libspdlog-dev libfmt-dev libgtest-dev libgmock-dev
  libpng-dev libcli11-dev nlohmann-json3-dev python3-matplotlib clang-format)
# The test suite also checks the installed systemd units (systemd-analyze, from the systemd package; it is
# only installed, not started), runs deploy/slurm/ on a private single-node Slurm (started by the test) and
# the multi-host fault test in network namespaces (ip, nft).
[[ "$what" == test ]] && PACKAGES+=(systemd munge slurmctld slurmd slurm-client iproute2 nftables)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "[setup] installing: ${missing[*]}"
  SUDO=""; [[ $(id -u) -ne 0 ]] && SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# Debian's LibTorch links the libblas.so.3 alternative; make sure it is OpenBLAS, not reference BLAS (~20x slower).
if command -v update-alternatives >/dev/null; then
  cur=$(update-alternatives --query libblas.so.3-x86_64-linux-gnu 2>/dev/null | awk '/^Value:/{print $2}')
  if [[ -n "$cur" && "$cur" != *openblas* ]]; then
    alt=$(update-alternatives --list libblas.so.3-x86_64-linux-gnu | grep openblas | head -1 || true)
    [[ -n "$alt" ]] && update-alternatives --set libblas.so.3-x86_64-linux-gnu "$alt" >/dev/null || true
  fi
fi
# One OpenBLAS thread in every process; LibTorch owns the threads.
export OPENBLAS_NUM_THREADS=1

JOBS=${FISHRL_JOBS:-$(nproc)}
cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$BUILD" -j "$JOBS"

case "$what" in
  build) echo "[setup] built into $BUILD/bin" ;;
  run)
    # The quick pipeline (deploy/configs/quick.pbtxt, embedded in the learner) unless --config says otherwise;
    # then its figures, and where everything is.
    RUN_DIR=$ROOT/runs/$(date +%Y%m%d-%H%M%S)
    args=("$@")
    for ((i = 0; i < ${#args[@]}; i++)); do [[ "${args[i]}" == --run-dir ]] && RUN_DIR=${args[i + 1]}; done
    [[ " ${args[*]} " == *" --run-dir "* ]] || args+=(--run-dir "$RUN_DIR")
    rc=0
    "$ROOT/deploy/run-local.sh" --bin "$BUILD/bin" "${args[@]}" || rc=$?
    if [[ -f "$RUN_DIR/summary.md" ]]; then
      "$ROOT/deploy/figures.sh" "$RUN_DIR" --bin "$BUILD/bin" || true
      echo
      cat "$RUN_DIR/summary.md"
      echo
      echo "[setup] results in $RUN_DIR: summary.md, training_curves.png, pareto.png, flow-ppo-final/, flow-best-gait/"
    fi
    exit $rc ;;
  test) cd "$BUILD" && exec ctest --output-on-failure -j "$JOBS" --timeout 1500 "$@" ;;
  *) echo "usage: deploy/setup.sh [build|run|test] [args...]" >&2; exit 2 ;;
esac
