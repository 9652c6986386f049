#!/usr/bin/env bash
# Installs what is missing, builds primer (Release, in build/ or $PRIMER_BUILD_DIR) and runs the
# main demo from the repository root: examples write their CSV, PNG and GIF files into the working
# directory's out/ folder. Arguments of demo.sh are passed on to the demo; without any, the VLIP
# demo also writes its animations (--animate).
# The demo is the first of these executables that the build has: vlip_primer, model_tour.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"

dir="${PRIMER_BUILD_DIR:-$PRIMER_ROOT/build}"
primer_install_packages
primer_log "build: $dir (Release)"
PRIMER_BUILD_TARGETS="vlip_primer model_tour" primer_configure_build "$dir" Release ""  # the demo only

demo=""
for name in vlip_primer model_tour; do
  if [ -x "$dir/examples/$name" ]; then
    demo="$dir/examples/$name"
    break
  fi
done
if [ -z "$demo" ]; then
  primer_log "no demo executable (vlip_primer, model_tour) in $dir/examples"
  exit 1
fi

out="$PRIMER_ROOT/out"
mkdir -p "$out"
primer_log "running $(basename "$demo")"
cd "$PRIMER_ROOT"
before="$(mktemp)"
trap 'rm -f "$before"' EXIT
args=("$@")
if [ "${#args[@]}" -eq 0 ] && [ "$(basename "$demo")" = vlip_primer ]; then
  args=(--animate)
fi
"$demo" "${args[@]+"${args[@]}"}"
echo
files="$(find "$out" -type f \( -name '*.csv' -o -name '*.png' -o -name '*.gif' \) -newer "$before" | sort)"
if [ -n "$files" ]; then
  echo "$(basename "$demo") wrote:"
  printf '%s\n' "$files" | sed 's/^/  /'
else
  echo "$(basename "$demo") wrote no CSV, PNG or GIF file into $out"
fi
