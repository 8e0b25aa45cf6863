"""Input checks shared by every public function of flightlib.

Each checker takes the value and the *name of the argument* it came from, and raises
``TypeError`` (wrong kind of object) or ``ValueError`` (right kind, wrong value) with a
sentence that names the argument, says what was expected and shows what was given.
They never use ``assert``, which ``python -O`` strips.
"""

from __future__ import annotations

import numbers
from collections.abc import Iterable

import numpy as np

__all__ = [
    "as_array",
    "as_scalar",
    "as_int",
    "as_choice",
    "as_uniform_grid",
    "as_polynomial",
    "as_square_matrix",
    "as_flag",
    "as_generator",
    "as_increasing",
]


def _show(value, limit: int = 60) -> str:
    """A short printable form of ``value`` for error messages."""
    text = repr(value)
    if len(text) > limit:
        text = text[: limit - 3] + "..."
    return text


def as_array(
    value,
    name: str,
    *,
    ndim: int | tuple[int, ...] | None = None,
    min_size: int = 1,
    finite: bool = True,
    complex_ok: bool = False,
    nonnegative: bool = False,
    positive: bool = False,
) -> np.ndarray:
    """Return ``value`` as a float (or complex) ndarray, or raise naming ``name``.

    Parameters
    ----------
    value : array_like
        What the caller passed.
    name : str
        The argument's name, used in the message.
    ndim : int or tuple of int, optional
        Allowed numbers of dimensions.
    min_size : int
        Fewest elements allowed (default 1: empty arrays are refused).
    finite : bool
        Refuse NaN and infinity (default True).
    complex_ok : bool
        Accept complex values (default False: complex input is a TypeError).
    nonnegative, positive : bool
        Refuse negative (or, with ``positive``, zero and negative) elements.
    """
    if isinstance(value, (str, bytes, dict, set)) or value is None:
        raise TypeError(f"{name} must be an array of numbers, got {type(value).__name__} "
                        f"{_show(value)}")
    try:
        arr = np.asarray(value)
    except (ValueError, TypeError) as exc:  # ragged nested lists, for example
        raise TypeError(f"{name} must be an array of numbers, got {_show(value)}") from exc
    if arr.dtype == object or arr.dtype.kind in "USVMm":
        raise TypeError(f"{name} must contain numbers, got an array of dtype {arr.dtype}")
    if arr.dtype.kind == "c":
        if not complex_ok:
            raise TypeError(f"{name} must be real, got complex values")
        arr = arr.astype(complex)
    else:
        arr = arr.astype(float)
    if ndim is not None:
        allowed = (ndim,) if isinstance(ndim, int) else tuple(ndim)
        if arr.ndim not in allowed:
            want = " or ".join(str(d) for d in allowed)
            raise ValueError(f"{name} must have {want} dimension(s), got shape {arr.shape}")
    if arr.size < min_size:
        raise ValueError(f"{name} must have at least {min_size} element(s), got {arr.size}")
    if finite and not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite (no NaN or inf), got {_show(value)}")
    if (positive or nonnegative) and arr.dtype.kind == "c":
        raise TypeError(f"{name} must be real to be checked for sign, got complex values")
    if positive and np.any(~(arr > 0)):
        raise ValueError(f"{name} must be positive everywhere, got minimum {np.min(arr)!r}")
    if nonnegative and np.any(~(arr >= 0)):
        raise ValueError(f"{name} must be zero or positive everywhere, got minimum "
                         f"{np.min(arr)!r}")
    return arr


def as_scalar(
    value,
    name: str,
    *,
    positive: bool = False,
    nonnegative: bool = False,
    low: float | None = None,
    high: float | None = None,
    finite: bool = True,
) -> float:
    """Return ``value`` as a Python float, checking sign and range, or raise naming ``name``."""
    if isinstance(value, bool) or not isinstance(value, (numbers.Real, np.generic)):
        if isinstance(value, np.ndarray) and value.ndim == 0 and value.dtype.kind in "iuf":
            value = value.item()
        else:
            raise TypeError(f"{name} must be a real number, got {type(value).__name__} "
                            f"{_show(value)}")
    if isinstance(value, np.generic) and np.asarray(value).dtype.kind not in "iuf":
        raise TypeError(f"{name} must be a real number, got {_show(value)}")
    x = float(value)
    if np.isnan(x) or (finite and not np.isfinite(x)):
        raise ValueError(f"{name} must be a finite number, got {x!r}")
    if positive and not x > 0:
        raise ValueError(f"{name} must be positive, got {x!r}")
    if nonnegative and not x >= 0:
        raise ValueError(f"{name} must be zero or positive, got {x!r}")
    if low is not None and x < low:
        raise ValueError(f"{name} must be at least {low}, got {x!r}")
    if high is not None and x > high:
        raise ValueError(f"{name} must be at most {high}, got {x!r}")
    return x


def as_int(value, name: str, *, low: int | None = None, high: int | None = None) -> int:
    """Return ``value`` as an int (bools refused), checking its range, or raise naming ``name``."""
    if isinstance(value, bool) or not isinstance(value, (numbers.Integral, np.integer)):
        raise TypeError(f"{name} must be an integer, got {type(value).__name__} {_show(value)}")
    n = int(value)
    if low is not None and n < low:
        raise ValueError(f"{name} must be at least {low}, got {n}")
    if high is not None and n > high:
        raise ValueError(f"{name} must be at most {high}, got {n}")
    return n


def as_choice(value, name: str, choices: Iterable[str]) -> str:
    """Return ``value`` if it is one of ``choices`` (case-insensitive); else raise naming ``name``.
    """
    options = tuple(choices)
    if not isinstance(value, str):
        raise TypeError(f"{name} must be one of {options}, got {type(value).__name__} "
                        f"{_show(value)}")
    key = value.strip().lower()
    for option in options:
        if option.lower() == key:
            return option
    raise ValueError(f"{name} must be one of {options}, got {value!r}")


def as_uniform_grid(t, name: str, *, min_size: int = 2, rtol: float = 1e-6) -> np.ndarray:
    """Return a strictly increasing, uniformly spaced 1-D grid, or raise naming ``name``.

    ``rtol`` bounds the spread of the steps relative to the mean step; grids made by
    ``numpy.linspace`` or ``numpy.arange`` pass.
    """
    grid = as_array(t, name, ndim=1, min_size=min_size)
    steps = np.diff(grid)
    if np.any(steps <= 0):
        raise ValueError(f"{name} must be strictly increasing")
    mean = steps.mean()
    if np.max(np.abs(steps - mean)) > rtol * abs(mean) + 1e-12 * np.max(np.abs(grid)):
        raise ValueError(f"{name} must be uniformly spaced; its steps range from "
                         f"{steps.min():.6g} to {steps.max():.6g}")
    return grid


def as_increasing(value, name: str, *, strict: bool = True, min_size: int = 2,
                  **kwargs) -> np.ndarray:
    """Return a 1-D array whose elements increase (strictly by default), or raise naming ``name``.

    Other keywords (``nonnegative``, ``positive``, ``finite``) are passed to :func:`as_array`.
    """
    arr = as_array(value, name, ndim=1, min_size=min_size, **kwargs)
    steps = np.diff(arr)
    if np.any(steps <= 0) if strict else np.any(steps < 0):
        k = int(np.argmax(steps <= 0) if strict else np.argmax(steps < 0))
        word = "strictly increasing" if strict else "non-decreasing"
        raise ValueError(f"{name} must be {word}; element {k + 1} ({arr[k + 1]!r}) follows "
                         f"{arr[k]!r}")
    return arr


def as_flag(value, name: str) -> bool:
    """Return ``value`` as a bool if it is ``True`` or ``False`` (numpy bools too), else raise
    a ``TypeError`` naming ``name``; 0, 1, strings and None are refused."""
    if not isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{name} must be True or False, got {type(value).__name__} "
                        f"{_show(value)}")
    return bool(value)


def as_generator(rng, name: str = "rng") -> np.random.Generator:
    """``numpy.random.default_rng(rng)``, or an error that names the argument.

    ``rng`` may be None (fresh entropy), a non-negative int seed, a ``SeedSequence`` or a
    ``numpy.random.Generator`` (returned as is).
    """
    if isinstance(rng, bool):
        raise TypeError(f"{name} must be None, a non-negative int seed or a "
                        f"numpy.random.Generator, got bool {rng!r}")
    try:
        return np.random.default_rng(rng)
    except (TypeError, ValueError) as exc:
        kind = ValueError if isinstance(exc, ValueError) else TypeError
        raise kind(f"{name} must be None, a non-negative int seed or a numpy.random.Generator, "
                   f"got {type(rng).__name__} {_show(rng)}") from exc


def as_polynomial(coefficients, name: str, *, min_degree: int = 0) -> np.ndarray:
    """Return polynomial coefficients, highest power first, with a nonzero leading term.

    Raises naming ``name`` if the leading coefficient is zero (the degree would be
    ambiguous) or the degree is below ``min_degree``.
    """
    c = as_array(coefficients, name, ndim=1, min_size=min_degree + 1, complex_ok=False)
    if c[0] == 0:
        raise ValueError(f"{name} must have a nonzero leading coefficient (highest power first), "
                         f"got {_show(c.tolist())}")
    return c


def as_square_matrix(A, name: str) -> np.ndarray:
    """Return ``A`` as a finite square float matrix, or raise naming ``name``."""
    M = as_array(A, name, ndim=2)
    if M.shape[0] != M.shape[1]:
        raise ValueError(f"{name} must be a square matrix, got shape {M.shape}")
    return M
