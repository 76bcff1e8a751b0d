#!/usr/bin/env bash
# Executed instructions per call of the derived and the loaded inverse kinematics
# (benches/icount_loaded.rs), per robot, under callgrind: deterministic where timing on a
# shared machine is not. Needs valgrind.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=$(cargo bench --bench icount_loaded --no-run --message-format=json 2>/dev/null |
    sed -n 's/.*"executable":"\([^"]*\)".*/\1/p' | tail -1)
count() {
    valgrind --tool=callgrind --callgrind-out-file=/dev/null --toggle-collect="*$1*" "$bin" 2>&1 |
        sed -n 's/.*Collected : \([0-9]*\).*/\1/p'
}
printf '%-10s %10s %10s %8s\n' robot derived loaded ratio
for robot in forklift car mecanum swerve; do
    d=$(count "derived_${robot}_loop")
    l=$(count "loaded_${robot}_loop")
    awk -v r="$robot" -v d="$d" -v l="$l" \
        'BEGIN { printf "%-10s %10.1f %10.1f %7.2fx\n", r, d / 10000, l / 10000, l / d }'
done
