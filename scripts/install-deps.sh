#!/usr/bin/env bash
# Installs segheap's build and test dependencies from Debian's packages. Idempotent:
# packages already present are skipped, so it is cheap to run before every build. Further
# packages may be named as arguments (scripts/fuzz.sh adds clang's).
set -euo pipefail
packages=(
  cmake g++ make pkg-config
  libopencv-dev          # segmentation, morphology, image I/O (core/imgproc/imgcodecs used)
  libjpeg-dev            # JPEG decoding with damaged files refused (OpenCV's reader only warns)
  libpng-dev             # PNG decoding with libpng's warnings kept off the terminal
  libtiff-dev            # TIFF reading (species masks from ImageJ)
  libgsl-dev             # random-mixture baseline draws
  libeigen3-dev          # DEM vectors, quaternions, clump inertia
  libtomlplusplus-dev    # colour profiles, scenario files
  libcli11-dev           # command line
  nlohmann-json3-dev     # result.json, sidecars
  libgtest-dev libgmock-dev libbenchmark-dev
  libomp-dev
  libosmesa6-dev libgl-dev   # off-screen renderer (libOSMesa; GL headers)
  gnuplot-nox fonts-dejavu-core   # charts and concentration maps (pngcairo)
  liggghts mpi-default-bin   # LIGGGHTS interop test (export -> mpirun -np 2 liggghts -> import)
  chromium               # the HTML report's test opens it in a real browser (headless)
  help2man dpkg-dev file # the man page from --help; the .deb's dependencies (dpkg-shlibdeps)
  "$@"
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "install-deps: installing ${missing[*]}"
  sudo_cmd=()
  [[ $(id -u) -ne 0 ]] && sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
