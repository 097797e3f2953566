#!/usr/bin/env bash
# Installable on a lab machine: `cmake --install` into a clean prefix and the Debian package from
# `cpack -G DEB`. The package depends on the Debian runtime packages (read off the executables), holds the
# executables, the shipped configs, the plotting helpers and the systemd units; its learner and worker, run
# from the unpacked package with a shipped config, finish a run; the installed units pass systemd-analyze.
source "$(dirname "$0")/lib.sh"
BUILD=$(cd "$BIN/.." && pwd)

# 1. A prefix install: the units point at the prefix's bin/, and systemd accepts them.
cmake --install "$BUILD" --prefix "$WORK/prefix" >"$WORK/install.log" 2>&1 || fail "cmake --install failed"
for exe in fishrl-learner fishrl-worker fishrl-gaits fishrl-episode fishrl-flow fishrl-validate fishrl-replay \
    fishrl-bench fishrl-ppo-pendulum fishrl-keys fishrl-status; do
  [[ -x "$WORK/prefix/bin/$exe" ]] || fail "$exe not installed"
done
[[ -f "$WORK/prefix/share/fishrl/configs/quick.pbtxt" && -f "$WORK/prefix/share/fishrl/configs/study/ptppo-20.pbtxt" \
  && -x "$WORK/prefix/share/fishrl/plot_flow.py" && -x "$WORK/prefix/share/fishrl/plot_study.py" ]] \
  || fail "configs or plotting helpers not installed"
units=$WORK/prefix/lib/systemd/system
grep -q "^ExecStart=$WORK/prefix/bin/fishrl-learner " "$units/fishrl-learner.service" || fail "learner unit ExecStart"
grep -q "^ExecStart=$WORK/prefix/bin/fishrl-worker " "$units/fishrl-worker@.service" || fail "worker unit ExecStart"
if command -v systemd-analyze >/dev/null; then
  systemd-analyze verify "$units/fishrl-learner.service" "$units/fishrl-worker@.service" >"$WORK/verify.log" 2>&1 \
    || fail "systemd-analyze verify: $(cat "$WORK/verify.log")"
  echo "systemd-analyze verify: both units pass"
else
  echo "systemd-analyze not found: unit verification skipped"
fi

# 2. The Debian package.
cpack --config "$BUILD/CPackConfig.cmake" -G DEB -B "$WORK/pkg" >"$WORK/cpack.log" 2>&1 || fail "cpack failed"
DEB=$(ls "$WORK"/pkg/fishrl_*.deb)
depends=$(dpkg-deb -f "$DEB" Depends)
echo "Depends: $depends"
for lib in libtorch libzmq5 libprotobuf libspdlog libpng16; do
  [[ "$depends" == *"$lib"* ]] || fail "the package does not depend on $lib"
done
dpkg-deb -c "$DEB" >"$WORK/contents.txt"
for f in ./usr/bin/fishrl-learner ./usr/bin/fishrl-worker ./usr/lib/systemd/system/fishrl-learner.service \
    ./usr/share/fishrl/configs/paper.pbtxt ./usr/share/fishrl/plot_flow.py; do
  grep -q " $f\$" "$WORK/contents.txt" || fail "$f not in the package"
done
dpkg-deb -x "$DEB" "$WORK/root"
grep -q '^ExecStart=/usr/bin/fishrl-learner ' "$WORK/root/usr/lib/systemd/system/fishrl-learner.service" \
  || fail "the packaged learner unit does not start /usr/bin/fishrl-learner"

# 3. The packaged learner and worker run a shipped config.
BIN=$WORK/root/usr/bin
sed -e 's/episodes: 20/episodes: 4/' "$WORK/root/usr/share/fishrl/configs/pendulum-test.pbtxt" >"$WORK/run.pbtxt"
start_learner "$WORK/run.pbtxt" "$WORK/run" "$WORK/learner.log"
start_worker pkg-w1 "$WORK/w1.log"
wait_for "! kill -0 $LEARNER 2>/dev/null" 60 || fail "the packaged learner did not finish"
wait "$LEARNER" && rc=0 || rc=$?
[[ $rc == 0 ]] || fail "packaged learner exit code $rc"
rows=$(tail -n +2 "$WORK/run/episodes.csv" | wc -l)
[[ $rows == 4 ]] || fail "$rows episodes accepted, expected 4"
echo "packaged learner and worker: $rows episodes"
echo "1 passed, 0 failed"
