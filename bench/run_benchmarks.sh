#!/bin/sh
# Runs the conversion benchmarks of docs/performance.md.
#   bench/run_benchmarks.sh [BUILD_DIR] [SCRATCH_DIR] [MIN_MB]
# BUILD_DIR defaults to build/release, SCRATCH_DIR to /tmp/railval_bench
# (needs ~8x MIN_MB of free space at the peak, the 4x RSS record and its
# output; removed afterwards), MIN_MB to 200.
# Uses `railval convert` for the memory figures when it is built, and the
# Debian python3-pandas for the pandas/numpy comparison when it is installed.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-build/release}
scratch=${2:-/tmp/railval_bench}
min_mb=${3:-200}
bench="$build/bench/convert_throughput"
[ -x "$bench" ] || { echo "run_benchmarks: $bench not built" >&2; exit 1; }
set -- --scratch "$scratch" --min-mb "$min_mb" --repeats 5
[ -x "$build/apps/railval" ] && set -- "$@" --railval "$build/apps/railval"
/usr/bin/python3 -c 'import pandas, numpy' 2>/dev/null && set -- "$@" --pandas "$here/pandas_convert.py"
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
echo "load before: $(cut -d' ' -f1-3 /proc/loadavg)"
"$bench" "$@"
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
rm -rf "$scratch"
