#!/usr/bin/env bash
# Instructions per exact stance, one at a time (scalar) and in lockstep (lanes), counted by
# valgrind's callgrind on the stances of benches/exact_stance.rs (see its documentation).
# Run from the repository root: bash benches/exact_stance_count.sh
set -euo pipefail
cargo bench -p slipmap-benches --bench exact_stance --no-run < /dev/null
bin=$(ls -t target/release/deps/exact_stance-* | grep -v '\.d$' | head -n 1)
count() {
    EXACT_STANCE_COUNT="$1" valgrind --tool=callgrind --callgrind-out-file=/dev/null "$bin" --bench 2>&1 |
        sed -n 's/.*Collected : \([0-9]*\).*/\1/p'
}
stances=$(EXACT_STANCE_COUNT=scalar:0 "$bin" --bench | cut -d' ' -f1)
base=$(count lanes:0)
for mode in scalar lanes; do
    total=$(count "$mode:10")
    echo "$mode: $(( (total - base) / (10 * stances) )) instructions per stance ($stances stances)"
done
