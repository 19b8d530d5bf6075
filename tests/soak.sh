#!/usr/bin/env bash
# Runs every proptest suite RUNS times (default 200), each with a fresh random seed, and
# reports the seed of each suite's first failure. `.ci/run` fixes PROPTEST_RNG_SEED so that
# the landing gate is deterministic; this script explores seeds beyond it.
#   bash tests/soak.sh [RUNS]
# A failure is saved in tests/<suite>.proptest-regressions (commit it with the fix) and is
# reproduced by: PROPTEST_RNG_SEED=<seed> cargo test --release -p s2l2 --test <suite>
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-200}
suites=$(grep -l 'proptest!' tests/*.rs | xargs -n1 basename | sed 's/\.rs$//')
args=()
for s in $suites; do args+=(--test "$s"); done
bins=$(cargo test --release -p s2l2 "${args[@]}" --no-run --message-format=json 2>/dev/null |
  python3 -c 'import json, sys
for line in sys.stdin:
    m = json.loads(line)
    if m.get("reason") == "compiler-artifact" and m.get("executable") and m["target"]["kind"] == ["test"]:
        print(m["target"]["name"], m["executable"])')
failed=0
while read -r name exe; do
  for ((i = 1; i <= runs; i++)); do
    seed=$(python3 -c 'import random; print(random.getrandbits(63))')
    if ! log=$(PROPTEST_RNG_SEED=$seed "$exe" -q 2>&1); then
      echo "FAIL $name run $i: PROPTEST_RNG_SEED=$seed"
      grep -E 'Test failed|minimal failing input' <<<"$log" | head -4
      failed=1
      break
    fi
  done
  [ "$i" -gt "$runs" ] && echo "ok   $name: $runs seeds"
done <<<"$bins"
exit $failed
