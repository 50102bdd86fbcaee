#!/usr/bin/env bash
# Re-makes the README's pictures from the presets and examples at the instants the README
# describes (the golden cases' instants where it has no word of its own). Run from anywhere,
# after `cargo build`; look at what changed (`git diff --stat docs/images`) before committing.
set -euo pipefail
cd "$(dirname "$0")/../.."
R=${ROTVIZ_BIN:-target/debug/rotviz}
out=docs/images
still() { "$R" render "$@" --quiet; }
for pt in "euler-sweep 3" "euler-theorem 2.9" "ex14-symmetric-box 7.5" "tennis-racket 5" \
  "heavy-top 4" "poinsot 6" "body-space-cones 3" "body-space-cones-oblate 3" "spinor-turn 4" \
  "rotating-frame 6" "finite-rotations-do-not-commute 6" "dzhanibekov 2.3" "book-toss 4" \
  "gyroscope 6" "satellite-spin-up 5" "kovalevskaya-top 4.3" "gimbal-lock 3.9" \
  "aircraft-gimbal 5.9" "gyroscope-in-gimbals 3"; do
  set -- $pt
  still --preset "$1" --still "$2" --size 480x270 --out "$out/$1.png"
done
still --preset euler-sweep --still 3 --out "$out/euler-sweep.svg"
still --preset euler-sweep --still 3 --size 960x540 --out "$out/euler-sweep-large.png"
still --preset tennis-racket --still 4.2 --size 960x540 --out "$out/panels.png"
still --preset dzhanibekov --sheet 4x1 --size 480x270 --out "$out/dzhanibekov-sheet.png"
still examples/l-bracket/l-bracket.toml --still 2.5 --size 480x270 --out "$out/l-bracket.png"
still examples/omega-components.toml --still 2.9 --size 480x270 --out "$out/omega-components.png"
still examples/annotations.toml --still 5 --size 480x270 --out "$out/annotations.png"
still examples/math-labels.toml --still 2 --size 960x540 --out "$out/math-labels.png"
still examples/recorded/flip.toml --still 2.8 --size 480x270 --out "$out/recorded-flip.png"
# The themes on the Euler sweep as first drawn (its own view left out), at its end.
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
for theme in dark print; do
  { sed '/^\[figure\]/,$d' scenes/euler-sweep.toml; printf '\n[figure.style]\ntheme = "%s"\n' "$theme"; } \
    > "$scratch/theme-$theme.toml"
  still "$scratch/theme-$theme.toml" --still 3.99 --size 480x270 --out "$out/theme-$theme.png"
done
# The interactive page as headless Chromium shows it, made by the browser test (needs chromium).
if command -v chromium >/dev/null; then
  cargo test -q --test tests -- browser::an_html_page_is_one_file >/dev/null
  cp target/browser-page.png "$out/browser.png"
fi
# The Beamer deck of docs/latex/deck.tex as poppler shows it (needs pdflatex with animate.sty,
# and pdftoppm).
if command -v pdflatex >/dev/null && command -v pdftoppm >/dev/null; then
  deck=$(mktemp -d)
  "$R" render --preset euler-sweep --frames 24 --poster 2.1 --controls --width 10cm --out "$deck/sweep.tex" --quiet
  "$R" render --preset euler-sweep --steps 0,1.5,3 --width 10cm --out "$deck/steps.tex" --quiet
  cp docs/latex/deck.tex "$deck/"
  (cd "$deck" && pdflatex -interaction=nonstopmode deck.tex >/dev/null && pdflatex -interaction=nonstopmode deck.tex >/dev/null)
  pdftoppm -f 1 -l 1 -scale-to-x 480 -scale-to-y -1 -png -singlefile "$deck/deck.pdf" "$out/beamer-animation"
  rm -rf "$deck"
fi
