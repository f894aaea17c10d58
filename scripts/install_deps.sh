#!/usr/bin/env bash
# Installs what the build needs and is missing: Debian packages through apt-get (sudo when not
# root) and Python packages into .venv. Quiet and quick when everything is already there.
set -euo pipefail
cd "$(dirname "$0")/.."

debian_packages=(cmake ninja-build g++ pkg-config python3-venv libcgal-dev libglm-dev libembree-dev
  libosmesa6-dev libegl-dev libegl-mesa0 libgl1-mesa-dri libgbm1 libgtest-dev
  clang libclang-rt-14-dev)
missing=()
for p in "${debian_packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "install_deps: installing Debian packages: ${missing[*]}"
  sudo=""; [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

python=${PYTHON:-python3}
if [ ! -x .venv/bin/python ]; then
  echo "install_deps: creating .venv"
  "$python" -m venv .venv
fi
stamp=.venv/.kcbp-requirements
if ! cmp -s scripts/requirements.txt "$stamp"; then
  echo "install_deps: installing Python packages into .venv"
  .venv/bin/python -m pip install -q --upgrade pip
  .venv/bin/python -m pip install -q -r scripts/requirements.txt
  cp scripts/requirements.txt "$stamp"
fi
