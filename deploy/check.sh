#!/bin/sh
# Checks deploy/ as ctest runs it: the systemd unit (verify, and its
# exposure score from `systemd-analyze security`), the example
# configuration and tokens file (hyselamd starts with them), and the Debian
# package (`cpack`, then lintian: no errors).
#   deploy/check.sh SOURCE_DIR BUILD_DIR
set -eu
src=$1
build=$2
work=$(mktemp -d)
trap '[ "$pid" -gt 0 ] && kill "$pid" 2>/dev/null; rm -rf "$work"' EXIT
pid=0

missing() { echo "SKIPPED PART: $1 is not installed (tools/install-deps.sh installs it)"; }

# The unit, with ExecStart pointing at this build's daemon.
if command -v systemd-analyze >/dev/null; then
  sed "s|/usr/bin/hyselamd|$build/bin/hyselamd|" "$src/deploy/hyselamd.service" \
    > "$work/hyselamd.service"
  systemd-analyze verify "$work/hyselamd.service"
  score=$(systemd-analyze security --offline=true "$work/hyselamd.service" 2>/dev/null |
          sed -n 's/.*Overall exposure level for hyselamd.service: \([0-9.]*\).*/\1/p')
  echo "systemd-analyze security: exposure $score (0 best, 10 worst; goal <= 2.0)"
  awk -v s="$score" 'BEGIN { exit !(s != "" && s <= 2.0) }'
  sed "s|/usr/bin/hyselam-xmpp|$build/bin/hyselam-xmpp|" "$src/deploy/hyselam-xmpp.service" \
    > "$work/hyselam-xmpp.service"
  systemd-analyze verify "$work/hyselam-xmpp.service"
else
  missing systemd-analyze
fi

# The example configuration and tokens file are accepted.
"$build/bin/hyselamd" --config "$src/deploy/hyselamd.conf" --listen 127.0.0.1:0 \
  --db "$work/h.db" --tokens "$src/deploy/tokens.example" --port-file "$work/port" \
  > "$work/log" 2>&1 &
pid=$!
for _ in $(seq 100); do
  [ -s "$work/port" ] && break
  kill -0 "$pid" 2>/dev/null || { cat "$work/log"; exit 1; }
  sleep 0.1
done
[ -s "$work/port" ] || { echo "hyselamd did not start"; cat "$work/log"; exit 1; }
kill -TERM "$pid"
wait "$pid"
pid=0
echo "the example configuration and tokens file start hyselamd"

# The package.
(cd "$build" && cpack -G DEB -B "$work/package" >/dev/null)
deb=$(ls "$work"/package/hyselam_*.deb)
dpkg-deb -c "$deb" > "$work/contents"
for file in ./usr/bin/hyselamd ./usr/bin/hyselam ./usr/lib/systemd/system/hyselamd.service \
            ./etc/hyselam/hyselamd.conf ./usr/share/hyselam/web/index.html \
            ./usr/share/hyselam/web/viewer.js; do
  grep -q " $file\$" "$work/contents" || { echo "the package lacks $file"; exit 1; }
done
echo "the package: $(basename "$deb")"
if command -v lintian >/dev/null; then
  lintian --allow-root "$deb" > "$work/lintian" 2>&1 || true
  cat "$work/lintian"
  if grep -q '^E:' "$work/lintian"; then
    echo "lintian reports errors"
    exit 1
  fi
  echo "lintian: no errors"
else
  missing lintian
fi
