"""What bench/plot.py and bench/stability_table.py both read: a results file of the benchmark
program ('# key = value' header lines, then a CSV column row and its rows), and the key a case
family's name becomes (as bench/stability.h's stability_key makes it)."""


class ResultsError(Exception):
    """The results file cannot be used: the message names the file and the reason."""


def read_header_and_lines(path):
    """Returns (header dict, the CSV's lines: the column row and its rows, blank lines left out)."""
    header = {}
    lines = []
    try:
        with open(path, newline="") as f:
            for line in f:
                if line.startswith("#"):
                    key, sep, value = line[1:].partition("=")
                    if sep:
                        header[key.strip()] = value.strip()
                elif line.strip():
                    lines.append(line)
    except OSError as e:
        raise ResultsError(f"{path}: cannot read: {e.strerror}")
    return header, lines


def slug(text):
    """A family's name as a key or in a file name: lower-case letters and digits, '_' between."""
    out = ""
    for c in text:
        if c.isascii() and c.isalnum():
            out += c.lower()
        elif out and not out.endswith("_"):
            out += "_"
    return out.rstrip("_")
