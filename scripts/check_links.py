#!/usr/bin/python3
"""Checks that every relative link and image of Markdown files points to an existing file.

usage: /usr/bin/python3 scripts/check_links.py FILE.md...

Links are `[text](target)` and `![alt](target)`; targets with a scheme (http:, https:,
mailto:) and pure anchors (#...) are skipped, an anchor after a path is dropped, and the path
is resolved against the folder of the Markdown file. Code spans and fenced code blocks are
ignored. Exit status 1 with one line per broken link, 2 on a usage error. The test suite runs
it on README.md and doc/*.md (test doc.links).
"""
import os
import re
import sys

LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")


def broken_links(path):
    folder = os.path.dirname(os.path.abspath(path))
    broken, fenced = [], False
    with open(path) as f:
        for number, line in enumerate(f, 1):
            if line.lstrip().startswith("```"):
                fenced = not fenced
                continue
            if fenced:
                continue
            text = re.sub(r"`[^`]*`", "", line)
            for target in LINK.findall(text):
                if re.match(r"^[a-z]+:", target) or target.startswith("#"):
                    continue
                file_part = target.split("#", 1)[0]
                if file_part and not os.path.exists(os.path.join(folder, file_part)):
                    broken.append("%s:%d: %s" % (path, number, target))
    return broken


def main(argv):
    if len(argv) < 2:
        print("usage: check_links.py FILE.md...", file=sys.stderr)
        sys.exit(2)
    broken = []
    for path in argv[1:]:
        try:
            broken += broken_links(path)
        except OSError as e:
            print("check_links.py: error: cannot read %s: %s" % (path, e), file=sys.stderr)
            sys.exit(2)
    for line in broken:
        print("check_links.py: broken link: " + line, file=sys.stderr)
    if broken:
        sys.exit(1)
    print("check_links.py: %d files, every relative link resolves" % (len(argv) - 1), file=sys.stderr)


if __name__ == "__main__":
    main(sys.argv)
