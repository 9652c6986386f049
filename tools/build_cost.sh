#!/usr/bin/env bash
# What the README's controller example costs to build alone, header-only and against the compiled
# library (README, "Build"; docs/architecture.md, "Two ways to link"): CPU seconds and peak memory
# of g++ -std=c++17 -O3 -DNDEBUG, measured with /usr/bin/time -v, and what building
# libprimer_compiled itself costs once.
#   tools/build_cost.sh        the example (extracted from README.md) in both modes, and the library
#   tools/build_cost.sh FILE   the same for FILE instead of the README's example
# Scratch files in $PRIMER_COST_DIR (default build-cost/).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
[ "${1:-}" = -h ] || [ "${1:-}" = --help ] && { awk 'NR > 1 && !/^#/ { exit } NR > 1 { sub(/^# ?/, ""); print }' "${BASH_SOURCE[0]}"; exit 0; }

PRIMER_PACKAGES+=(time)
primer_install_packages
dir="${PRIMER_COST_DIR:-$PRIMER_ROOT/build-cost}"
mkdir -p "$dir"
src="${1:-$dir/readme_example.cpp}"
if [ $# -eq 0 ]; then  # the README's example, as tests/consumer_test.cmake extracts it
  awk '/^```cpp$/ { on = 1; next } on && /^```$/ { exit } on' "$PRIMER_ROOT/README.md" > "$src"
  grep -q '#include <primer/' "$src" || { primer_log "no controller example in README.md"; exit 1; }
fi
[ -f "$src" ] || { primer_log "$src: no such file"; exit 2; }

flags=(-std=c++17 -O3 -DNDEBUG -I"$PRIMER_ROOT/include" -I/usr/include/eigen3 -I/usr/include/urdfdom
       -DPRIMER_MODEL_DIR="\"$PRIMER_ROOT/models\"")
measure() {  # measure LABEL COMMAND...: one line "LABEL: S s of CPU, M MB peak"
  local log="$dir/time.log"
  /usr/bin/time -v "${@:2}" 2> "$log" >/dev/null || { cat "$log" >&2; exit 1; }
  awk -v label="$1" -F': ' '/User time/ { u = $2 } /System time/ { s = $2 }
    /Maximum resident/ { m = $2 } END { printf "%s: %.1f s of CPU, %.0f MB peak\n", label, u + s, m / 1024 }' "$log"
}

echo "Machine: $(lscpu | sed -n 's/^Model name:[[:space:]]*//p' | head -1), $(nproc) cores; $(g++ --version | head -1); $(date -u +%Y-%m-%d)"
measure "libprimer_compiled (once)" g++ "${flags[@]}" -fPIC -c "$PRIMER_ROOT/src/primer.cpp" -o "$dir/primer.o"
ar rcs "$dir/libprimer_compiled.a" "$dir/primer.o"
libs=(-lurdfdom_model -lconsole_bridge -ltinyxml)
measure "$(basename "$src"), header-only (primer::primer)" g++ "${flags[@]}" "$src" -o "$dir/header_only" "${libs[@]}"
measure "$(basename "$src"), compiled (primer::compiled)" g++ "${flags[@]}" -DPRIMER_COMPILED "$src" -o "$dir/compiled" \
  "$dir/libprimer_compiled.a" "${libs[@]}"
# Both programs must print the same.
diff <("$dir/header_only") <("$dir/compiled") >/dev/null || { primer_log "the two builds print different results"; exit 1; }
echo "both builds print the same"
