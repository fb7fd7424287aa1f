#!/bin/sh
# Runs one fuzz target with the limits of docs/fuzzing.md: one job, 4 GB of memory, 10 s a
# unit, inputs up to the size of the largest fixture it is seeded with, and the target's
# dictionary (fuzz/dicts/).
# Usage: fuzz/run.sh TARGET [SECONDS] [more libFuzzer flags]
set -eu
cd "$(dirname "$0")"
target=$1
seconds=${2:-600}
[ $# -ge 2 ] && shift 2 || shift 1
case $target in
    model_ron | model_json) max_len=262144 dict=serde ;;
    op4_ascii | op4_binary) max_len=65536 dict=op4 ;;
    planform) max_len=16384 dict=serde ;;
    *) echo "unknown target $target" >&2; exit 2 ;;
esac
[ -d "corpus/$target" ] || ./seed.sh
exec nice -n 10 cargo +nightly fuzz run -O "$target" "corpus/$target" -- \
    -max_total_time="$seconds" -max_len="$max_len" -rss_limit_mb=4096 -timeout=10 \
    -dict="dicts/$dict.dict" -jobs=1 -workers=1 -print_final_stats=1 "$@"
