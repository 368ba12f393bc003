#!/bin/bash
# The installed throwkit, away from the build and source trees (ctest: package_deb,
# install_relocated; tests/CMakeLists.txt):
#   run_package_test.sh deb  BUILD_DIR SOURCE_DIR   cpack -G DEB, `dpkg-deb -x` into a temporary
#                                                   root, everything from <root>/usr
#   run_package_test.sh move BUILD_DIR SOURCE_DIR   cmake --install to P, mv P P2, everything
#                                                   from P2
# Then, from a working directory outside both trees: `throwkit plugins --json` (every shipped
# plugin loaded from the prefix, nothing else), `throwkit plan` on the shipped ball and both
# pneumatic configs (status ok), a config looked up in share/throwkit by a relative path, the
# error for a missing config naming the places tried; the examples (examples/, with the
# flight plugin) and (deb) a program including every installed header, each header in a
# translation unit of its own, built against the prefix with find_package(throwkit);
# throwkit-conformance on the example plugin; each example run.
# THROWKIT_CACHE_DIR (set by ctest) reuses the BRT and hedgehog caches.
set -euo pipefail
mode=$1 build=$(realpath "$2") src=$(realpath "$3")
work=$(mktemp -d /tmp/throwkit-package-test.XXXXXX)
trap 'rm -rf "$work"' EXIT
log() { echo "== $* ($(date +%T))"; }
# Build trees are never on a path this test uses; builds of the examples use ccache when it is
# there (CCACHE_BASEDIR makes the random work folder irrelevant to its hashes).
export CCACHE_BASEDIR=$work
launcher=()
command -v ccache > /dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
unset LD_LIBRARY_PATH THROWKIT_PLUGIN_PATH

case $mode in
  deb)
    log "cpack -G DEB"
    cpack --config "$build/CPackConfig.cmake" -G DEB -B "$work/cpack" > "$work/cpack.log" || { cat "$work/cpack.log"; exit 1; }
    deb=$(ls "$work"/cpack/throwkit_*.deb)
    for f in Package Version Depends Recommends Installed-Size; do echo "$f: $(dpkg-deb -f "$deb" $f)"; done
    test -n "$(dpkg-deb -f "$deb" Depends)" || { echo "the package has no Depends" >&2; exit 1; }
    dpkg-deb -x "$deb" "$work/root"
    prefix=$work/root/usr ;;
  move)
    log "cmake --install --prefix P, mv P P2"
    cmake --install "$build" --prefix "$work/P" > /dev/null
    mv "$work/P" "$work/P2"
    prefix=$work/P2 ;;
  *) echo "usage: $0 deb|move BUILD_DIR SOURCE_DIR" >&2; exit 2 ;;
esac
cd "$work"
tk=$prefix/bin/throwkit
share=$prefix/share/throwkit
check() { /usr/bin/python3 "$src/tests/package/check_prefix.py" "$@"; }
for p in "$build" "$src"; do
  if ldd "$tk" | grep -q "$p"; then echo "throwkit resolves a library from $p" >&2; ldd "$tk"; exit 1; fi
done

log "throwkit plugins --json"
"$tk" plugins --json > plugins.json
check plugins "$prefix" plugins.json

for c in panda_ball panda_pneumatic_pollen panda_pneumatic_dishwasher; do
  log "throwkit plan --config $share/configs/$c.yaml"
  "$tk" plan --config "$share/configs/$c.yaml" --json > "plan_$c.json"
  check plan "plan_$c.json"
done
log "a relative config path resolved in share/throwkit"
"$tk" plan --config configs/panda_ball.yaml --target 0.9,0.2,-0.2 --json > plan_rel.json
check plan plan_rel.json
log "a missing config names every place tried"
if "$tk" plan --config no_such_config.yaml 2> missing.err; then echo "plan of a missing config succeeded" >&2; exit 1; fi
for w in "$work/no_such_config.yaml" "$share/no_such_config.yaml" "$share/configs/no_such_config.yaml"; do
  grep -qF "$w" missing.err || { echo "error does not name $w:" >&2; cat missing.err >&2; exit 1; }
done

log "examples and the installed-headers program built against $prefix"
cmake -S "$src/examples" -B examples -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF "${launcher[@]}" > examples.log
grep -q "throwkit_DIR:PATH=$prefix/" examples/CMakeCache.txt || { grep throwkit_DIR examples/CMakeCache.txt; exit 1; }
cmake --build examples -j2 > examples_build.log || { cat examples_build.log; exit 1; }
if [ "$mode" = deb ]; then  # the same files as the moved prefix: compiled once
  cmake -S "$src/tests/package/headers" -B headers -DCMAKE_PREFIX_PATH="$prefix" \
    -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF "${launcher[@]}" > headers.log
  grep "installed headers" headers.log
  cmake --build headers -j2 > headers_build.log || { cat headers_build.log; exit 1; }
  headers/installed_headers | tee headers_run.log
  grep -qF "data $share" headers_run.log
fi

plugin=examples/flight_plugin/libexample_linear_drag.so
log "throwkit-conformance $plugin"
"$prefix/bin/throwkit-conformance" "$plugin" --config "$share/configs/panda_ball.yaml" > conformance.log \
  || { cat conformance.log; exit 1; }
tail -n 3 conformance.log

log "examples/plan_one_throw (shipped config, then the example plugin's)"
examples/plan_one_throw | tee one.log
grep -q "^status: ok" one.log
examples/plan_one_throw examples/flight_plugin/panda_ball_linear_drag.yaml | tee one_drag.log
grep -q "^status: ok" one_drag.log
log "throwkit plan with the example plugin (the config's plugin_paths)"
"$tk" plan --config examples/flight_plugin/panda_ball_linear_drag.yaml --json > plan_drag.json
check plan plan_drag.json
log "examples/replan_moving_box"
examples/replan_moving_box | tee replan.log
test "$(grep -c 'status ok' replan.log)" -ge 3
log "done"
