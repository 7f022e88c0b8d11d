#!/usr/bin/python3
"""Writes the output of `mvrp options` between the GENERATED OPTION TABLES markers of
docs/scenes.md (run after changing an options declaration; tests/app/options_doc_test.py checks it).

    /usr/bin/python3 scripts/gen_option_docs.py [MVRP_EXE]
"""
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DOC = os.path.join(ROOT, "docs", "scenes.md")
BEGIN = "<!-- BEGIN GENERATED OPTION TABLES"
END = "<!-- END GENERATED OPTION TABLES -->"


def splice(doc, tables):
    """The document with the block between the markers replaced by `tables`."""
    b = doc.index(BEGIN)
    b = doc.index("\n", b) + 1
    e = doc.index(END)
    return doc[:b] + "\n" + tables + "\n" + doc[e:]


def main():
    exe = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "build", "app", "mvrp")
    tables = subprocess.run([exe, "options"], check=True, capture_output=True, text=True).stdout
    with open(DOC, encoding="utf-8") as f:
        doc = f.read()
    new = splice(doc, tables)
    tmp = DOC + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(new)
    os.replace(tmp, DOC)
    print("gen_option_docs: docs/scenes.md " + ("unchanged" if new == doc else "updated"))


if __name__ == "__main__":
    main()
