#!/usr/bin/env bash
# Installs everything hopnav needs on Debian 12. Idempotent: re-running only
# installs what is missing. Debian packages with apt; the dashboard's
# JavaScript packages (Leaflet, and playwright-core for its browser test)
# with npm into web/node_modules, exactly as web/package-lock.json pins them.
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config ninja-build
  libopencv-dev libeigen3-dev libgdal-dev gdal-bin python3-gdal
  libgtest-dev libgmock-dev libbenchmark-dev
  nlohmann-json3-dev libcpp-httplib-dev
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  cyclonedds-dev cyclonedds-tools
  chromium
  clang libclang-rt-14-dev wrk
  python3 bc curl openssl
)
# Node.js and npm: Debian's, unless the machine already has a Node.js with npm.
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  PACKAGES+=(nodejs npm)
fi

missing=()
for pkg in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$pkg")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} Debian packages already installed"
else
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  echo "setup: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# web/node_modules, re-installed only when the lock file changed since.
WEB="$(cd "$(dirname "${BASH_SOURCE[0]}")/../web" && pwd)"
STAMP="$WEB/node_modules/.hopnav-lock.sha256"
LOCK_SUM="$(sha256sum "$WEB/package-lock.json" | cut -d' ' -f1)"
if [ -f "$STAMP" ] && [ "$(cat "$STAMP")" = "$LOCK_SUM" ]; then
  echo "setup: web/node_modules matches web/package-lock.json"
else
  echo "setup: npm ci in web/"
  (cd "$WEB" && npm ci --no-audit --no-fund --loglevel=error)
  echo "$LOCK_SUM" > "$STAMP"
fi
echo "setup: done"
