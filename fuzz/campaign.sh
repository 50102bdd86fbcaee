#!/usr/bin/env bash
# The long campaign (fuzz/README.md): each target (or those named) to a million executions
# with the limits the issue set (300 MB, 1 s an input), at most MINUTES minutes each (default
# 20), its log in target/campaign/TARGET.log. New inputs go to target/campaign/corpus/TARGET
# (the committed seeds/TARGET and corpus/TARGET are read, not written); `./campaign.sh
# --merge` then minimises the corpus and the new inputs into corpus/TARGET (libFuzzer's merge
# keeps the smallest set with all their coverage). Needs nightly and cargo-fuzz.
set -uo pipefail
cd "$(dirname "$0")"
minutes=${MINUTES:-20}
# AddressSanitizer keeps 256 MB of freed memory in quarantine by default, which alone would
# meet the 300 MB limit after a few hundred scenes; 16 MB keeps the limit about rotviz. Freed
# memory goes back to the system each second, or the allocator's caches grow towards the limit
# over a long run (the http target: 222 to 242 MB over 750 000 runs, while the service's own RSS,
# replayed uninstrumented, stays flat at 35 MB pass after pass).
export ASAN_OPTIONS=${ASAN_OPTIONS:-quarantine_size_mb=16:allocator_release_to_os_interval_ms=1000}
mkdir -p target/campaign
merge=0
[ "${1:-}" = --merge ] && { merge=1; shift; }
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(manifest diff_config mesh log scene http)
for target in "${targets[@]}"; do
  # The scene target is safe Rust through and through; under AddressSanitizer (about 3× slower)
  # a legitimate simulation (a fast heavy top: 0.4 s in release) ran past the 1 s an input has,
  # so it runs uninstrumented for memory errors, in its own build folder.
  # The http target too: under AddressSanitizer its RSS crept up with libFuzzer's bookkeeping
  # (223 to 238 MB over its first 110 000 runs, towards the limit by 10^6) while the service's
  # own stays flat (42 MB over 49 000 replays uninstrumented).
  flags=()
  case "$target" in scene | http) flags=(--sanitizer none --target-dir target/plain) ;; esac
  work=target/campaign/corpus/$target
  mkdir -p "$work"
  if [ $merge = 1 ]; then
    rm -rf "target/campaign/merged/$target" && mkdir -p "target/campaign/merged/$target"
    mkdir -p "corpus/$target"
    cargo +nightly fuzz run "${flags[@]}" "$target" "target/campaign/merged/$target" "corpus/$target" "$work" \
      -- -merge=1 -rss_limit_mb=300 -timeout=1 > "target/campaign/$target-merge.log" 2>&1 &&
      rm -rf "corpus/$target" && mv "target/campaign/merged/$target" "corpus/$target"
    echo "$target: merged, $(ls "corpus/$target" | wc -l) inputs"
    continue
  fi
  mkdir -p "corpus/$target"
  cargo +nightly fuzz run "${flags[@]}" "$target" "$work" "seeds/$target" "corpus/$target" -- -runs=1000000 \
    -rss_limit_mb=300 -timeout=1 \
    -max_total_time=$((minutes * 60)) -dict="dictionaries/$target.dict" -print_final_stats=1 \
    > "target/campaign/$target.log" 2>&1
  echo "$target: exit $? ($(grep -E '^stat::number_of_executed_units' "target/campaign/$target.log"))"
done
