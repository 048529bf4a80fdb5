#!/usr/bin/env python3
"""Function length in libslam/: no function body longer than MAX lines, except the numerical
kernels listed (with their reason) in scripts/long_functions.txt.

The tree is clang-formatted (scripts/format.sh), so a definition is recognised by its layout: a
statement that starts at namespace level (column 0) or as a class member (column 2), contains a
parameter list and ends with "{"; it ends at the next line that is exactly its indentation
followed by "}". Lambdas, initialisers and type definitions are not functions here. The length
counted is the number of lines from the signature to the closing brace.

usage: scripts/check_function_length.py [--max N] [--list]
  --list  print every function above N lines (allowed or not) and exit 0
Exit 1 if a function above N lines is not allowed, or an allowed one no longer exists (so the
list stays true).
"""
import argparse
import os
import re
import sys

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
NOT_FUNCTIONS = re.compile(
    r"^\s*(namespace|struct|class|enum|union|extern|return|if|for|while|switch|do|else|case)\b")
NAME = re.compile(r"([A-Za-z_~][A-Za-z0-9_:~<>]*(?:operator\S*)?)\s*\(")


def functions(path):
    lines = open(path, encoding="utf-8").read().split("\n")
    i = 0
    n = len(lines)
    while i < n:
        line = lines[i]
        indent = len(line) - len(line.lstrip(" "))
        text = line.strip()
        if indent not in (0, 2) or not text or text.startswith(("#", "//", "}", "template", "public:", "private:", "protected:")):
            i += 1
            continue
        # Accumulate the statement up to its "{" or ";".
        start = i
        stmt = text
        j = i
        while not (stmt.endswith("{") or stmt.endswith(";") or stmt.endswith("}")) and j + 1 < n:
            j += 1
            nxt = lines[j].strip()
            if not nxt or nxt.startswith("#"):
                break
            stmt += " " + nxt
        if not stmt.endswith("{") or "(" not in stmt or NOT_FUNCTIONS.match(stmt):
            i = j + 1
            continue
        head = stmt[: stmt.index("(")]
        if "=" in head or "[" in head:  # a variable initialised by a lambda or a braced list
            i = j + 1
            continue
        close = " " * indent + "}"
        k = j + 1
        while k < n and lines[k].rstrip() != close:
            k += 1
        m = NAME.search(stmt)
        name = m.group(1) if m else stmt[:40]
        yield name, start + 1, k - start + 1
        i = k + 1


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--max", type=int, default=80)
    ap.add_argument("--list", action="store_true")
    args = ap.parse_args()
    allowed = {}
    allow_file = os.path.join(ROOT, "scripts", "long_functions.txt")
    if os.path.exists(allow_file):
        for raw in open(allow_file, encoding="utf-8"):
            raw = raw.split("#", 1)[0].strip()
            if raw:
                where, name = raw.split()[:2]
                allowed[(where, name)] = False
    long_ones = []
    for dirpath, _, files in os.walk(os.path.join(ROOT, "libslam")):
        for f in sorted(files):
            if not f.endswith((".cpp", ".hpp")):
                continue
            path = os.path.join(dirpath, f)
            rel = os.path.relpath(path, ROOT)
            for name, line, length in functions(path):
                if length > args.max:
                    long_ones.append((rel, name, line, length))
    bad = 0
    for rel, name, line, length in sorted(long_ones):
        key = (rel, name)
        ok = key in allowed
        if ok:
            allowed[key] = True
        if args.list or not ok:
            tag = "allowed" if ok else "TOO LONG"
            print(f"{rel}:{line}: {name}: {length} lines ({tag})")
        bad += not ok
    if args.list:
        return 0
    for (where, name), seen in allowed.items():
        if not seen:
            print(f"scripts/long_functions.txt: {where} {name} is no longer above {args.max} lines"
                  " (or was renamed): remove it from the list")
            bad += 1
    if bad:
        print(f"function length: {bad} problem(s); limit {args.max} lines "
              "(split the function, or list a cohesive numerical kernel in "
              "scripts/long_functions.txt with its reason)", file=sys.stderr)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
