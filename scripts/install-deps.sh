#!/usr/bin/env bash
# Installs the Debian packages granula needs, if any is missing (Debian 12).
set -euo pipefail
packages=(g++ cmake make pkg-config clang-format libhypre-dev libopenmpi-dev libtomlplusplus-dev
          libcli11-dev libfmt-dev libqhull-dev libgtest-dev libbenchmark-dev python3
          python3-matplotlib python3-numpy)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
