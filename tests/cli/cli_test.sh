#!/usr/bin/env bash
# Exercises the ltldiff command line: outputs, exit codes, error messages.
# usage: cli_test.sh /path/to/ltldiff /path/to/data VERSION (the project's, from CMake)
#        /path/to/ltldiff_write_sample_dataset (tests/cli/write_sample_dataset.cpp)
set -u
bin=$1
data=$2
version=$3
sample=$4
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0

# expect NAME RC EXPECTED_STDOUT EXPECTED_STDERR_SUBSTRING -- command args...
expect() {
  local name=$1 rc=$2 out=$3 err=$4
  shift 5
  local got_out got_err got_rc
  got_out=$("$@" 2>"$tmp/err")
  got_rc=$?
  got_err=$(cat "$tmp/err")
  if [[ $got_rc != "$rc" || $got_out != "$out" || $got_err != *"$err"* ]]; then
    echo "FAIL $name: $*"
    echo "  exit $got_rc (want $rc)"
    echo "  stdout: $got_out"
    echo "  want:   $out"
    echo "  stderr: $got_err"
    echo "  want substring: $err"
    failures=$((failures + 1))
  else
    echo "ok   $name"
  fi
}

# expect_match NAME RC PATTERN -- command args...: ltldiff's exit status is RC and a line of its
# standard output matches the extended regular expression PATTERN (stderr is kept in $tmp/err).
expect_match() {
  local name=$1 rc=$2 pattern=$3
  shift 4
  local got_rc
  "$@" >"$tmp/out" 2>"$tmp/err"
  got_rc=$?
  if [[ $got_rc != "$rc" ]] || ! grep -qE -- "$pattern" "$tmp/out"; then
    echo "FAIL $name: $*"
    echo "  exit $got_rc (want $rc)"
    echo "  stdout: $(head -c 2000 "$tmp/out")"
    echo "  want a line matching: $pattern"
    echo "  stderr: $(head -c 2000 "$tmp/err")"
    failures=$((failures + 1))
  else
    echo "ok   $name"
  fi
}

pick='G(!p3 -> (!p3 U p1)) & G(p1 -> X(F p2)) & G(p2 -> F p3)'

expect parse 0 'G(!p3 -> !p3 U p1) & G(p1 -> X F p2) & G(p2 -> F p3)' '' -- "$bin" parse "$pick"
expect parse-full 0 '(G((!p3) -> ((!p3) U p1))) & (G(p1 -> (X(F p2))))' '' -- \
  "$bin" parse --full-parens 'G(!p3 -> (!p3 U p1)) & G(p1 -> X(F p2))'
expect parse-spot 0 'G F p2' '' -- "$bin" parse 'GFp2'
# Propositions: a word that starts lowercase is one atom (camelCase too); an uppercase word is
# unary operator letters and an optional atom; U, R, W are binary only as words of their own.
expect parse-camel 0 'isUp' '' -- "$bin" parse 'isUp'
expect parse-camel-until 0 'isWet U aUb' '' -- "$bin" parse 'isWet U aUb'
expect parse-prefixes 0 'X F a & WX p & F p2 & G F doorOpen' '' -- "$bin" parse 'XFa & WXp & Fp2 & GFdoorOpen'
expect parse-atom-with-U 0 'p1Uq | p1 U q' '' -- "$bin" parse 'p1Uq | p1 U q'
expect parse-glued-binary 2 '' "byte 1: binary operator 'U' must stand apart from the letters next to it" -- \
  "$bin" parse 'XU a'
expect parse-bad-escape 2 '' 'byte 2: unknown escape in quoted proposition' -- "$bin" parse '"a\q"'
expect parse-error 2 '' $'ltlf parse error at byte 6: expected a formula, found end of input\n  G(a ->\n        ^' -- \
  "$bin" parse 'G(a ->'

printf '%s\n' "$pick" >"$tmp/pick.ltl"
expect parse-file 0 'G(!p3 -> !p3 U p1) & G(p1 -> X F p2) & G(p2 -> F p3)' '' -- "$bin" parse -f "$tmp/pick.ltl"
expect parse-stdin 0 'G(!p3 -> !p3 U p1) & G(p1 -> X F p2) & G(p2 -> F p3)' '' -- \
  bash -c "\"$bin\" parse -f - <\"$tmp/pick.ltl\""
expect parse-missing-file 2 '' "cannot open formula file '$tmp/none.ltl': No such file or directory" -- \
  "$bin" parse -f "$tmp/none.ltl"

expect check-sat 0 satisfied '' -- "$bin" check "$pick" --trace '{};p1;p1,p2;p2,p3'
expect check-viol 1 violated '' -- "$bin" check "$pick" --trace '{};p2;p2,p3'
expect check-positions 0 $'0 satisfied\n1 satisfied\n2 satisfied\n3 satisfied' '' -- \
  "$bin" check "$pick" --trace '{};p1;p1,p2;p2,p3' --positions
expect check-positions-x 0 $'0 satisfied\n1 violated' '' -- "$bin" check 'X a' --trace ';a' --positions
expect check-positions-viol 1 $'0 violated\n1 satisfied\n2 violated' '' -- "$bin" check 'X a' --trace 'a;;a' --positions
# A compact trace may name propositions the formula does not use, as a CSV may have more columns.
expect check-extra-prop 0 satisfied '' -- "$bin" check "$pick" --trace '{};p1,p4;p1,p2;p2,p3'
expect check-extra-prop-x 1 violated '' -- "$bin" check 'X true' --trace a
expect check-extra-prop-wx 0 satisfied '' -- "$bin" check 'WX false' --trace a
expect check-trace-constant 2 '' "--trace:1:3: 'true' is a constant; write \"true\" for a proposition of that name" -- \
  "$bin" check a --trace 'a;true'
expect check-camel-trace 0 satisfied '' -- "$bin" check 'F isUp' --trace ';isUp'
expect check-trace-bad-escape 2 '' '--trace:1:3: unknown escape in quoted proposition' -- \
  "$bin" check a --trace '"a\q"'
expect check-empty-trace 2 '' '--trace:1:1: empty trace' -- "$bin" check "$pick" --trace ''

printf 'p1,p2,p3\n0,0,0\n1,0,0\n1,1,0\n0,1,1\n' >"$tmp/good.csv"
expect check-csv 0 satisfied '' -- "$bin" check "$pick" "$tmp/good.csv"
expect check-csv-file-formula 0 satisfied '' -- "$bin" check -f "$tmp/pick.ltl" "$tmp/good.csv"
expect check-csv-stdin 0 satisfied '' -- bash -c "\"$bin\" check '$pick' - <\"$tmp/good.csv\""
expect check-both-stdin 2 '' 'cannot both come from standard input' -- \
  "$bin" check -f - - </dev/null
expect monitor-both-stdin 2 '' 'the formula and the trace cannot both come from standard input' -- \
  bash -c "printf 'a\\n0\\n1\\n' | \"$bin\" monitor -f - -"
expect robustness-both-stdin 2 '' 'the formula and the signals cannot both come from standard input' -- \
  "$bin" robustness -f - - </dev/null
printf 'isUp,other\n0,1\n1,0\n' >"$tmp/camel.csv"
expect check-camel-csv 0 satisfied '' -- "$bin" check 'F isUp' "$tmp/camel.csv"
printf 'p1,p2\n0,1\n' >"$tmp/short.csv"
expect check-missing-column 2 '' "formula proposition 'p3' is not among the trace's propositions [p1, p2]" -- \
  "$bin" check "$pick" "$tmp/short.csv"
printf 'p1,p2,p3\n0,1,2\n' >"$tmp/bad.csv"
expect check-bad-csv 2 '' "$tmp/bad.csv:2:5: expected 0, 1, true or false for 'p3', found '2'" -- \
  "$bin" check "$pick" "$tmp/bad.csv"
printf 'p1,p2,p3\n' >"$tmp/empty.csv"
expect check-empty-csv 2 '' 'no steps after the header (an empty trace has no verdict)' -- \
  "$bin" check "$pick" "$tmp/empty.csv"
expect check-missing-trace 2 '' 'ltldiff check: missing argument' -- "$bin" check "$pick"
expect check-unknown-option 2 '' "unknown option '--frobnicate'" -- "$bin" check "$pick" --frobnicate x

# A formula longer than the argument limit of the operating system, through -f.
python3 - "$tmp/long.ltl" <<'PY' 2>/dev/null || { for i in $(seq 1 300000); do printf 'a & '; done; printf 'b\n'; } >"$tmp/long.ltl"
import sys
open(sys.argv[1], "w").write("a & " * 300000 + "b\n")
PY
expect check-long-formula 0 satisfied '' -- "$bin" check -f "$tmp/long.ltl" --trace 'a,b'

expect embed-csv 0 '1,0,0,0,0,0,0,0,1,0,0,0' '' -- "$bin" embed 'F a' --props a,b --dim 12
expect embed-json 0 '[0,0,0,1,0,0,0,0,0.5,0,0,0,0,0,0,0.5,0,0.5,0,0]' '' -- \
  "$bin" embed 'a U !b' --props a,b --dim 20 --format json
expect_match embed-default-dim 0 '^([^,]*,){127}[^,]*$' -- "$bin" embed 'G(p1 -> X F p2)' --props p1,p2
expect embed-overflow 2 '' 'embedding: the formula needs 129 dimensions, more than the 128 available' -- \
  "$bin" embed 'F F F F F F F F F F F F F F F F a' --props a
expect embed-unknown-prop 2 '' "formula proposition 'q' is not among the task's propositions [a, b]" -- \
  "$bin" embed 'F q' --props a,b
expect embed-no-props 2 '' 'missing --props' -- "$bin" embed 'F a'
expect embed-bad-format 2 '' "--format must be csv or json, not 'xml'" -- "$bin" embed 'F a' --props a --format xml

printf 'a,b\n1,-2\n-3,4\n0.5,-1\n' >"$tmp/sig.csv"
expect robustness 0 1 '' -- "$bin" robustness 'a U b' "$tmp/sig.csv"
expect robustness-inf 0 '-inf' '' -- "$bin" robustness 'X X X a' "$tmp/sig.csv"
expect robustness-bottom 0 '-7' '' -- "$bin" robustness 'X X X a' "$tmp/sig.csv" --bottom -7
expect robustness-bottom-inf 0 '-inf' '' -- "$bin" robustness 'X X X a' "$tmp/sig.csv" --bottom -inf
expect robustness-bad-bottom 2 '' "--bottom must be a number, not 'nan'" -- \
  "$bin" robustness 'X X X a' "$tmp/sig.csv" --bottom nan
printf '"#a"," b",c\n1,2,3\n' >"$tmp/oddsig.csv"
expect robustness-grad-quoting 0 $'1\n"#a"," b",c\n1,0,0' '' -- "$bin" robustness '"#a"' "$tmp/oddsig.csv" --grad
expect robustness-grad 0 $'-3\na,b\n0,0\n1,0\n0,0' '' -- "$bin" robustness 'X a' "$tmp/sig.csv" --grad
expect_match robustness-smooth 0 '^4' -- "$bin" robustness 'F b' "$tmp/sig.csv" --smooth 0.01
expect robustness-stdin 0 '1' '' -- bash -c "\"$bin\" robustness 'F(a & !b)' - <$tmp/sig.csv"
printf 'a,b\n1,x\n' >"$tmp/badsig.csv"
expect robustness-bad-csv 2 '' "$tmp/badsig.csv:2:3: expected a number for 'b', found 'x'" -- \
  "$bin" robustness 'F a' "$tmp/badsig.csv"
expect robustness-bad-smooth 2 '' "--smooth must be a number ≥ 0, not 'warm'" -- \
  "$bin" robustness 'F a' "$tmp/sig.csv" --smooth warm

expect dfa 0 $'2 states (1 accepting), 3 edges over 1 propositions\n0 (initial): !a -> 0; a -> 1\n1 (accepting): true -> 1' '' -- "$bin" dfa 'F a'
expect_match dfa-dot 0 'doublecircle' -- "$bin" dfa 'a U b' --dot
resp4='G(a1 -> F b1) & G(a2 -> F b2) & G(a3 -> F b3) & G(a4 -> F b4)'
expect dfa-budget 2 '' "ltldiff dfa: ltlf: DFA construction exceeded max_states = 16 (17 states in a product of conjuncts) for 'G(a1 -> F b1) & G(a2 -> F b2) & G(a3 -> F b3) & G(a4 -> F...'" -- \
  "$bin" dfa "$resp4" --max-states 16
expect_match dfa-budget-raised 0 '^17 states \(1 accepting\)' -- "$bin" dfa "$resp4" --max-states 17
expect dfa-budget-bad 2 '' "--max-states must be" -- "$bin" dfa 'F a' --max-states 0
expect_match dfa-max-nodes 0 '^2 states' -- "$bin" dfa 'F a' --max-nodes 100
expect equiv-same 0 equivalent '' -- "$bin" equiv 'a W b' 'a U b | G a'
expect equiv-different 1 $'different\n{}  (satisfies the second formula only)' '' -- "$bin" equiv 'X a' 'WX a'
expect monitor 0 $'0 presumably-violated\n1 presumably-violated\n2 satisfied\n3 satisfied' '' -- "$bin" monitor 'F a' --trace ';;a;'
# Each prefix as a finished trace: {} misses the grasp, and the grasp may not be the last step.
expect monitor-csv 0 $'0 presumably-violated\n1 presumably-violated\n2 presumably-violated\n3 presumably-satisfied' '' -- "$bin" monitor "$pick" "$tmp/good.csv"
expect_match lint-ok 0 'vacuous: occurrence 2 \(a\) can be replaced by false' -- "$bin" lint 'a | F a' --props a,b
expect_match lint-unused 0 'unused proposition: b' -- "$bin" lint 'F a' --props a,b
expect_match lint-unsat 1 'reading X as WX makes it satisfiable' -- "$bin" lint "$data/specs/take_photo.json"
expect lint-valid 1 'valid: every finite trace satisfies it (it constrains nothing)' '' -- "$bin" lint 'F a | G !a'

tasks=$data/tasks
replay=$data/replays/take_photo.jsonl
expect_match generate-replay 0 '"task": "Take Photo"' -- "$bin" generate --task-file "$tasks/take_photo.txt" --replay "$replay"
cp "$tmp/err" "$tmp/gen.err"
expect generate-progress 0 '' '' -- bash -c "grep -q '^candidate 3/10: rejected  candidate 3:9:3: malformed JSON' $tmp/gen.err && grep -q '^candidate 1/10: rejected  unsatisfiable: no finite trace satisfies it' $tmp/gen.err && grep -q '^chose candidate 5: chosen by the model on re-examination (its option 1 of 2)' $tmp/gen.err"
expect generate-out 0 '' 'wrote' -- "$bin" generate --task-file "$tasks/take_photo.txt" --replay "$replay" --out "$tmp/spec.json"
expect generate-out-valid 0 '' '' -- bash -c "grep -q '\"ltl_formula\"' $tmp/spec.json"
expect generate-exhausted 0 '' 'no answer left for call 12 (it holds 11)' -- \
  "$bin" generate --task-file "$tasks/take_photo.txt" --replay "$replay" -k 12 --out "$tmp/spec2.json"
expect generate-no-task 2 '' 'missing --task-file FILE' -- "$bin" generate --replay "$replay"
expect generate-both 2 '' '--replay and --endpoint/--model exclude each other' -- \
  "$bin" generate --task-file "$tasks/take_photo.txt" --replay "$replay" --endpoint http://127.0.0.1:9
expect generate-bad-k 2 '' "-k must be a whole number from 1 to 100, not 'ten'" -- \
  "$bin" generate --task-file "$tasks/take_photo.txt" --replay "$replay" -k ten
expect generate-k-zero 2 '' "-k must be a whole number from 1 to 100, not '0'" -- \
  "$bin" generate --task-file "$tasks/take_photo.txt" --replay "$replay" -k 0
printf '{"answer": "nothing useful"}\n' >"$tmp/bad.jsonl"
expect generate-none-valid 2 '' 'no valid specification among 1 candidates' -- \
  "$bin" generate --task-file "$tasks/take_photo.txt" --replay "$tmp/bad.jsonl" -k 1

# Every paper formula parses and prints back to itself.
grep '^formula = ' "$data/paper_formulas.txt" | sed 's/^formula = //' | while IFS= read -r f; do
  once=$("$bin" parse "$f") && twice=$("$bin" parse "$once") && [[ $once == "$twice" ]] ||
    { echo "FAIL paper formula round trip: $f"; exit 1; }
done || failures=$((failures + 1))

expect_match help 0 'check       check a formula' -- "$bin" --help
expect_match check-help 0 'Exit status: 0 satisfied, 1 violated, 2 error\.' -- "$bin" check --help
expect unknown-command 2 '' "ltldiff: unknown command 'frob'" -- "$bin" frob
expect version 0 "ltldiff $version" '' -- "$bin" --version

# Git-style helpers: ltldiff links the standard library alone (its start-up), and runs the arm
# world's commands and generate in helper executables, with their help and exit codes.
needed=$(readelf -d "$bin" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p')
expect links-no-world-or-http 1 '' '' -- grep -E 'fcl|ccd|octomap|ssl|crypto|brotli|httplib|libz' <<<"$needed"
expect_match links-libstdcxx 0 '^libstdc\+\+' -- echo "$needed"
expect_match helper-help 0 '^usage: ltldiff task list$' -- "$bin" task --help
expect_match helper-help-generate 0 '^usage: ltldiff generate ' -- "$bin" generate --help
expect helper-usage-error 2 '' "ltldiff task: 'task list' takes no task name" -- "$bin" task list x
mkdir "$tmp/alone" && cp "$bin" "$tmp/alone/ltldiff"
expect helper-missing 2 '' "ltldiff task: cannot run its helper ltldiff-arm: tried $tmp/alone/ltldiff-arm (No such file or directory)" -- \
  "$tmp/alone/ltldiff" task list

# tensors: a weight file written byte by byte (perl is in every Debian base system).
header='{"__metadata__":{"widths":"2,1"},"w":{"dtype":"F64","shape":[1,2],"data_offsets":[0,16]}}'
perl -e 'print pack("Q<", length $ARGV[0]), $ARGV[0], "\0" x 16' "$header" >"$tmp/w.safetensors"
expect tensors 0 $'metadata widths = 2,1\nw F64 [1, 2]\n1 tensors, 16 bytes of data' '' -- \
  "$bin" tensors "$tmp/w.safetensors"
head -c 40 "$tmp/w.safetensors" >"$tmp/cut.safetensors"
expect tensors-truncated 2 '' "cut.safetensors: byte 0: truncated: header says 89 bytes, file has 32 after the 8-byte length" -- \
  "$bin" tensors "$tmp/cut.safetensors"
expect tensors-missing 2 '' "$tmp/none.safetensors" -- "$bin" tensors "$tmp/none.safetensors"

# arm: the Panda's kinematics. Rest pose known answer (robofactory-tasks.md §1), to 3 decimals.
rest='0 0.39269908169872414 0 -1.9634954084936207 0 2.356194490192345 0.7853981633974483'
# Each number to 3 decimals, "-0.000" (a rounding residue's sign) written as 0.000.
round3='{for (i = 1; i <= NF; i++) {v = sprintf("%.3f", $i); if (v == "-0.000") v = "0.000"; printf "%s%s", (i > 1 ? " " : ""), v}; print ""}'
# ltldiff's own status is checked first (expect_match keeps its output in $tmp/out); the
# numbers are then read from the saved output.
echo "$rest" >"$tmp/rest.txt"
expect_match arm-fk-rest 0 '^([^ ]+ ){13}[^ ]+$' -- "$bin" arm fk "$tmp/rest.txt"
expect arm-fk-rest-value 0 '0.615 0.000 0.170 0.000 1.000 0.000 0.000 0.615 0.000 0.273 0.000 0.924 -0.383 0.000' '' -- \
  awk "$round3" "$tmp/out"
cut -d' ' -f1-7 "$tmp/out" >"$tmp/pose.txt"
printf '# rest pose, CSV\n\n%s\n' "${rest// /, }" >"$tmp/rest.csv"
expect_match arm-fk-jacobian-count 0 '^([^ ]+ ){55}[^ ]+$' -- "$bin" arm fk --jacobian "$tmp/rest.csv"
# Row-major, linear rows first, at the flange (0.615, 0, 0.273): fields 16 and 22 are
# J(0,1) = dx/dq2 = -0.060 (-0.163 at the TCP) and J(1,0) = dy/dq1 = x = 0.615.
expect arm-fk-jacobian-entries 0 '-0.060 0.615' '' -- \
  awk '{printf "%.3f %.3f\n", $16, $22}' "$tmp/out"
# ik of the rest TCP pose, then fk of the answer: the same position to 1e-4 m and the same
# rotation (|q·q'| ≈ 1: at rest qw ≈ 0, so the sign of q may differ).
# The target is the TCP pose of the j4 = -pi/2 variant (robofactory-tasks.md §1), solved from the
# rest pose: a real solve, not the start returned.
echo '0 0.39269908169872414 0 -1.5707963267948966 0 2.356194490192345 0.7853981633974483' >"$tmp/bent.txt"
expect_match arm-fk-bent 0 '^0\.74' -- "$bin" arm fk "$tmp/bent.txt"
cut -d' ' -f1-7 "$tmp/out" >"$tmp/pose.txt"
expect_match arm-ik-rest 0 '^([^ ]+ ){6}[^ ]+$' -- "$bin" arm ik "$tmp/pose.txt"
cp "$tmp/out" "$tmp/ik.txt"
expect_match arm-fk-of-ik 0 '.' -- "$bin" arm fk "$tmp/ik.txt"
cut -d' ' -f1-7 "$tmp/out" | paste -d' ' - "$tmp/pose.txt" >"$tmp/both.txt"
same_pose='{d = 0; for (i = 1; i <= 3; i++) if ($i - $(i + 7) > 1e-4 || $(i + 7) - $i > 1e-4) d = 1; dot = 0; for (i = 4; i <= 7; i++) dot += $i * $(i + 7); if (dot < 0) dot = -dot; print (d || dot < 1 - 1e-8) ? "differ: " $0 : "ok"}'
expect arm-ik-round-trip 0 'ok' '' -- awk "$same_pose" "$tmp/both.txt"
expect arm-ik-unreachable 1 'nan nan nan nan nan nan nan' '<stdin>:2: no solution within the joint limits' -- \
  bash -c "printf '# 2 m away\n2 0 0.5 0 1 0 0\n' | \"$bin\" arm ik"
expect arm-bad-count 2 '' 'ltldiff arm: <stdin>:2: expected 7 joint values, got 6' -- \
  bash -c "printf '%s\n1 2 3 4 5 6\n' '$rest' | \"$bin\" arm fk"
expect arm-bad-number 2 '' "ltldiff arm: <stdin>:1: field 3 is not a finite number: 'x'" -- \
  bash -c "echo '1 2 x 4 5 6 7' | \"$bin\" arm fk"
expect arm-nan 2 '' "ltldiff arm: <stdin>:1: field 7 is not a finite number: 'nan'" -- \
  bash -c "echo '0.5 0 0.3 0 1 0 nan' | \"$bin\" arm ik"
expect arm-zero-quaternion 2 '' 'ltldiff arm: <stdin>:1: quaternion of zero norm has no rotation' -- \
  bash -c "echo '0.5 0 0.3 0 0 0 0' | \"$bin\" arm ik"
expect arm-missing-file 2 '' "cannot open joint file '$tmp/none.txt'" -- "$bin" arm fk "$tmp/none.txt"
expect arm-unknown-sub 2 '' "unknown sub-command 'fx' (fk or ik)" -- "$bin" arm fx

# task: the arm world's tasks. Every task of data/specs is listed, and runs its script.
for spec in "$data"/specs/*.json; do
  name=$(basename "$spec" .json)
  expect_match "task-list-$name" 0 "^$name +[1-4] +[0-9]+ " -- "$bin" task list
  expect_match "task-run-$name" 0 "^$name seed 3: [0-9]+ steps, success, formula satisfied" -- \
    "$bin" task run "$name" --seed 3
done
expect_match task-show-formula 0 '^formula \(read\): +G\(!p3 -> !p3 U p1\) & G\(p1 -> WX F p2\)' -- \
  "$bin" task show pick_meat
expect_match task-show-proposition 0 '^  p2  meat lifted: ' -- "$bin" task show pick_meat
expect_match task-run-json 0 '^\{"task":"pick_meat","seed":5,"steps":[0-9]+,"success":true,"satisfied":true,"collisions":0,"collision_pairs":\[\],"planned":true,"failure":""\}$' -- \
  "$bin" task run pick_meat --seed 5 --json
expect_match task-run-files 0 '^\{"task":"pick_meat","seed":0,' -- "$bin" task run pick_meat --svg "$tmp/run.svg" --csv "$tmp/run.csv" --json
expect task-run-svg 0 '</svg>' '' -- tail -n 1 "$tmp/run.svg"
expect task-run-csv-header 0 'p1,p2,p3' '' -- head -n 1 "$tmp/run.csv"
# One row per state: the start and every step; the last has the meat grasped, lifted and high.
expect task-run-csv-last 0 '1,1,1' '' -- tail -n 1 "$tmp/run.csv"
steps=$("$bin" task run pick_meat --json | sed 's/.*"steps":\([0-9]*\).*/\1/')
expect task-run-csv-rows 0 "$((steps + 2))" '' -- bash -c "wc -l < '$tmp/run.csv'"
expect task-unknown 2 '' "no task 'pick_fish' (tasks: pick_meat" -- "$bin" task run pick_fish
expect task-bad-seed 2 '' "--seed must be a whole number, not '-3'" -- "$bin" task run pick_meat --seed -3
expect task-no-name 2 '' "'task run' needs a task name" -- "$bin" task run
expect task-list-extra 2 '' "'task list' takes no task name" -- "$bin" task list pick_meat
expect task-show-option 2 '' "are options of 'task run', not 'task show'" -- "$bin" task show pick_meat --json
expect task-unwritable 2 '' "cannot write SVG file '$tmp/none/x.svg'" -- \
  "$bin" task run pick_meat --svg "$tmp/none/x.svg"

# inspect and render: small datasets of recorded scripted runs (the generator's stand-in).
"$sample" "$tmp/demos" pick_meat 0 1 2 && "$sample" "$tmp/two" lift_barrier 3 ||
  { echo "FAIL the sample datasets could not be written"; failures=$((failures + 1)); }
expect_match inspect-summary 0 "^dataset $tmp/demos: task pick_meat, generator baseline, 1 agent, 3 episodes \(seed 17, dt 0.05 s\)$" -- \
  "$bin" inspect "$tmp/demos"
expect_match inspect-variants 0 '^variants: paper 2, paper-again 1$' -- "$bin" inspect "$tmp/demos"
expect_match inspect-counts 0 '^kept 3 \(success and satisfied\), satisfied 3, success 3; mean attempts 2.00$' -- \
  "$bin" inspect "$tmp/demos"
expect_match inspect-episode 0 '^episode_000001  1     paper-again  [0-9]+ +yes +yes +2$' -- "$bin" inspect "$tmp/demos"
expect_match inspect-json 0 '^\{"dir":".*","task":"pick_meat","generator":"baseline","agents":1,"seed":17,"dt":0.05,.*"episodes":3,"variants":\[\{"name":"paper",.*"episodes":2\},\{"name":"paper-again",.*"kept":3,"satisfied":3,"success":3,"mean_attempts":2.0,"list":\[\{"dir":"episode_000000","seed":0,' -- \
  "$bin" inspect "$tmp/demos" --json
# The steps in all are the sum of the episodes' steps.
total=$("$bin" inspect "$tmp/demos" | sed -n 's/^steps: \([0-9]*\) in all$/\1/p')
sum=$("$bin" inspect "$tmp/demos" | awk '/^episode_/ {s += $4} END {print s}')
expect_match inspect-steps-some 0 '^[1-9][0-9]*$' -- echo "$sum"
expect inspect-steps-total 0 "$sum" '' -- echo "$total"
expect_match inspect-two-agents 0 '^dataset .*: task lift_barrier, generator baseline, 2 agents, 1 episode ' -- \
  "$bin" inspect "$tmp/two"
expect inspect-missing 2 '' "cannot open dataset manifest '$tmp/none/manifest.json': No such file or directory" -- \
  "$bin" inspect "$tmp/none"
expect inspect-no-dir 2 '' 'ltldiff inspect: missing argument' -- "$bin" inspect
cp -r "$tmp/demos" "$tmp/bad"
sed -i 's/"generator": "baseline"/"generator": 7/' "$tmp/bad/manifest.json"
expect inspect-mistyped 2 '' "ltldiff inspect: $tmp/bad/manifest.json: generator: expected a string, found 7" -- \
  "$bin" inspect "$tmp/bad"
sed -i 's/"generator": 7/"generator": "baseline"/; /"dt":/d' "$tmp/bad/manifest.json"
expect inspect-missing-field 2 '' "$tmp/bad/manifest.json: missing field 'dt'" -- "$bin" inspect "$tmp/bad"
rm -rf "$tmp/bad" && cp -r "$tmp/demos" "$tmp/bad"
cp "$tmp/demos/episode_000002/qpos.npy" "$tmp/bad/episode_000000/qpos.npy"
expect inspect-shape 2 '' "$tmp/bad/episode_000000/qpos.npy: shape (" -- "$bin" inspect "$tmp/bad"
rm -rf "$tmp/bad" && cp -r "$tmp/demos" "$tmp/bad"
truncate -s -8 "$tmp/bad/episode_000001/obs.npy"
expect inspect-cut 2 '' "$tmp/bad/episode_000001/obs.npy: expected " -- "$bin" inspect "$tmp/bad"

expect render 0 '' "wrote $tmp/render.svg: pick_meat episode_000001 (seed 1), step " -- \
  "$bin" render --episode "$tmp/demos/episode_000001" --svg "$tmp/render.svg"
expect render-svg 0 '</svg>' '' -- tail -n 1 "$tmp/render.svg"
expect_match render-marks 0 '<title>1 start</title>' -- cat "$tmp/render.svg"
expect render-step 0 '' 'step 0 of ' -- \
  "$bin" render --episode "$tmp/demos/episode_000001/" --svg "$tmp/render0.svg" --step 0
expect render-two-agents 0 '' "wrote $tmp/two.svg: lift_barrier episode_000000 (seed 3)" -- \
  "$bin" render --episode "$tmp/two/episode_000000" --svg "$tmp/two.svg" --step 20
expect_match render-two-paths 0 '<title>panda-1 TCP path</title>' -- cat "$tmp/two.svg"
expect render-bad-step 2 '' "--step must be a whole number from 0 to " -- \
  "$bin" render --episode "$tmp/demos/episode_000001" --svg "$tmp/x.svg" --step 100000
expect render-negative-step 2 '' "--step must be a whole number from 0 to " -- \
  "$bin" render --episode "$tmp/demos/episode_000001" --svg "$tmp/x.svg" --step -1
expect render-no-episode 2 '' "$tmp/demos/manifest.json: no episode 'episode_000009' (it lists 3)" -- \
  "$bin" render --episode "$tmp/demos/episode_000009" --svg "$tmp/x.svg"
expect render-no-dataset 2 '' "cannot open dataset manifest '$tmp/none/manifest.json'" -- \
  "$bin" render --episode "$tmp/none/episode_000000" --svg "$tmp/x.svg"
expect render-missing-episode-option 2 '' 'missing --episode DIR/episode_NNNNNN' -- \
  "$bin" render --svg "$tmp/x.svg"
expect render-missing-svg 2 '' 'missing --svg FILE' -- "$bin" render --episode "$tmp/demos/episode_000001"
expect render-unwritable 2 '' "cannot write SVG file '$tmp/none/x.svg'" -- \
  "$bin" render --episode "$tmp/demos/episode_000001" --svg "$tmp/none/x.svg"
expect render-cut 2 '' "$tmp/bad/episode_000001/obs.npy: expected " -- \
  "$bin" render --episode "$tmp/bad/episode_000001" --svg "$tmp/x.svg"
expect_match help-lists-dataset-commands 0 '^  render +one state of a recorded demonstration' -- "$bin" --help

# gen-data: the generators from the command line, read back by inspect.
expect gen-data-no-task 2 '' "--task NAME is required" -- "$bin" gen-data --demos 2 --out "$tmp/g"
expect gen-data-unknown 2 '' "no task 'pick_fish'" -- "$bin" gen-data --task pick_fish --demos 2 --out "$tmp/g"
expect gen-data-generator 2 '' "--generator is ltlf or baseline, not 'random'" -- \
  "$bin" gen-data --task pick_meat --demos 2 --generator random --out "$tmp/g"
expect gen-data-zero 2 '' "--demos must be at least 1" -- "$bin" gen-data --task pick_meat --demos 0 --out "$tmp/g"
expect_match gen-data-ltlf 0 '^  satisfied: paper 4/4, keeps_hold 4/4$' -- \
  "$bin" gen-data --task pick_meat --demos 4 --seed 3 --jobs 2 --out "$tmp/g-ltlf" --quiet
expect_match gen-data-inspect 0 '^variants: paper 2, keeps_hold 2$' -- "$bin" inspect "$tmp/g-ltlf"
expect_match gen-data-seeds 0 '^episode_000003  1003000003 ' -- "$bin" inspect "$tmp/g-ltlf"
expect gen-data-exists 2 '' "exists" -- "$bin" gen-data --task pick_meat --demos 4 --seed 3 --out "$tmp/g-ltlf"
expect_match gen-data-force 0 '^wrote .*: 4 pick_meat demonstrations \(baseline\), 4 attempts over 4 scenes' -- \
  "$bin" gen-data --task pick_meat --demos 4 --seed 3 --generator baseline --out "$tmp/g-ltlf" --force --quiet
expect_match gen-data-baseline 0 '^variants: paper 4$' -- "$bin" inspect "$tmp/g-ltlf"

# experiment: bad arguments exit 2 naming them, before any work.
expect experiment-none 2 '' "a sub-command is required (cell, grid or collect)" -- "$bin" experiment
expect experiment-sub 2 '' "unknown sub-command 'cells'" -- "$bin" experiment cells
expect experiment-method 2 '' "unknown method 'ltldog'" -- \
  "$bin" experiment cell --task pick_meat --demos 5 --method ltldog --out "$tmp/c.json"
expect experiment-task 2 '' "no task 'pick_fish'" -- \
  "$bin" experiment cell --task pick_fish --demos 5 --method base --out "$tmp/c.json"
expect experiment-demos 2 '' "--demos must be" -- \
  "$bin" experiment cell --task pick_meat --demos 0 --method base --out "$tmp/c.json"
expect experiment-out 2 '' "--out FILE.json is required" -- \
  "$bin" experiment cell --task pick_meat --demos 5 --method base
expect experiment-option 2 '' "--tasks is not an option of 'experiment cell'" -- \
  "$bin" experiment cell --tasks pick_meat --task pick_meat --demos 5 --method base --out "$tmp/c.json"
expect_match experiment-shielded 0 '^ltldiff experiment cell --task pick_meat --demos 50 --method shielded ' -- \
  "$bin" experiment grid --tasks pick_meat --demos 50 --methods shielded --out "$tmp/grid" --print-commands
expect experiment-grid-method 2 '' "unknown method 'fast'" -- \
  "$bin" experiment grid --methods base,fast --out "$tmp/grid" --print-commands
expect_match experiment-grid 0 '^ltldiff experiment cell --task lift_barrier --demos 50 --method ltldog_r --cache .*/grid/cache --quiet --jobs 1 --episodes 7 --out .*/grid/lift_barrier-ltldog_r-50\.json$' -- \
  "$bin" experiment grid --tasks pick_meat,lift_barrier --demos 50 --methods base,ltldog_r \
  --episodes 7 --out "$tmp/grid" --print-commands
expect experiment-collect-empty 2 '' "cannot" -- "$bin" experiment collect "$tmp/no-such-folder"
expect experiment-quick-task 2 '' "no task 'lift_barier'" -- \
  "$bin" experiment --quick --task lift_barier --out "$tmp/quick"
expect experiment-quick-option 2 '' "--demos is not an option of 'experiment --quick'" -- \
  "$bin" experiment --quick --demos 5 --out "$tmp/quick"

if ((failures)); then
  echo "$failures CLI check(s) failed"
  exit 1
fi
echo "all CLI checks passed"
