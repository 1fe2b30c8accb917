#!/usr/bin/env bash
# Prepares what a bare GPU machine (CMake, a compiler, CUDA; none of our Debian packages, no
# network) needs to build and run the renderer benchmark: the .deb files of MuJoCo and its few
# libraries, the header-only libraries, and the GL dispatch libraries, in .devdeps/ (git-ignored).
# On the GPU machine, scripts/device_build.sh unpacks them and builds ffdtb against them.
set -euo pipefail
cd "$(dirname "$0")/.."
packages=(
  libmujoco2.2.2 libmujoco-dev libccd2 liblodepng0 libqhull-r8.0 libtinyxml2-9
  libeigen3-dev libcli11-dev nlohmann-json3-dev libyaml-cpp-dev libyaml-cpp0.7
  libegl-dev libgl-dev
  libegl1 libglvnd0 libopengl0 libgl1 libglx0 libgles2
)
mkdir -p .devdeps/debs
cd .devdeps/debs
if [ "$(ls ./*.deb 2>/dev/null | wc -l)" -lt "${#packages[@]}" ]; then
  apt-get update -qq
  apt-get download "${packages[@]}"
fi
du -sh .
