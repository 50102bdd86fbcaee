#!/usr/bin/env bash
# Prints the README's file sizes, measured: the Euler sweep's 120-frame animation in each
# format the binary writes alone, and the vector and PNG stills of the five Euler and dynamics
# presets at their start, middle and end. The README's size table and figures are what this
# prints (the times beside them are quoted with their machine: they are not measured here).
#   docs/sizes.sh            print the two tables
#   docs/sizes.sh --write    put them in README.md between its `sizes` markers
# Run after `cargo build` (or with ROTVIZ_BIN naming a binary); needs python3.
set -euo pipefail
cd "$(dirname "$0")/.."
R=${ROTVIZ_BIN:-target/debug/rotviz}
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT

mb() { python3 -c "import sys; print(f'{int(sys.argv[1]) / 1e6:.2f} MB')" "$1"; }
bytes() { du -sb --apparent-size "$1" | cut -f1; }

tables() {
  echo "| output (Euler sweep, 120 frames at 1280×720) | size |"
  echo "| --- | --- |"
  "$R" render --preset euler-sweep --frames 120 --out "$scratch/frames" --quiet
  echo "| PNG sequence (folder, manifest included) | $(mb "$(bytes "$scratch/frames")") |"
  for ext in apng gif mp4; do
    "$R" render --preset euler-sweep --frames 120 --out "$scratch/sweep.$ext" --quiet
    echo "| \`.$ext\` | $(mb "$(bytes "$scratch/sweep.$ext")") |"
  done
  echo
  echo "| still at 1280×720 | t = 0 | middle | end |"
  echo "| --- | --- | --- | --- |"
  for ext in svg pdf png; do
    for preset in euler-sweep euler-theorem ex14-symmetric-box tennis-racket heavy-top; do
      duration=$(python3 -c "import tomllib,sys; print(tomllib.load(open(sys.argv[1],'rb'))['motion']['duration'])" "scenes/$preset.toml")
      row="| \`$preset\` .$ext |"
      for t in 0 "$(python3 -c "print($duration / 2)")" "$duration"; do
        "$R" render --preset "$preset" --still "$t" --out "$scratch/still.$ext" --quiet
        row="$row $(python3 -c "import sys; print(f'{int(sys.argv[1]) / 1e3:.1f} KB')" "$(bytes "$scratch/still.$ext")") |"
      done
      echo "$row"
    done
  done
}

if [ "${1:-}" = "--write" ]; then
  tables > "$scratch/tables.md"
  python3 - "$scratch/tables.md" <<'EOF'
import re, sys
tables = open(sys.argv[1]).read()
readme = open("README.md").read()
start, end = "<!-- sizes: docs/sizes.sh -->\n", "<!-- /sizes -->"
pattern = re.compile(re.escape(start) + ".*?" + re.escape(end), re.S)
if not pattern.search(readme):
    sys.exit("README.md has no sizes markers")
open("README.md", "w").write(pattern.sub(lambda _: start + tables + end, readme))
EOF
else
  tables
fi
