#!/bin/sh
# Instructions per call of one kernel of model_evaluation_bench, by callgrind: the difference of
# two runs (1000 and 11000 calls) divided by 10000, so that loading the plugins and setting up
# cancel. Instruction counts do not depend on the machine's load (wall times on a shared
# machine do), so ratios between kernels are best taken from them.
# Usage: bench/callgrind_per_call.sh BUILD_DIR KERNEL...   (kernels: model_evaluation_bench --list)
set -eu
build=$1
shift
bench="$build/bench/model_evaluation_bench"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
count() {  # count KERNEL CALLS: instructions of the whole run
  valgrind --tool=callgrind --callgrind-out-file="$work/out" "$bench" --kernel "$1" --calls "$2" > /dev/null 2> "$work/log"
  sed -n 's/.*Collected : \([0-9]*\).*/\1/p' "$work/log"
}
for kernel in "$@"; do
  short=$(count "$kernel" 1000)
  long=$(count "$kernel" 11000)
  echo "$kernel $(( (long - short) / 10000 )) instructions per call"
done
