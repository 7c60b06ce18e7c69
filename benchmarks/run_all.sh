#!/usr/bin/env bash
# Every benchmark in sequence at modest sizes, all output to the terminal. Run from anywhere:
#     bash benchmarks/run_all.sh
# The ORCA comparison is added when the optional pyrvo package is importable (pip install "robpath[orca]").
set -euo pipefail
cd "$(dirname "$0")/.."
export PYTHONPATH="$PWD${PYTHONPATH:+:$PYTHONPATH}"
export QT_QPA_PLATFORM="${QT_QPA_PLATFORM:-offscreen}"
PY="${PYTHON:-python}"

run() {
    echo
    echo "== $*"
    "$@"
}

orca=()
if "$PY" -c "import pyrvo" 2>/dev/null; then
    orca=(--orca)
else
    echo "(pyrvo is not installed: the engine benchmark runs without the ORCA comparison)"
fi

run "$PY" -m robpath bench --robots 1000,10000 --steps 10 --load "${orca[@]}"
run "$PY" benchmarks/profile_step.py --robots 10000 --steps 10
run "$PY" benchmarks/bench_conflicts.py --sizes 1000 10000 --steps 20
run "$PY" benchmarks/bench_escape.py --scenes 40
run "$PY" benchmarks/bench_doorway_paths.py
run "$PY" benchmarks/bench_gui.py --robots 1000 --frames 10
