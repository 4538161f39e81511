#!/usr/bin/env bash
# Installs the Debian packages wetdem needs, only those that are missing.
set -euo pipefail
pkgs=(cmake g++ ninja-build libeigen3-dev libboost-dev doctest-dev libbenchmark-dev
      python3 python3-numpy python3-meshio python3-matplotlib ccache)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}" >/dev/null
fi
