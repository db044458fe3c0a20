#!/bin/bash
# Viewer frame time, side by side: runs each given mecanum-mrac binary (e.g. a build of the previous commit and
# of this one, or a wrapper script that sets MECANUM_FULL_REPAINT=1) alternately for ROUNDS rounds of FRAMES
# frames and prints each run's median and 90th-percentile frame time. One warm-up run comes first and is not
# reported: the first run after the machine sat idle is consistently slower.
# Needs a display (e.g. `Xvfb :99 -screen 0 1920x1080x24 & export DISPLAY=:99`).
#
#   benches/viewer_frame_time.sh OLD_BINARY NEW_BINARY [-- extra view arguments]
set -euo pipefail
if [ $# -lt 1 ]; then
  echo "usage: $0 BINARY [BINARY ...] [-- VIEW_ARGS ...]" >&2
  exit 2
fi
binaries=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do binaries+=("$1"); shift; done
[ $# -gt 0 ] && shift
rounds=${ROUNDS:-3}
frames=${FRAMES:-300}
timeout 300 "${binaries[0]}" view --exit-after-frames "$frames" "$@" > /dev/null 2>&1 || true
for round in $(seq "$rounds"); do
  for binary in "${binaries[@]}"; do
    line=$(timeout 300 "$binary" view --exit-after-frames "$frames" "$@" 2>&1 | tail -1)
    echo "round $round | $binary $* | $line"
  done
done
