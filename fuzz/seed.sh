#!/bin/sh
# Seeds each fuzz target's corpus (fuzz/corpus/<target>/, not committed) with the
# fixtures it reads; see docs/fuzzing.md. Run from anywhere; existing corpus files stay.
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
fx="$root/fixtures"
seed() {
    target=$1
    shift
    mkdir -p "$root/fuzz/corpus/$target"
    for f in "$@"; do
        [ -f "$f" ] && cp "$f" "$root/fuzz/corpus/$target/"
    done
    echo "$target: $(ls "$root/fuzz/corpus/$target" | wc -l) files"
}
seed model_ron "$fx"/*.ron "$fx"/invalid/*.ron
seed model_json "$fx"/*.json "$fx"/invalid/*.json
seed op4_ascii "$fx"/op4/*.op4
seed op4_binary "$fx"/op4/*.op4
seed planform "$fx"/planform/*
