#!/usr/bin/env bash
# Builds the C++ API reference with Doxygen (Debian's `doxygen`, installed here if missing; it is
# not among the build's dependencies because it pulls in LLVM). Output:
# build/api-docs/html/index.html (override with THROWKIT_API_DOCS_OUT). Exits non-zero when
# doxygen reports a documentation error (a wrong @param name, a broken reference).
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v doxygen >/dev/null; then
  SUDO=""; if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  echo "api-docs: installing doxygen"
  $SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends doxygen
fi
export THROWKIT_API_DOCS_OUT="${THROWKIT_API_DOCS_OUT:-$PWD/build/api-docs}"
mkdir -p "$THROWKIT_API_DOCS_OUT"
doxygen docs/Doxyfile
if [ -s "$THROWKIT_API_DOCS_OUT/warnings.log" ]; then
  echo "api-docs: doxygen warnings ($THROWKIT_API_DOCS_OUT/warnings.log):" >&2
  cat "$THROWKIT_API_DOCS_OUT/warnings.log" >&2
  exit 1
fi
echo "api-docs: wrote $THROWKIT_API_DOCS_OUT/html/index.html"
