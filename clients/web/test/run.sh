#!/bin/sh
# ctest's viewer_browser_test: installs playwright-core (pinned in
# package-lock.json) into the build tree, then drives Debian's Chromium.
#   run.sh SOURCE_DIR BUILD_DIR [--bench]
set -eu
src=$1
build=$2
shift 2
modules="$build/web-test"
mkdir -p "$modules"
if ! cmp -s "$src/clients/web/test/package-lock.json" "$modules/package-lock.json" ||
   [ ! -d "$modules/node_modules/playwright-core" ]; then
  cp "$src/clients/web/test/package.json" "$src/clients/web/test/package-lock.json" "$modules/"
  if ! (cd "$modules" && npm ci --no-audit --no-fund --loglevel=error); then
    # The one thing here from outside Debian: without the registry the
    # test cannot run, and says so (ctest shows it as skipped, exit 77).
    rm -f "$modules/package-lock.json"
    echo "viewer_browser_test: SKIPPED: npm could not install playwright-core from the npm registry (see above)" >&2
    exit 77
  fi
fi
[ -x /usr/bin/chromium ] || { echo "viewer_browser_test: no /usr/bin/chromium: run tools/install-deps.sh" >&2; exit 1; }
NODE_PATH="$modules/node_modules" exec node "$src/clients/web/test/viewer_test.cjs" \
  "$build/bin/hyselamd" "$build/bin/hyselam" "$src/clients/web" "$build/web-test" "$@"
