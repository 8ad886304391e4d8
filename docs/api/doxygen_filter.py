#!/usr/bin/env python3
"""Reads tearcloth.h and writes it with its comments marked for Doxygen.

The header keeps plain C comments; this turns the comment that opens the file
into the file's page, a comment before a declaration into that declaration's
documentation (/** ... */), and a comment after a field or enumerator on its
line into a member comment (/**< ... */). Section rules ("/* ---- context */")
stay plain comments.
"""
import re
import sys

text = open(sys.argv[1], encoding="utf-8").read()
out = []
first = True
for line in text.splitlines():
    stripped = line.lstrip()
    if first and stripped.startswith("/*"):
        line = line.replace("/*", "/** @file", 1)
        first = False
    elif stripped.startswith("/* ---") or stripped.startswith("/* -"):
        pass
    elif stripped.startswith("/*") and not stripped.startswith("/**"):
        line = line.replace("/*", "/**", 1)
    else:
        # code, then a comment on the same line: the member's own
        line = re.sub(r"^(\s*\S.*?[;,{]\s*)/\*(?![*<])", r"\1/**<", line)
        # the last enumerator has no comma
        line = re.sub(r"^(\s*[A-Z_0-9]+\s*=\s*[0-9]+\s*)/\*(?![*<])", r"\1/**<", line)
    out.append(line)
sys.stdout.write("\n".join(out) + "\n")
