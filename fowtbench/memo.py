"""One-entry memos of the models: within a time step the integrator's last evaluation, the
load modules' state update and the output row ask for the same state, so the models keep
the value computed for the last state. A memo is an attribute declared with the model
(never a key slipped into ``__dict__``) and is keyed on values (a state's bytes), never on
``id()`` of arrays: parameters are fixed once a model is built (a changed model is a new
object, ``dataclasses.replace``), so they are not part of the key."""
from __future__ import annotations

from dataclasses import field
from typing import Any, Callable, Hashable, TypeVar

T = TypeVar("T")
_EMPTY = object()


class LastValue:
    """The value ``compute()`` gave for the last ``key``."""

    __slots__ = ("_key", "_value")

    def __init__(self):
        self._key: Any = _EMPTY
        self._value: Any = None

    def get(self, key: Hashable, compute: Callable[[], T]) -> T:
        if self._key is not _EMPTY and self._key == key:
            return self._value
        value = compute()
        self._key, self._value = key, value
        return value


def memo_field() -> Any:
    """A dataclass field holding a fresh :class:`LastValue` (not an argument, not compared,
    not shown, not copied by ``dataclasses.replace``)."""
    return field(default_factory=LastValue, init=False, repr=False, compare=False)
