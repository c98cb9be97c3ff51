#!/usr/bin/env bash
# `mpirun sslrl train|report` on localhost (docs/scaling.md): the same results as one process
# for any number of ranks, and a rank that dies ends the job with a message while a rerun
# with --resume continues from the last checkpoint. Usage: mpi_test.sh SSLRL MPIRUN SCRATCH
set -euo pipefail
sslrl=$1
mpirun=$2
scratch=$3
rm -rf "$scratch"
mkdir -p "$scratch"
cd "$scratch"
# Root in a container (CI): Open MPI refuses root unless told it is meant.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
# Localhost only, over shared memory and loopback TCP.
export OMPI_MCA_btl=self,vader,tcp OMPI_MCA_btl_tcp_if_include=lo OMPI_MCA_oob_tcp_if_include=lo
mpi() { timeout 600 "$mpirun" --oversubscribe "$@"; }
fail() { echo "FAIL: $*" >&2; exit 1; }

# The learned network (weights.md is its exact text) and its test results.
learned() { cat "$1/weights.md"; grep -A3 '"learned"' "$1/eval.json" | grep -E 'successes|episodes'; }

echo "== train: 1 process, then 2 and 3 ranks"
"$sslrl" train --episodes 240 --out one --threads 2 --quiet > one.log
mpi -np 2 "$sslrl" train --episodes 240 --out two --threads 1 --quiet > two.log
mpi -np 3 "$sslrl" train --episodes 240 --out three --threads 1 --quiet > three.log
cmp <(learned one) <(learned two) || fail "2 ranks trained another network than 1 process"
cmp <(learned one) <(learned three) || fail "3 ranks trained another network than 1 process"
grep -q "trained 240 episodes" two.log || fail "rank 0 did not report: $(cat two.log)"
[ "$(grep -c "trained 240 episodes" two.log)" = 1 ] || fail "more than rank 0 spoke"

echo "== train --learner q_learning on 2 ranks"
"$sslrl" train --learner q_learning --episodes 120 --out q1 --threads 2 --quiet > /dev/null
mpi -np 2 "$sslrl" train --learner q_learning --episodes 120 --out q2 --threads 1 --quiet > /dev/null
cmp <(learned q1) <(learned q2) || fail "Q-learning on 2 ranks trained another network"

echo "== report: 1 process, then 2 ranks"
report=(report --experiments exp1,exp3 --seeds 2 --episodes 30 --test-episodes 10 --no-figures --quiet)
"$sslrl" "${report[@]}" --out rep1 --threads 2
mpi -np 2 "$sslrl" "${report[@]}" --out rep2 --threads 1
# Everything but the wall and CPU seconds (the last columns but one and two).
rates() { awk -F, 'BEGIN{OFS=","} {NF-=3; print}' "$1/results.csv"; }
cmp <(rates rep1) <(rates rep2) || fail "the report on 2 ranks differs from one process"
cmp <(cut -d, -f1-17 rep1/summary.csv) <(cut -d, -f1-17 rep2/summary.csv) || fail "the seed statistics on 2 ranks differ"

echo "== a rank that dies ends the job; --resume continues"
set +e
"$mpirun" --oversubscribe -np 2 "$sslrl" train --episodes 20000 --out killed --threads 1 --quiet \
  > killed.out 2> killed.err &
job=$!
set -e
for _ in $(seq 1 600); do
  [ -f killed/model.sslrl ] && break
  sleep 0.2
done
[ -f killed/model.sslrl ] || fail "no checkpoint after 120 s"
victim=""
for pid in $(pgrep -f "sslrl train --episodes 20000 --out killed" || true); do
  if tr '\0' '\n' < "/proc/$pid/environ" 2>/dev/null | grep -qx "OMPI_COMM_WORLD_RANK=1"; then victim=$pid; fi
done
[ -n "$victim" ] || fail "rank 1 not found"
kill -KILL "$victim"
set +e
wait "$job"
code=$?
set -e
[ "$code" != 0 ] || fail "the job went on without rank 1"
grep -Eiq "signal 9|killed|exited|abort" killed.err || fail "no message says a rank died: $(cat killed.err)"
saved=$(grep -c . killed/metrics.csv || true)
# 500 episodes past the checkpoint the kill left (its header's first "episodes" is the model's).
checkpoint=$(grep -ao '"episodes":[0-9]*' killed/model.sslrl | head -n 1 | cut -d: -f2)
[ -n "$checkpoint" ] || fail "no episode count in the checkpoint's header"
budget=$((checkpoint + 500))
"$sslrl" train --episodes "$budget" --out killed --threads 2 --quiet --resume > resumed.log \
  || fail "--resume after the lost rank failed: $(cat resumed.log)"
grep -q "resuming after episode" resumed.log || fail "did not resume: $(cat resumed.log)"
"$sslrl" train --episodes "$budget" --out straight --threads 2 --quiet > /dev/null
cmp <(learned killed) <(learned straight) || fail "the resumed run differs from one never interrupted"
echo "mpi_test: all passed (metrics rows before the kill: $saved, resumed from episode $checkpoint to $budget)"
