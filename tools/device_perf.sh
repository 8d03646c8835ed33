#!/usr/bin/env bash
# The GPU performance measurements of one node, from the bundle (tools/gpu_bundle.sh [--fp32]),
# in one command that ends by a deadline: (1) `icedem bench --items fused` at 1e4, 1e5, 1e6 and
# 4e6 particles with each engine of the bundle (FP64, and the FP32 state where the bundle has
# it), into OUT/bench.csv; (2) Nsight Compute's kernel durations and its launch, occupancy,
# scheduler and memory sections at 1e4 (FP64), into OUT/ncu_durations.txt and
# OUT/ncu_sections.txt (skipped where ncu is missing); (3) the HSVA 0.38 m/s case for 7 s alone
# with each engine (the last closing passes listed), its summary into OUT/v380_ENGINE.json, for what
# is left of the deadline.
#   tools/device_perf.sh BUNDLE OUT [DEADLINE_SECONDS]      (default deadline 560 s)
# ICEDEM_PERF_SIZES sets the bench's sizes (default 1e4,1e5,1e6,4e6); ICEDEM_PERF_CLOSING the
# closing-kernel passes to compare (default "auto"; for example "reduce reduce_teams"): the bench runs
# each in turn, twice over (ICEDEM_PERF_ROUNDS), and ncu measures each, with the spread of the
# multiprocessors' active cycles (the slowest, mean and fastest SM) beside the durations;
# ICEDEM_PERF_HSVA=0 leaves out the HSVA runs. ICEDEM_PERF_BATCH=K adds the bench of K sheets
# side by side (K walls) at ICEDEM_PERF_BATCH_SIZE particles in all (default 5e4), with each
# closing form; ICEDEM_PERF_JACKET=SECONDS adds cases/bohai/jacket4_4D_45deg.toml for that much
# simulated time with each closing form, its summary into OUT/jacket_FORM.json (both before ncu).
# ICEDEM_PERF_DRIFT lists the drift forms of the bench at the sizes (default "fused"; for example
# "fused separate"); the other measurements take the first. ICEDEM_PERF_NCU=durations measures only
# the kernel durations with Nsight Compute (not its sections), ICEDEM_PERF_NCU=0 neither.
# ICEDEM_PERF_ENGINES names the engines to time (default: every one in the bundle),
# ICEDEM_PERF_HSVA_ENGINES those of the HSVA runs (default: the timed ones), ICEDEM_PERF_NCU_ENGINES
# those Nsight Compute measures (default: icedem; another engine's files: ncu_durations_ENGINE_FORM.txt).
# ICEDEM_PERF_ITEMS lists the fused kernel's forms (default "fused"; for example "fused slot"):
# the bench, the jacket, ncu and the HSVA runs take each in turn (files of a form other than fused
# end in _FORM).
set -uo pipefail
if [ $# -lt 2 ]; then
  sed -n '2,27p' "$0" >&2
  exit 2
fi
bundle=$(cd "$1" && pwd) out=$2 deadline=${3:-560}
mkdir -p "$out"
log=$out/log.txt
cd "$bundle" || exit 2
./unpack.sh || exit 1
export LD_LIBRARY_PATH=$bundle/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH} OMP_PROC_BIND=false HDF5_USE_FILE_LOCKING=FALSE
engines=(icedem)
[ -x icedem_fp32 ] && engines+=(icedem_fp32)
[ -n "${ICEDEM_PERF_ENGINES:-}" ] && engines=($ICEDEM_PERF_ENGINES)
card=$(nvidia-smi --query-gpu=name --format=csv,noheader 2>/dev/null | head -1)
nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader >>"$log" 2>&1
day=$(date -u +%F)
left() { echo $((deadline - SECONDS)); }
closings=(${ICEDEM_PERF_CLOSING:-auto})
drifts=(${ICEDEM_PERF_DRIFT:-fused})
items=(${ICEDEM_PERF_ITEMS:-fused})
sfx() { [ "$1" = fused ] || echo "_$1"; }
for round in $(seq "${ICEDEM_PERF_ROUNDS:-1}"); do
  for e in "${engines[@]}"; do
    precision=FP64
    [ "$e" = icedem_fp32 ] && precision="FP32 state"
    for c in "${closings[@]}"; do
      for d in "${drifts[@]}"; do
        for it in "${items[@]}"; do
          timeout 150 ./"$e" bench --particles "${ICEDEM_PERF_SIZES:-1e4,1e5,1e6,4e6}" --steps 400 --warmup 200 \
            --items "$it" --closing "$c" --drift "$d" \
            --label "$e, $precision, items $it, closing $c, drift $d, round $round, ${card:-GPU}, CUDA, $day" -o "$out" >>"$log" 2>&1
          echo "bench $e items $it closing $c drift $d round $round: status $? after $SECONDS s" >>"$log"
        done
      done
    done
  done
done
if [ -n "${ICEDEM_PERF_BATCH:-}" ]; then
  for c in "${closings[@]}"; do
    timeout 120 ./icedem bench --particles "${ICEDEM_PERF_BATCH_SIZE:-5e4}" --batch "$ICEDEM_PERF_BATCH" --steps 400 \
      --warmup 200 --closing "$c" --drift "${drifts[0]}" --label "FP64, closing $c, batch $ICEDEM_PERF_BATCH, ${card:-GPU}, CUDA, $day" \
      -o "$out" >>"$log" 2>&1
    echo "bench batch $ICEDEM_PERF_BATCH closing $c: status $? after $SECONDS s" >>"$log"
  done
fi
if [ -n "${ICEDEM_PERF_JACKET:-}" ]; then
  for c in "${closings[@]}"; do
    for it in "${items[@]}"; do
      run=/tmp/device_perf_jacket_$c$(sfx "$it")
      rm -rf "$run"
      timeout 150 ./icedem run cases/bohai/jacket4_4D_45deg.toml --set run.end_time="$ICEDEM_PERF_JACKET" \
        --set run.snapshot_interval=0 --set run.closing_kernel="\"$c\"" --set run.drift_kernel="\"${drifts[0]}\"" \
        --set run.kernel_items="\"$it\"" -q -o "$run" >>"$log" 2>&1
      echo "jacket $ICEDEM_PERF_JACKET s closing $c items $it: status $? after $SECONDS s" >>"$log"
      cp "$run/summary.json" "$out/jacket_$c$(sfx "$it").json" 2>/dev/null
    done
  done
fi
ncuParts=${ICEDEM_PERF_NCU:-all}
ncuEngines=(${ICEDEM_PERF_NCU_ENGINES:-icedem})
if [ "$ncuParts" != 0 ] && command -v ncu >/dev/null 2>&1; then
  for e in "${ncuEngines[@]}"; do
    pre=
    [ "$e" = icedem ] || pre=${e}_
    for c in "${closings[@]}"; do
      for it in "${items[@]}"; do
        [ "$(left)" -gt 130 ] || { echo "ncu $e closing $c items $it: no time left" >>"$log"; continue; }
        # The launches of the 200 warm-up steps skipped (3 kernels a step, 2 with the drift fused):
        # then 12 steps of the warm-up's end.
        per=3
        [ "${drifts[0]}" = fused ] && per=2
        timeout 60 ncu --clock-control none --launch-skip $((200 * per)) --launch-count $((12 * per)) \
          --metrics gpu__time_duration.sum,sm__cycles_active.max,sm__cycles_active.avg,sm__cycles_active.min,gpc__cycles_elapsed.max \
          ./"$e" bench --particles 1e4 --warmup 200 --steps 10 --items "$it" --closing "$c" --drift "${drifts[0]}" \
          -o /tmp/device_perf_ncu >"$out/ncu_durations_$pre$c$(sfx "$it").txt" 2>&1
        [ "$ncuParts" = durations ] || timeout 60 ncu --clock-control none --section LaunchStats --section Occupancy --section SpeedOfLight \
          --section WarpStateStats --section SchedulerStats --section MemoryWorkloadAnalysis --launch-skip $((200 * per)) \
          --launch-count $per ./"$e" bench --particles 1e4 --warmup 200 --steps 10 --items "$it" --closing "$c" \
          --drift "${drifts[0]}" -o /tmp/device_perf_ncu >"$out/ncu_sections_$pre$c$(sfx "$it").txt" 2>&1
        echo "ncu $e closing $c items $it: after $SECONDS s" >>"$log"
      done
    done
  done
fi
[ -n "${ICEDEM_PERF_HSVA_ENGINES:-}" ] && engines=($ICEDEM_PERF_HSVA_ENGINES)
n=$((${#engines[@]} * ${#items[@]}))
[ "${ICEDEM_PERF_HSVA:-1}" = 0 ] && engines=()
for e in "${engines[@]}"; do
  for it in "${items[@]}"; do
    limit=$(($(left) / n - 10))
    n=$((n - 1))
    if [ "$limit" -lt 30 ]; then
      echo "HSVA 7 s with $e items $it: no time left" >>"$log"
      continue
    fi
    run=/tmp/device_perf_$e$(sfx "$it")
    rm -rf "$run"
    timeout $((limit + 20)) ./"$e" run cases/hsva/cone_v380.toml --set run.snapshot_interval=0 -q \
      --set run.closing_kernel="\"${closings[-1]}\"" --set run.drift_kernel="\"${drifts[0]}\"" \
      --set run.kernel_items="\"$it\"" --wall-limit "$limit" -o "$run" >>"$log" 2>&1
    echo "HSVA 7 s with $e items $it: status $? after $SECONDS s (wall limit $limit s)" >>"$log"
    cp "$run/summary.json" "$out/v380_$e$(sfx "$it").json" 2>/dev/null
  done
done
echo "done after $SECONDS s" >>"$log"
