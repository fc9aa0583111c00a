#!/usr/bin/env bash
# bootstrap.sh: install every Debian 12 package spmscan needs to build, test and run.
# Idempotent: packages already present are left alone; run as root (or with sudo).
set -euo pipefail

packages=(
  build-essential cmake pkg-config git ca-certificates
  libeigen3-dev libboost-dev libspdlog-dev libfmt-dev nlohmann-json3-dev
  libgpiod-dev libmodbus-dev libsystemd-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev libcairo2-dev fonts-dejavu-core
  clang-format
  systemd python3
  python3-pymodbus python3-serial python3-serial-asyncio socat mbpoll
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "bootstrap: all ${#packages[@]} packages present"
  exit 0
fi

SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
echo "bootstrap: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "bootstrap: done"
