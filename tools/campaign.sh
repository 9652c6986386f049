#!/usr/bin/env bash
# The robustness campaign (docs/robustness.md): builds primer_campaign (Release, in build/ or
# $PRIMER_BUILD_DIR), runs the family of both robots with every method on all cores, writes the
# JSON lines, a CSV, the plots and the summary into OUT_DIR (default out/campaign).
#   tools/campaign.sh [--quick] [--docs] [OUT_DIR] [-- primer_campaign options]
#     --quick   20 cases per model, no NMPC (under two minutes)
#     --docs    also copy the plots into docs/img/ and the summary to docs/campaign_summary.txt
#               (how docs/robustness.md is regenerated: tools/campaign.sh --docs)
# primer_campaign --help lists its own options (--cases, --seed, --shard K/N, --methods, --mu, ...).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"

quick=()
docs=0
out="$PRIMER_ROOT/out/campaign"
extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) quick=(--quick) ;;
    --docs) docs=1 ;;
    --) shift; extra=("$@"); break ;;
    -h|--help) sed -n '2,9p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) primer_log "unknown argument '$1' (try --help)"; exit 2 ;;
    *) out="$1" ;;
  esac
  shift
done

dir="${PRIMER_BUILD_DIR:-$PRIMER_ROOT/build}"
primer_install_packages
PRIMER_BUILD_TARGETS="primer_campaign" primer_configure_build "$dir" Release ""
mkdir -p "$out"
primer_log "host: $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
start=$(date +%s)
"$dir/examples/primer_campaign" "${quick[@]}" --out "$out/campaign.jsonl" "${extra[@]}" | tee "$out/summary.txt"
primer_log "campaign took $(( $(date +%s) - start )) s"
"$dir/examples/primer_campaign" --csv "$out/campaign.jsonl" "$out/campaign.csv"
python3 "$PRIMER_ROOT/tools/plot_campaign.py" "$out/campaign.jsonl" "$out"
if [ "$docs" = 1 ]; then
  cp "$out"/campaign_*.png "$PRIMER_ROOT/docs/img/"
  cp "$out/summary.txt" "$PRIMER_ROOT/docs/campaign_summary.txt"
  primer_log "copied the plots into docs/img/ and the summary into docs/campaign_summary.txt"
fi
echo "campaign files in $out: campaign.jsonl campaign.csv summary.txt campaign_*.png"
