#!/usr/bin/env bash
# batch.sh: one asero command per model file, many at once on one machine (GNU parallel
# when it is installed, else xargs -P), one JSON file per case, then one table.
#
#   docs/scaling/batch.sh [-j N] [-o OUTDIR] LIST -- ASERO-ARGS...
#   docs/scaling/batch.sh --gather OUTDIR
#
# LIST is a file of model paths, one per line (`#` starts a comment, blank lines are
# skipped, a relative path is relative to the list's folder: what `asero flutter --batch`
# reads). ASERO-ARGS is the asero command for one case with `{}` where the model path
# goes, e.g. `flutter {} --density 1.225 --v-max 450 --json`. Each case runs as
# `asero --quiet --jobs $ASERO_JOBS ASERO-ARGS` (ASERO_JOBS: 1 by default, since the cases
# already fill the cores) and writes OUTDIR/NNNN-STEM.json (NNNN: the case's place in the
# list), with its stderr in NNNN-STEM.err when it wrote any. After the last case the
# results are gathered (`--gather`) into OUTDIR/summary.tsv: one row per case with its
# status, the lowest flutter onset (its V and q) and where it is, the lowest divergence
# onset (V and q; lowest in q in a q sweep, whose V is fixed, and in EAS with --eas) and the number of roots
# unstable at the start of a range within the tabulated k (those beyond it are notes, not
# flutter; the JSON lists both) (needs jq or python3).
#
# Environment: ASERO (the binary, default `asero` on PATH), ASERO_JOBS (threads per case).
# Exit status: 0 when every case succeeded, 1 when any failed (each is listed), 2 for a
# usage error.
set -euo pipefail

self=${BASH_SOURCE[0]}
asero=${ASERO:-asero}

usage() {
    sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//;p}' "$self" >&2
    exit "${1:-2}"
}

# One case (run by parallel or xargs): OUTDIR INDEX MODEL.
run_one() {
    local out=$1 index=$2 model=$3 stem name
    local -a args
    mapfile -d '' -t args <"$out/.args"
    # The replacement quoted: bash 5.2 reads an unquoted `&` there as the matched text
    # (a model path `r&d.ron` became `r{}d.ron`; helper-46).
    args=("${args[@]//\{\}/"$model"}")
    stem=$(basename "$model")
    name=$(printf '%04d-%s' "$index" "${stem%.*}")
    if "$asero" --quiet --jobs "${ASERO_JOBS:-1}" "${args[@]}" >"$out/$name.json" 2>"$out/$name.err"; then
        [[ -s $out/$name.err ]] || rm -f "$out/$name.err"
        echo "done   $name" >&2
    else
        echo "FAILED $name: $(head -n 1 "$out/$name.err")" >&2
        rm -f "$out/$name.json"
        return 1
    fi
}

# The table of OUTDIR's results: case, status, lowest flutter onset (V, q, f in Hz,
# branch, condition), lowest divergence onset (V, q), roots unstable at the start.
gather() {
    local out=$1 f bad=0
    local -a files=("$out"/[0-9][0-9][0-9][0-9]-*.json)
    [[ -e ${files[0]} ]] || { echo "batch.sh: no results in $out" >&2; return 1; }
    {
        printf 'case\tstatus\tV_f\tq_f\tf_Hz\tbranch\tat\tV_d\tq_d\tunstable_at_start\n'
        if command -v jq >/dev/null; then
            for f in "${files[@]}"; do
                jq -r --arg case "$(basename "$f" .json)" '
                    [if .conditions then .conditions[] else . end] as $r
                    | ([$r[] as $c | $c.flutter[] | select(.direction == "destabilizing")
                        | . + {at: (if $c.condition then "Mach \($c.condition.mach) \($c.condition.atmosphere.altitude
                              // "density \($c.condition.sweep.velocity.density // "-")")" else "-" end),
                               key: (if $c.sweep.dynamic_pressure then .q
                                     elif $c.condition.eas_range then .velocity * ((.density / $c.vgf.rho0) | sqrt)
                                     else .velocity end)}]
                       | min_by(.key)) as $p
                    | ([$r[] as $c | $c.divergence[] | select(.direction == "destabilizing")
                        | . + {key: (if $c.sweep.dynamic_pressure then .q
                                     elif $c.condition.eas_range then .velocity * ((.density / $c.vgf.rho0) | sqrt)
                                     else .velocity end)}]
                       | min_by(.key)) as $d
                    | [$case, ([$r[].status] | unique | join(",")),
                       ($p.velocity // "none"), ($p.q // "none"), (if $p then $p.omega / 6.283185307179586 else "-" end),
                       ($p.branch // "-"), ($p.at // "-"), ($d.velocity // "none"), ($d.q // "none"),
                       ([$r[].unstable_at_start[] | select(.beyond_table | not)] | length)] | @tsv' "$f" \
                    || { echo "batch.sh: $f: not an asero flutter --json report (left out of the table)" >&2; bad=1; }
            done
        elif command -v python3 >/dev/null; then
            python3 - "${files[@]}" <<'PY' || bad=1
import json, math, os, sys
def num(x):
    # As jq writes numbers: whole ones without a fraction, the others in their shortest form.
    return str(int(x)) if isinstance(x, (int, float)) and float(x).is_integer() and abs(x) < 1e17 else repr(x)
def at(c):
    cond = c.get("condition")
    if not cond:
        return "-"
    where = (cond.get("atmosphere") or {}).get("altitude")
    if where is None:
        density = (cond["sweep"].get("velocity") or {}).get("density")
        where = "density %s" % ("-" if density is None else num(density))
    return "Mach %s %s" % (num(cond["mach"]), where)
bad = 0
for path in sys.argv[1:]:
    try:
        v = json.load(open(path))
        reports = v.get("conditions", [v])
        def key(r, p):
            # The sweep's order: q at fixed speed, the EAS of an --eas run, else the speed.
            if "dynamic_pressure" in r["sweep"]:
                return p["q"]
            if (r.get("condition") or {}).get("eas_range"):
                return p["velocity"] * math.sqrt(p["density"] / r["vgf"]["rho0"])
            return p["velocity"]
        onsets = [(key(r, p), p, at(r)) for r in reports for p in r["flutter"] if p["direction"] == "destabilizing"]
        _, p, where = min(onsets, key=lambda o: o[0]) if onsets else (None, None, "-")
        status = ",".join(sorted({r["status"] for r in reports}))
        row = [os.path.basename(path)[:-5], status]
        if p:
            row += [num(p["velocity"]), num(p["q"]), num(p["omega"] / (2 * math.pi)), p["branch"], where]
        else:
            row += ["none", "none", "-", "-", "-"]
        ds = [(key(r, d), d) for r in reports for d in r["divergence"] if d["direction"] == "destabilizing"]
        d = min(ds, key=lambda o: o[0])[1] if ds else None
        inside = [u for r in reports for u in r["unstable_at_start"] if not u["beyond_table"]]
        row += [num(d["velocity"]), num(d["q"])] if d else ["none", "none"]
        row += [str(len(inside))]
    except (ValueError, KeyError, TypeError, AttributeError, OSError):
        print("batch.sh: %s: not an asero flutter --json report (left out of the table)" % path, file=sys.stderr)
        bad = 1
        continue
    print("\t".join(row))
sys.exit(bad)
PY
        else
            echo "batch.sh: neither jq nor python3 is installed: the JSON files are in $out" >&2
            return 1
        fi
    } >"$out/summary.tsv"
    echo "summary written to $out/summary.tsv" >&2
    column -t -s $'\t' "$out/summary.tsv" 2>/dev/null || cat "$out/summary.tsv" || true
    return "$bad"
}

case ${1:-} in
    --one) shift; run_one "$@"; exit ;;
    --gather) [[ $# -eq 2 ]] || usage; gather "$2"; exit ;;
    -h | --help) usage 0 ;;
esac

jobs=$(nproc 2>/dev/null || getconf _NPROCESSORS_ONLN 2>/dev/null || echo 1)
out=results
while getopts j:o: opt; do
    case $opt in
        j) jobs=$OPTARG ;;
        o) out=$OPTARG ;;
        *) usage ;;
    esac
done
shift $((OPTIND - 1))
[[ $# -ge 3 && $2 == -- ]] || usage
list=$1
shift 2
[[ -f $list ]] || { echo "batch.sh: $list: no such list file" >&2; exit 2; }
[[ $jobs =~ ^[1-9][0-9]*$ ]] || { echo "batch.sh: -j $jobs: a whole number of cases at once, at least 1" >&2; exit 2; }
[[ " $* " == *"{}"* ]] || { echo "batch.sh: the asero arguments have no {} for the model path" >&2; exit 2; }
command -v "$asero" >/dev/null || { echo "batch.sh: $asero: not found (set ASERO to the asero binary)" >&2; exit 2; }

mkdir -p "$out"
rm -f "$out"/[0-9][0-9][0-9][0-9]-*.json "$out"/[0-9][0-9][0-9][0-9]-*.err "$out/summary.tsv"
printf '%s\0' "$@" >"$out/.args"

# The cases, NUL-separated pairs `INDEX MODEL`, relative paths joined to the list's folder.
dir=$(dirname "$list")
cases() {
    local n=0 line
    while IFS= read -r line || [[ -n $line ]]; do
        line=${line%%#*}
        line=${line#"${line%%[![:space:]]*}"}
        line=${line%"${line##*[![:space:]]}"}
        [[ -n $line ]] || continue
        [[ $line == /* ]] || line=$dir/$line
        n=$((n + 1))
        printf '%d\0%s\0' "$n" "$line"
    done <"$list"
}

if [[ -z $(cases | head -c 1) ]]; then
    echo "batch.sh: $list: no model paths in the list (one model file per line; \`#\` starts a comment)" >&2
    exit 2
fi

status=0
if command -v parallel >/dev/null && parallel --version 2>/dev/null | grep -q GNU; then
    echo "batch.sh: GNU parallel, $jobs cases at once" >&2
    cases | parallel -0 -N 2 -j "$jobs" bash "$self" --one "$out" || status=1
else
    echo "batch.sh: xargs -P (GNU parallel not found), $jobs cases at once" >&2
    cases | xargs -0 -n 2 -P "$jobs" bash "$self" --one "$out" || status=1
fi
gather "$out" || status=1
if [[ $status -ne 0 ]]; then
    echo "batch.sh: some cases failed or wrote no flutter report (above; their .err files in $out say why)" >&2
fi
exit "$status"
