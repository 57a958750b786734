#!/bin/sh
# `phigamma map` killed (SIGKILL, no clean-up) once a few columns are saved and then resumed writes
# the same file as an uninterrupted run (issue 5: an interrupted map can be resumed): every group,
# dataset and attribute compared by compare_h5.py, the run's date, command line and git hash aside.
# Usage: test_map_resume.sh PHIGAMMA PYTHON COMPARE_PY CONFIG DIR. Exit 77 (skip) without h5py.
set -u
bin=$1 py=$2 compare=$3 config=$4 dir=$5
"$py" -c "import h5py, numpy" 2>/dev/null || { echo "no h5py: skipped"; exit 77; }
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$dir" && mkdir -p "$dir" || fail "cannot make $dir"

"$bin" map "$config" -o "$dir/whole.h5" --fresh > "$dir/whole.out" 2> "$dir/whole.err" || fail "the uninterrupted run failed: $(cat "$dir/whole.err")"

# The columns take ~25 ms each: on a busy machine the run can finish between two looks at its
# checkpoints. It runs at the lowest priority, and is tried again (fresh) if it was not caught.
saved() { ls "$dir/killed.h5.partial" 2>/dev/null | grep -c '^column_[0-9]*\.h5$'; }
rc=0
for attempt in 1 2 3 4 5; do
  nice -n 19 "$bin" map "$config" -o "$dir/killed.h5" --fresh > "$dir/first.out" 2> "$dir/first.err" &
  pid=$!
  while [ "$(saved)" -lt 3 ] && kill -0 "$pid" 2>/dev/null; do sleep 0.005; done
  kill -9 "$pid" 2>/dev/null
  wait "$pid"
  rc=$?
  [ "$rc" -eq 137 ] && break
  echo "attempt $attempt: the run ended with $rc before it could be killed"
  rm -rf "$dir/killed.h5" "$dir/killed.h5.partial"
done
[ "$rc" -eq 137 ] || fail "the first run could not be killed before it finished (exit $rc)"
n=$(saved)
[ ! -e "$dir/killed.h5" ] || fail "the killed run left a map file"
echo "killed with $n columns saved"

"$bin" map "$config" -o "$dir/killed.h5" > "$dir/second.out" 2> "$dir/second.err" || fail "the resumed run failed: $(cat "$dir/second.err")"
grep -q "resuming from" "$dir/second.err" || fail "the second run did not resume: $(cat "$dir/second.err")"
[ ! -e "$dir/killed.h5.partial" ] || fail "the checkpoint directory was left behind"
"$py" "$compare" "$dir/whole.h5" "$dir/killed.h5" || fail "the resumed map differs from the uninterrupted one"
echo "the resumed map is the uninterrupted one"
