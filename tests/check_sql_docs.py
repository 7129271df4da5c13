#!/usr/bin/env python3
"""Every ```sql block of the given Markdown files runs against an empty database made from
results/schema.sql, and every code fence is closed: a documented query that names a column the
schema does not have fails here, not on a user's first day.

usage: tests/check_sql_docs.py results/schema.sql FILE.md ..."""
import sqlite3
import sys


def sql_blocks(path):
    """(line number, text) of each ```sql block; an error when a fence is left open."""
    blocks, current, start, fence_open = [], None, 0, False
    with open(path, encoding="utf-8") as f:
        for n, line in enumerate(f, 1):
            if line.startswith("```"):
                if not fence_open:
                    fence_open, start = True, n
                    current = [] if line.strip() == "```sql" else None
                else:
                    fence_open = False
                    if current is not None:
                        blocks.append((start, "".join(current)))
                continue
            if fence_open and current is not None:
                current.append(line)
    if fence_open:
        raise SystemExit(f"{path}:{start}: code block never closed")
    return blocks


def statements(text):
    """The complete statements of a block, in order."""
    out, pending = [], ""
    for line in text.splitlines(keepends=True):
        pending += line
        if sqlite3.complete_statement(pending):
            out.append(pending.strip())
            pending = ""
    if pending.strip() and not all(l.strip().startswith("--") or not l.strip() for l in pending.splitlines()):
        out.append(pending.strip())  # an unterminated last statement still has to run
    return out


def main(argv):
    if len(argv) < 3:
        raise SystemExit(__doc__)
    db = sqlite3.connect(":memory:")
    with open(argv[1], encoding="utf-8") as f:
        db.executescript(f.read())
    failed = checked = 0
    for path in argv[2:]:
        for line, block in sql_blocks(path):
            for stmt in statements(block):
                checked += 1
                try:
                    db.execute(stmt).fetchall()
                except sqlite3.Error as e:
                    failed += 1
                    print(f"{path}:{line}: {e}: {stmt.splitlines()[-1]}", file=sys.stderr)
    if failed:
        raise SystemExit(f"check-sql-docs: {failed} of {checked} documented statements fail")
    print(f"check-sql-docs: ok ({checked} statements)")


if __name__ == "__main__":
    main(sys.argv)
