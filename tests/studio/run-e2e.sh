#!/usr/bin/env bash
# The studio's end-to-end tests: starts `spatialcot studio` on a free port, runs the Playwright
# specs of this folder in Debian's Chromium against it, stops the server, exits with Playwright's code.
#
#   tests/studio/run-e2e.sh build/bin/spatialcot [--screenshots DIR] [playwright test arguments...]
#
# --screenshots DIR writes studio-table.png, studio-house.png and studio-solvers.png there (the
# pictures of docs/studio.md: --screenshots docs/images). STUDIO_WEB_ROOT=apps/studio/web serves the
# page from disk instead of the files compiled into the binary (front-end work without a rebuild).
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(cd "$here/../.." && pwd)
if [[ $# -lt 1 ]]; then
  echo "usage: $0 path/to/spatialcot [--screenshots DIR] [playwright arguments...]" >&2
  exit 2
fi
bin=$(realpath "$1")
shift
if [[ "${1:-}" == "--screenshots" ]]; then
  mkdir -p "$2"
  export STUDIO_SCREENSHOTS=$(realpath "$2")
  shift 2
fi

web_root=""
[[ -n "${STUDIO_WEB_ROOT:-}" ]] && web_root=$(realpath "$STUDIO_WEB_ROOT")

[[ -x "$bin" ]] || { echo "run-e2e: $bin is not an executable" >&2; exit 2; }
chromium=${STUDIO_CHROMIUM:-/usr/bin/chromium}
[[ -x "$chromium" ]] || { echo "run-e2e: no Chromium at $chromium (Debian: apt-get install chromium)" >&2; exit 1; }
command -v npm >/dev/null || { echo "run-e2e: npm is missing (Debian: apt-get install npm)" >&2; exit 1; }

cd "$here"
if [[ ! -d node_modules/@playwright/test ]]; then
  echo "run-e2e: npm ci (@playwright/test, the browser is the system's Chromium)"
  PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund --loglevel=error
fi

work=$(mktemp -d "${TMPDIR:-/tmp}/studio-e2e.XXXXXX")
log="$work/studio.log"
args=(studio --port 0 --data "$repo/data")
[[ -n "$web_root" ]] && args+=(--web-root "$web_root")
"$bin" "${args[@]}" >"$log" 2>&1 &
server=$!
cleanup() {
  kill "$server" 2>/dev/null || true
  wait "$server" 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT

# The server prints "studio: http://127.0.0.1:PORT/" on its first line.
url=""
for _ in $(seq 1 300); do
  if ! kill -0 "$server" 2>/dev/null; then
    echo "run-e2e: the studio exited before it listened:" >&2
    cat "$log" >&2
    exit 1
  fi
  url=$(head -n 1 "$log" | sed -n 's#^studio: \(http://[^ ]*\)$#\1#p')
  [[ -n "$url" ]] && break
  sleep 0.1
done
if [[ -z "$url" ]]; then
  echo "run-e2e: no 'studio: http://...' line from the server after 30 s:" >&2
  cat "$log" >&2
  exit 1
fi
echo "run-e2e: studio at $url"

export STUDIO_URL=$url
export PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1
set +e
npx --no-install playwright test "$@"
rc=$?
set -e
if [[ $rc -ne 0 ]]; then
  echo "run-e2e: playwright exited $rc; the server's log:" >&2
  tail -n 50 "$log" >&2
fi
exit $rc
