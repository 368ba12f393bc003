#!/usr/bin/env bash
# Builds the Debian package: configures a Release build without the benchmarks into
# ./build-deb (or $THROWKIT_DEB_BUILD_DIR), builds it and runs `cpack -G DEB`. Prints the .deb's
# path. The tests stay on: they build throwkit-conformance, which the package ships. Install it
# with `sudo apt install ./build-deb/throwkit_<version>_<arch>.deb` (apt resolves the Depends
# computed by dpkg-shlibdeps). Extra arguments go to cmake configure.
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${THROWKIT_DEB_BUILD_DIR:-build-deb}
cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release -DTHROWKIT_BUILD_BENCH=OFF "$@" >/dev/null
cmake --build "$dir" -j"${THROWKIT_JOBS:-2}"
(cd "$dir" && cpack -G DEB >/dev/null)
ls "$dir"/throwkit_*.deb
