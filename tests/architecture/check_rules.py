#!/usr/bin/env python3
"""The layering and code-shape rules of docs/architecture.md, checked on the source tree.

Usage: check_rules.py SOURCE_DIR   (exit 0: every rule holds; 1: the violations are printed)

Rules:
 1. core/include and core/src include no plugin or application header and neither FCL nor OMPL.
 2. No dynamic_cast anywhere in core/ or plugins/ (plugin kinds are told by capabilities).
 3. No thread_local in core/ or plugins/ (scratch memory is an explicit workspace).
 4. No plugin CMakeLists.txt touches an application target (throwkit, throwkit_sequence,
    throwkit_experiments) and none compiles a tests/reference source.
 5. No function in core/ or plugins/ longer than 120 lines, unless the line before it carries a
    comment with "long function:" and the reason.
"""
import os
import re
import sys

MAX_LINES = 120
PLUGIN_HEADERS = re.compile(r'#\s*include\s*[<"](throwkit_(fcl|otg|hedgehog|mpc|pneumatic|apps)/|mujoco_world|fcl/|ompl/)')
APP_TARGETS = re.compile(r'\b(throwkit|throwkit_sequence|throwkit_experiments)\b\s+(PRIVATE|PUBLIC|INTERFACE)|TARGET\s+throwkit\b')


def sources(root, sub, exts=(".cpp", ".hpp", ".h", ".cc")):
    for d, _, files in os.walk(os.path.join(root, sub)):
        for f in sorted(files):
            if f.endswith(exts):
                yield os.path.join(d, f)


def strip_code(text):
    """Removes comments and string/char literals (keeps newlines) for brace counting."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            i = n if j < 0 else j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            seg = text[i:(n if j < 0 else j + 2)]
            out.append("\n" * seg.count("\n"))
            i = n if j < 0 else j + 2
        elif c in "\"'":
            q, j = c, i + 1
            while j < n and text[j] != q:
                j += 2 if text[j] == "\\" else 1
            out.append(q + q)
            i = j + 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


def long_functions(path):
    raw = open(path, encoding="utf-8", errors="replace").read()
    raw_lines = raw.split("\n")
    code = strip_code(raw).split("\n")
    found, depth, stack = [], 0, []  # stack of (kind, start_line)
    for ln, line in enumerate(code):
        for ch in line:
            if ch == "{":
                head = " ".join(code[max(0, ln - 3):ln + 1])
                head = head[:head.rfind("{")] if "{" in head else head
                outer_is_scope = all(k in ("namespace", "class") for k, _ in stack)
                if re.search(r"\b(namespace|extern\s+\"C\")\b[^;(){}]*$", head):
                    kind = "namespace"
                elif re.search(r"\b(class|struct|union|enum)\b[^;(){}]*$", head):
                    kind = "class"
                elif outer_is_scope and re.search(r"\)\s*(const)?\s*(noexcept)?\s*(override|final)?\s*(->[^{;]*)?\s*(:[^;{]*)?$", head):
                    kind = "function"
                else:
                    kind = "block"
                stack.append((kind, ln))
            elif ch == "}" and stack:
                kind, start = stack.pop()
                if kind == "function":
                    length = ln - start + 1
                    prev = raw_lines[start - 1] if start > 0 else ""
                    sig = raw_lines[max(0, start - 2):start + 1]
                    if length > MAX_LINES and not any("long function:" in s for s in sig + [prev]):
                        found.append((start + 1, length, raw_lines[start].strip()[:80]))
    return found


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else "."
    bad = []
    for sub in ("core/include", "core/src"):
        for p in sources(root, sub):
            for ln, line in enumerate(open(p, errors="replace"), 1):
                if PLUGIN_HEADERS.search(line):
                    bad.append(f"{p}:{ln}: the core library includes a plugin/app/FCL/OMPL header: {line.strip()}")
    for sub in ("core", "plugins"):
        for p in sources(root, sub):
            for ln, line in enumerate(open(p, errors="replace"), 1):
                code = line.split("//")[0]
                if "dynamic_cast" in code:
                    bad.append(f"{p}:{ln}: dynamic_cast (tell plugin kinds by capabilities)")
                if re.search(r"\bthread_local\b", code):
                    bad.append(f"{p}:{ln}: thread_local (use an explicit workspace)")
            for ln, length, sig in long_functions(p):
                bad.append(f"{p}:{ln}: function of {length} lines (> {MAX_LINES}): {sig}")
    for d, _, files in os.walk(os.path.join(root, "plugins")):
        if "CMakeLists.txt" in files:
            p = os.path.join(d, "CMakeLists.txt")
            for ln, line in enumerate(open(p), 1):
                code = line.split("#")[0]
                if APP_TARGETS.search(code):
                    bad.append(f"{p}:{ln}: a plugin's CMake touches an application target")
                if "tests/reference" in code or "_v1" in code:
                    bad.append(f"{p}:{ln}: a shipped plugin compiles a reference implementation")
    for b in bad:
        print(b)
    print(f"check_rules: {len(bad)} violation(s)")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
