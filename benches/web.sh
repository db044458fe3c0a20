#!/usr/bin/env bash
# The web viewer against the native one, in one sitting: `bash benches/web.sh [SITE_DIR] [ROUNDS]`.
# Prints the .wasm's size (raw and gzip -9), then per round: time to first frame and the median frame time in
# headless Chromium on WebGL2 and WebGPU (SwiftShader; 1280x800, circle-slope after 10 simulated seconds),
# and the native viewer's median frame time on lavapipe and llvmpipe (1280x800, circle-slope from
# --start-at 10, 300 frames, vsync off). Needs the site (bash web/build.sh), `npm ci --prefix web/tests`,
# Chromium and a display (DISPLAY, e.g. Xvfb) for the native viewer. Browsers pace frames to 60 Hz: the
# page's frame time is at least 16.7 ms.
set -euo pipefail
cd "$(dirname "$0")/.."
site=${1:-target/web-site}
rounds=${2:-3}
[ -f "$site/mecanum_mrac_bg.wasm" ] || { echo "no site at $site: bash web/build.sh $site" >&2; exit 1; }
[ -n "${DISPLAY:-}" ] || { echo "no DISPLAY for the native viewer (start Xvfb)" >&2; exit 1; }
wasm="$site/mecanum_mrac_bg.wasm"
echo "wasm: $(stat -c %s "$wasm") bytes raw, $(gzip -9 -c "$wasm" | wc -c) gzipped"
port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
python3 -m http.server --bind 127.0.0.1 --directory "$site" "$port" >/dev/null 2>&1 &
server=$!
trap 'kill $server' EXIT
sleep 1
cargo build --release --quiet
for round in $(seq 1 "$rounds"); do
    node web/tests/measure.mjs "http://127.0.0.1:$port/" 1 | sed "s/^round 1/round $round/"
    for backend in vulkan gl; do
        echo "round $round native $backend: $(target/release/mecanum-mrac view -s circle-slope --size 1280x800 \
            --backend "$backend" --start-at 10 --exit-after-frames 300 | grep -o 'median frame time [0-9.]* ms')"
    done
done
