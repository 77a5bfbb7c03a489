#!/usr/bin/env python3
"""Compares the outputs of two `paper_repro all` runs (scripts/fault-check.sh): every table (.tex)
and figure file (.csv, .png, .pdf) of the first folder must equal the second's byte for byte, except
  - the cells that time something: table columns headed "sec./shape" (tab:efficiency,
    tab:extended-timing, tab:heat-steps, tab:field-mode-heat-method) and the rows of
    tab:negative-insights that quote seconds per shape;
  - a PDF's creation/modification dates and /ID.
Prints one line per file that differs; exit 1 if any does.
Usage: fault-compare.py REFERENCE_OUT OTHER_OUT
"""
import pathlib
import re
import sys

TIMED_COLUMN = "sec./shape"
TIMED_ROW = re.compile(r"s per shape")
PDF_VOLATILE = re.compile(rb"/(CreationDate|ModDate) *\([^)]*\)|/ID *\[[^\]]*\]")


def split_cells(row):
    """The & separated cells of one LaTeX table row (a \\multicolumn counts as its span)."""
    cells = []
    for cell in re.split(r"(?<!\\)&", row):
        span = re.match(r"\s*\\multicolumn\{(\d+)\}", cell)
        cells.extend([cell] * (int(span.group(1)) if span else 1))
    return cells


def mask_timings(tex):
    lines = tex.split("\n")
    out, timed, in_body = [], set(), False
    for i, line in enumerate(lines):
        if line.startswith("\\toprule") and i + 1 < len(lines):
            header = split_cells(lines[i + 1])
            timed = {c for c, cell in enumerate(header) if TIMED_COLUMN in cell}
            out.append(line)
            continue
        if line.startswith("\\midrule"):
            in_body = True
        elif line.startswith("\\bottomrule"):
            in_body = False
        elif in_body and TIMED_ROW.search(line):
            line = "<row quoting timings>"
        elif in_body and timed and line.endswith("\\\\"):
            cells = split_cells(line[:-2])
            line = " & ".join("<timing>" if c in timed else cell.strip() for c, cell in enumerate(cells)) + " \\\\"
        out.append(line)
    return "\n".join(out)


def comparable(path, data):
    if path.suffix == ".tex":
        return mask_timings(data.decode("utf-8", "replace")).encode()
    if path.suffix == ".pdf":
        return PDF_VOLATILE.sub(b"", data)
    return data


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    reference, other = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
    files = sorted(p for p in reference.rglob("*") if p.is_file() and p.suffix in {".tex", ".csv", ".png", ".pdf"}
                   and p.parent.name in {"tables", "figures"})
    differing, exact, masked = [], 0, 0
    for path in files:
        twin = other / path.relative_to(reference)
        if not twin.exists():
            differing.append(f"{twin}: missing")
            continue
        a, b = path.read_bytes(), twin.read_bytes()
        if a == b:
            exact += 1
        elif comparable(path, a) == comparable(path, b):
            masked += 1
        else:
            differing.append(f"{twin}: differs from {path}")
    for line in differing:
        print("fault-compare: " + line)
    print(f"fault-compare: {len(files)} files: {exact} byte-identical, {masked} identical but for timings or PDF "
          f"dates, {len(differing)} differ", file=sys.stderr)
    return 1 if differing else 0


if __name__ == "__main__":
    sys.exit(main())
