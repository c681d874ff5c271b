"""Conversion between Python values and the C library's double buffers, with numpy when it is
installed (Debian python3-numpy) and plain lists otherwise. WG2_NDO_NO_NUMPY=1 forces lists."""

import ctypes
import math
import numbers
import os

if os.environ.get("WG2_NDO_NO_NUMPY") == "1":
    np = None
else:
    try:
        import numpy as np
    except ImportError:
        np = None

from .errors import ArgumentError

HAVE_NUMPY = np is not None


class DoubleBuffer:
    """A contiguous C array of doubles (a numpy array or a ctypes array) and a pointer to it."""

    def __init__(self, count):
        self.count = count
        if np is not None:
            self.array = np.empty(count, dtype=np.float64)
            self.pointer = self.array.ctypes.data_as(ctypes.POINTER(ctypes.c_double))
        else:
            self.array = (ctypes.c_double * max(count, 1))()
            self.pointer = ctypes.cast(self.array, ctypes.POINTER(ctypes.c_double))

    def values(self, shape=None):
        """The contents: a numpy array of `shape`, or a list (of lists, rows first) without numpy."""
        if np is not None:
            return self.array.copy() if shape is None else self.array.reshape(shape).copy()
        flat = list(self.array[:self.count])
        if shape is None or len(shape) == 1:
            return flat
        rows, cols = shape
        return [flat[r * cols:(r + 1) * cols] for r in range(rows)]


class StatusBuffer:
    def __init__(self, count):
        self.count = count
        if np is not None:
            self.array = np.empty(count, dtype=np.uint32)
            self.pointer = self.array.ctypes.data_as(ctypes.POINTER(ctypes.c_uint32))
        else:
            self.array = (ctypes.c_uint32 * max(count, 1))()
            self.pointer = ctypes.cast(self.array, ctypes.POINTER(ctypes.c_uint32))

    def values(self):
        return self.array.copy() if np is not None else list(self.array[:self.count])


def _flatten(value, name):
    """The numbers of a scalar, sequence or nested sequence (rows first), with its shape."""
    if np is not None and isinstance(value, np.ndarray):
        if value.dtype.kind not in "fiub":
            raise TypeError(f"{name} must hold numbers, got an array of {value.dtype}")
        return [float(x) for x in value.reshape(-1)], value.shape
    if isinstance(value, (str, bytes)):
        raise TypeError(f"{name} must be numbers, got {type(value).__name__}")
    if isinstance(value, numbers.Real):
        return [float(value)], ()
    try:
        items = list(value)
    except TypeError:
        raise TypeError(f"{name} must be a number or a sequence of numbers, got "
                        f"{type(value).__name__}") from None
    if items and not isinstance(items[0], numbers.Real) and not isinstance(items[0], (str, bytes)):
        rows = [_flatten(row, name) for row in items]
        widths = {shape for _, shape in rows}
        if len(widths) != 1:
            raise ArgumentError(f"{name}: rows of different lengths")
        return [x for flat, _ in rows for x in flat], (len(items),) + widths.pop()
    for x in items:
        if isinstance(x, bool) or not isinstance(x, numbers.Real):
            raise TypeError(f"{name} must hold numbers, got {type(x).__name__}")
    return [float(x) for x in items], (len(items),)


def doubles(value, name, count, finite=False):
    """`value` as a C array of exactly `count` doubles (a vector of that length)."""
    if np is not None and isinstance(value, np.ndarray) and value.dtype == np.float64 \
            and value.ndim == 1 and value.size == count and not finite:
        array = np.ascontiguousarray(value)
        return array, array.ctypes.data_as(ctypes.POINTER(ctypes.c_double))
    flat, shape = _flatten(value, name)
    if len(shape) != 1 or len(flat) != count:
        got = "a number" if shape == () else f"shape {shape}" if len(shape) > 1 else f"{len(flat)} entries"
        raise ArgumentError(f"{name} must have {count} entries (one per joint), got {got}")
    if finite:
        bad = [i for i, x in enumerate(flat) if not math.isfinite(x)]
        if bad:
            raise ArgumentError(f"{name}[{bad[0]}] must be finite, got {flat[bad[0]]}")
    array = (ctypes.c_double * count)(*flat)
    return array, ctypes.cast(array, ctypes.POINTER(ctypes.c_double))


def table(value, name, columns):
    """`value` as a flat row-major C array: samples x columns, or a vector of samples when columns
    is None (a vector also serves as samples x 1). Returns (array, pointer, samples)."""
    if np is not None and isinstance(value, np.ndarray):
        if value.dtype.kind not in "fiu":
            raise TypeError(f"{name} must hold numbers, got an array of {value.dtype}")
        keep = np.ascontiguousarray(value, dtype=np.float64)
        shape = keep.shape
        pointer = keep.ctypes.data_as(ctypes.POINTER(ctypes.c_double))
    else:
        flat, shape = _flatten(value, name)
        keep = (ctypes.c_double * max(len(flat), 1))(*flat)
        pointer = ctypes.cast(keep, ctypes.POINTER(ctypes.c_double))
    if columns is None or (columns == 1 and len(shape) == 1):
        if len(shape) != 1:
            raise ArgumentError(f"{name} must be a vector (one entry per sample), got shape {shape}")
    elif len(shape) != 2 or shape[1] != columns:
        raise ArgumentError(f"{name} must be samples x {columns} (one column per joint), got shape "
                            f"{shape}")
    return keep, pointer, shape[0]
