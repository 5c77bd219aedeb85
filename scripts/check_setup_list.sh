#!/usr/bin/env bash
# Proves that apt can install the set-up list on a bare Debian 12 machine, whatever this
# machine has installed: apt-get simulates the install against an empty dpkg status (every
# package, libc included, counts as absent), so a conflict or a missing package fails here
# as it would on a fresh machine. Nothing is installed. Needs apt's package lists (run
# `apt-get update` once; setup.sh does).
# usage: scripts/check_setup_list.sh [LIST_FILE...]   (default: the set-up list and the peers')
# exit 0: resolvable; 1: apt cannot resolve it (its complaint is printed); 2: no package lists
set -uo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
source "$here/package_list.sh"
lists=("$@")
((${#lists[@]})) || lists=("$here/debian-packages.txt" "$here/debian-packages-peers.txt")
for f in "${lists[@]}"; do
  [[ -f "$f" ]] || { echo "check_setup_list: no list file $f"; exit 2; }
done
mapfile -t packages < <(read_package_list "${lists[@]}")
((${#packages[@]})) || { echo "check_setup_list: the lists name no package"; exit 2; }
if ! compgen -G "/var/lib/apt/lists/*_Packages*" >/dev/null; then
  echo "check_setup_list: apt has no package lists; run 'apt-get update' first"
  exit 2
fi
t=$(mktemp -d)
trap 'rm -rf "$t"' EXIT
: >"$t/status"
if apt-get --simulate -o Dir::State::status="$t/status" -o Debug::NoLocking=1 \
  install --no-install-recommends "${packages[@]}" >"$t/log" 2>&1; then
  echo "check_setup_list: ${#packages[@]} packages resolve on a bare machine ($(grep -c '^Inst' "$t/log") to install)"
else
  echo "check_setup_list: apt cannot install the list on a bare machine:"
  grep -E '^E:|Conflicts|Breaks|Depends|not available|Unable to locate' "$t/log" | head -12
  exit 1
fi
