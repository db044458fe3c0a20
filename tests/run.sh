#!/usr/bin/env bash
# Every test CI runs, after the packages README's test command installs: the page (web/build.sh, then
# playwright-core for tests/web.rs), `cargo test` under Xvfb, then the Python package's tests
# (python/test.sh). The page is built while the test binaries and the Python package are: each build has
# long stretches on one core (the page's link-time optimisation, each test binary's link), which the other
# fills. The tests run after every build has finished, on an otherwise idle machine.
#   bash tests/run.sh [CARGO_TEST_ARGS...]
set -euo pipefail
cd "$(dirname "$0")/.."

web_log=$(mktemp)
# In a process group of its own (job control on), so that stopping this script stops the whole build.
set -m
bash web/build.sh target/web-site > "$web_log" 2>&1 &
web=$!
set +m
trap 'kill -- -"$web" 2>/dev/null || true; rm -f "$web_log"' EXIT
trap 'exit 130' INT TERM

cargo test --no-run --quiet
bash python/test.sh --build-only
if ! wait "$web"; then
    cat "$web_log" >&2
    echo "error: bash web/build.sh target/web-site failed (its output is above)" >&2
    exit 1
fi
tail -n 1 "$web_log"

npm ci --prefix web/tests
xvfb-run -a -s "-screen 0 1920x1080x24" cargo test "$@"
bash python/test.sh --tests-only
