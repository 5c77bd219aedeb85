#!/usr/bin/env bash
# Installs every Debian package pmfrag needs (scripts/debian-packages.txt). Idempotent:
# re-running only checks. PMFRAG_WITH_PEERS=1 adds the peer benchmark's packages.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
source "$here/package_list.sh"

lists=("$here/debian-packages.txt")
[[ "${PMFRAG_WITH_PEERS:-0}" == "1" ]] && lists+=("$here/debian-packages-peers.txt")
mapfile -t PACKAGES < <(read_package_list "${lists[@]}")

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  SUDO=""; [[ $(id -u) -ne 0 ]] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "setup: all packages present"
fi
