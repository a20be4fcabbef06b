#!/usr/bin/env bash
# Installs the Debian packages explora needs that are missing (checked with dpkg), through
# apt-get, via sudo where not root, then the viewer test's node packages (tools/viewer-test, from
# its lock file, when node_modules is missing). Usage: tools/install-deps.sh
set -euo pipefail
build_packages=(cmake ninja-build g++ make pkg-config libeigen3-dev libyaml-cpp-dev libsqlite3-dev sqlite3
  libcairo2-dev libosmesa6-dev libcli11-dev nlohmann-json3-dev libfmt-dev zlib1g-dev
  libgtest-dev libgmock-dev libbenchmark-dev fonts-dejavu-core libegl-dev libgl1-mesa-dev
  xz-utils libpng-dev lld)
# the sanitizer build and the fuzz targets: clang with its runtimes (ASan, UBSan, libFuzzer) and
# llvm-symbolizer for readable reports
sanitizer_packages=(clang libclang-rt-14-dev llvm)
# the renderer pipes frames to the ffmpeg program (ffprobe checks the videos in the tests)
video_packages=(ffmpeg)
# a single-node Slurm for the campaign integration test (tools/slurm/local-slurm.sh), ~8 MB
slurm_packages=(slurmctld slurmd slurm-client munge)
# the report tests open the HTML in headless Chromium and read the PDF with pdftotext
report_packages=(chromium poppler-utils)
# the Python module (python/, docs/python.md): pybind11 for Debian's own python3, with the
# libraries its frames, pictures and tests use
python_packages=(pybind11-dev python3-dev python3-numpy python3-pandas python3-matplotlib python3-pytest)
# the viewer's browser test drives that Chromium with playwright-core, run by node; a nodejs
# that brings its own npm (NodeSource's) must not get Debian's npm on top
viewer_packages=(nodejs)
command -v npm >/dev/null 2>&1 || viewer_packages+=(npm)
missing=()
for p in "${build_packages[@]}" "${sanitizer_packages[@]}" "${video_packages[@]}" "${slurm_packages[@]}" "${report_packages[@]}" \
         "${python_packages[@]}" "${viewer_packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing missing Debian packages: ${missing[*]}"
  sudo_cmd=()
  if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
# playwright-core only (no browser download: the test points it at /usr/bin/chromium)
viewer_test="$(cd "$(dirname "$0")" && pwd)/viewer-test"
if [ ! -d "$viewer_test/node_modules/playwright-core" ]; then
  echo "installing the viewer test's node packages (npm ci in $viewer_test)"
  (cd "$viewer_test" && npm ci --no-audit --no-fund)
fi
