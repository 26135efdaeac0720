#!/usr/bin/env bash
# Installs mbtrack's build dependencies from Debian 12 packages. Idempotent and non-interactive:
# packages already present are skipped, so a second run does nothing.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev nlohmann-json3-dev libcli11-dev libtbb-dev
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev libopencv-videoio-dev
  libdeflate-dev  # the PNG decoder's inflater
  libgtest-dev libgmock-dev libbenchmark-dev
  libopenni2-dev  # depth cameras and .oni recordings (optional: built when found)
  pybind11-dev python3-dev python3-numpy python3-pytest
)

# Debian's numpy and pytest serve /usr/bin/python3; a python3 earlier on PATH (pyenv, venv) that
# lacks them can still import mbtrack, but its arrays need numpy there too.
python_note() {
  if command -v python3 >/dev/null && ! python3 -c "import numpy" 2>/dev/null; then
    echo "install_deps: note: $(command -v python3) has no numpy: use /usr/bin/python3 for mbtrack's" \
         "Python module, or install numpy into that interpreter"
  fi
}
trap python_note EXIT

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#packages[@]} packages present"
  exit 0
fi

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "install_deps: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
  sudo_cmd=(sudo)
fi
echo "install_deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
