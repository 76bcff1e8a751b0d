#!/usr/bin/env bash
# Executed instructions per call of the derived and the loaded inverse kinematics
# (benches/icount_loaded.rs) and forward kinematics (benches/icount_forward.rs), per
# robot, under callgrind: deterministic where timing on a shared machine is not. Needs
# valgrind.
set -euo pipefail
cd "$(dirname "$0")/.."
executable() {
    cargo bench --bench "$1" --no-run --message-format=json 2>/dev/null |
        sed -n 's/.*"executable":"\([^"]*\)".*/\1/p' | tail -1
}
inverse=$(executable icount_loaded)
forward=$(executable icount_forward)
# count PATTERN BINARY [ARG]: instructions executed inside functions matching PATTERN.
count() {
    valgrind --tool=callgrind --callgrind-out-file=/dev/null --toggle-collect="*$1*" "$2" ${3:-} 2>&1 |
        sed -n 's/.*Collected : \([0-9]*\).*/\1/p'
}
ratio() {
    awk -v r="$1" -v d="$2" -v l="$3" \
        'BEGIN { printf "%-10s %10.1f %10.1f %7.2fx\n", r, d / 10000, l / 10000, l / d }'
}
printf '%-10s %10s %10s %8s\n' inverse derived loaded ratio
for robot in forklift car mecanum swerve; do
    ratio "$robot" "$(count "derived_${robot}_loop" "$inverse")" "$(count "loaded_${robot}_loop" "$inverse")"
done
printf '%-10s %10s %10s %8s\n' forward derived loaded ratio
for robot in forklift car mecanum swerve; do
    ratio "$robot" "$(count derived_forward "$forward" "$robot")" "$(count loaded_forward "$forward" "$robot")"
done
