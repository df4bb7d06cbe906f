"""airlint.records against its oracle, the standard library's dataclasses: the same class body
gives the same __init__, repr, equality, hashing, frozenness and replace."""

from __future__ import annotations

import dataclasses
import pickle
import subprocess
import sys
from pathlib import Path
from typing import Any, ClassVar

import pytest
from hypothesis import given
from hypothesis import strategies as st

from airlint import records
from airlint.findings import Edit

VALUES = st.one_of(st.integers(-3, 3), st.text(max_size=2), st.none(), st.booleans())


@st.composite
def class_specs(draw: st.DrawFn) -> tuple[list[tuple[str, str, Any]], bool]:
    """Fields as (name, kind, default) with kind one of plain/default/factory/hidden, and
    whether the class is frozen; required fields come first, as both require."""
    count = draw(st.integers(0, 5))
    kinds = sorted(
        draw(st.lists(st.sampled_from(["plain", "default", "factory", "hidden"]), min_size=count,
                      max_size=count)),
        key=lambda kind: kind != "plain",
    )  # fmt: skip
    return [(f"f{i}", kind, draw(VALUES)) for i, kind in enumerate(kinds)], draw(st.booleans())


def build(module: Any, decorate: Any, spec: list[tuple[str, str, Any]], frozen: bool) -> type:
    namespace: dict[str, Any] = {"__annotations__": {}, "__qualname__": "Point"}
    for name, kind, default in spec:
        namespace["__annotations__"][name] = "Any"
        if kind == "default":
            namespace[name] = default
        elif kind == "factory":
            namespace[name] = module.field(default_factory=lambda default=default: (default,))
        elif kind == "hidden":
            namespace[name] = module.field(default=default, compare=False, repr=False)
    namespace["__annotations__"]["LIMIT"] = "ClassVar[int]"
    namespace["LIMIT"] = 3
    return decorate(frozen=frozen)(type("Point", (), namespace))  # type: ignore[no-any-return]


@given(class_specs(), st.lists(VALUES, min_size=12, max_size=12), st.sampled_from([0, 32]))
def test_a_record_behaves_as_the_dataclass_of_the_same_body(
    spec_and_frozen: tuple[list[tuple[str, str, Any]], bool], values: list[Any], after: int
) -> None:
    """Both ``__init__`` forms: compiled at once (0), and generic for the first instances."""
    records.COMPILE_AFTER, default = after, records.COMPILE_AFTER
    try:
        _compare_with_dataclass(spec_and_frozen, values)
    finally:
        records.COMPILE_AFTER = default


def _compare_with_dataclass(
    spec_and_frozen: tuple[list[tuple[str, str, Any]], bool], values: list[Any]
) -> None:
    spec, frozen = spec_and_frozen
    oracle: Any = build(dataclasses, dataclasses.dataclass, spec, frozen)
    mine: Any = build(records, records.record, spec, frozen)
    names = [name for name, _, _ in spec]
    required = [name for name, kind, _ in spec if kind == "plain"]
    given_values = dict(zip(names, values))  # every field given
    fewest = dict(zip(required, values[6:]))  # the defaults used
    for arguments in (given_values, fewest):
        ours, theirs = mine(**arguments), oracle(**arguments)
        assert repr(ours) == repr(theirs)
        assert vars(ours) == vars(theirs)
        assert (ours == mine(**fewest)) == (theirs == oracle(**fewest))
        assert ours != theirs  # different classes never compare equal
        if frozen:
            assert hash(ours) == hash(theirs)
            with pytest.raises(AttributeError):
                ours.f0 = 1
        if spec:
            change = {names[0]: values[-1]}
            assert vars(records.replace(ours, **change)) == vars(
                dataclasses.replace(theirs, **change)
            )
    assert (mine.__hash__ is None) == (oracle.__hash__ is None)
    assert mine.LIMIT == oracle.LIMIT == 3
    if hasattr(oracle, "__match_args__"):  # dataclasses set it from Python 3.10 on
        assert mine.__match_args__ == oracle.__match_args__


@pytest.mark.parametrize("after", [0, 32])
def test_missing_and_unknown_arguments_are_refused_as_by_dataclasses(
    after: int, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(records, "COMPILE_AFTER", after)

    @records.record
    class Pair:
        left: int
        right: int = 2

    @dataclasses.dataclass
    class Oracle:
        left: int
        right: int = 2

    for arguments in ((), (1, 2, 3), (1,), (1, 2)):
        for keywords in ({}, {"middle": 2}, {"left": 1}, {"right": 3}):
            try:
                expected: object = vars(Oracle(*arguments, **keywords))
            except TypeError:
                expected = TypeError
            try:
                got: object = vars(Pair(*arguments, **keywords))
            except TypeError:
                got = TypeError
            assert got == expected, (arguments, keywords)
    assert Pair(1) == Pair(left=1, right=2)


def test_the_init_is_compiled_after_the_first_instances() -> None:
    @records.record
    class Point:
        x: int
        y: list[int] = records.field(default_factory=list)

    made = [Point(index) for index in range(records.COMPILE_AFTER + 2)]
    assert [point.x for point in made] == list(range(records.COMPILE_AFTER + 2))
    assert all(point.y == [] for point in made) and made[0].y is not made[-1].y
    assert Point.__init__.__code__.co_varnames[:3] == ("self", "x", "y")  # the compiled one


def test_inherited_fields_come_first_and_post_init_runs() -> None:
    @records.record
    class Base:
        a: int
        b: list[int] = records.field(default_factory=list)

    @records.record
    class Child(Base):
        c: str = "c"
        seen: ClassVar[list[str]] = []

        def __post_init__(self) -> None:
            Child.seen.append(self.c)

    child = Child(1, [2], "x")
    assert (child.a, child.b, child.c) == (1, [2], "x") and Child.seen == ["x"]
    assert Base(1).b is not Base(1).b  # a fresh list each time
    assert [spec.name for spec in records.fields(Child)] == ["a", "b", "c"]


def test_methods_the_body_defines_are_kept() -> None:
    @records.record(frozen=True)
    class Named:
        name: str

        def __repr__(self) -> str:
            return f"<{self.name}>"

    assert repr(Named("x")) == "<x>" and hash(Named("x")) == hash(("x",))


def test_records_pickle_as_worker_processes_send_them() -> None:
    edit = Edit(1, 2, b"x")
    assert pickle.loads(pickle.dumps(edit)) == edit


def test_a_one_file_check_does_not_import_dataclasses() -> None:
    # a file without a mixing table: one with a table loads numpy, which imports inspect
    airframe = (
        Path(__file__).parents[1] / "fixtures" / "airframes" / "AL001_xml_not_well_formed_pass.xml"
    )
    code = (
        "import sys\nfrom airlint.cli import main\n"
        f"try:\n    main(['check', '--no-cache', '--isolated', {str(airframe)!r}])\n"
        "except SystemExit:\n    pass\n"
        "print(sorted(m for m in ('dataclasses', 'inspect') if m in sys.modules))\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stdout.strip().splitlines()[-1] == "[]"
