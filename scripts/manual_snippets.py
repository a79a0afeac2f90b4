#!/usr/bin/python3
"""Keeps the code snippets of the manual identical to the compiled examples.

usage: /usr/bin/python3 scripts/manual_snippets.py [--check] FILE.md...

In FILE.md a snippet is a fenced code block between the lines

    <!-- snippet: examples/NAME.cpp LABEL -->
    <!-- /snippet -->

and its text is the part of examples/NAME.cpp between the two lines `//! [LABEL]` (Doxygen's
snippet markers), with its common indentation removed. Without --check the blocks are
rewritten in place; with --check nothing is written and the exit status is 1 when a block
differs from its example (the test suite runs this, so a snippet cannot drift from code that
is built and run in CI). A missing example, label or closing line is an error (exit 2).
Paths are relative to the repository root (the parent of scripts/). Standard library only.
"""
import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OPEN = re.compile(r"^<!-- snippet: (\S+) (\S+) -->$")
CLOSE = "<!-- /snippet -->"


def fail(message):
    print("manual_snippets.py: error: " + message, file=sys.stderr)
    sys.exit(2)


def extract(example, label):
    path = os.path.join(ROOT, example)
    try:
        with open(path) as f:
            lines = f.read().split("\n")
    except OSError as e:
        fail("cannot read %s: %s" % (example, e))
    marks = [i for i, line in enumerate(lines) if line.strip() == "//! [%s]" % label]
    if len(marks) != 2:
        fail("%s: expected two lines '//! [%s]', found %d" % (example, label, len(marks)))
    body = lines[marks[0] + 1:marks[1]]
    while body and not body[-1].strip():
        body.pop()
    indent = min((len(l) - len(l.lstrip()) for l in body if l.strip()), default=0)
    return [l[indent:] for l in body]


def refresh(text, name):
    out, lines, i, count = [], text.split("\n"), 0, 0
    while i < len(lines):
        m = OPEN.match(lines[i])
        out.append(lines[i])
        i += 1
        if not m:
            continue
        end = i
        while end < len(lines) and lines[end] != CLOSE:
            if OPEN.match(lines[end]):
                fail("%s: snippet %s %s is not closed by %s" % (name, m.group(1), m.group(2), CLOSE))
            end += 1
        if end == len(lines):
            fail("%s: snippet %s %s is not closed by %s" % (name, m.group(1), m.group(2), CLOSE))
        out += ["```cpp"] + extract(m.group(1), m.group(2)) + ["```"]
        out.append(CLOSE)
        i = end + 1
        count += 1
    return "\n".join(out), count


def main(argv):
    check = "--check" in argv
    files = [a for a in argv[1:] if a != "--check"]
    if not files:
        fail("usage: manual_snippets.py [--check] FILE.md...")
    stale = []
    for name in files:
        try:
            with open(name) as f:
                old = f.read()
        except OSError as e:
            fail("cannot read %s: %s" % (name, e))
        new, count = refresh(old, name)
        if count == 0:
            fail(name + " has no snippet")
        if new != old:
            stale.append(name)
            if not check:
                with open(name + ".tmp", "w") as f:
                    f.write(new)
                os.replace(name + ".tmp", name)
        print("manual_snippets.py: %s: %d snippets%s" % (
            name, count, (" differ from the examples" if check else " rewritten") if new != old else " up to date"),
            file=sys.stderr)
    if check and stale:
        print("manual_snippets.py: run /usr/bin/python3 scripts/manual_snippets.py " + " ".join(stale),
              file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    main(sys.argv)
