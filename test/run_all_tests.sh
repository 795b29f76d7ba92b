#!/usr/bin/env bash
# `make test` after the build: the gtests and rostests (catkin's run_tests, one after another) and
# the pytest suite, as two streams side by side, then the few pytest tests that measure real time
# (marker realtime) alone, then flake8 / clang-format and one summary.
#
# The two streams run at once because each spends most of its time waiting (for a master, a bag
# playing at real time, a timeout that must expire), not computing: on a 2-core machine the whole
# run takes about as long as the longer stream. TEST_STREAMS=1 runs them one after the other.
#
# Usage (from the source tree, ROS environment sourced): test/run_all_tests.sh WORKSPACE ARTIFACTS
set -uo pipefail
ws=$1
artifacts=$2
results="$ws/build/test_results"
mkdir -p "$artifacts" "$results/rgbd_people_tracking"
start=$SECONDS

# Each stream's log, filtered to one line per result, is echoed with its name as it grows (tail
# stops once the stream's process has ended and its last lines are out).
show() {  # show NAME PID LOG PATTERN
  tail --pid="$2" -n +1 -F "$3" 2>/dev/null | grep --line-buffered -E "$4" | sed -u "s/^/$1 | /"
}

echo "gtest and rostest: log $artifacts/run_tests.log; pytest: log $artifacts/pytest.log"
: > "$artifacts/run_tests.log"
(cd "$ws" && catkin_make -j1 run_tests > "$artifacts/run_tests.log" 2>&1) &
rostests=$!
show rostest $rostests "$artifacts/run_tests.log" '^\[ *(FAILED|SKIPPED|PASSED) *\]|^\[ROSTEST\]|^\[Testcase|RESULT:' &
show_rostest=$!
if [ "${TEST_STREAMS:-2}" = 1 ]; then wait "$rostests" "$show_rostest"; fi
: > "$artifacts/pytest.log"
python -u -m pytest -q test/python -m 'not realtime' --junitxml="$results/rgbd_people_tracking/pytest.xml" \
  -p no:cacheprovider > "$artifacts/pytest.log" 2>&1 &
pytests=$!
show pytest $pytests "$artifacts/pytest.log" '\[ *[0-9]+%\]|^(FAILED|ERROR)|passed|failed' &
show_pytest=$!
wait "$rostests" "$pytests" "$show_rostest" "$show_pytest"
# The tests that count frames against real time (pytest.ini, marker realtime), with the machine to
# themselves.
python -u -m pytest -q test/python -m realtime --junitxml="$results/rgbd_people_tracking/pytest-realtime.xml" \
  -p no:cacheprovider 2>&1 | tee -a "$artifacts/pytest.log" | grep --line-buffered -E '\[ *[0-9]+%\]|passed|failed' |
  sed -u 's/^/pytest (realtime) | /'
echo "tests ran in $((SECONDS - start)) s"

lint=0
make --no-print-directory lint-only || lint=1
python test/summarize_results.py "$results" && exit $lint
