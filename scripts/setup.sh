#!/usr/bin/env bash
# Installs every Debian 12 package bridgenav needs. Idempotent: packages that
# are already installed are skipped, and apt is not touched at all then.
set -euo pipefail
PACKAGES=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libceres-dev libsuitesparse-dev
  libgflags-dev libgoogle-glog-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libgeographiclib-dev libfuzzylite-dev libyaml-cpp-dev zlib1g-dev
  clang-14 libclang-rt-14-dev bc  # scripts/fuzz.sh: libFuzzer, ASan, UBSan
  chromium  # the report's real-browser test (tests/apps/report_cli_test.cc) and screenshots
)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages already installed"
  exit 0
fi
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "setup: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
