"""The gear-count explorer: tooth numbers that realise a target structure matrix.

A column ``[s, e]`` of A(N) is one transmission line (DESIGN.md §3), and its
entries share the line's structure: row s is the motor reduction R, and each
later row multiplies in one more step (the mesh carried by link m, with its
idlers)::

    A[s] = R,   A[m+1] = A[m] · q_m   (m = s … e−1)

Every *component* (R, or a step q_m) is a signed product of stage ratios
N_driven/N_driving, so an exact rational target is **factorised** component
by component, never searched blindly: p/q is split into f stage ratios a_i/b_i
with every a_i, b_i an allowed tooth number, so Π a_i = p·g and Π b_i = q·g.
The factorisations are enumerated by their largest tooth, smallest first
(each level M adds the tooth multisets whose largest tooth is M and looks
their products up), so the first level with a match is the optimum.  A prime
factor of p or q that no allowed tooth number holds makes the ratio
impossible, and that is the reason given.

Signs: each reduction stage and each external mesh gives −1, an internal
mesh +1 (:data:`synthesis.mechanism.MESH_SIGNS`).  A step of f stage ratios
uses f − 1 compound idlers, and one simple idler when the sign needs it (a
simple idler flips the sign and keeps the ratio); a positive one-stage step
may instead be one internal mesh (``internal=True``).  Bevel meshes appear
only when a spec's fixed train has them (``train=``).

Choices where DESIGN.md is silent:

* ``gears`` counts wheels (tooth numbers to cut): a compound gear counts two,
  a simple idler one.  Solutions are ranked by gears, then the largest tooth
  number, then line by line (drive order) by each line's own ranking, and in
  a line component by component (reduction first) by gears, largest tooth,
  sum of teeth.  This key grows with every part, so keeping the best few of
  each component and line and combining them best-first is exact.
* Every line has wheels of its own (:mod:`synthesis.construction`; lines
  ending on one link e each fix their own wheel to it), so the lines are
  searched independently and any choice of one option per line is a train.
* The reduction stages of a line pair the largest driven wheel with the
  largest pinion (balanced stage ratios).
* A simple idler gets the smallest allowed tooth number that fits.
* With ``module`` and ``offsets`` every step (not the reductions, which sit on
  their own motor axes) must close its centre-distance polygon, as
  :mod:`synthesis.spec` checks it; :func:`sweep` checks each point the same
  way and reports the steps that do not fit.
* With a ``tolerance`` every entry of the realised A is within it of the
  target (absolute error) and keeps the target's sign; the components of a
  line are chosen in order, each within the error left by the ones before.
* The search is bounded by ``budget``: the tooth multisets built and the
  candidate pairs looked at per component.  A component that reaches it
  stops at the largest tooth reached, and the answer says so (also
  :func:`stage_ratios`, whose list is then only the best below that tooth).

The forward exploration :func:`sweep` varies chosen wheels of a spec and
tabulates A, the null vector and the actuator ratings for a required torque
box (Eq. 16, 17, 25).
"""

from __future__ import annotations

import bisect
import heapq
import itertools
import math
from dataclasses import dataclass, field
from fractions import Fraction

import sympy

from .io import InputError, exact_rows, exact_str, parse_matrix, parse_number
from .kinematics import substitute_teeth
from .patterns import Pattern
from .sizing import box_vertices, size_actuators
from .spec import MechanismSpec, centre_distance, spec_from_text
from .statics import normalize_signs, null_vector

__all__ = ["parse_teeth", "stage_ratios", "GearTrain", "GearSearch", "realise", "SweepRow", "sweep", "parse_vary", "plot_sweep"]

#: Default bound on the tooth multisets and candidate pairs of one component.
BUDGET = 400_000
#: Most allowed tooth numbers (a range or a set).
MAX_TEETH = 1000


def parse_teeth(text: str) -> tuple[int, ...]:
    """The allowed tooth numbers: a range ``"10..120"`` or a set ``"12,15,20"``.

    >>> parse_teeth("10..13"), parse_teeth("20, 12,15")
    ((10, 11, 12, 13), (12, 15, 20))
    >>> parse_teeth("50..10")
    Traceback (most recent call last):
    ...
    synthesis.io.InputError: teeth range 50..10 is empty: write LOW..HIGH with LOW <= HIGH
    """
    text = str(text).strip()
    try:
        numbers = [int(x) for x in (text.split("..") if ".." in text else text.split(","))]
    except ValueError:
        raise InputError(f"teeth must be a range LOW..HIGH or a list A,B,C of integers, got {text!r}") from None
    if ".." in text:
        if len(numbers) != 2 or numbers[0] > numbers[1]:
            raise InputError(f"teeth range {text} is empty: write LOW..HIGH with LOW <= HIGH")
        if numbers[1] - numbers[0] >= MAX_TEETH:
            raise InputError(f"at most {MAX_TEETH} allowed tooth numbers, got {numbers[1] - numbers[0] + 1}")
        teeth = tuple(range(numbers[0], numbers[1] + 1))
    else:
        teeth = tuple(sorted(set(numbers)))
    if teeth[0] < 1:
        raise InputError(f"tooth numbers must be positive integers, got {teeth[0]}")
    if len(teeth) > MAX_TEETH:
        raise InputError(f"at most {MAX_TEETH} allowed tooth numbers, got {len(teeth)}")
    return teeth


def _describe(teeth: tuple[int, ...]) -> str:
    if len(teeth) > 2 and teeth == tuple(range(teeth[0], teeth[-1] + 1)):
        return f"{teeth[0]}..{teeth[-1]}"
    return "{" + ", ".join(map(str, teeth)) + "}"


class _Budget(Exception):
    """The search budget of a component ran out."""


class _Table:
    """The f-multisets of the allowed teeth, level by level (largest tooth ascending), grown on demand.

    Shared by every search of one :func:`realise` call: ``index`` maps a
    product to its multisets, ``products`` are the distinct products,
    sorted; ``counts[pos]`` is the number of multisets up to level pos.
    """

    def __init__(self, size: int, teeth: tuple[int, ...]):
        self.size, self.teeth = size, teeth
        self.levels: list[list[tuple]] = []
        self.index: dict[int, list[tuple]] = {}
        self.products: list[int] = []
        self.counts: list[int] = []

    def level(self, pos: int) -> list[tuple]:
        while len(self.levels) <= pos:
            at, top = len(self.levels), self.teeth[len(self.levels)]
            new = [low + (top,) * c for c in range(1, self.size + 1)
                   for low in itertools.combinations_with_replacement(self.teeth[:at], self.size - c)]
            fresh = sorted({math.prod(x) for x in new} - self.index.keys())
            for x in new:
                self.index.setdefault(math.prod(x), []).append(x)
            self.products += fresh
            self.products.sort()
            self.levels.append(new)
            self.counts.append((self.counts[-1] if self.counts else 0) + len(new))
        return self.levels[pos]


def _levels(lo: Fraction, hi: Fraction, stages: int, teeth: tuple[int, ...], budget: int, tables: dict | None = None):
    """Per largest tooth M (ascending), the pairs (driven, driving) of f-multisets with ratio in [lo, hi].

    Integer arithmetic only: a driven product N needs a driving product D
    with lo·D <= N <= hi·D (one dictionary look-up when lo = hi).
    ``tables`` holds the :class:`_Table` of each size, shared between
    searches.  Raises _Budget, after the levels already yielded, when the
    multisets built and the pairs found exceed ``budget``.
    """
    tables = {} if tables is None else tables
    table = tables.setdefault((stages, teeth), _Table(stages, teeth))
    bounds = (lo.numerator, lo.denominator, hi.numerator, hi.denominator)
    inverse = (hi.denominator, hi.numerator, lo.denominator, lo.numerator)
    used = 0
    for pos, top in enumerate(teeth):
        found = []
        for z in table.level(pos):  # z driven: D in [N/hi, N/lo], driving largest <= M;
            # z driving: N in [lo·D, hi·D], driven largest < M
            found += [(z, y) for d in _partners(math.prod(z), inverse, table) for y in table.index[d] if y[-1] <= top]
            found += [(x, z) for n in _partners(math.prod(z), bounds, table) for x in table.index[n] if x[-1] < top]
        used += len(found)
        if table.counts[pos] + used > budget:
            raise _Budget(top)
        yield top, found


def _partners(m: int, bounds: tuple, table: _Table) -> list[int]:
    """The products p of ``table`` with m·a/b <= p <= m·c/d, ``bounds = (a, b, c, d)`` (d = 0: unbounded)."""
    a, b, c, d = bounds
    if a * d == b * c:
        p, r = divmod(m * a, b)
        return [p] if not r and p in table.index else []
    start = bisect.bisect_left(table.products, -(-m * a // b))
    stop = bisect.bisect_right(table.products, m * c // d) if d else len(table.products)
    return table.products[start:stop]


def _prime_reason(ratio: Fraction, teeth: tuple[int, ...]) -> str | None:
    for p in sorted(sympy.primefactors(ratio.numerator * ratio.denominator)):
        if not any(t % p == 0 for t in teeth):
            return f"the ratio {ratio} has the prime factor {p}, which no tooth number in {_describe(teeth)} holds"
    return None


def stage_ratios(ratio, stages: int, teeth, limit: int = 5, tolerance=0, budget: int = BUDGET) -> tuple[list[tuple], str | None]:
    """Split a ratio into ``stages`` stage ratios of tooth numbers, least largest tooth first.

    Parameters
    ----------
    ratio : positive number (exact rational, or any real with ``tolerance``)
    stages : int
        f >= 1 stage ratios a_i/b_i, each a pair ``(driven, driving)``.
    teeth : sequence of int
        The allowed tooth numbers.
    limit : int
        Stop after the level (largest tooth) at which ``limit`` are found.
    tolerance : number
        Allowed |Π a_i/b_i − ratio|; 0 for an exact factorisation.
    budget : int
        Bound on the tooth multisets built and the pairs looked at.

    Returns
    -------
    trains : list of tuple of (int, int)
        Ranked by the largest tooth, then the sum of teeth; largest driven
        wheel paired with the largest driving one.
    reason : str or None
        None when ``trains`` is complete (the best ``limit``, or all there
        are); else why it may not be: the budget ran out, and ``trains``
        holds only the best below the largest tooth reached.

    Examples
    --------
    Eq. 16's reduction 40.96 = 1024/25 in two stages of 10..120 teeth:

    >>> stage_ratios(sympy.Rational(1024, 25), 2, range(10, 121), limit=2)
    ([((64, 10), (64, 10)), ((96, 15), (64, 10))], None)

    A budget too small for three says so:

    >>> stage_ratios(sympy.Rational(1024, 25), 2, range(10, 121), limit=3, budget=2000)
    ([((64, 10), (64, 10))], 'the search budget of 2000 ran out at largest tooth 72')
    """
    teeth = tuple(sorted(set(teeth)))
    lo, hi = _interval(sympy.sympify(ratio), sympy.sympify(tolerance))
    found, reason = [], None
    try:
        for _, pairs in _levels(lo, hi, stages, teeth, budget):
            found += [_pairing(x, y) for x, y in sorted(pairs, key=_pair_key)[:limit]]
            if len(found) >= limit:
                break
    except _Budget as stop:
        reason = f"the search budget of {budget} ran out at largest tooth {stop.args[0]}"
    return sorted(set(found), key=lambda s: (max(max(p) for p in s), sum(map(sum, s)), s))[:limit], reason


def _pair_key(pair: tuple) -> tuple:
    return (sum(pair[0]) + sum(pair[1]), pair)


def _pairing(driven: tuple, driving: tuple) -> tuple:
    return tuple(sorted(zip(sorted(driven, reverse=True), sorted(driving, reverse=True)), reverse=True))


_DIGITS = 10**30


def _interval(x: sympy.Expr, tolerance: sympy.Expr) -> tuple[Fraction, Fraction]:
    """Rational bounds [lo, hi] ⊇ [|x| − tol, |x| + tol] ∩ [0, ∞), exact when both are rational."""
    low, high = abs(x) - tolerance, abs(x) + tolerance
    if not (low.is_Rational and high.is_Rational):  # irrational: widen outward by 10^-30
        low, high = sympy.floor(low * _DIGITS) / _DIGITS, sympy.ceiling(high * _DIGITS) / _DIGITS
    return max(Fraction(int(low.p), int(low.q)), Fraction(0)), Fraction(int(high.p), int(high.q))


# --- components: the motor reduction of a line, and each step of a line -------------------------

@dataclass(frozen=True)
class _Piece:
    """A component's train: meshes (driving, driven) in walk order, its mesh kind and idlers."""

    meshes: tuple
    ratio: Fraction
    wheels: int
    kind: str = "external"
    idlers: tuple = ()

    @property
    def key(self):
        teeth = [t for m in self.meshes for t in m]
        return (self.wheels, max(teeth, default=0), sum(teeth), self.meshes)


@dataclass(frozen=True)
class _Search:
    """What a component search is allowed: teeth, stages, geometry, internal meshes, budget, limit.

    ``train`` fixes the topology: ((drive, m), config) items, the number of
    reductions for m = 0, (mesh kind, idlers) for a step on link m.
    ``tables`` holds the tooth multisets, built once for all the searches.
    """

    teeth: tuple
    max_stages: int
    module: object
    limit: int
    internal: bool
    budget: int
    train: tuple | None = None
    tables: dict = field(default_factory=dict, compare=False, hash=False)


#: The sign of each mesh kind a spec names (:mod:`synthesis.spec`).
_KIND_SIGNS = {"external": -1, "internal": 1, "bevel": -1, "bevel+": 1}


def _configs(sign: int, where: tuple, search: _Search) -> list[tuple]:
    """(stages f, kind, idlers, wheels) giving ``sign``, fewest wheels first.

    ``where`` is (drive, link m), m = 0 for the motor reduction.  With a
    fixed train only its own configuration, when its sign is ``sign``.
    """
    if search.train is not None:
        fixed = dict(search.train)[where]
        if where[1] == 0:
            return [(fixed, "reduction", (), 2 * fixed)] if (-1) ** fixed == sign else []
        kind, idlers = fixed
        f = 1 + idlers.count("compound")
        wheels = 2 * f + idlers.count("simple")
        return [(f, kind, idlers, wheels)] if _KIND_SIGNS[kind] * (-1) ** len(idlers) == sign else []
    if where[1] == 0:
        return [(f, "reduction", (), 2 * f) for f in range(search.max_stages + 1) if (-1) ** f == sign]
    out = []
    for f in range(1, search.max_stages + 1):
        idlers = ("compound",) * (f - 1) + ("simple",) * ((f - 1 + (sign > 0)) % 2)
        out.append((f, "external", idlers, 2 * f + idlers.count("simple")))
        if f == 1 and sign > 0 and search.internal:
            out.append((1, "internal", (), 2))
    return sorted(out, key=lambda cfg: cfg[3])


def _fits(meshes, kind: str, module, offset) -> bool:
    if module is None or offset is None or kind.startswith("bevel"):
        return True
    sides = [centre_distance(module, p, q, kind) for p, q in meshes]
    return 2 * max(sides + [offset]) <= sum(sides) + offset


def _chain(stages: tuple, idlers: tuple, simple: int) -> tuple:
    """The meshes (driving, driven) of a step from its stage ratios, idlers in order, simple idlers' teeth."""
    meshes, current, k = [], stages[0][0], 0
    for idler in idlers:
        if idler == "compound":
            meshes.append((current, stages[k][1]))
            k, current = k + 1, stages[k + 1][0]
        else:
            meshes.append((current, simple))
            current = simple
    return tuple(meshes) + ((current, stages[k][1]),)


def _realise_pair(driven: tuple, driving: tuple, cfg, search: _Search, offset) -> list[_Piece]:
    """The trains of one factorisation: balanced, or with an offset the first stage order that fits."""
    f, kind, idlers, wheels = cfg
    ratio = Fraction(math.prod(driven), math.prod(driving))
    balanced = tuple((b, a) for a, b in _pairing(driven, driving))
    if kind == "reduction":
        return [_Piece(balanced, ratio, wheels)]
    orders = [balanced] if offset is None else sorted({tuple(zip(driving, p)) for p in itertools.permutations(driven)})
    out = []
    for stages in orders:
        if kind == "internal" and stages[0][0] == stages[0][1]:
            continue
        for simple in search.teeth if "simple" in idlers else search.teeth[:1]:
            meshes = _chain(stages, idlers, simple)
            if _fits(meshes, kind, search.module, offset):
                out.append(_Piece(meshes, ratio, wheels, kind, idlers))
                break
    return out


def _pieces(lo: Fraction, hi: Fraction, sign: int, where: tuple, offset, search: _Search):
    """The best ``limit`` trains of one component, and why there are none (or None)."""
    found: list[_Piece] = []
    why: list[str] = []
    configs = _configs(sign, where, search)
    for cfg in configs:
        if len(found) >= search.limit and cfg[3] > sorted(p.key for p in found)[search.limit - 1][0]:
            break
        f = cfg[0]
        if f == 0:
            if lo <= 1 <= hi:
                found.append(_Piece((), Fraction(1), 0))
            continue
        span = Fraction(search.teeth[-1], search.teeth[0]) ** f
        if lo > span or hi < 1 / span:
            why.append(f"{f} stage{'s' * (f > 1)} give{'s' * (f == 1)} ratios from 1/{span} to {span} only")
            continue
        if lo == hi and (reason := _prime_reason(lo, search.teeth)):
            return (), reason
        before = len(found)
        try:
            for _, pairs in _levels(lo, hi, f, search.teeth, search.budget, search.tables):
                for x, y in sorted(pairs, key=_pair_key):  # one level: the least sum of teeth first
                    found += _realise_pair(x, y, cfg, search, offset)
                    if len(found) - before >= search.limit:
                        break
                if len(found) - before >= search.limit:
                    break
        except _Budget as stop:
            why.append(f"the search budget of {search.budget} ran out at {f} stages (largest tooth {stop.args[0]})")
    if not found:
        if not configs and search.train is not None:
            return (), f"the spec's train gives a {'positive' if sign < 0 else 'negative'} ratio here, the target a {'negative' if sign < 0 else 'positive'} one"
        if where[1] == 0:
            why.append(f"a {'negative' if sign < 0 else 'positive'} reduction needs {'an odd' if sign < 0 else 'an even'} number of stages")
        fit = f" that fits the offset {offset} with module {search.module}" if offset is not None and search.module is not None else ""
        bound = "the spec's train" if search.train is not None else f"no train of at most {search.max_stages} stages"
        why.insert(0, f"{bound} with teeth in {_describe(search.teeth)}{fit} gives{' it' if search.train is None else ' no solution'}")
    return tuple(sorted(found, key=lambda p: p.key)[: search.limit]), "; ".join(why) or None


# --- lines ----------------------------------------------------------------------------------------

def _sign(x) -> int:
    return 1 if x > 0 else -1


def _line_options(values: list, drive: int, column: tuple, tolerance, offsets, search: _Search, memo: dict):
    """The best trains (reduction piece, step pieces…) of one line, or ((), reason).

    A component asked again (the same interval, as for every reduction of
    an exact target) is searched once (``memo``).
    """
    s, e = column
    tol = sympy.sympify(tolerance or 0)

    def component(*key):
        if key not in memo:
            memo[key] = _pieces(*key, search)
        return memo[key]

    def extend(done: tuple, value: Fraction, m: int):
        if m == e:
            return [done], None
        target = values[m - s + 1]
        lo, hi = _interval(target / sympy.Rational(value.numerator, value.denominator), tol / sympy.Rational(value.numerator, value.denominator))
        pieces, why = component(lo, hi, _sign(target / values[m - s]), (drive, m), offsets[m - 1] if offsets else None)
        if not pieces:
            return [], f"step on link {m} (ratio A[{m + 1}]/A[{m}] = {exact_str(target / values[m - s])}): {why}"
        out, reason = [], None
        for piece in pieces:
            more, reason = extend(done + (piece,), value * piece.ratio, m + 1)
            out += more
        return out, (None if out else reason)

    lo, hi = _interval(values[0], tol)
    reductions, why = component(lo, hi, _sign(values[0]), (drive, 0), None)
    if not reductions:
        return (), f"motor reduction A[{s}] = {exact_str(values[0])}: {why}"
    options, reason = [], None
    for r in reductions:
        more, reason = extend((r,), r.ratio, s)
        options += more
    if not options:
        return (), reason
    return tuple(sorted(options, key=_key)[: search.limit]), None


def _key(unit):
    """Gears, then the largest tooth, then the parts' own keys in order.

    A unit is a component's train, a line (its components) or a whole
    choice of lines.  Each part of the key grows when any part of
    the unit is replaced by a worse one, so the best of a product of sorted
    lists is found by a best-first walk, and the best few of each list hold
    the best few of the product.
    """
    if isinstance(unit, _Piece):
        return unit.key
    keys = [_key(u) for u in unit]
    return (sum(k[0] for k in keys), max(k[1] for k in keys), tuple(keys))


# --- solutions ------------------------------------------------------------------------------------

@dataclass(frozen=True)
class GearTrain:
    """One solution: a complete mechanism spec and how well it realises the target.

    Attributes
    ----------
    spec : str
        TOML text that :func:`synthesis.spec.spec_from_text` accepts as it is.
    gears : int
        The number of wheels (tooth numbers).
    largest : int
        The largest tooth number.
    error : sympy.Expr
        max |A_ij − target_ij|, exact (0 for an exact realisation).
    structure_matrix : sympy.ImmutableMatrix
        A of the spec, re-evaluated through :mod:`synthesis.spec`.
    """

    spec: str
    gears: int
    largest: int
    error: sympy.Expr
    structure_matrix: sympy.ImmutableMatrix

    def to_dict(self) -> dict:
        return {"spec": self.spec, "gears": self.gears, "largest": self.largest, "error": exact_str(self.error)}


@dataclass(frozen=True)
class GearSearch:
    """The answer of :func:`realise`: the ranked solutions, or why there are none."""

    solutions: tuple
    reason: str | None = None

    def to_dict(self) -> dict:
        out = {"solutions": [s.to_dict() for s in self.solutions]}
        if self.reason:
            out["reason"] = self.reason
        return out

    def text(self) -> str:
        if not self.solutions:
            return f"no train exists within the bounds: {self.reason}\n"
        blocks = []
        for i, s in enumerate(self.solutions, start=1):
            err = "exact" if s.error == 0 else f"error {exact_str(s.error)} ~ {float(s.error):.3g}"
            blocks.append(f"# solution {i}: {s.gears} gears, largest {s.largest}, {err}\n{s.spec}")
        return "\n".join(blocks)


def _decimal(x) -> str:
    """A rational with a finite decimal form, as TOML writes it (the spec reads it back exactly)."""
    x = sympy.Rational(x)
    k = max(sympy.multiplicity(2, x.q), sympy.multiplicity(5, x.q))
    if 10**k % x.q:
        raise InputError(f"{x} has no finite decimal form for the TOML spec; give module and offsets as decimals")
    if k == 0:
        return str(x.p)
    digits = str(abs(x.p) * (10**k // x.q)).rjust(k + 1, "0")
    return ("-" if x < 0 else "") + digits[:-k] + "." + digits[-k:]


def _topology(pattern: Pattern, lines: tuple) -> str:
    out = [f'pattern = "{pattern.name}"']
    for drive, ((s, e), option) in enumerate(zip(pattern.columns, lines), start=1):
        reduction, steps = option[0], option[1:]
        body = []
        if any(p.kind != "external" for p in steps):
            body.append("meshes = [" + ", ".join(f'"{p.kind}"' for p in steps) + "]")
        idlers = [f'{{ link = {m}, kind = "{kind}" }}' for m, p in zip(range(s, e), steps) for kind in p.idlers]
        if idlers:
            body.append("idlers = [" + ", ".join(idlers) + "]")
        if reduction.meshes:
            body.append(f"reductions = {len(reduction.meshes)}")
        if body:
            out += ["", "[[line]]", f"drive = {drive}"] + body
    return "\n".join(out) + "\n"


def _walk(topology: str) -> tuple:
    """The meshes' wheel symbols (wheel_p, wheel_q) in the tooth-symbol rule's walk order."""
    return tuple((d["wheel_p"], d["wheel_q"]) for d in spec_from_text(topology).mechanism.meshes())


def _spec_text(pattern: Pattern, lines: tuple, module, offsets, walks: dict) -> str:
    """The complete spec: the topology, then the teeth in the order of the construction's walk.

    A simple idler's wheel is met twice (driven, then driving) and keeps its symbol.
    """
    topology = _topology(pattern, lines)
    if topology not in walks:
        walks[topology] = _walk(topology)
    meshes = (mesh for option in lines for p in option for mesh in p.meshes)
    teeth = {wheel: tooth for mesh, wheels in zip(meshes, walks[topology], strict=True) for wheel, tooth in zip(wheels, mesh)}
    head = f'name = "gear train for {pattern.name}"\n'
    if module is not None:
        head += f"module = {_decimal(module)}\n"
    if offsets is not None:
        head += "offsets = [" + ", ".join(_decimal(a) for a in offsets) + "]\n"
    table = "\n[teeth]\n" + "".join(f"{k} = {v}\n" for k, v in sorted(teeth.items(), key=lambda kv: int(kv[0][1:])))
    return head + topology + table


def _steps(spec: MechanismSpec) -> dict:
    """The meshes of a spec by (drive, link m), m = 0 for the motor reduction, in walk order."""
    out: dict[tuple, list] = {}
    for d in spec.mechanism.meshes():
        out.setdefault((d["line"], d["segment"]), []).append(d)
    return out


def _train_topology(spec: MechanismSpec) -> tuple:
    """A spec's train as ``_Search.train``: reductions per line, (mesh kind, idlers) per step."""
    steps = _steps(spec)
    out = []
    for j, (s, e) in enumerate(spec.pattern.columns, start=1):
        out.append(((j, 0), len(steps.get((j, 0), []))))
        for m in range(s, e):
            step = steps[j, m]
            kind = "bevel+" if step[0]["kind"] == "bevel" and step[0]["sign"] > 0 else step[0]["kind"]
            idlers = tuple("simple" if a["wheel_q"] == b["wheel_p"] else "compound" for a, b in zip(step, step[1:]))
            out.append(((j, m), (kind, idlers)))
    return tuple(out)


def _check_target(pattern: Pattern, target) -> None:
    if target.shape != (pattern.dof, pattern.drives):
        raise InputError(f"the target is {target.shape[0]} x {target.shape[1]}, but pattern {pattern.name} is {pattern.dof} x {pattern.drives}")
    for j, (s, e) in enumerate(pattern.columns, start=1):
        for i in range(1, pattern.dof + 1):
            x = target[i - 1, j - 1]
            if not x.is_number or not x.is_real:
                raise InputError(f"target entry ({i}, {j}) must be a real number, got {x}")
            if (s <= i <= e) != (x != 0):
                need = "a non-zero" if s <= i <= e else "a zero"
                raise InputError(f"target entry ({i}, {j}) is {x}, but pattern {pattern.name} needs {need} there (column {j} spans rows {s}..{e})")


def realise(pattern: Pattern, target, teeth, max_stages: int = 3, tolerance=None, limit: int = 10,
            module=None, offsets=None, internal: bool = True, budget: int = BUDGET,
            train: MechanismSpec | None = None) -> GearSearch:
    """Gear trains of ``pattern`` whose structure matrix is ``target`` (Eq. 15 → 16).

    Parameters
    ----------
    pattern : Pattern
    target : matrix-like, n × k
        Exact rationals (``40.96`` is read as 1024/25), or any reals with ``tolerance``.
    teeth : sequence of int
        Allowed tooth numbers (see :func:`parse_teeth`).
    max_stages : int
        Most stage ratios per component: reduction stages of a line, and per
        step its mesh plus compound idlers.
    tolerance : number, optional
        Largest absolute error per entry; None asks for an exact realisation.
    limit : int
        The number of solutions to return.
    module, offsets : numbers, optional
        With both, every step must fit its link's offset (centre distances).
    internal : bool
        Allow an internal mesh for a positive one-stage step.
    budget : int
        Bound on the candidates per component (time and memory).
    train : MechanismSpec, optional
        Keep this spec's train (reductions, mesh kinds, idlers) and search
        only its tooth numbers; its pattern must be ``pattern``.

    Returns
    -------
    GearSearch
        Solutions ranked by gears, largest tooth, sum of teeth; each spec is
        re-evaluated through :mod:`synthesis.spec`.  No solutions: ``reason``.

    Examples
    --------
    Eq. 16 on g2s-2 with 10..120 teeth:

    >>> from synthesis.patterns import pattern_from_name
    >>> best = realise(pattern_from_name("g2s-2"), [[40.96, 40.96, 0], [5.12, 0, -24]], range(10, 121), limit=1).solutions[0]
    >>> best.gears, best.largest, best.error
    (16, 80, 0)
    >>> best.structure_matrix
    Matrix([
    [1024/25, 1024/25,   0],
    [ 128/25,       0, -24]])
    """
    if hasattr(target, "tolist"):
        target = target.tolist()
    target = parse_matrix(target if isinstance(target, str) else [list(row) for row in target], "target")
    _check_target(pattern, target)
    teeth = tuple(sorted(set(teeth)))
    if not teeth or teeth[0] < 1 or len(teeth) > MAX_TEETH:
        raise InputError(f"the allowed tooth numbers must be 1..{MAX_TEETH} positive integers")
    if max_stages < 0 or limit < 1 or budget < 1:
        raise InputError("max_stages must be >= 0, limit and budget >= 1")
    tol = None if tolerance is None else parse_number(tolerance, "tolerance")
    if tol is not None and (not tol.is_number or tol.is_negative):
        raise InputError(f"the tolerance must be a number >= 0, got {tol}")
    if tol is None and not all(x.is_Rational for x in target):
        raise InputError("the target has irrational entries: give a tolerance")
    if (module is None) != (offsets is None):
        raise InputError("give both module and offsets for the centre-distance check, or neither")
    if offsets is not None:
        offsets = tuple(sympy.Rational(parse_number(a, "offset")) for a in offsets)
        if len(offsets) != pattern.dof - 1:
            raise InputError(f"offsets needs {pattern.dof - 1} entries (a_1..a_{pattern.dof - 1}), got {len(offsets)}")
    module = None if module is None else sympy.Rational(parse_number(module, "module"))
    if train is not None and train.pattern != pattern:
        raise InputError(f"the train is of pattern {train.pattern.name}, not {pattern.name}")
    search = _Search(teeth, max_stages, module, limit, internal, budget, None if train is None else _train_topology(train))
    lines, memo = [], {}
    for j, (s, e) in enumerate(pattern.columns, start=1):
        values = [target[i - 1, j - 1] for i in range(s, e + 1)]
        options, why = _line_options(values, j, (s, e), tol, offsets, search, memo)
        if not options:
            return GearSearch((), f"line {j} [{s}, {e}]: {why}")
        lines.append(options)
    walks: dict[str, tuple] = {}
    return GearSearch(tuple(_train(_spec_text(pattern, choice, module, offsets, walks), target)
                            for choice in _best_combinations(lines, limit)))


def _best_combinations(lines: list, limit: int) -> list[tuple]:
    """The ``limit`` best choices of one option per line, by :func:`_key`.

    A best-first walk over the option indices: each line's options are
    sorted and :func:`_key` grows with every index, so popping the least
    key and pushing its successors visits the choices in order.
    """
    def key(index):
        return _key(tuple(line[i] for line, i in zip(lines, index)))

    start = (0,) * len(lines)
    heap, seen, out = [(key(start), start)], {start}, []
    while heap and len(out) < limit:
        _, index = heapq.heappop(heap)
        out.append(tuple(line[i] for line, i in zip(lines, index)))
        for j in range(len(lines)):
            succ = index[:j] + (index[j] + 1,) + index[j + 1:]
            if succ[j] < len(lines[j]) and succ not in seen:
                seen.add(succ)
                heapq.heappush(heap, (key(succ), succ))
    return out


def _train(text: str, target) -> GearTrain:
    """A solution, re-evaluated through :mod:`synthesis.spec`: its A and its error."""
    spec = spec_from_text(text)
    A = spec.numeric_structure_matrix()
    error = max((abs(a - t) for a, t in zip(A, target)), key=lambda d: (d.evalf(30), sympy.srepr(d)))
    return GearTrain(text, len(spec.teeth), max(spec.teeth.values()), error, A)


# --- the forward sweep ------------------------------------------------------------------------------

def parse_vary(text: str) -> tuple[str, tuple[int, ...]]:
    """A ``--vary`` option: a wheel and its tooth numbers, ``"N5=40..80"``.

    >>> parse_vary("N5=60..62")
    ('N5', (60, 61, 62))
    """
    name, sep, values = str(text).partition("=")
    if not sep or not name.strip().startswith("N"):
        raise InputError(f"--vary needs WHEEL=TEETH, e.g. N5=40..80, got {text!r}")
    return name.strip(), parse_teeth(values)


@dataclass(frozen=True)
class SweepRow:
    """One point of a sweep: the varied tooth numbers and what they give.

    ``actuator_limits`` is None (and ``note`` says why) when the drives of
    that A cannot all be loaded, e.g. a singular pattern for unlucky teeth.
    ``fits`` is None when the spec has no module and offsets, else whether
    every step fits its link (``note`` names the steps that do not).
    """

    teeth: dict
    structure_matrix: sympy.ImmutableMatrix
    null_vector: sympy.ImmutableMatrix
    actuator_limits: tuple | None
    note: str = ""
    fits: bool | None = None

    def to_dict(self) -> dict:
        return {
            "teeth": self.teeth,
            "structure_matrix": exact_rows(self.structure_matrix),
            "null_vector": [exact_str(x) for x in self.null_vector],
            "actuator_limits": None if self.actuator_limits is None else [exact_str(x) for x in self.actuator_limits],
            **({"fits": self.fits} if self.fits is not None else {}),
            **({"note": self.note} if self.note else {}),
        }


#: Most points one sweep evaluates.
SWEEP_POINTS = 5000


def sweep(spec: MechanismSpec, vary: dict, box) -> tuple[SweepRow, ...]:
    """Vary chosen wheels of a spec; tabulate A, μ and the ratings for a torque box (Eq. 16, 17, 25).

    The ratings are the least actuator limits ξ̂ (Eq. 25) after the sign
    normalisation (Eq. 17) for the box |τ_i| ≤ T_i.  When the spec has a
    module and offsets, each point's steps are checked against them as
    :mod:`synthesis.spec` does (``fits``); a point that does not fit is
    still tabulated.

    Examples
    --------
    >>> from pathlib import Path
    >>> import synthesis
    >>> from synthesis.spec import load_spec
    >>> arm = load_spec(Path(synthesis.__file__).parents[1] / "examples" / "experimental-arm.toml")
    >>> [(r.teeth, list(r.null_vector), r.actuator_limits) for r in sweep(arm, {"N8": (12, 24)}, [100, 50])]
    [({'N8': 12}, [75, -75, 16], (625/64, 3125/256, 125/48)), ({'N8': 24}, [75, -75, 32], (625/128, 1875/256, 25/8))]

    The idler wheel N6 = 80 makes the idler too large for the 50 mm offset:

    >>> [(r.fits, r.note) for r in sweep(arm, {"N6": (16, 80)}, [100, 50])]
    [(True, ''), (False, 'line 1 does not fit link 1 (offset 50, module 1)')]
    """
    unknown = [w for w in vary if w not in spec.teeth and w not in {s.name for s in spec.structure_matrix().free_symbols}]
    if unknown:
        raise InputError(f"no wheel {', '.join(unknown)} in this spec's A(N)")
    points = math.prod(len(v) for v in vary.values())
    if not vary or points > SWEEP_POINTS:
        raise InputError(f"a sweep needs 1..{SWEEP_POINTS} points, got {points}")
    symbolic = spec.structure_matrix()
    corners = box_vertices(box)
    rows = []
    for values in itertools.product(*vary.values()):
        chosen = dict(zip(vary, values))
        A = substitute_teeth(symbolic, {**spec.teeth, **chosen})
        mu = null_vector(A)
        try:
            limits, notes = tuple(size_actuators(normalize_signs(A).structure_matrix, corners).actuator_limits), []
        except InputError as err:
            limits, notes = None, [str(err)]
        misfits = _misfits(spec, {**spec.teeth, **chosen})
        fits = None if misfits is None else not misfits
        rows.append(SweepRow(chosen, A, mu, limits, "; ".join(notes + (misfits or [])), fits))
    return tuple(rows)


def _misfits(spec: MechanismSpec, teeth: dict) -> list[str] | None:
    """The steps whose centre distances cannot span their link's offset; None without module and offsets."""
    if spec.module is None or spec.offsets is None:
        return None
    out = []
    for (j, m), step in sorted(_steps(spec).items()):
        pairs = [(teeth[d["wheel_p"]], teeth[d["wheel_q"]]) for d in step]
        if m and not _fits(pairs, step[0]["kind"], spec.module, spec.offsets[m - 1]):
            out.append(f"line {j} does not fit link {m} (offset {spec.offsets[m - 1]}, module {spec.module})")
    return out


def _direction(mu) -> list[float]:
    scale = max(abs(float(m)) for m in mu) or 1.0
    return [float(m) / scale for m in mu]


def plot_sweep(rows: tuple):
    """The designer's trade-off view of :func:`sweep`: ratings and null vector against the first varied wheel.

    One curve per drive, and per combination of the other varied wheels;
    points whose drives cannot all be loaded are left out of the ratings,
    those whose steps do not fit the spec's offsets are crossed out.
    The null vector is drawn as its direction μ/max|μ_j| (its primitive
    integer form jumps with the tooth numbers' common factors).

    >>> from synthesis.spec import spec_from_text
    >>> arm = spec_from_text('pattern = "g2s-2"\\n[teeth]\\nN1 = 64\\nN2 = 16')
    >>> plot_sweep(sweep(arm, {"N2": (12, 16, 20)}, [1, 1])).axes[0].get_ylabel()
    'rating xi_hat_j'
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    wheels = list(rows[0].teeth)
    fig, (ax_limits, ax_mu) = plt.subplots(2, 1, sharex=True, figsize=(6.4, 6.4))
    groups: dict[tuple, list[SweepRow]] = {}
    for row in rows:
        groups.setdefault(tuple(row.teeth[w] for w in wheels[1:]), []).append(row)
    for rest, group in groups.items():
        tag = "".join(f", {w}={v}" for w, v in zip(wheels[1:], rest))
        x = [row.teeth[wheels[0]] for row in group]
        for j in range(len(group[0].null_vector)):
            loaded = [(xi, float(row.actuator_limits[j])) for xi, row in zip(x, group) if row.actuator_limits is not None]
            ax_limits.plot([p for p, _ in loaded], [v for _, v in loaded], marker="o", label=f"drive {j + 1}{tag}")
            ax_mu.plot(x, [_direction(row.null_vector)[j] for row in group], marker="o", label=f"mu_{j + 1}{tag}")
    misfits = [(row.teeth[wheels[0]], float(v)) for row in rows if row.fits is False and row.actuator_limits for v in row.actuator_limits]
    if misfits:
        ax_limits.plot(*zip(*misfits), linestyle="none", marker="x", markersize=10, color="black", label="does not fit the offsets")
    ax_limits.set_ylabel("rating xi_hat_j")
    ax_mu.set_ylabel("null vector mu_j / max |mu|")
    ax_mu.set_xlabel(f"teeth {wheels[0]}")
    for ax in (ax_limits, ax_mu):
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize="small")
    return fig
