"""The layout of a recording's text: encoding, delimiter, decimal mark, header and columns.

The rules are those of :mod:`seatss.iso2631.recording` (its "Format" and "Columns"),
whose :func:`~seatss.iso2631.recording.read_recording` uses this module:
:func:`read_head` finds the format from the start of a file, and :func:`plan_columns`
which columns are the time and the accelerations, and in which units. Reading the
samples (blocks, parsing, the time base) is left to ``recording``.

Examples
--------
>>> import pathlib, tempfile
>>> path = pathlib.Path(tempfile.mkdtemp()) / "ride.csv"
>>> _ = path.write_text("# bus\\ntime [ms];X [g];Z [g]\\n0;0,01;1,0\\n1;0,02;1,1\\n", encoding="utf-8")
>>> head = read_head(path)
>>> head.delimiter, head.decimal, head.header, head.comments
(';', ',', ('time [ms]', 'X [g]', 'Z [g]'), ('bus',))
>>> plan, time_unit, axis_units, *_ = plan_columns(path, head, None, None, None, {}, None)
>>> time_unit, axis_units, plan.time_scale
('ms', {'ax': 'g', 'az': 'g'}, 0.001)
"""

from __future__ import annotations

import codecs
import csv
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Mapping

from seatss.iso2631.assessment import AXES, evaluation_constant

__all__ = [
    "TIME_UNITS",
    "ACCELERATION_UNITS",
    "Head",
    "Plan",
    "read_head",
    "plan_columns",
    "parse_column_map",
]

#: Seconds per unit of a time column.
TIME_UNITS = {"s": 1.0, "ms": 1e-3, "us": 1e-6}
#: Acceleration units of a column, with the m/s^2 of one (g: standard gravity).
ACCELERATION_UNITS = ("m/s2", "g")
#: Bytes at the start (and end) of a file read to find its format.
_SNIFF_BYTES = 64 << 10
#: Data lines looked at to find the delimiter, decimal mark and time resolution.
SNIFF_LINES = 200
#: A header must start within this many bytes (comment lines before it included).
_MAX_HEADER_BYTES = 1 << 20
_DELIMITERS = ("\t", ";", ",", "|", " ")
#: How each delimiter is named in a report.
DELIMITER_NAMES = {"\t": "tab", ";": "semicolon", ",": "comma", "|": "bar", " ": "spaces"}

_TIME_NAME = re.compile(r"^(?:time|t|timestamp)(?:_(s|ms|us|µs|μs))?$")
_AXIS_NAME = re.compile(r"^(?:a|acc|accel|acceleration)?_?([xyz])$")
_BRACKETS = re.compile(r"^(.*?)\s*[\[(]\s*([^\])]*?)\s*[\])]\s*$")
_NUMBER = re.compile(r"^[+-]?(\d*)(?:[.,](\d*))?(?:[eE]([+-]?\d+))?$")
_DECIMAL_COMMA = re.compile(r"^[+-]?\d*,\d+(?:[eE][+-]?\d+)?$")


def _standard_gravity() -> float:
    return float(evaluation_constant("recording", "standard_gravity_m_s2"))


# --------------------------------------------------------------------------- names and units

def _split_name(cell: str) -> tuple[str, str | None]:
    """``("time", "ms")`` for ``Time [ms]``; the base name lower-case with ``_`` separators."""
    match = _BRACKETS.match(cell)
    base, unit = (match.group(1), match.group(2)) if match else (cell, None)
    return re.sub(r"[\s\-.]+", "_", base.strip().lower()).strip("_"), unit


def _time_unit_of(cell: str) -> tuple[bool, str | None]:
    """Whether a header cell names a time column, and the unit it states (or None)."""
    base, bracket = _split_name(cell)
    match = _TIME_NAME.match(base)
    if not match:
        return False, None
    unit = match.group(1) or bracket
    return True, None if unit is None else _normal_time_unit(unit, cell)


def _normal_time_unit(unit: str, where: str) -> str:
    text = unit.strip().lower().replace("µ", "u").replace("μ", "u")
    text = {"sec": "s", "secs": "s", "seconds": "s", "msec": "ms", "usec": "us"}.get(text, text)
    if text not in TIME_UNITS:
        raise ValueError(f"time unit {unit!r} of {where!r}: expected one of {', '.join(TIME_UNITS)}")
    return text


def _axis_of(cell: str) -> tuple[str | None, str | None]:
    """``("az", "g")`` for ``Z [g]``: the axis a header cell names (or None) and its stated unit."""
    base, bracket = _split_name(cell)
    match = _AXIS_NAME.match(base)
    return (f"a{match.group(1)}" if match else None), bracket


def _normal_acceleration_unit(unit: str, where: str) -> str:
    text = unit.strip().lower().replace(" ", "").replace("²", "2").replace("^", "").replace("**", "")
    text = text.replace("·", "*").replace("*", "")
    if text in ("m/s2", "ms-2", "m/s/s"):
        return "m/s2"
    if text in ("g", "gn", "g0"):
        return "g"
    raise ValueError(f"unit {unit!r} of {where!r} is not an acceleration unit seatss reads "
                     f"({', '.join(ACCELERATION_UNITS)})")


def parse_column_map(text: str | Mapping[str, str] | None) -> dict[str, str]:
    """``ax=COL,ay=COL,az=COL`` (``--columns``) as ``{axis: column}``.

    Examples
    --------
    >>> parse_column_map("az=Acc Z [g], ax=X")
    {'az': 'Acc Z [g]', 'ax': 'X'}
    """
    if text is None:
        return {}
    if isinstance(text, Mapping):
        items = list(text.items())
    else:
        items = []
        for part in text.split(","):
            axis, sep, column = part.partition("=")
            if not sep or not axis.strip() or not column.strip():
                raise ValueError(f"--columns expects AXIS=COLUMN pairs separated by commas "
                                 f"(ax=X,az=Z), got {text!r}")
            items.append((axis, column))
    out: dict[str, str] = {}
    for axis, column in items:
        axis = str(axis).strip().lower()
        if axis not in AXES:
            raise ValueError(f"--columns: {axis!r} is not an axis; axes are {', '.join(AXES)}")
        if axis in out:
            raise ValueError(f"--columns names {axis} twice")
        out[axis] = str(column).strip()
    return out


# --------------------------------------------------------------------------- format

def _encoding(path: Path, head: bytes) -> str:
    if head.startswith((codecs.BOM_UTF32_LE, codecs.BOM_UTF32_BE)):
        return "utf-32"
    if head.startswith((codecs.BOM_UTF16_LE, codecs.BOM_UTF16_BE)):
        return "utf-16"
    if head.startswith(codecs.BOM_UTF8):
        return "utf-8-sig"
    if b"\x00" in head:
        line = head[:head.index(b"\x00")].count(b"\n") + 1
        raise ValueError(f"{path}, line {line}: NUL bytes: not a text file, or UTF-16 without a byte order "
                         f"mark; save it as UTF-8 text")
    try:
        codecs.getincrementaldecoder("utf-8")().decode(head, final=False)
        return "utf-8"
    except UnicodeDecodeError:
        pass
    try:
        head.decode("cp1252")
        return "cp1252"
    except UnicodeDecodeError as error:
        line = head[:error.start].count(b"\n") + 1
        raise ValueError(f"{path}, line {line}: byte {head[error.start:error.start + 1]!r} is neither UTF-8 nor "
                         f"Windows-1252 text; save the file as UTF-8") from None


def ascii_compatible(encoding: str) -> bool:
    """Whether byte offsets of lines in ``encoding`` can be found by counting ``\\n`` bytes."""
    return encoding in ("utf-8", "utf-8-sig", "cp1252")


def split_fields(line: str, delimiter: str) -> list[str]:
    """The cells of one line (``" "``: runs of spaces; otherwise CSV quoting rules)."""
    if delimiter == " ":
        return line.split()
    return [cell.strip() for cell in next(csv.reader([line], delimiter=delimiter))]


def _is_number(cell: str, decimal: str) -> bool:
    text = cell.strip().strip('"')
    if decimal == ",":
        text = text.replace(",", ".")
    try:
        float(text)
    except ValueError:
        return False
    return True


def _delimiter(header: str, sample: list[str]) -> str:
    lines = [header, *sample]
    for candidate in _DELIMITERS:
        counts = {len(split_fields(line, candidate)) for line in lines}
        if len(counts) == 1 and counts.pop() >= 2:
            return candidate
    return ","


def _decimal(path: Path, delimiter: str, sample: list[str], first_line: int) -> str:
    if delimiter == ",":
        return "."
    comma = dot = None
    for number, line in enumerate(sample, start=first_line):
        for cell in split_fields(line, delimiter):
            text = cell.strip('"')
            if _DECIMAL_COMMA.match(text) and comma is None:
                comma = (number, text)
            elif "." in text and _is_number(text, ".") and dot is None:
                dot = (number, text)
    if comma and dot:
        raise ValueError(f"{path}, line {max(comma[0], dot[0])}: numbers with a decimal comma "
                         f"({comma[1]!r}, line {comma[0]}) and with a decimal point ({dot[1]!r}, line {dot[0]})")
    return "," if comma else "."


def printed_resolution(cells: list[str]) -> float | None:
    """The finest resolution printed among number cells (``0.001`` for ``1.234``)."""
    finest = None
    for cell in cells:
        match = _NUMBER.match(cell.strip().strip('"'))
        if not match:
            continue
        decimals = len(match.group(2) or "")
        exponent = int(match.group(3) or 0)
        step = 10.0 ** (exponent - decimals)
        finest = step if finest is None else min(finest, step)
    return finest


@dataclass(frozen=True)
class Head:
    """What the start of a file says: encoding, comments, header, first data lines, delimiter, decimal."""

    encoding: str
    comments: tuple[str, ...]
    header_line: int          # 0: no header
    header: tuple[str, ...]   # cells (numbers "1", "2", ... without a header)
    data_line: int            # line of the first data line
    data_offset: int          # bytes (ASCII-compatible encodings) or lines to skip (others)
    sample: tuple[str, ...]
    delimiter: str
    decimal: str


def read_head(path: Path) -> Head:
    """The format of ``path`` from its first bytes (up to ``SNIFF_LINES`` data lines)."""
    with open(path, "rb") as handle:
        raw = handle.read(_SNIFF_BYTES)
        at_end = len(raw) < _SNIFF_BYTES
        encoding = _encoding(path, raw)
        while not at_end and len(raw) < _MAX_HEADER_BYTES and raw.count(b"\n") <= SNIFF_LINES + 50:
            more = handle.read(_SNIFF_BYTES)
            at_end = len(more) < _SNIFF_BYTES
            raw += more
    if ascii_compatible(encoding):
        text = raw.decode(encoding, errors="replace")
        lines = text.split("\n")
        raw_lines = raw.split(b"\n")
    else:
        text = raw.decode(encoding, errors="ignore")
        lines = text.split("\n")
        raw_lines = None
    if "\r" in text and "\n" not in text:
        raise ValueError(f"{path}: lines end in CR only (old Mac text); save the file with LF or CRLF line ends")
    complete = lines if at_end else lines[:-1]
    comments: list[str] = []
    header_index = None
    for index, line in enumerate(complete):
        stripped = line.strip()
        if not stripped:
            continue
        if stripped.startswith("#"):
            comments.append(stripped.lstrip("#").strip())
            continue
        header_index = index
        break
    if header_index is None:
        raise ValueError(f"{path}: no header line and no data (only comments or blank lines)")
    header_text = complete[header_index].strip()
    sample: list[str] = []
    for line in complete[header_index + 1:]:
        stripped = line.strip()
        if stripped and not stripped.startswith("#"):
            sample.append(stripped)
        if len(sample) >= SNIFF_LINES:
            break
    delimiter = _delimiter(header_text, sample)
    cells = split_fields(header_text, delimiter)
    decimal = _decimal(path, delimiter, [header_text, *sample], header_index + 1)
    no_header = all(_is_number(cell, decimal) for cell in cells)
    if no_header:
        sample = [header_text, *sample][:SNIFF_LINES]
        data_index = header_index
        header = tuple(str(i) for i in range(1, len(cells) + 1))
        header_line = 0
    else:
        data_index = header_index + 1
        header = tuple(cell.strip('"').strip() for cell in cells)
        header_line = header_index + 1
    if raw_lines is not None:
        offset = sum(len(line) + 1 for line in raw_lines[:data_index])
    else:
        offset = data_index
    return Head(encoding, tuple(comments), header_line, header, data_index + 1, offset, tuple(sample),
                 delimiter, decimal)


# --------------------------------------------------------------------------- columns

def _find_column(name: str, header: tuple[str, ...], what: str, path: Path, line: int) -> int:
    if name in header:
        return header.index(name)
    lower = [cell.lower() for cell in header]
    if lower.count(name.lower()) == 1:
        return lower.index(name.lower())
    if name.isdigit() and 1 <= int(name) <= len(header):
        return int(name) - 1
    raise ValueError(f"{path}, line {line}: {what}: no column {name!r}; columns: {', '.join(map(repr, header))}")


@dataclass(frozen=True)
class Plan:
    """Which columns are read, and how they become seconds and m/s^2."""

    ncols: int
    time_index: int | None
    time_scale: float
    axis_index: dict
    axis_scale: dict


def plan_columns(path: Path, head: Head, time_column, time_unit, fs_hz, columns: dict, units) -> tuple:
    """The columns read and their units: ``(plan, time_unit, axis_units, all_units_stated, ignored, used)``.

    The arguments are those of :func:`seatss.iso2631.recording.read_recording`; every
    contradiction between them and the header is refused, naming the file and line.
    """
    header = head.header
    line = head.header_line or head.data_line
    if len(set(header)) != len(header):
        repeated = sorted({c for c in header if header.count(c) > 1})
        raise ValueError(f"{path}, line {line}: column {', '.join(map(repr, repeated))} appears twice")
    empty = [i + 1 for i, cell in enumerate(header) if not cell]
    if empty:
        raise ValueError(f"{path}, line {line}: column {empty[0]} has no name")
    if time_unit is not None:
        time_unit = _normal_time_unit(time_unit, "--time-unit")
    if units is not None and units not in ACCELERATION_UNITS:
        raise ValueError(f"--units must be one of {', '.join(ACCELERATION_UNITS)}, got {units!r}")
    if head.header_line == 0 and not columns:
        raise ValueError(f"{path}, line {line}: the first line holds numbers, not column names; name the "
                         f"columns by number (from 1): --columns az=2 with --time-column 1, or --fs HZ")

    # the time column
    time_index = None
    stated_time_unit = None
    if time_column is not None:
        if fs_hz is not None:
            raise ValueError("give either --time-column or --fs, not both")
        time_index = _find_column(str(time_column), header, "--time-column", path, line)
        stated_time_unit = _time_unit_of(header[time_index])[1] if head.header_line else None
    else:
        candidates = [i for i, cell in enumerate(header) if head.header_line and _time_unit_of(cell)[0]]
        if fs_hz is not None:
            if candidates and not columns:
                raise ValueError(f"{path}, line {line}: the file has a time column {header[candidates[0]]!r}; "
                                 f"--fs is for a file without one (or name the axes with --columns to leave it out)")
        elif len(candidates) > 1:
            raise ValueError(f"{path}, line {line}: several time columns "
                             f"({', '.join(repr(header[i]) for i in candidates)}); name one with --time-column")
        elif candidates:
            time_index = candidates[0]
            stated_time_unit = _time_unit_of(header[time_index])[1]
        else:
            raise ValueError(f"{path}, line {line}: no time column (time_s, time, t or timestamp, a unit in "
                             f"brackets allowed); name it with --time-column, or give --fs HZ for a file "
                             f"without one")
    if time_index is not None and stated_time_unit and time_unit and stated_time_unit != time_unit:
        raise ValueError(f"{path}, line {line}: column {header[time_index]!r} is in {stated_time_unit}, "
                         f"but --time-unit says {time_unit}")
    unit = stated_time_unit or time_unit

    # the acceleration columns
    axis_index: dict[str, int] = {}
    if columns:
        for axis, name in columns.items():
            index = _find_column(name, header, f"--columns {axis}", path, line)
            if index == time_index:
                raise ValueError(f"--columns {axis}={name}: that is the time column")
            if index in axis_index.values():
                raise ValueError(f"--columns: column {header[index]!r} is given for two axes")
            axis_index[axis] = index
    else:
        unknown = []
        for index, cell in enumerate(header):
            if index == time_index:
                continue
            axis, _ = _axis_of(cell)
            if axis is None:
                unknown.append(cell)
            elif axis in axis_index:
                raise ValueError(f"{path}, line {line}: columns {header[axis_index[axis]]!r} and {cell!r} are "
                                 f"both {axis}; pick one with --columns")
            else:
                axis_index[axis] = index
        if unknown:
            raise ValueError(f"{path}, line {line}: unknown column {', '.join(map(repr, unknown))}; seatss reads a "
                             f"time column and ax, ay, az (or x, y, z; a unit in brackets allowed); name the axes "
                             f"with --columns to leave other columns out")
        if not axis_index:
            raise ValueError(f"{path}, line {line}: no acceleration column; expected any of {', '.join(AXES)} "
                             f"(or x, y, z) besides the time column")
    axis_index = {axis: axis_index[axis] for axis in AXES if axis in axis_index}
    axis_units: dict[str, str] = {}
    stated_all = True
    for axis, index in axis_index.items():
        _, bracket = _axis_of(header[index]) if head.header_line else (None, None)
        stated = _normal_acceleration_unit(bracket, header[index]) if bracket else None
        if stated and units and stated != units:
            raise ValueError(f"{path}, line {line}: column {header[index]!r} is in {stated}, but --units says {units}")
        axis_units[axis] = stated or units or "m/s2"
        stated_all &= bool(stated or units)
    used = set(axis_index.values()) | ({time_index} if time_index is not None else set())
    ignored = tuple(cell for i, cell in enumerate(header) if i not in used)
    gravity = _standard_gravity()
    plan = Plan(len(header), time_index, TIME_UNITS[unit or "s"],
                 axis_index, {axis: gravity if u == "g" else 1.0 for axis, u in axis_units.items()})
    columns_used = ({"time": header[time_index]} if time_index is not None else {})
    columns_used.update({axis: header[index] for axis, index in axis_index.items()})
    return plan, unit, axis_units, stated_all, ignored, columns_used
