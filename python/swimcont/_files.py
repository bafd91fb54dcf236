"""The strict readers of the text files of an output folder (swimcont.read uses them): a file
that is not as swimcont writes it is a DataError naming the file and the line
("FILE:LINE: problem"), so that a cut-short or edited file is reported where it is wrong.
Pure Python (csv, json) and NumPy."""
import csv
import json
import math

import numpy as np


class DataError(ValueError):
    """A data file of an output folder that cannot be read as swimcont writes it."""

    def __init__(self, path, line, problem):
        ValueError.__init__(self, "%s:%s: %s" % (path, line, problem) if line else "%s: %s" % (path, problem))
        self.path, self.line, self.problem = str(path), line, problem


def _line_of(text, position):
    return text.count("\n", 0, position) + 1


def _text(path):
    try:
        with open(path) as f:
            return f.read()
    except UnicodeDecodeError as error:
        raise DataError(path, None, "not text (%s)" % error)


def read_json(path, expect=dict):
    """The JSON value of a file, which must be of type `expect` (a dict or a list)."""
    text = _text(path)
    try:
        value = json.loads(text)
    except ValueError as error:
        line = getattr(error, "lineno", None)
        reason = getattr(error, "msg", str(error))
        if getattr(error, "colno", None):
            reason += " (column %d)" % error.colno
        if text.strip() and text.rstrip()[-1] not in "]}":
            reason += "; the file is cut short"
        raise DataError(path, line, "not valid JSON: %s" % reason)
    if not isinstance(value, expect):
        raise DataError(path, 1, "expected a JSON %s, got %s" % (
            "object" if expect is dict else "array", type(value).__name__))
    return value


def json_array_lines(text):
    """The line of each element of the (valid) top-level JSON array in text."""
    decoder, lines, i = json.JSONDecoder(), [], text.index("[") + 1
    space = " \t\r\n"
    while True:
        while i < len(text) and text[i] in space:
            i += 1
        if i >= len(text) or text[i] == "]":
            return lines
        lines.append(_line_of(text, i))
        _, i = decoder.raw_decode(text, i)
        while i < len(text) and text[i] in space + ",":
            i += 1


def read_points(path):
    """special_points.json / user_points.json: an array of objects, each with an integer "label"
    and a string "type" (a point without them is a DataError at its line)."""
    data = read_json(path, expect=list)
    lines = json_array_lines(_text(path))
    for k, (p, line) in enumerate(zip(data, lines)):
        if not isinstance(p, dict):
            raise DataError(path, line, "point %d is not an object" % k)
        for key, kind in (("label", int), ("type", str)):
            if key not in p:
                raise DataError(path, line, "point %d has no \"%s\"" % (k, key))
            if not isinstance(p[key], kind) or isinstance(p[key], bool):
                raise DataError(path, line, "point %d: \"%s\" is %s, not %s" % (
                    k, key, json.dumps(p[key]), "an integer" if kind is int else "a string"))
    return data


class Column(list):
    """The text cells of one CSV column, with the file and the line of each cell."""

    def __init__(self, path, name):
        list.__init__(self)
        self.path, self.name, self.lines = path, name, []


class Columns(dict):
    """name -> Column; a column the file lacks is a DataError naming the header's line."""

    def __init__(self, path, names):
        dict.__init__(self, ((n, Column(path, n)) for n in names))
        self.path, self.names = path, names

    def __missing__(self, name):
        raise DataError(self.path, 1, "no column '%s' in the header (it has: %s)" % (name, ", ".join(self.names)))


def read_csv(path):
    """Columns of a CSV file with a header: (names, Columns). Every row must have one cell per
    column of the header (a shorter last row: the file was cut short)."""
    text = _text(path)
    reader = csv.reader(text.splitlines(keepends=True))
    try:
        rows = [(reader.line_num, row) for row in reader]
    except csv.Error as error:
        raise DataError(path, reader.line_num, "not CSV (%s)" % error)
    if not rows or not rows[0][1]:
        raise DataError(path, 1, "empty: no header line")
    names = rows[0][1]
    for k, n in enumerate(names):
        if not n.strip():
            raise DataError(path, 1, "column %d of the header has no name" % (k + 1))
        if n in names[:k]:
            raise DataError(path, 1, "the header names column '%s' twice" % n)
    columns = Columns(path, names)
    for index, (line, row) in enumerate(rows[1:]):
        if not row:
            continue
        if len(row) != len(names):
            cut = " (the file is cut short)" if index == len(rows) - 2 and not text.endswith("\n") else ""
            raise DataError(path, line, "%d cells, but the header has %d columns%s" % (len(row), len(names), cut))
        for n, v in zip(names, row):
            columns[n].append(v)
            columns[n].lines.append(line)
    return names, columns


def numbers(texts):
    """The cells as floats: an empty cell is a missing value (NaN); other text is a DataError
    naming the file, line and column."""
    out = np.empty(len(texts))
    for i, t in enumerate(texts):
        if not t.strip():
            out[i] = math.nan
            continue
        try:
            out[i] = float(t)
        except ValueError:
            if isinstance(texts, Column):
                raise DataError(texts.path, texts.lines[i], "column '%s': '%s' is not a number" % (texts.name, t))
            out[i] = math.nan
    return out


def _integers(texts):
    try:
        return np.array([int(t) for t in texts], dtype=int)
    except ValueError:
        return None


def numeric_columns(path, text_columns=(), required=()):
    """(names, {name: array}) of a CSV file: integer columns as int arrays, the others as floats
    (checked, DataError at the cell), the columns named in text_columns as object arrays of the
    text; a required column the header lacks is a DataError naming the header."""
    names, columns = read_csv(path)
    for name in required:
        columns[name]  # noqa: B018  (Columns.__missing__ raises the DataError)
    out = {}
    for n in names:
        if n in text_columns:
            out[n] = np.array(list(columns[n]), dtype=object)
            continue
        ints = _integers(columns[n]) if columns[n] else None
        out[n] = ints if ints is not None else numbers(columns[n])
    return names, out
