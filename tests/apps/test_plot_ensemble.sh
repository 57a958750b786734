#!/bin/sh
# apps/plot_ensemble.py: draws the reference ensemble (PNG and PDF), and a missing input gives one
# "error:" line and exit code 1.  Usage: test_plot_ensemble.sh PYTHON SCRIPT ENSEMBLE_DIR
set -e
py=$1 script=$2 d=$3
"$py" "$script" "$d/serial.h5" -o "$d/plot"
test -s "$d/plot.png"
test -s "$d/plot.pdf"
rc=0
"$py" "$script" "$d/missing.h5" -o "$d/x" 2> "$d/plot.err" || rc=$?
test "$rc" -eq 1
grep -q '^error: no such file' "$d/plot.err"
test "$(wc -l < "$d/plot.err")" -eq 1
