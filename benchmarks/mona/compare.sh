#!/usr/bin/env bash
# Compares ltldiff's DFA construction with MONA's on every formula family member of bench_dfa.
# usage: benchmarks/mona/compare.sh BUILD_DIR [TIMEOUT_SECONDS] [NAME_REGEX]
#   BUILD_DIR holds benchmarks/bench_dfa and tools/ltldiff (a release build).
# ltldiff: to_dfa in process (bench_dfa --measure: the best of 3 runs under a second).
# MONA: `mona -q -n -s` as a process on the formula's first-order encoding (ltlf2mona.py) —
# it builds the minimal DFA and neither analyses nor prints it; the best of 3 wall times when a
# run takes under a second. Both run under a 6 GB address-space limit (ulimit -v).
# Prints a Markdown table: states are ltldiff's and MONA's own counts (MONA's M2L-Str automaton
# has one extra initial state, and sometimes a second state for the empty string).
set -u
build=$1
timeout_s=${2:-120}
filter=${3:-.}
here=$(cd "$(dirname "$0")" && pwd)
bench=$build/benchmarks/bench_dfa
cli=$build/tools/ltldiff
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
limit_kb=6000000

# best_time CMD...: the best wall time in seconds of up to 3 runs (1 if a run takes ≥ 1 s),
# "timeout" or "failed (rc N)".
best_time() {
  local best="" t rc
  for run in 1 2 3; do
    local start end
    start=$(date +%s.%N)
    (ulimit -v $limit_kb; timeout "$timeout_s" "$@" >"$tmp/out" 2>"$tmp/err")
    rc=$?
    end=$(date +%s.%N)
    if [[ $rc == 124 ]]; then echo "timeout"; return; fi
    if [[ $rc != 0 ]]; then echo "failed (rc $rc)"; return; fi
    t=$(echo "$end - $start" | bc -l)
    if [[ -z $best ]] || (($(echo "$t < $best" | bc -l))); then best=$t; fi
    if (($(echo "$t >= 1" | bc -l))); then break; fi
  done
  printf '%.4f' "$best"
}

echo "| member | props | ltldiff states | ltldiff s | MONA states | MONA s | MONA / ltldiff |"
echo "|---|---|---|---|---|---|---|"
"$bench" --formulas | grep -E "^($filter)" | while IFS=$'\t' read -r name formula; do
  props=$("$cli" parse --full-parens "$formula" | grep -oE '\b[a-z_][A-Za-z0-9_]*\b' |
    grep -vE '^(true|false)$' | sort -u | wc -l)
  read -r states edges secs < <((ulimit -v $limit_kb; timeout "$timeout_s" "$bench" --measure "$formula") 2>/dev/null ||
    echo "- - failed")
  "$cli" parse --full-parens "$formula" | python3 "$here/ltlf2mona.py" >"$tmp/f.mona"
  mona_s=$(best_time mona -q -n -s "$tmp/f.mona")
  mona_states=$(grep -oE 'Minimizing \([0-9]+,[0-9]+\) -> \([0-9]+' "$tmp/out" 2>/dev/null | tail -1 |
    grep -oE '[0-9]+$' || true)
  ratio=""
  if [[ $secs =~ ^[0-9.]+$ && $mona_s =~ ^[0-9.]+$ ]]; then
    ratio=$(printf '%.1f×' "$(echo "$mona_s / ($secs + 0.0000001)" | bc -l)")
  fi
  echo "| $name | $props | $states | $secs | ${mona_states:--} | $mona_s | $ratio |"
done
