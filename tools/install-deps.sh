#!/bin/sh
# Installs the Debian 12 packages the build needs, only those that are missing.
# Idempotent: a second run installs nothing and does not touch apt's lists.
set -eu

PACKAGES="
  build-essential cmake pkg-config
  protobuf-compiler libprotobuf-dev protobuf-compiler-grpc libgrpc++-dev
  libabsl-dev libeigen3-dev liboctomap-dev libsqlite3-dev libpng-dev
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev
  libopencv-ml-dev libgtest-dev libgmock-dev libssl-dev openssl
  python3-grpcio python3-protobuf systemd lintian
  libstrophe-dev prosody python3-slixmpp wordnet-base
  clang libcpp-httplib-dev chromium nodejs
"
# clang checks the lock annotations (tests: ThreadSafetyAnalysis).
# chromium and node drive the web viewer (tests: viewer_browser_test); npm
# comes with some builds of node, else from Debian.
command -v npm >/dev/null 2>&1 || PACKAGES="$PACKAGES npm"
# Extra groups, asked for by name: "fuzz" adds libFuzzer's runtime.
for group in "$@"; do
  case "$group" in
    fuzz) PACKAGES="$PACKAGES libclang-rt-14-dev" ;;
    *) echo "install-deps: unknown group '$group'" >&2; exit 2 ;;
  esac
done

missing=""
for pkg in $PACKAGES; do
  status=$(dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null || true)
  case "$status" in
    *" installed") ;;
    *) missing="$missing $pkg" ;;
  esac
done

if [ -z "$missing" ]; then
  exit 0
fi

if [ "$(id -u)" -eq 0 ]; then
  SUDO=""
elif command -v sudo >/dev/null 2>&1; then
  SUDO="sudo"
else
  echo "install-deps: need root or sudo to install:$missing" >&2
  exit 1
fi

echo "install-deps: installing$missing"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
# shellcheck disable=SC2086
$SUDO apt-get install -y -qq --no-install-recommends $missing
