#!/usr/bin/env bash
# Runs every fuzz target for SECONDS each (default 600), one after another on
# one core, and prints a summary line per target: time, executions, exec/s,
# and whether it stopped on a finding (kept in fuzz/artifacts/<target>/).
#
#   fuzz/run-all.sh [SECONDS] [TARGET...]
#
# Needs cargo-fuzz (`cargo install cargo-fuzz`); RUSTC_BOOTSTRAP=1 lets the
# stable toolchain accept its nightly flags. Logs go to fuzz/fuzz-<target>.log.
set -u
cd "$(dirname "$0")"
here=$(pwd)
seconds=${1:-600}
shift || true
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(scene_file obj ply gltf off hdr exr cube_faces)
export RUSTC_BOOTSTRAP=1
max_len() {
  case $1 in
    hdr|exr|cube_faces) echo 262144 ;;
    scene_file) echo 16384 ;;
    *) echo 65536 ;;
  esac
}
cargo fuzz build --sanitizer none >/dev/null 2>&1 || true
for t in "${targets[@]}"; do
  mkdir -p "corpus/$t" "artifacts/$t"
  log="fuzz-$t.log"
  start=$(date +%s)
  # Absolute paths: the targets work in a folder of their own.
  cargo fuzz run --sanitizer none "$t" "$here/corpus/$t" -- \
    -max_total_time="$seconds" -timeout=5 -rss_limit_mb=2048 \
    -max_len="$(max_len "$t")" -print_final_stats=1 >"$log" 2>&1
  rc=$?
  took=$(( $(date +%s) - start ))
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
  rate=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
  finding=$(grep -o 'Test unit written to .*' "$log" | tail -1)
  echo "$t: ${took}s, ${runs:-?} executions, ${rate:-?} exec/s, exit $rc${finding:+, $finding}"
done
