# Helpers for the scripts that test the python helpers (tools/plots): a private dir, fail, Debian's python3.
# Set SRC (the source tree) before sourcing.
set -euo pipefail
WORK=$(mktemp -d /tmp/fishrl-py.XXXXXX)
trap 'rm -rf "$WORK"' EXIT
fail() { echo "FAIL: $*"; echo "== output"; cat "$WORK/out.txt" 2>/dev/null; exit 1; }
PY=/usr/bin/python3
