"""Record classes: what :mod:`dataclasses` gives airlint, without its start-up cost.

``dataclasses`` imports :mod:`inspect` (with ``ast``, ``dis`` and ``tokenize``) and compiles
four to six methods per class with ``exec`` while a module is imported: about 15 ms for the
import and 0.5 ms a class, half of what a one-file ``check`` spent before it read the file.
:func:`record` builds ``__repr__``, ``__eq__``, ``__hash__`` and the frozen ``__setattr__``
from shared closures. ``__init__`` binds its arguments generically for a class's first
:data:`COMPILE_AFTER` instances and is then compiled, as ``dataclasses`` writes it: a
one-file run makes few instances of most classes, and compiling takes some 0.15 ms a class
(19 classes, a tenth of such a run), while a run over many files makes thousands.

The subset of ``dataclasses`` kept is the one airlint uses: fields from annotations (inherited
fields first, ``ClassVar`` skipped), defaults, :func:`field` with ``default_factory``,
``compare`` and ``repr``, ``frozen``, ``__post_init__``, and :func:`replace`. Equality and
hashing follow ``dataclasses``: instances of the same class compare by the tuple of their
compared fields; a frozen record hashes that tuple, a mutable one is unhashable; methods the
class body defines are kept.
"""

from __future__ import annotations

from operator import attrgetter

TYPE_CHECKING = False
if TYPE_CHECKING:
    from collections.abc import Callable
    from typing import Any, TypeVar, dataclass_transform, overload

    T = TypeVar("T")
    C = TypeVar("C", bound=type)


class FrozenInstanceError(AttributeError):
    """Assigning to a field of a frozen record."""


class _Missing:
    def __repr__(self) -> str:
        return "MISSING"


MISSING: Any = _Missing()


class Field:
    """A field's declaration: its name, default or default factory, and whether it takes part
    in ``__eq__``/``__hash__`` and ``__repr__``."""

    __slots__ = ("compare", "default", "default_factory", "name", "repr")

    def __init__(
        self,
        default: object = MISSING,
        default_factory: Callable[[], object] | None = None,
        compare: bool = True,
        repr: bool = True,
    ) -> None:
        self.name = ""
        self.default = default
        self.default_factory = default_factory
        self.compare = compare
        self.repr = repr


if TYPE_CHECKING:

    @overload
    def field(*, default: T, compare: bool = ..., repr: bool = ...) -> T: ...
    @overload
    def field(*, default_factory: Callable[[], T], compare: bool = ..., repr: bool = ...) -> T: ...
    @overload
    def field(*, compare: bool = ..., repr: bool = ...) -> Any: ...
    def field(
        *,
        default: object = ...,
        default_factory: Callable[[], object] | None = ...,
        compare: bool = ...,
        repr: bool = ...,
    ) -> Any:
        """Declare a field with a default factory, or left out of equality or repr."""

else:

    def field(*, default=MISSING, default_factory=None, compare=True, repr=True):
        """Declare a field with a default factory, or left out of equality or repr."""
        return Field(default, default_factory, compare, repr)


def _own_fields(cls: type) -> list[Field]:
    """The fields ``cls``'s own body declares; field() markers are taken off the class."""
    fields = []
    annotations = cls.__dict__.get("__annotations__", {})  # noqa: RUF063 (no inspect import)
    for name, annotation in annotations.items():
        if isinstance(annotation, str) and annotation.split("[", 1)[0].strip() in (
            "ClassVar",
            "typing.ClassVar",
        ):
            continue
        declared = cls.__dict__.get(name, MISSING)
        spec = declared if isinstance(declared, Field) else Field(declared)
        spec.name = name
        if spec.default is MISSING:
            if name in cls.__dict__:
                delattr(cls, name)  # a field() without a default leaves no class attribute
        else:
            setattr(cls, name, spec.default)
        fields.append(spec)
    return fields


def _fields_of(cls: type) -> tuple[Field, ...]:
    by_name: dict[str, Field] = {}
    for base in reversed(cls.__mro__[1:]):
        for spec in base.__dict__.get("__record_fields__", ()):
            by_name[spec.name] = spec
    for spec in _own_fields(cls):
        by_name[spec.name] = spec
    return tuple(by_name.values())


def _key(names: tuple[str, ...]) -> Callable[[object], tuple[object, ...]]:
    """A function from an instance to the tuple of the named attributes."""
    if not names:
        return lambda instance: ()
    if len(names) == 1:
        get = attrgetter(names[0])
        return lambda instance: (get(instance),)
    return attrgetter(*names)


def _compile_init(cls: type, fields: tuple[Field, ...], frozen: bool) -> Callable[..., None]:
    """``cls.__init__``, compiled as ``dataclasses`` would write it."""
    namespace: dict[str, object] = {"_set": object.__setattr__, "_MISSING": MISSING}
    parameters, body = [], []
    for spec in fields:
        name = spec.name
        value = name
        if spec.default_factory is not None:
            namespace[f"_factory_{name}"] = spec.default_factory
            parameters.append(f"{name}=_MISSING")
            value = f"_factory_{name}() if {name} is _MISSING else {name}"
        elif spec.default is not MISSING:
            namespace[f"_default_{name}"] = spec.default
            parameters.append(f"{name}=_default_{name}")
        else:
            parameters.append(name)
        body.append(f"_set(self, {name!r}, {value})" if frozen else f"self.{name} = {value}")
    if hasattr(cls, "__post_init__"):
        body.append("self.__post_init__()")
    source = f"def __init__(self, {', '.join(parameters)}):\n    " + "\n    ".join(body or ["pass"])
    exec(source, namespace)
    init: Callable[..., None] = namespace["__init__"]  # type: ignore[assignment]
    init.__qualname__ = f"{cls.__qualname__}.__init__"
    return init


COMPILE_AFTER = 32
"""Instances of a record class made by the generic ``__init__`` before its own is compiled."""
_ABSENT = object()  # an argument not given


def _generic_init(
    cls: type, fields: tuple[Field, ...], frozen: bool
) -> Callable[[object, tuple[object, ...], dict[str, object]], None]:
    """An ``__init__`` that binds arguments as the compiled one does, without compiling."""
    names = tuple(spec.name for spec in fields)
    known = frozenset(names)
    required = [
        spec.name for spec in fields if spec.default is MISSING and not spec.default_factory
    ]
    post_init = hasattr(cls, "__post_init__")
    store = object.__setattr__ if frozen else setattr
    where = f"{cls.__qualname__}.__init__()"

    def init(self: object, args: tuple[object, ...], kwargs: dict[str, object]) -> None:
        if len(args) > len(names):
            raise TypeError(
                f"{where} takes {len(names) + 1} positional arguments but {len(args) + 1} "
                "were given"
            )
        values = dict(zip(names, args))
        for key, value in kwargs.items():
            if key not in known:
                raise TypeError(f"{where} got an unexpected keyword argument {key!r}")
            if key in values:
                raise TypeError(f"{where} got multiple values for argument {key!r}")
            values[key] = value
        missing = [name for name in required if name not in values]
        if missing:
            raise TypeError(f"{where} missing required arguments: {', '.join(missing)}")
        for spec in fields:
            value = values.get(spec.name, _ABSENT)
            if value is _ABSENT:
                value = spec.default_factory() if spec.default_factory else spec.default
            elif value is MISSING and spec.default_factory:  # as the compiled one reads it
                value = spec.default_factory()
            store(self, spec.name, value)
        if post_init:
            self.__post_init__()  # type: ignore[attr-defined]

    return init


def _set_new(cls: type, name: str, value: object) -> None:
    if name not in cls.__dict__:
        setattr(cls, name, value)


def _process(cls: C, frozen: bool) -> C:
    fields = _fields_of(cls)
    cls.__record_fields__ = fields  # type: ignore[attr-defined]
    setattr(cls, "__match_args__", tuple(spec.name for spec in fields))  # noqa: B010
    compared = _key(tuple(spec.name for spec in fields if spec.compare))
    shown = tuple(spec.name for spec in fields if spec.repr)
    record_class = cls

    generic = _generic_init(cls, fields, frozen)
    made = [0]

    def __init__(self: object, *args: object, **kwargs: object) -> None:
        made[0] += 1
        if made[0] <= COMPILE_AFTER:
            generic(self, args, kwargs)
            return
        init = _compile_init(record_class, fields, frozen)
        record_class.__init__ = init  # type: ignore[misc]
        init(self, *args, **kwargs)

    def __repr__(self: object) -> str:
        inner = ", ".join(f"{name}={getattr(self, name)!r}" for name in shown)
        return f"{type(self).__qualname__}({inner})"

    def __eq__(self: object, other: object) -> bool:
        if other.__class__ is self.__class__:
            return compared(self) == compared(other)
        return NotImplemented

    _set_new(cls, "__init__", __init__)
    _set_new(cls, "__repr__", __repr__)
    explicit_hash = "__hash__" in cls.__dict__ and not (
        cls.__dict__["__hash__"] is None and "__eq__" in cls.__dict__
    )
    _set_new(cls, "__eq__", __eq__)
    if not explicit_hash:

        def __hash__(self: object) -> int:
            return hash(compared(self))

        cls.__hash__ = __hash__ if frozen else None  # type: ignore[assignment]
    if frozen:
        cls.__setattr__ = _refuse_set  # type: ignore[assignment]
        cls.__delattr__ = _refuse_delete  # type: ignore[assignment]
    return cls


def _refuse_set(self: object, name: str, value: object) -> None:
    raise FrozenInstanceError(f"cannot assign to field {name!r}")


def _refuse_delete(self: object, name: str) -> None:
    raise FrozenInstanceError(f"cannot delete field {name!r}")


if TYPE_CHECKING:

    @overload
    def record(cls: C, /) -> C: ...
    @overload
    def record(*, frozen: bool = ...) -> Callable[[C], C]: ...
    @dataclass_transform(field_specifiers=(field,))
    def record(cls: C | None = None, /, *, frozen: bool = False) -> Any:
        """Make ``cls`` a record class (``@record`` or ``@record(frozen=True)``)."""

else:

    def record(cls=None, /, *, frozen=False):
        """Make ``cls`` a record class (``@record`` or ``@record(frozen=True)``)."""
        if cls is None:
            return lambda cls: _process(cls, frozen)
        return _process(cls, frozen)


def replace(instance: T, /, **changes: Any) -> T:
    """A copy of the record ``instance`` with ``changes`` to its fields."""
    for spec in type(instance).__record_fields__:  # type: ignore[attr-defined]
        if spec.name not in changes:
            changes[spec.name] = getattr(instance, spec.name)
    return type(instance)(**changes)


def fields(cls_or_instance: object) -> tuple[Field, ...]:
    """The fields of a record class or instance, in ``__init__`` order."""
    return cls_or_instance.__record_fields__  # type: ignore[attr-defined, no-any-return]
