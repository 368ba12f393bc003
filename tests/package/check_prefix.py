#!/usr/bin/python3
"""Checks of an installed or unpacked throwkit prefix (tests/package/run_package_test.sh).

  check_prefix.py plugins PREFIX FILE.json      `throwkit plugins --json`: every plugin file
                                                shipped in PREFIX/lib*/throwkit/plugins is
                                                loaded from there, nothing from elsewhere
  check_prefix.py plan FILE.json                `throwkit plan --json`: status ok
"""
import glob
import json
import os
import sys


def fail(msg):
    print("check_prefix: " + msg, file=sys.stderr)
    sys.exit(1)


def check_plugins(prefix, path):
    prefix = os.path.realpath(prefix)
    with open(path) as f:
        j = json.load(f)
    shipped = sorted(glob.glob(os.path.join(prefix, "lib*", "**", "throwkit", "plugins", "lib*.so"), recursive=True))
    if not shipped:
        fail("no plugin files under " + prefix)
    if j["errors"]:
        fail("plugin load errors: %s" % j["errors"])
    loaded = {os.path.realpath(p["library"]) for p in j["plugins"]}
    outside = [l for l in loaded if not l.startswith(prefix + os.sep)]
    if outside:
        fail("plugins loaded from outside %s: %s" % (prefix, outside))
    missing = [s for s in shipped if os.path.realpath(s) not in loaded]
    if missing:
        fail("shipped plugins not loaded: %s" % missing)
    for d in j["search_path"]:
        if not os.path.realpath(d).startswith(prefix + os.sep):
            fail("search path entry outside %s: %s" % (prefix, d))
    print("plugins: %d aliases from %d files, all under %s" % (len(j["plugins"]), len(shipped), prefix))


def check_plan(path):
    with open(path) as f:
        j = json.load(f)
    if j.get("status") != "ok" or not j.get("feasible"):
        fail("%s: status %s, feasible %s" % (path, j.get("status"), j.get("feasible")))
    print("plan ok: %s" % path)


if __name__ == "__main__":
    if sys.argv[1] == "plugins":
        check_plugins(sys.argv[2], sys.argv[3])
    elif sys.argv[1] == "plan":
        check_plan(sys.argv[2])
    else:
        fail("unknown check " + sys.argv[1])
