#!/usr/bin/env bash
# Does a change leave the behaviour alone? Records what every example prints and every run of the
# four quick campaigns (pinned and DART, both models), or compares them with such a record.
#   tools/behaviour.sh record FILE   build the examples in build/ (or $PRIMER_BUILD_DIR), run, write FILE
#   tools/behaviour.sh check FILE    the same, then compare with FILE: exit 1 on a difference
# Use: `record` on the commit before a restructuring, `check` after it. Numbers are compared as
# printed: a difference of one unit in the last printed digit is rounding (listed, not a failure),
# any other difference fails. Timings (wall time, tick times, progress) are left out.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
[ $# -eq 2 ] && { [ "$1" = record ] || [ "$1" = check ]; } ||
  { echo "usage: tools/behaviour.sh record|check FILE" >&2; exit 2; }
action=$1
file=$(realpath -m "$2")
if [ "$action" = check ] && [ ! -f "$file" ]; then
  echo "tools/behaviour.sh: no record $file (make one with: tools/behaviour.sh record $2)" >&2; exit 2
fi
dir="${PRIMER_BUILD_DIR:-$PRIMER_ROOT/build}"
examples=(model_tour vlip_primer three_link_walk five_link_walk five_link_primer five_link_kicks
          dart_five_link_primer dart_vlip_primer)
PRIMER_BUILD_TARGETS="${examples[*]} primer_campaign"
export PRIMER_BUILD_TARGETS
primer_install_packages
primer_configure_build "$dir" Release ""
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
record="$work/record.txt"
for ex in "${examples[@]}"; do
  primer_log "behaviour: $ex"
  echo "== example $ex" >> "$record"
  (cd "$work" && "$dir/examples/$ex" "$work/out" 2>&1 | grep -v -E "wall|elapsed|ms per|us per|ns per|per tick|written|wrote|\.(csv|png|gif|mp4)" || true) >> "$record"
done
for plant in pinned dart; do
  for model in five_link vlip; do
    primer_log "behaviour: campaign --quick --model $model --plant $plant"
    "$dir/examples/primer_campaign" --quick --model "$model" --plant "$plant" --out "$work/c.jsonl" > /dev/null 2>&1
    echo "== campaign $model $plant" >> "$record"
    python3 - "$work/c.jsonl" >> "$record" <<'PY'
import json, sys
timing = {"tick_median_ns", "tick_p99_ns", "wall_s"}
runs = [json.loads(line) for line in open(sys.argv[1])]  # in the order the threads finished
for r in sorted(runs, key=lambda r: (r["case"], r["method"])):
    print(" ".join(f"{k}={v}" for k, v in r.items() if k not in timing))
PY
  done
done
sed -i "s#$PRIMER_ROOT#<root>#g; s#$work#<out>#g" "$record"  # the checkout's and the run's folders
if [ "$action" = record ]; then
  cp "$record" "$file"
  primer_log "behaviour: recorded $(grep -c . "$file") lines into $file"
  exit 0
fi
python3 - "$file" "$record" <<'PY'
import re, sys
number = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")
def split(line):
    return number.split(line), number.findall(line)
def ulp(text):  # one unit of the last printed digit
    mant, _, exp = text.lower().partition("e")
    dec = len(mant.split(".")[1]) if "." in mant else 0
    return 10.0 ** (-dec + (int(exp) if exp else 0))
old, new = open(sys.argv[1]).read().splitlines(), open(sys.argv[2]).read().splitlines()
if len(old) != len(new):
    print(f"behaviour: {len(old)} lines recorded, {len(new)} now")
section, failed, rounded = "", 0, 0
for a, b in zip(old, new):
    if a.startswith("== "):
        section = a[3:]
    if a == b:
        continue
    (ta, na), (tb, nb) = split(a), split(b)
    same_words = ta == tb and len(na) == len(nb)
    near = same_words and all(abs(float(x) - float(y)) <= 1.0001 * max(ulp(x), ulp(y)) for x, y in zip(na, nb))
    tag = "rounding" if near else "DIFFERENT"
    rounded += near
    failed += not near
    print(f"[{section}] {tag}\n  was: {a}\n  now: {b}")
failed += len(old) != len(new)
print(f"behaviour: {len(new)} lines, {rounded} differ by rounding, {failed} differ")
sys.exit(1 if failed else 0)
PY
