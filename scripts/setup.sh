#!/usr/bin/env bash
# Installs the Debian packages foothold needs (idempotent) and builds it in Release.
# Usage: scripts/setup.sh            # install dependencies, configure and build into build/
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

packages=(
  cmake g++ make pkg-config
  libeigen3-dev
  libopen3d-dev
  # dlib's CMake package links these by absolute path but libdlib-dev does not depend on all of
  # them (see /usr/lib/x86_64-linux-gnu/cmake/dlib/dlib.cmake, INTERFACE_LINK_LIBRARIES).
  libdlib-dev libblas-dev liblapack-dev libjpeg-dev libpng-dev zlib1g-dev libsqlite3-dev
  libmujoco-dev
  libcli11-dev nlohmann-json3-dev
  libstb-dev
  # Figures (docs/REPORT.md): Cairo with its FreeType backend, and the font they are drawn in.
  libcairo2-dev fonts-dejavu-core
  libcpp-httplib-dev
  libyaml-cpp-dev
  libxgboost-dev
  liburdfdom-dev liborocos-kdl-dev libtinyxml-dev
  # Robot recordings (docs/ROS.md): bz2 and lz4 chunks of ROS 1 bags, lz4 and zstd chunks of MCAP
  # (libsqlite3-dev above reads rosbag2's sqlite3 storage); lz4 is the independent reader of
  # scripts/ros1_bag_census.py.
  libbz2-dev liblz4-dev libzstd-dev lz4
  python3-dev python3-numpy pybind11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  clang libclang-rt-14-dev clang-format
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# The label page (docs/LABEL.md): npm installs three.js and playwright-core into web/, Chromium
# runs the page test. Checked by command, so a Node.js installed another way is used as it is.
command -v node >/dev/null 2>&1 || missing+=(nodejs)
command -v npm >/dev/null 2>&1 || missing+=(npm)
command -v chromium >/dev/null 2>&1 || missing+=(chromium)
if [ ${#missing[@]} -gt 0 ]; then
  echo "foothold setup: installing ${missing[*]}" >&2
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# web/package.json pins the versions; web/.npmrc keeps npm from writing a lock file. Installed
# again only when package.json changed since the last install (or node_modules is gone).
web="$here/web"
stamp="$web/node_modules/.foothold-package.json"
if ! cmp -s "$web/package.json" "$stamp"; then
  echo "foothold setup: npm install in web/" >&2
  (cd "$web" && npm install --no-progress --loglevel=error >/dev/null)
  cp "$web/package.json" "$stamp"
fi

cmake -S "$here" -B "$here/build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$here/build" -j"$(nproc)"
