#!/usr/bin/env bash
# Batch throughput (issue 17): the same render of every study, once as `lucent render` run N
# times in sequence (each render on all cores) and once as python3 -m lucent.batch on a
# LocalCluster of WORKERS single-threaded processes. Prints both wall times and their ratio.
# Usage: bench/batch_vs_sequential.sh BUILD_DIR WORKERS STUDY...
set -euo pipefail
if (($# < 3)); then
  echo "usage: bench/batch_vs_sequential.sh BUILD_DIR WORKERS STUDY..." >&2
  exit 1
fi
build=$1 workers=$2
shift 2
for s in "$@"; do [ -e "$s" ] || { echo "batch_vs_sequential: $s: no such study" >&2; exit 2; }; done
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

start=$(date +%s.%N)
k=0
for s in "$@"; do
  "$build/bin/lucent" render "$s" -o "$work/seq-$k.png" >/dev/null 2>&1
  k=$((k + 1))
done
sequential=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { print b - a }')

start=$(date +%s.%N)
PYTHONPATH=$build/python /usr/bin/python3 -m lucent.batch render "$@" -o "$work/batch" \
  --workers "$workers" >/dev/null 2>&1
batch=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { print b - a }')

awk -v n="$#" -v s="$sequential" -v w="$workers" -v b="$batch" 'BEGIN {
  printf "studies %d  sequential %.2f s  batch (%d workers) %.2f s  sequential / batch %.2f\n", n, s, w, b, s / b }'
