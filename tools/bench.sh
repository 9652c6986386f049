#!/usr/bin/env bash
# Builds primer_bench (Release, -DPRIMER_BUILD_BENCH=ON; packages from tools/setup.sh), runs it and
# prints Markdown tables (docs/benchmarks.md holds the latest):
#   1. every micro-benchmark: stage, model, median CPU ns over the repetitions, ratio to the primer
#      tick as the examples run it (BM_TickTabulated_<model>) of the same model;
#   2. the scenarios (one run each): violation fraction, largest violation, RMS deviation from the
#      target gait, the governor's median time per tick and its ratio to the primer's.
# Usage:
#   tools/bench.sh                 all benchmarks (micro: 5 repetitions)
#   tools/bench.sh --quick         micro-benchmarks with 3 repetitions, scenarios without NMPC
#   tools/bench.sh --no-scenarios  micro-benchmarks only
#   tools/bench.sh --instructions  instead of timings: instructions of the primer tick and of the
#                                  closed loop under callgrind (primer_instructions), which the
#                                  host's load does not move, header-only and with primer::compiled,
#                                  and of the stance dynamics (five-link, Harpy with and without loops)
#   tools/bench.sh -- ARGS         extra arguments for both primer_bench runs
# Build directory: $PRIMER_BENCH_DIR (default build-bench/); JSON results in it (micro.json,
# scenarios.json; callgrind.*.out with --instructions); CPU model and core count printed first.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"

reps=5
scenarios=1
instructions=0
scen_filter='BM_(Scenario_|ClosedLoop|Example)'
extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) reps=3; scen_filter='BM_(Scenario_(Tick|TickExact|TickRoundRobin|ScalarRG|ScalarRGRecover|Optim_SLSQP|Optim_QP|Optim_QPTuned|Unprimed)_|ClosedLoop|Example)' ;;
    --no-scenarios) scenarios=0 ;;
    --instructions) instructions=1 ;;
    --) shift; extra=("$@"); break ;;
    -h|--help) awk 'NR > 1 && !/^#/ { exit } NR > 1 { sub(/^# ?/, ""); print }' "${BASH_SOURCE[0]}"; exit 0 ;;
    *) primer_log "unknown argument '$1' (try --help)"; exit 2 ;;
  esac
  shift
done

command -v python3 >/dev/null 2>&1 || PRIMER_PACKAGES+=(python3)  # formats the tables
[ "$instructions" -eq 1 ] && PRIMER_PACKAGES+=(valgrind)           # callgrind and its header
primer_install_packages
dir="${PRIMER_BENCH_DIR:-$PRIMER_ROOT/build-bench}"
target=primer_bench
[ "$instructions" -eq 1 ] && target="primer_instructions primer_instructions_compiled"
primer_log "build: $dir (Release, $target)"
cmake -S "$PRIMER_ROOT" -B "$dir" -DCMAKE_BUILD_TYPE=Release -DPRIMER_BUILD_BENCH=ON >/dev/null
cmake --build "$dir" -j"$(nproc)" --target $target
bench="$dir/bench/primer_bench"

model="$(lscpu | sed -n 's/^Model name:[[:space:]]*//p' | head -1)"
echo "Machine: ${model:-unknown CPU}, $(nproc) cores; $(date -u +%Y-%m-%d)"
echo

if [ "$instructions" -eq 1 ]; then
  # callgrind's "Collected" count of what primer_instructions instruments (bench/instructions.cpp),
  # header-only; primer_instructions_compiled is the same program linking primer::compiled.
  count() {  # count NAME ARGS...: prints the tool's output line; the count into $ir ($binary)
    local log="$dir/callgrind.$1.log"
    out="$(valgrind --tool=callgrind --instr-atstart=no --callgrind-out-file="$dir/callgrind.$1.out" \
      "$dir/bench/${binary:-primer_instructions}" "${@:2}" 2>"$log")" || { cat "$log" >&2; exit 1; }
    ir="$(sed -n 's/.*Collected : *\([0-9]*\).*/\1/p' "$log")"
    [ -n "$ir" ] && [ "$ir" -gt 0 ] || {
      primer_log "callgrind collected nothing for $1: was primer_instructions built before valgrind" \
        "(its header valgrind/callgrind.h) was installed? Touch bench/instructions.cpp and rerun."
      exit 1
    }
  }
  echo "| tick (TickTabulated) | ticks | instructions per tick | with primer::compiled | node evaluations per tick |"
  echo "|---|---:|---:|---:|---:|"
  for m in vlip three_link five_link; do
    primer_log "callgrind: tick, $m"
    binary=primer_instructions_compiled count "tick.$m.compiled" tick "$m" 3
    compiled=$ir
    count "tick.$m" tick "$m" 3
    read -r _ _ ticks _ evals _ <<<"$out"
    echo "| $m | $ticks | $((ir / ticks)) | $((compiled / ticks)) | $(printf '%.3g' "$evals") |"
  done
  echo
  echo "| closed loop (ClosedLoopTabulated) | simulated s | instructions per 1 ms control period | with primer::compiled |"
  echo "|---|---:|---:|---:|"
  per_period() { awk -v ir="$1" -v t="$2" 'BEGIN { printf "%.0f", ir / (t * 1000) }'; }
  for m in vlip three_link five_link; do
    primer_log "callgrind: closed loop, $m"
    binary=primer_instructions_compiled count "closed_loop.$m.compiled" closed-loop "$m"
    compiled=$ir
    count "closed_loop.$m" closed-loop "$m"
    read -r _ _ sim _ <<<"$out"
    echo "| $m | $sim | $(per_period "$ir" "$sim") | $(per_period "$compiled" "$sim") |"
  done
  echo
  echo "| stance dynamics (stanceDynamics, affine in u) | calls | instructions per call |"
  echo "|---|---:|---:|"
  for m in five_link harpy_tree harpy; do
    primer_log "callgrind: stance dynamics, $m"
    count "stance.$m" stance "$m"
    read -r _ _ calls _ <<<"$out"
    echo "| $m | $calls | $((ir / calls)) |"
  done
  primer_log "callgrind: the law through the template, harpy"
  count "template.harpy" template harpy
  read -r _ _ calls _ <<<"$out"
  echo "| harpy through the VLIP template (outputs, reference, thrusters' loops, law; docs/harpy.md) | $calls | $((ir / calls)) |"
  exit 0
fi

primer_log "micro-benchmarks ($reps repetitions)"
"$bench" --benchmark_filter='-Scenario_|ClosedLoop|Example' --benchmark_repetitions="$reps" \
  --benchmark_report_aggregates_only=true --benchmark_out="$dir/micro.json" --benchmark_out_format=json \
  "${extra[@]+"${extra[@]}"}" >/dev/null
if [ "$scenarios" -eq 1 ]; then
  primer_log "scenarios (one run each)"
  "$bench" --benchmark_filter="$scen_filter" --benchmark_out="$dir/scenarios.json" \
    --benchmark_out_format=json "${extra[@]+"${extra[@]}"}" >/dev/null
fi

python3 - "$dir/micro.json" "$([ "$scenarios" -eq 1 ] && echo "$dir/scenarios.json")" <<'PY'
import json, re, sys

MODELS = ("three_link", "five_link", "vlip", "harpy_tree", "harpy")

def split(name):
    name = re.sub(r"/.*$", "", name)
    for m in MODELS:
        if name.endswith("_" + m):
            return name[3:-len(m) - 1], m
    return name[3:], ""

micro = json.load(open(sys.argv[1]))["benchmarks"]
rows = {}
for b in micro:
    if b.get("aggregate_name", "median") != "median" or b.get("error_occurred"):
        continue
    stage, model = split(b.get("run_name", b["name"]))
    scale = {"ns": 1, "us": 1e3, "ms": 1e6, "s": 1e9}[b.get("time_unit", "ns")]
    rows[(stage, model)] = b["cpu_time"] * scale
tick = {m: rows.get(("TickTabulated", m)) for m in MODELS}
print("| stage | model | median ns | ratio to primer tick |")
print("|---|---|---:|---:|")
order = {m: i for i, m in enumerate(("vlip", "three_link", "five_link", "harpy_tree", "harpy"))}
for (stage, model), ns in sorted(rows.items(), key=lambda kv: (order.get(kv[0][1], 9), kv[0][0])):
    t = tick.get(model)
    ratio = f"{ns / t:.3g}" if t else ""
    print(f"| {stage} | {model} | {ns:.0f} | {ratio} |")

if len(sys.argv) > 2 and sys.argv[2]:
    scen = json.load(open(sys.argv[2]))["benchmarks"]
    print()
    print("| scenario | model | violation fraction | max violation | RMS deviation | governor median ns | "
          "ratio to primer | sim s / wall s |")
    print("|---|---|---:|---:|---:|---:|---:|---:|")
    srows = []
    for b in scen:
        stage, model = split(b["name"])
        srows.append((stage, model, b))
    prim = {m: b.get("gov_median_ns") for s, m, b in srows if s == "Scenario_Tick"}
    for stage, model, b in sorted(srows, key=lambda r: (order.get(r[1], 9), r[0])):
        if b.get("error_occurred"):
            print(f"| {stage} | {model} | error: {b.get('error_message', '')} | | | | | |")
            continue
        g = b.get("gov_median_ns")
        p = prim.get(model)
        ratio = f"{g / p:.3g}" if g and p else ""
        def f(key, fmt):
            v = b.get(key)
            return format(v, fmt) if v is not None else ""
        print(f"| {stage} | {model} | {f('violation_fraction', '.4f')} | {f('max_violation', '.4g')} | "
              f"{f('rms_deviation', '.4g')} | {f('gov_median_ns', '.0f')} | {ratio} | {f('sim_s_per_wall_s', '.3g')} |")
PY
