#!/usr/bin/env bash
# Snapshot what a wearwork binary writes for the shipped studies and fixtures, with the
# lines that name the run's date, wall time or thread count masked, so that two builds
# can be compared byte for byte:
#
#   scripts/snapshot-outputs.sh OLD_BINARY /tmp/before
#   scripts/snapshot-outputs.sh target/release/wearwork /tmp/after
#   diff -r /tmp/before /tmp/after && echo identical
#
# Covers `run` (samples.csv, summary.json, index.html, study.yaml) of the paper study at
# its own sample count and of every other study and fixture at a few samples, `report`
# re-rendered from a folder, `merge` of two shards, and the text of `check`, `modes`,
# `simulate` and `regress`.
set -uo pipefail
bin=$(realpath "$1")
out=$2
root=$(cd "$(dirname "$0")/.." && pwd)
rm -rf "$out"
mkdir -p "$out"
cd "$root"

mask() { # files in a run folder whose lines carry the date, wall time or threads
  local d=$1
  # the run's provenance and every drift stage's (drift/<case>/stage-NN/)
  find "$d" -name provenance.json -delete
  find "$d" -name index.html -o -name '*.html' | while read -r f; do
    sed -i -E \
      -e 's/[0-9]{4}-[0-9]{2}-[0-9]{2} [0-9]{2}:[0-9]{2}:[0-9]{2} UTC/DATE/g' \
      -e 's#(threads / wall time</th><td class="l">)[^<]*#\1MASKED#' \
      -e 's#(run history</th><td class="l">)[^<]*#\1MASKED#' \
      -e 's#git [0-9a-f]{7,40} \((clean|dirty|unknown)\)#git MASKED#' "$f"
  done
}

run() { # name, then the arguments of `wearwork run`
  local name=$1
  shift
  "$bin" run "$@" --threads 2 --out "$out/$name" >"$out/$name.stdout" 2>"$out/$name.stderr"
  echo "exit $?" >>"$out/$name.stdout"
  sed -i -E 's/in [0-9.]+ s on [0-9]+ threads?/in T on N threads/' "$out/$name.stdout"
  [ -d "$out/$name" ] && mask "$out/$name"
}

run paper
for s in studies/*.yaml tests/fixtures/*.yaml tests/fixtures/report/*.yaml tests/fixtures/expect/expect.yaml tests/fixtures/expect/sweep.yaml; do
  n=$(echo "$s" | tr '/' '_' | sed 's/\.yaml$//')
  run "$n" "$s" --samples 12
done
run regularized studies/delaune2000.yaml --samples 16 --set friction.model=regularized --set mu=0.2

# report re-rendered from a saved folder
cp -r "$out/paper" "$out/paper-rerendered"
"$bin" report "$out/paper-rerendered" >/dev/null 2>&1
mask "$out/paper-rerendered"

# two shards merged
for i in 0 1; do
  "$bin" run --samples 24 --shard "$i/2" --threads 1 --out "$out/shard$i" >/dev/null 2>&1
done
"$bin" merge "$out/shard0" "$out/shard1" --out "$out/merged" >"$out/merged.stdout" 2>&1
mask "$out/merged"
rm -rf "$out/shard0" "$out/shard1"

# text commands
{
  "$bin" check 2>&1
  for s in studies/*.yaml; do "$bin" check "$s" 2>&1; done
  "$bin" modes 2>&1
  "$bin" modes studies/rig_beam.yaml --json 2>&1
  "$bin" simulate --case case2 --set mu=0.18 2>&1
  "$bin" simulate --case case1 --json 2>&1
  "$bin" regress "$out/paper" 2>&1
  echo "regress exit $?"
} >"$out/commands.txt"
# the output folder's own path, where a command prints it
grep -rlF "$out" "$out" | while read -r f; do sed -i "s#$out#OUT#g" "$f"; done
echo "snapshot in $out"
