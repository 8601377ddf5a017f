"""Memo of geometry work that one table asks for at every Mach number.

A prediction (``design.predict``) evaluates its methods at each Mach point of the grid,
and several of them repeat work that depends on the shape only (the body radius at the
same stations, a fin's span integrals). The shape is a frozen model, so a result can be
kept for the very object it was computed from: the memo is keyed on the identity of the
model arguments (held, so an identity is not reused while its entry lives) and on the
values of the others. A campaign run validates a new shape, so nothing is shared between
runs by mistake, and the values are those the function returns, bit for bit.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import Any, TypeVar

import numpy as np
from pydantic import BaseModel

F = TypeVar("F", bound=Callable[..., Any])
C = TypeVar("C", bound=dict[Any, Any])

#: Entries kept per function (oldest dropped first): a table needs a handful.
SIZE = 64
#: Every memo's cache, for :func:`clear`.
_CACHES: list[dict[Any, Any]] = []


def clear() -> None:
    """Forget everything remembered (a benchmark timing a prediction from scratch)."""
    for cache in _CACHES:
        cache.clear()


def register(cache: C) -> C:
    """Have :func:`clear` forget ``cache`` too: a module's own cache keyed by value (a
    benchmark that times a new copy of a shape must not find its body there)."""
    _CACHES.append(cache)
    return cache


def _key(value: Any) -> Any:
    if isinstance(value, BaseModel):
        return ("id", id(value))
    if isinstance(value, np.ndarray):
        return ("array", value.dtype.str, value.shape, value.tobytes())
    return value


def per_shape(fn: F) -> F:
    """``fn`` remembered per (model objects, other argument values: numbers, tuples,
    arrays); a returned array is made read-only (every caller that asks again shares it)."""
    cache: dict[tuple[Any, ...], tuple[tuple[Any, ...], Any]] = {}
    _CACHES.append(cache)

    @functools.wraps(fn)
    def remembered(*args: Any) -> Any:
        key = tuple(map(_key, args))
        hit = cache.get(key)
        if hit is not None:  # the same objects, not only their ids (held, so not reused)
            for a, b in zip(hit[0], args, strict=True):
                if a is not b and isinstance(b, BaseModel):
                    break
            else:
                return hit[1]
        value = _read_only(fn(*args))
        if len(cache) >= SIZE:
            cache.pop(next(iter(cache)))
        cache[key] = (args, value)
        return value

    remembered.cache = cache  # type: ignore[attr-defined]
    return remembered  # type: ignore[return-value]


def per_body(fn: F) -> F:
    """``fn(g, *args)`` remembered per the values of ``g``'s nose and body stack (not its
    fins or anything else: only for a function that reads no more of the shape) and of
    ``args``, across shape objects: a campaign that draws on the fins solves the body of
    every run once. Returned arrays are made read-only."""
    cache: dict[tuple[Any, ...], Any] = {}
    _CACHES.append(cache)

    @functools.wraps(fn)
    def remembered(g: Any, *args: Any) -> Any:
        key = (body_key(g), *map(_key, args))
        if key not in cache:
            if len(cache) >= SIZE:
                cache.pop(next(iter(cache)))
            cache[key] = _read_only(fn(g, *args))
        return cache[key]

    remembered.cache = cache  # type: ignore[attr-defined]
    return remembered  # type: ignore[return-value]


@per_shape
def body_key(g: Any) -> str:
    """The nose and body stack of shape ``g`` by value (every field, floats exactly)."""
    return repr((g.nose, g.body))


def _read_only(value: Any) -> Any:
    for item in value if isinstance(value, tuple) else (value,):
        if isinstance(item, np.ndarray):
            item.setflags(write=False)
    return value
