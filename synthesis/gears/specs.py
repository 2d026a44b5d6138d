"""Gear trains as mechanism specs: built as values, and written as the TOML a designer reads.

A train is described line by line (:class:`LineTrain`): the kind of each
step's mesh, the idlers in order and the motor reduction stages.
:func:`train_spec` builds the derived mechanism from it with the
construction's own operations (in the order :mod:`synthesis.spec` applies
them: mesh kinds, idlers, reductions) and puts the tooth numbers in, wheel
by wheel in the tooth-symbol rule's walk order.  No TOML is parsed on the
way.  :func:`spec_toml` writes any spec back as TOML that
:func:`synthesis.spec.spec_from_text` reads to the same mechanism and teeth;
:func:`line_trains` reads a spec's train off its mechanism.

References
----------
.. [1] Chang, S.-L., Tsai, L.-W., "Topological synthesis of articulated gear
   mechanisms", IEEE Trans. Robotics and Automation 6(1), 1990 (derived
   mechanisms: idlers and reductions keep the zero pattern).
.. [2] Chang & Tsai 1993, Eq. 15: A(N) of the derived mechanism in tooth numbers.

See Also
--------
synthesis.spec : the TOML reader.
synthesis.construction : basic and derived mechanisms.
synthesis.gears.search : builds its solutions with :func:`train_spec`.
"""

from __future__ import annotations

import json
from dataclasses import dataclass

import sympy

from ..construction import add_idler, add_reduction, basic_mechanism, set_mesh_kind
from ..io import InputError
from ..mechanism import Mechanism
from ..patterns import Pattern, pattern_from_name
from ..spec import MechanismSpec

__all__ = ["LineTrain", "derived_mechanism", "train_spec", "line_trains", "line_steps", "spec_toml", "decimal_text"]

#: A spec's mesh kind and the (kind, sign) the construction stores.
KINDS = {"external": ("external", -1), "internal": ("internal", 1), "bevel": ("bevel", -1), "bevel+": ("bevel", 1)}


@dataclass(frozen=True)
class LineTrain:
    """The derived train of one line (drive j): mesh kinds per step, idlers in order, reduction stages.

    ``meshes`` has one kind per step s..e−1 (``"external"``, ``"internal"``,
    ``"bevel"``, ``"bevel+"``); ``idlers`` holds (link m, ``"simple"`` or
    ``"compound"``) in the order they are added.

    >>> LineTrain(3, (), (), 2).plain
    False
    """

    drive: int
    meshes: tuple = ()
    idlers: tuple = ()
    reductions: int = 0

    @property
    def plain(self) -> bool:
        """True for a basic line (external meshes only, no idlers, no reductions)."""
        return all(k == "external" for k in self.meshes) and not self.idlers and not self.reductions


def derived_mechanism(pattern: Pattern, lines: tuple[LineTrain, ...]) -> Mechanism:
    """The basic mechanism of ``pattern`` with each line's mesh kinds, idlers and reductions.

    >>> from synthesis.patterns import pattern_from_name
    >>> len(derived_mechanism(pattern_from_name("g2s-2"), (LineTrain(3, (), (), 2),)).meshes())
    3
    """
    mechanism = basic_mechanism(pattern)
    for line in lines:
        s, _ = pattern.columns[line.drive - 1]
        for segment, kind in zip(range(s, s + len(line.meshes)), line.meshes):
            if kind != "external":
                mechanism = set_mesh_kind(mechanism, line.drive, segment, *KINDS[kind])
        for segment, kind in line.idlers:
            mechanism = add_idler(mechanism, line.drive, segment, kind)
        for _ in range(line.reductions):
            mechanism = add_reduction(mechanism, line.drive)
    return mechanism


def train_spec(pattern: Pattern, lines: tuple[LineTrain, ...], meshes: tuple, *, name: str = "",
               module=None, offsets=None, mechanism: Mechanism | None = None) -> MechanismSpec:
    """The spec of a train: tooth numbers ``meshes`` ((driving, driven) per mesh) in the walk order.

    A simple idler's wheel is met twice (driven, then driving) and keeps its
    symbol.  ``mechanism`` is :func:`derived_mechanism` of the lines when the
    caller has it already.  The centre distances are not checked here (the
    search checks them as it builds each step).

    >>> from synthesis.patterns import pattern_from_name
    >>> spec = train_spec(pattern_from_name("g2s-2"), (LineTrain(3, (), (), 2),), ((10, 80), (10, 20), (10, 30)))
    >>> spec.teeth
    {'N1': 10, 'N2': 80, 'N3': 10, 'N4': 20, 'N5': 10, 'N6': 30}
    >>> spec.numeric_structure_matrix()
    Matrix([
    [ 1, 1, 0],
    [-8, 0, 6]])
    """
    mechanism = derived_mechanism(pattern, lines) if mechanism is None else mechanism
    walk = [(d["wheel_p"], d["wheel_q"]) for d in mechanism.meshes()]
    teeth = {w: t for mesh, wheels in zip(meshes, walk, strict=True) for w, t in zip(wheels, mesh)}
    return MechanismSpec("<train>", name, pattern, mechanism, dict(sorted(teeth.items(), key=lambda kv: int(kv[0][1:]))),
                         module, None if offsets is None else tuple(offsets))


def line_steps(mechanism: Mechanism) -> dict:
    """The meshes of a mechanism by (drive, link m), m = 0 for the motor reduction, in walk order."""
    out: dict[tuple, list] = {}
    for d in mechanism.meshes():
        out.setdefault((d["line"], d["segment"]), []).append(d)
    return out


def line_trains(spec: MechanismSpec) -> tuple[LineTrain, ...]:
    """Each line's train read off a spec's mechanism, in drive order.

    >>> from pathlib import Path
    >>> import synthesis
    >>> from synthesis.spec import load_spec
    >>> arm = load_spec(Path(synthesis.__file__).parents[1] / "examples" / "experimental-arm.toml")
    >>> line_trains(arm)[0]
    LineTrain(drive=1, meshes=('external',), idlers=((1, 'compound'),), reductions=2)
    """
    steps = line_steps(spec.mechanism)
    out = []
    for j, (s, e) in enumerate(spec.pattern.columns, start=1):
        kinds, idlers = [], []
        for m in range(s, e):
            step = steps[j, m]
            kinds.append("bevel+" if step[0]["kind"] == "bevel" and step[0]["sign"] > 0 else step[0]["kind"])
            idlers += [(m, "simple" if a["wheel_q"] == b["wheel_p"] else "compound") for a, b in zip(step, step[1:])]
        out.append(LineTrain(j, tuple(kinds), tuple(idlers), len(steps.get((j, 0), []))))
    return tuple(out)


def decimal_text(x) -> str:
    """A rational with a finite decimal form, as TOML writes it (the spec reads it back exactly).

    >>> decimal_text(sympy.Rational(3, 2)), decimal_text(50)
    ('1.5', '50')
    """
    x = sympy.Rational(x)
    k = max(sympy.multiplicity(2, x.q), sympy.multiplicity(5, x.q))
    if 10**k % x.q:
        raise InputError(f"{x} has no finite decimal form for the TOML spec; give module and offsets as decimals")
    if k == 0:
        return str(x.p)
    digits = str(abs(x.p) * (10**k // x.q)).rjust(k + 1, "0")
    return ("-" if x < 0 else "") + digits[:-k] + "." + digits[-k:]


def _line_table(line: LineTrain) -> list[str]:
    body = []
    if any(k != "external" for k in line.meshes):
        body.append("meshes = [" + ", ".join(f'"{k}"' for k in line.meshes) + "]")
    if line.idlers:
        body.append("idlers = [" + ", ".join(f'{{ link = {m}, kind = "{kind}" }}' for m, kind in line.idlers) + "]")
    if line.reductions:
        body.append(f"reductions = {line.reductions}")
    return ["", "[[line]]", f"drive = {line.drive}"] + body


def _value(x) -> str:
    if isinstance(x, (list, tuple)):
        return "[" + ", ".join(_value(v) for v in x) + "]"
    if isinstance(x, str):
        return json.dumps(x, ensure_ascii=False)
    if isinstance(x, (int, sympy.Rational)) and not isinstance(x, bool):  # a bool is refused, not written as 1
        return decimal_text(x)
    raise InputError(f"cannot write {x!r} in a TOML spec")


def _nested(v) -> bool:
    return isinstance(v, list) and bool(v) and all(isinstance(x, dict) for x in v)


def _table(title: str, table: dict, array: bool = False) -> str:
    """A TOML table: its values, then its arrays of tables [[title.key]] (the arm's links)."""
    out = f"\n[[{title}]]\n" if array else f"\n[{title}]\n"
    out += "".join(f"{k} = {_value(v)}\n" for k, v in table.items() if not _nested(v))
    for k, v in table.items():
        if _nested(v):
            out += "".join(_table(f"{title}.{k}", x, array=True) for x in v)
    return out


def _pattern_line(pattern: Pattern) -> str:
    """``pattern = "name"``, or ``columns = [...]`` when the name reads back as another pattern (g3-1 is n = 2).

    >>> from synthesis.patterns import check_pattern
    >>> _pattern_line(check_pattern([[1, 1, 1]]).pattern)
    'columns = [[1, 1], [1, 1], [1, 1]]'
    """
    try:
        if pattern_from_name(pattern.name) == pattern:
            return f'pattern = "{pattern.name}"'
    except InputError:
        pass
    return "columns = [" + ", ".join(f"[{s}, {e}]" for s, e in pattern.columns) + "]"


def spec_toml(spec: MechanismSpec) -> str:
    """The TOML text of a spec: name, pattern, module, offsets, the derived lines, the teeth.

    ``[requirements]`` and ``[arm]`` are written when the spec has them.
    :func:`synthesis.spec.spec_from_text` reads the text back to the same
    mechanism and tooth numbers.

    >>> from synthesis.patterns import pattern_from_name
    >>> spec = train_spec(pattern_from_name("g2s-2"), (LineTrain(3, (), (), 2),),
    ...                   ((10, 80), (10, 20), (10, 30)), name="demo")
    >>> print(spec_toml(spec))
    name = "demo"
    pattern = "g2s-2"
    <BLANKLINE>
    [[line]]
    drive = 3
    reductions = 2
    <BLANKLINE>
    [teeth]
    N1 = 10
    N2 = 80
    N3 = 10
    N4 = 20
    N5 = 10
    N6 = 30
    <BLANKLINE>
    """
    head = f"name = {json.dumps(spec.name, ensure_ascii=False)}\n" if spec.name else ""
    if spec.module is not None:
        head += f"module = {decimal_text(spec.module)}\n"
    if spec.offsets is not None:
        head += "offsets = [" + ", ".join(decimal_text(a) for a in spec.offsets) + "]\n"
    body = [_pattern_line(spec.pattern)]
    for line in line_trains(spec):
        if not line.plain:
            body += _line_table(line)
    text = head + "\n".join(body) + "\n"
    text += "\n[teeth]\n" + "".join(f"{k} = {v}\n" for k, v in spec.teeth.items())
    for title in ("requirements", "arm"):
        if getattr(spec, title):
            text += _table(title, getattr(spec, title))
    return text
