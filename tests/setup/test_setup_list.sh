#!/usr/bin/env bash
# The set-up list resolves on a bare Debian 12 machine, and the check that says so is not
# blind: the same list plus a package that conflicts with it (python3-vtk9 against
# python3-paraview, the defect that broke fresh installs) and a package that does not
# exist must both fail it. Exit 77 (skipped) when apt has no package lists.
set -uo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
check="$root/scripts/check_setup_list.sh"
t=$(mktemp -d)
trap 'rm -rf "$t"' EXIT

bash "$check" "$root/scripts/debian-packages.txt" "$root/scripts/debian-packages-peers.txt"
rc=$?
[[ $rc == 2 ]] && { echo "skipped: no apt package lists"; exit 77; }
[[ $rc == 0 ]] || { echo "FAIL: the set-up list does not resolve on a bare machine"; exit 1; }

printf '# deliberately conflicting\npython3-vtk9\n' >"$t/conflict.txt"
bash "$check" "$root/scripts/debian-packages.txt" "$t/conflict.txt"
[[ $? == 1 ]] || { echo "FAIL: a conflicting list (python3-vtk9 + python3-paraview) passed the check"; exit 1; }

printf 'pmfrag-no-such-package\n' >"$t/missing.txt"
bash "$check" "$t/missing.txt"
[[ $? == 1 ]] || { echo "FAIL: a list with a package Debian does not have passed the check"; exit 1; }

# setup.sh installs exactly the list files (nothing chosen by what is installed).
if grep -nE 'dpkg-query.*&&|PACKAGES\+=' "$root/scripts/setup.sh"; then
  echo "FAIL: setup.sh adds packages outside the list files"; exit 1
fi
echo "set-up list: resolvable; conflicting and missing packages are caught"
