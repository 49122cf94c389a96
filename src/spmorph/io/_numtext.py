"""Numbers as text, many at a time: exact decimal doubles and integers for the ASCII writers.

Python's ``repr`` gives each double the shortest decimal string that reads
back to it, one float at a time (about a third of a microsecond each, which
is most of the time of writing a large ASCII mesh).  Here whole arrays are
converted with numpy operations, to the same shortest digits:

* ``|x|`` is scaled to ``y = |x| * 10**(16 - E)`` in ``[1e16, 1e17)``
  (``E`` the decimal exponent) as an unevaluated sum of two doubles
  (Dekker, "A floating-point technique for extending the available
  precision", Numerische Mathematik 18, 1971: the split product, exact, and
  ``10**k`` stored as the sum of two doubles), accurate to about 1e-14 of a
  unit of its last integer digit;
* ``y`` rounded to 15, 16 and 17 significant digits is tested against the
  interval of reals that round to ``x`` (half the gap to each neighbouring
  double; the gap below a power of two is half the one above), and the
  shortest that lies inside it, with a margin far above the arithmetic's
  error, is kept.  Seventeen digits always lie inside (Matula, "In-and-out
  conversions", Communications of the ACM 11, 1968); one to fifteen are
  found by dropping the trailing zeros of the fifteen-digit rounding, the
  only fifteen-digit decimal that can lie inside.  The digits are those of
  ``repr`` (Steele and White, "How to print floating-point numbers
  accurately", PLDI 1990: the shortest, and the nearest of the shortest),
  except that where two candidates are equally good the choice may differ;
  either reads back to the same double.  Where ``repr``'s decimal lies
  exactly halfway between two doubles (it reads back by the rule of ties to
  even), which happens only for integers above ``2**53``, it is refused as
  too close to call, and a longer one written.

Every string reads back bit for bit through a correctly rounded decimal
parser (C's ``strtod``, VTK, numpy, Python's ``float``).  Numbers from
``1e-4`` to below ``1e5`` are written positionally (``0.00125``,
``123.5``, ``20.0``), others as ``1.25e-05``; zeros as ``0.0`` and
``-0.0``.  NaN, infinities and magnitudes outside ``[1e-99, 9e99)`` (where
the exponent would need three digits) are written by ``repr``, one by one.

Each number is laid out in a fixed-width row of bytes (the separator
before it, its sign, its digits in groups looked up in tables), ``NUL``
where a character is absent, and the rows are joined by dropping the
``NUL`` bytes, a few thousand numbers at a time.
"""

from __future__ import annotations

from collections.abc import Iterator
from fractions import Fraction
from functools import cache

import numpy as np

__all__ = ["format_numbers", "number_text"]

_CHUNK = 1 << 14  # numbers per pass: the temporaries of a pass stay in cache
_ZERO, _DOT, _MINUS, _PLUS, _NUL = b"0.-+\0"
#: the byte before a number, by kind: 0 the first number, 1 within a line, 2 the first of a line
_SEPARATORS = (b"", b" ", b"\n")
_SPLIT = 134217729.0  # 2**27 + 1 (Dekker's split of a double into two 26-bit halves)
_LOWEST, _HIGHEST = 1e-99, 9e99  # the fast path's magnitudes: two-digit exponents
_K_MIN, _K_MAX = 16 - 100, 16 + 100  # 10**k for E in [-100, 100] (an estimate off by one included)
_MARGIN = 1.0 - 2.0**-36  # relative: some 300 times the arithmetic's error (below 4e-14 of a half-gap)
_INT_LIMIT = 10**18  # integers of up to 18 digits take the fast path


def format_numbers(values: np.ndarray, per_line: int) -> bytes:
    """``values`` (flattened, C order) as text: ``per_line`` numbers a line, separated by one space.

    Integers in decimal; floats (of any width, taken as float64) as the
    shortest decimal that reads back to the float64 exactly (see the module
    docstring).  Every line, the last too, ends with a newline; no values
    give ``b""``.
    """
    return b"".join(number_text(values, per_line))


def number_text(values: np.ndarray, per_line: int) -> Iterator[bytes]:
    """The text of :func:`format_numbers` in pieces of a few thousand numbers (to write as they come)."""
    flat = np.asarray(values).reshape(-1)
    n = flat.size
    if n == 0:
        return
    if flat.dtype.kind in "iub":
        bottom, top = int(flat.min()), int(flat.max())
        if bottom <= -_INT_LIMIT or top >= _INT_LIMIT:
            yield _by_repr(flat.tolist(), _kinds(0, n, per_line)) + b"\n"
            return
        digits = len(str(max(top, -bottom)))
        words = 1 if digits + (bottom < 0) <= 7 else 2 if digits <= 14 else 3
        v = flat.astype(np.int64, copy=False)
        for s in range(0, n, _CHUNK):
            yield _int_chunk(v[s:s + _CHUNK], _kinds(s, min(n, s + _CHUNK), per_line), words)
    else:
        x = flat.astype(np.float64, copy=False)
        for s in range(0, n, _CHUNK):
            yield _float_chunk(x[s:s + _CHUNK], _kinds(s, min(n, s + _CHUNK), per_line))
    yield b"\n"


def _kinds(start: int, stop: int, per_line: int) -> np.ndarray:
    """The separator before each of numbers ``start`` to ``stop`` (an index into :data:`_SEPARATORS`)."""
    kind = np.ones(stop - start, dtype=np.int64)
    kind[-start % per_line::per_line] = 2
    if start == 0:
        kind[0] = 0
    return kind


def _by_repr(items: list, kind: np.ndarray) -> bytes:
    """Python's own text of ``items`` with their separators (values outside the vectorized paths)."""
    return b"".join(
        _SEPARATORS[k] + repr(item).encode("ascii") for k, item in zip(kind.tolist(), items, strict=True)
    )


def _joined(rows: np.ndarray) -> bytes:
    return rows.tobytes().translate(None, b"\0")


# -- integers ----------------------------------------------------------------------------------------
#
# An integer's row is 8, 16 or 24 bytes: its digits right-aligned (4-digit groups from a table), the
# leading zeros masked to NUL, and the separator and sign just before the first digit.


def _int_chunk(v: np.ndarray, kind: np.ndarray, words: int) -> bytes:
    negative = v < 0
    a = np.abs(v)
    if words == 1:
        eights = [a]
    elif words == 2:
        high = a // 10**8
        eights = [high, a - high * 10**8]
    else:
        high = a // 10**16
        rest = a - high * 10**16
        middle = rest // 10**8
        eights = [high, middle, rest - middle * 10**8]
    left, right, lengths = _word_tables()
    cells = []
    for eight in eights:  # an 8-byte word of 8 digits: two groups of 4 from the tables
        upper = eight // 10**4
        lower = eight - upper * 10**4
        cells.append(left[upper] | right[lower])
    if words == 1:
        short = lengths[lower]  # (upper, lower: those of the one word)
        digits = short + (upper > 0) * (4 + lengths[upper] - short)
    else:
        digits = np.searchsorted(_powers_of_ten(), a, side="right") + 1
    keep, before = _int_masks(words)
    lead = (kind * 2 + negative) * (8 * words + 1) + digits
    for j in range(words):
        cells[j] = (cells[j] & keep[j][digits]) | before[j][lead]
    return _joined(cells[0] if words == 1 else np.stack(cells, axis=1))


@cache
def _powers_of_ten() -> np.ndarray:
    return 10 ** np.arange(1, 19, dtype=np.int64)


@cache
def _int_masks(words: int) -> tuple[list[np.ndarray], list[np.ndarray]]:
    """Lookup tables for rows of ``words`` 8-byte words, word by word.

    The mask that keeps the last ``d`` bytes, ``[d]``, and the separator and
    sign before them, ``[(kind * 2 + negative) * (8 * words + 1) + d]``.
    """
    width = 8 * words
    keep = np.zeros((width + 1, width), dtype=np.uint8)
    before = np.zeros((3, 2, width + 1, width), dtype=np.uint8)
    for d in range(1, width + 1):
        keep[d, width - d:] = 0xFF
        for kind, sep in enumerate(_SEPARATORS):
            for negative in (0, 1):
                text = sep + b"-" * negative
                if len(text) <= width - d:
                    before[kind, negative, d, width - d - len(text):width - d] = np.frombuffer(text, np.uint8)
    keep_words = keep.view(np.uint64)
    before_words = before.reshape(-1, width).view(np.uint64)
    return (
        [keep_words[:, j].copy() for j in range(words)],
        [before_words[:, j].copy() for j in range(words)],
    )


# -- floats ------------------------------------------------------------------------------------------
#
# A float's row (32 bytes):
#   0..7    separator, sign, then right-aligned "d." | "d.0" | "d" | "0.d" | "0.0d" | "0.00d" | "0.000d"
#   8..15   digits 2-5, with the point when it falls among them (1 <= E <= 4), trailing zeros dropped
#   16..27  digits 6-9, 10-13, 14-17 (4 each), trailing zeros dropped
#   28..31  "e+dd" / "e-dd" (scientific) or NUL


def _float_chunk(x: np.ndarray, kind: np.ndarray) -> bytes:
    a = np.abs(x)
    fast = (a >= _LOWEST) & (a < _HIGHEST)  # False for zeros, NaN and the infinities too
    all_fast = bool(fast.all())
    if not all_fast:
        a = np.where(fast, a, 1.0)
    E = np.floor(np.log10(a)).astype(np.int64)
    hi, lo, ph = _scaled(a, E)
    floor_lo = np.floor(lo)
    Y = hi.astype(np.int64) + floor_lo.astype(np.int64)  # y = Y + frac, 0 <= frac < 1 (hi is an integer)
    wrong = np.flatnonzero((Y < 10**16) | (Y >= 10**17))  # log10 off by one, next to a power of ten
    if wrong.size:
        E[wrong] += np.where(Y[wrong] < 10**16, -1, 1)
        hi[wrong], lo[wrong], ph[wrong] = _scaled(a[wrong], E[wrong])
        floor_lo[wrong] = np.floor(lo[wrong])
        Y[wrong] = hi[wrong].astype(np.int64) + floor_lo[wrong].astype(np.int64)
        fast &= (Y >= 10**16) & (Y < 10**17)  # (always, after the correction; kept as a guard)
    frac = lo - floor_lo
    half_up = (0.5 * _MARGIN) * np.spacing(a) * ph  # half the gap to the next double, in units of y
    power_of_two = (a.view(np.int64) & ((1 << 52) - 1)) == 0
    half_down = half_up * (1.0 - 0.5 * power_of_two)  # below a power of two the gap halves
    # 17 significant digits: the nearest always reads back (it is within half a unit, and the half-gaps,
    # even below a power of two, are above 0.55 units); then 16 and 15 where they do, the shortest last
    D = Y + ((frac > 0.5) | ((frac == 0.5) & (Y & 1 == 1)))  # to nearest, ties to even (as repr)
    for q in (10, 100):  # the multiples of q on either side of y
        quotient = Y // q
        below = (Y - quotient * q) + frac  # y - quotient * q
        above = q - below  # (quotient + 1) * q - y
        fits_below, fits_above = below < half_down, above < half_up
        # the nearer of the two that fit (ties to even); the farther one only where the nearer does not
        # (next to a power of two, where the gap below is half the gap above)
        nearer_below = (below < above) | ((below == above) & (quotient & 1 == 0))
        up = fits_above & ~(fits_below & nearer_below)
        D += (fits_below | fits_above) * ((quotient + up) * q - D)
    carry = np.flatnonzero(D == 10**17)  # 99999999999999999.7 rounded up
    D[carry] = 10**16
    E[carry] += 1
    if not all_fast:  # zeros; and NaN, infinities and extreme magnitudes laid out as zeros, then overwritten
        D[~fast] = 0
        E[~fast] = 0
    rows = _float_rows(np.signbit(x), D, E, kind).view(np.uint8)
    slow = np.flatnonzero(~fast & (x != 0.0)) if not all_fast else ()
    for i in slow:
        value, k = float(x[i]), int(kind[i])
        text = _SEPARATORS[k] + repr(value).encode("ascii")
        rows[i] = 0
        rows[i, :len(text)] = np.frombuffer(text, dtype=np.uint8)
    return _joined(rows)


def _scaled(a: np.ndarray, E: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``a·10**(16 − E)`` as ``hi + lo`` (``|lo| <= ulp(hi)/2``, 1e-31 relative) and ``10**(16 − E)``."""
    k = 16 - E - _K_MIN
    ph, pl, ph_hi, ph_lo = (t[k] for t in _tens())
    c = _SPLIT * a
    a_hi = c - (c - a)
    a_lo = a - a_hi
    p = a * ph
    err = ((a_hi * ph_hi - p) + a_hi * ph_lo + a_lo * ph_hi) + a_lo * ph_lo  # a * ph - p, exactly
    err = err + a * pl
    hi = p + err
    return hi, err - (hi - p), ph


@cache
def _tens() -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``10**k`` for ``k`` in ``[_K_MIN, _K_MAX]`` as ``hi + lo`` (exact to 2**-106), and ``hi``'s split."""
    exact = [Fraction(10) ** k for k in range(_K_MIN, _K_MAX + 1)]
    hi = np.array([float(f) for f in exact])  # correctly rounded
    lo = np.array([float(f - Fraction(h)) for f, h in zip(exact, hi.tolist(), strict=True)])
    c = _SPLIT * hi
    hi_hi = c - (c - hi)
    return hi, lo, hi_hi, hi - hi_hi


def _float_rows(negative: np.ndarray, D: np.ndarray, E: np.ndarray, kind: np.ndarray) -> np.ndarray:
    """The rows of 17-digit integers ``D`` (0 for zero) and exponents ``E``.

    Four 8-byte words each, in the layout described above.
    """
    lead = D // 10**16
    rest = D - lead * 10**16
    high = rest // 10**8
    low = (rest - high * 10**8).astype(np.int32)
    high = high.astype(np.int32)
    g1 = high // 10**4
    g2 = high - g1 * 10**4
    g3 = low // 10**4
    g4 = low - g3 * 10**4
    last = np.maximum(np.maximum((g1 != 0).view(np.int8), (g2 != 0).view(np.int8) * np.int8(2)),
                      np.maximum((g3 != 0).view(np.int8) * np.int8(3), (g4 != 0).view(np.int8) * np.int8(4)))
    positional = (E >= -4) & (E <= 4)
    heads, firsts, exponents = _float_tables()
    left, right = _group_word_tables()
    exponent: np.ndarray | int
    if positional.all():  # (the usual case: the blends below, without their selections)
        form, point, exponent = E + 4, np.maximum(E, 0), 199
    else:
        form = np.where(positional, E + 4, 9)
        point = np.where(positional & (E > 0), E, 0)
        exponent = np.where(positional, 199, E + 99)
    mode2, mode3, mode4 = ((last <= q).astype(np.int64) * 10**4 + (last < q) * 10**4 for q in (2, 3, 4))
    # (mode 0: all four digits, 1: the last group, without trailing zeros, 2: none)
    return np.stack([heads[(((kind * 2 + negative) * 10 + form) * 10 + lead) * 2 + (last == 0)],
                     firsts[(point * 2 + (last <= 1)) * 10**4 + g1],
                     left[mode2 + g2] | right[mode3 + g3],
                     left[mode4 + g4] | exponents[exponent]], axis=1)


def _digit_matrix(width: int) -> np.ndarray:
    """The digits of 0 .. 10**width - 1 as ``(10**width, width)`` ASCII bytes."""
    numbers = np.arange(10**width)[:, None]
    return (numbers // 10 ** np.arange(width - 1, -1, -1)[None, :] % 10 + _ZERO).astype(np.uint8)


def _strip_trailing_zeros(chars: np.ndarray) -> np.ndarray:
    """``chars`` (rows of digits) with the zeros after each row's last other digit as NUL."""
    if chars.shape[1] == 0:
        return chars.copy()
    nonzero = chars != _ZERO
    last = np.where(nonzero.any(axis=1), chars.shape[1] - 1 - np.argmax(nonzero[:, ::-1], axis=1), -1)
    out = chars.copy()
    out[np.arange(chars.shape[1])[None, :] > last[:, None]] = _NUL
    return out


@cache
def _group_word_tables() -> tuple[np.ndarray, np.ndarray]:
    """4-digit groups in the first and in the last 4 bytes of a native 8-byte word.

    Indexed ``[mode * 10**4 + group]``: mode 0 all digits, 1 without trailing
    zeros, 2 none.
    """
    digits = _digit_matrix(4)
    modes = np.zeros((3, 10**4, 4), dtype=np.uint8)
    modes[0] = digits
    modes[1] = _strip_trailing_zeros(digits)
    return _in_word(modes.reshape(-1, 4), 0), _in_word(modes.reshape(-1, 4), 4)


@cache
def _word_tables() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """4-digit groups with leading zeros in the first and last 4 bytes of an 8-byte word; digit counts.

    The counts are the number of digits of 0 .. 9999 (1 for 0).
    """
    digits = _digit_matrix(4)
    lengths = np.maximum(4 - np.argmax(digits != _ZERO, axis=1), 1)
    lengths[0] = 1
    return _in_word(digits, 0), _in_word(digits, 4), lengths.astype(np.int64)


def _in_word(chars: np.ndarray, at: int) -> np.ndarray:
    """Rows of bytes placed at byte ``at`` of native 8-byte words (NUL elsewhere)."""
    words = np.zeros((chars.shape[0], 8), dtype=np.uint8)
    words[:, at:at + chars.shape[1]] = chars
    return words.view(np.uint64)[:, 0].copy()


@cache
def _float_tables() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Words of a float's row: heads (bytes 0-7), digits 2-5 (bytes 8-15), exponents (in bytes 28-31)."""
    heads = np.zeros((3, 2, 10, 10, 2, 8), dtype=np.uint8)
    for kind, sep in enumerate(_SEPARATORS):
        for negative in (0, 1):
            for form in range(10):  # E + 4 for -4 <= E <= 4, 9 scientific
                for lead in range(10):
                    for empty in (0, 1):  # no digit after the first
                        d = b"%d" % lead
                        if form < 4:
                            body = b"0." + b"0" * (3 - form) + d
                        elif form == 4:
                            body = d + (b".0" if empty else b".")
                        elif form < 9:
                            body = d
                        else:
                            body = d if empty else d + b"."
                        row = heads[kind, negative, form, lead, empty]
                        row[8 - len(body):] = np.frombuffer(body, dtype=np.uint8)
                        row[:len(sep)] = np.frombuffer(sep, dtype=np.uint8)
                        row[1] = _MINUS if negative else row[1]
    digits = _digit_matrix(4)
    firsts = np.zeros((5, 2, 10**4, 8), dtype=np.uint8)  # [E or 0, without trailing zeros, group]
    firsts[0, 0, :, :4] = digits
    firsts[0, 1, :, :4] = _strip_trailing_zeros(digits)
    for e in range(1, 5):
        firsts[e, 0, :, :e] = digits[:, :e]
        firsts[e, 0, :, e] = _DOT
        firsts[e, 0, :, e + 1:5] = digits[:, e:]
        firsts[e, 1, :, :e + 1] = firsts[e, 0, :, :e + 1]
        fraction = _strip_trailing_zeros(digits[:, e:])
        firsts[e, 1, :, e + 1:5] = fraction
        empty = ~(fraction != _NUL).any(axis=1)
        firsts[e, 1, empty, e + 1] = _ZERO  # "20.0", not "20."
    exponents = np.zeros((200, 4), dtype=np.uint8)  # [E + 99], and NUL at 199 (positional)
    for e in range(-99, 100):
        exponents[e + 99] = np.frombuffer(b"e%+03d" % e, dtype=np.uint8)
    return (
        heads.reshape(-1, 8).view(np.uint64)[:, 0].copy(),
        firsts.reshape(-1, 8).view(np.uint64)[:, 0].copy(),
        _in_word(exponents, 4),
    )
