"""The atlas of a pattern: its derived mechanisms up to isomorphism, and the sign patterns they reach.

A derived mechanism is the basic mechanism of a pattern (Fig. 2) with
operations on its transmission lines (Fig. 3, Fig. 5), the operations of
:mod:`synthesis.construction`:

* on each step of a line (the mesh carried by link m between axes m and
  m+1): a chain of idlers, each *simple* (1 added wheel) or *compound*
  (2 added wheels), appended in order; or an *internal* mesh in place of
  the external one (0 added wheels; no idler then, as
  :func:`~synthesis.construction.set_mesh_kind` requires);
* at the motor: input reductions (2 added wheels each);
* with ``bevel=True`` (spatial arms), a step may also be a bevel mesh of
  either sign (``bevel``, ``bevel+`` of the spec), 0 added wheels.

:func:`derived_mechanisms` lists every mechanism with at most ``wheels``
added wheels (the basic mechanism, with none, included), one per
isomorphism class, in atlas order: fewest added wheels first, then the lines'
operations in a fixed order (fewer and simpler operations first).

Isomorphism and the ID
----------------------
Two mechanisms are the same when their labelled graphs are isomorphic with
the arm links L0 … Ln fixed.  The labelled graph (:func:`labelled_graph`)
has a vertex for every body (``link i`` or ``gear``), every wheel, every
turning pair (its axis: a joint axis ``1`` … ``n`` or an axis of its own, and
how many actuators drive it) and every mesh (its kind and sign), with edges
labelled ``parent``/``child`` (pair to bodies), ``on`` (wheel to body),
``wheel`` (mesh to its two wheels) and ``carrier`` (mesh to its carrier).
Tooth symbols, body names and drive numbers are not labels: relabelled
wheels, renamed bodies, or lines built in another order give the same
mechanism, and drives are interchangeable as the columns of R4 are.

The certificate (:func:`certificate`) is a canonical form of our own: the
graph without the links and the arm's joint pairs (whose labels are fixed)
falls apart into components (one per transmission line); each component
gets the lexicographically least encoding over an individualisation-
refinement search (colour refinement by labels, then every choice in the
first ambiguous colour class); the certificate is the arm's actuated joints
and the sorted component codes.  It is plain JSON text built from strings
and integers only, so it is the same on every run, platform and library
version; the ID is the first 16 hex digits of its SHA-256.

For every mechanism: the wheels, the motors on moving links, A(ρ) in the
stage ratios of DESIGN.md §9 (from the lines' operations; the tests check it
against the circuit equations of the mechanism's own graph), its sign
pattern and whether a positive null vector μ exists as built (Eq. 17 with no
motor sense redefined).  Each entry of A(ρ) is ± a product of ratios, the
lines have disjoint ratios, and a maximal minor is a sum of distinct
multilinear monomials, so a μ_j whose terms all have one sign has that sign
for every tooth numbers, and one with terms of both signs takes either sign
for some tooth numbers (``±``).  ``mu_positive`` is True when every μ_j has
one common sign, False when two have opposite fixed signs, and None when the
tooth numbers decide.

Cost and the limit
------------------
The number of operation combinations grows exponentially with the budget
(Fibonacci-like per step).  :func:`atlas_size` counts them before anything
is built; a run of more than :data:`MAX_COMBINATIONS` is refused with
InputError (``synthesis atlas`` exits 2).  g2s-2 reaches 16 added wheels
(the experimental arm of Fig. 3) and up to 19 within the limit; the
3-DOF patterns 6 to 14, the 4-DOF ones 2 to 10.

References
----------
.. [1] Chang, S.-L., Tsai, L.-W., "On the Redundant-Drive Backlash-Free
   Robotic Mechanisms", ASME J. Mech. Design 115(2), 1993: Fig. 2–5, Eq. 15–17.
.. [2] Chang, S.-L., Tsai, L.-W., "Topological synthesis of articulated gear
   mechanisms", IEEE Trans. Robotics and Automation 6(1), 1990.
.. [3] Tsai, L.-W., "Mechanism Design: Enumeration of Kinematic Structures
   According to Function", CRC Press, 2001 (graphs up to isomorphism).

See Also
--------
synthesis.construction : the operations.
synthesis.kinematics : A(N) from the circuit equations of a graph.
synthesis.analysis : μ and Eq. 17 for numeric A.
"""

from __future__ import annotations

import functools
import itertools
import json
from collections import Counter
from dataclasses import dataclass
from functools import cached_property

import sympy

from ..construction import add_idler, add_reduction, basic_mechanism, transmission_line
from ..io import InputError, exact_rows, exact_str, latex
from ..kinematics import stage_ratios
from ..mechanism import Mechanism
from ..patterns import Pattern, check_pattern, pattern_from_name
from .canonical import certificate, certificate_text, codes, digest, labelled_graph, mechanism_id
from .lines import LineOperations, convolve, line_states, multisets, step_counts
from ..limits import ATLAS_COMBINATIONS

__all__ = ["LineOperations", "DerivedMechanism", "SignGroup", "Atlas", "derived_mechanisms", "build_atlas",
           "atlas_summary", "atlas_size", "certificate", "mechanism_id", "labelled_graph", "read_pattern",
           "MAX_COMBINATIONS"]

#: The most operation combinations one atlas builds (see the module notes; :mod:`synthesis.limits`).
MAX_COMBINATIONS = ATLAS_COMBINATIONS

# --- the atlas -----------------------------------------------------------------------------------------------


def _sign_char(x) -> str:
    return "+" if x > 0 else "-" if x < 0 else "0"


@functools.cache
def _mu_signs(signs: tuple[tuple[int, ...], ...]) -> tuple[str, ...] | None:
    """The signs of μ_j ∝ (−1)^j |A_j| from the sign pattern of A (k = n + 1), ``±`` where the teeth decide."""
    n, k = len(signs), len(signs[0])
    if k != n + 1:
        return None
    out = []
    for j in range(k):
        cols = [c for c in range(k) if c != j]
        terms = set()
        for perm in itertools.permutations(range(n)):
            term = (-1) ** j * _parity(perm)
            for i, c in zip(range(n), (cols[p] for p in perm)):
                term *= signs[i][c]
            if term:
                terms.add(term)
        out.append("+" if terms == {1} else "-" if terms == {-1} else "±" if terms else "0")
    first = next((s for s in out if s in "+-"), "+")
    flip = {"+": "-", "-": "+"}
    return tuple(flip.get(s, s) if first == "-" else s for s in out)


def _parity(perm: tuple[int, ...]) -> int:
    """The sign of a permutation (+1 even, −1 odd)."""
    return (-1) ** sum(1 for a, b in itertools.combinations(perm, 2) if a > b)


def _mu_positive(mu: tuple[str, ...] | None) -> bool | None:
    if mu is None:
        return None
    fixed = set(mu) & {"+", "-", "0"}
    if fixed == {"+"} and "±" not in mu:
        return True
    return False if fixed - {"+"} else None


@dataclass(frozen=True)
class DerivedMechanism:
    """One mechanism of an atlas, built on demand from its lines' operations.

    Attributes
    ----------
    id : str
        :func:`mechanism_id` of the mechanism.
    pattern : Pattern
    lines : tuple of LineOperations
        One per drive, in drive order.
    structure_matrix_ratios : sympy.ImmutableMatrix
        A(ρ), the symbols ``rho<j>_<s>`` (:attr:`definitions`).
    sign_pattern : tuple of tuple of int
        The signs (−1, 0, 1) of A(ρ) (the same for every tooth numbers).
    null_vector_signs : tuple of str or None
        μ's signs, first fixed one ``+``; ``±`` where the teeth decide; None for k > n + 1.
    mu_positive : bool or None
        Whether μ > 0 as built (Eq. 17 with no sense redefined); None where the teeth decide.

    Examples
    --------
    >>> m = derived_mechanisms("g2s-2", wheels=2)[0]
    >>> m.lines[0].describe(), m.wheels, m.mu_positive, m.null_vector_signs
    ('basic', 2, False, ('+', '-', '+'))
    """

    id: str
    pattern: Pattern
    lines: tuple[LineOperations, ...]
    structure_matrix_ratios: sympy.ImmutableMatrix
    sign_pattern: tuple[tuple[int, ...], ...]
    null_vector_signs: tuple[str, ...] | None
    mu_positive: bool | None

    @property
    def wheels(self) -> int:
        """The gear wheels of the whole mechanism."""
        return sum(line.wheels for line in self.lines)

    @property
    def added_wheels(self) -> int:
        """The wheels added to the basic mechanism."""
        return sum(line.added_wheels for line in self.lines)

    @property
    def motors_on_moving_links(self) -> int:
        """Motors mounted on a moving link (a line starting beyond axis 1)."""
        return sum(1 for line in self.lines if line.column[0] > 1)

    @cached_property
    def mechanism(self) -> Mechanism:
        """The mechanism graph (basic mechanism, then each line's operations, as a spec builds it)."""
        m = basic_mechanism(self.pattern)
        for line in self.lines:
            m = line.apply(m)
        return m

    @cached_property
    def definitions(self) -> dict[str, sympy.Expr]:
        """Each stage ratio in the tooth numbers of :attr:`mechanism`: ``{"rho1_1": N2/N1, ...}``."""
        return {str(r.symbol): r.teeth for r in stage_ratios(self.mechanism)}

    def structure_matrix(self) -> sympy.ImmutableMatrix:
        """A(N): A(ρ) with the ratios put back in tooth numbers (the form of Eq. 15)."""
        put = {sympy.Symbol(k, positive=True): v for k, v in self.definitions.items()}
        return sympy.ImmutableMatrix(self.structure_matrix_ratios.xreplace(put))

    def describe(self) -> str:
        """The operations, line by line: ``1: compound idler on L1; 3: 2 reductions`` (``basic``)."""
        return "; ".join(f"{line.drive}: {line.describe()}" for line in self.lines if line.describe() != "basic") or "basic"

    def spec_text(self) -> str:
        """A mechanism spec (TOML) that builds this mechanism, for ``synthesis mechanism``."""
        out = [f'name = "{self.pattern.name} {self.id}"', f'pattern = "{self.pattern.name}"']
        for line in self.lines:
            data = line.to_dict()
            if len(data) == 1:
                continue
            out += ["", "[[line]]", f"drive = {line.drive}"]
            if "meshes" in data:
                out.append("meshes = [" + ", ".join(f'"{k}"' for k in data["meshes"]) + "]")
            if "idlers" in data:
                out.append("idlers = [" + ", ".join(f'{{ link = {d["link"]}, kind = "{d["kind"]}" }}' for d in data["idlers"]) + "]")
            if "reductions" in data:
                out.append(f"reductions = {data['reductions']}")
        return "\n".join(out) + "\n"

    def to_dict(self, *, definitions: bool = True) -> dict:
        """Plain JSON values; ``definitions`` (building the graph) may be left out."""
        data = {
            "id": self.id,
            "wheels": self.wheels,
            "added_wheels": self.added_wheels,
            "motors_on_moving_links": self.motors_on_moving_links,
            "operations": self.describe(),
            "lines": [line.to_dict() for line in self.lines],
            "sign_pattern": ["".join(_sign_char(x) for x in row) for row in self.sign_pattern],
            "null_vector_signs": None if self.null_vector_signs is None else list(self.null_vector_signs),
            "mu_positive": self.mu_positive,
            "structure_matrix_ratios": exact_rows(self.structure_matrix_ratios),
        }
        if definitions:
            data["definitions"] = {k: exact_str(v) for k, v in self.definitions.items()}
        return data


@dataclass(frozen=True)
class SignGroup:
    """The mechanisms of an atlas that reach one sign pattern of A.

    Drives on identical columns are interchangeable, so the pattern is taken
    with their columns sorted (``+`` before ``0`` before ``−``, row by row).

    Attributes
    ----------
    sign_pattern : tuple of tuple of int
    null_vector_signs : tuple of str or None
    mu_positive : bool or None
    count : int
    representative : DerivedMechanism
        The one with the fewest wheels (the first in atlas order among them).
    """

    sign_pattern: tuple[tuple[int, ...], ...]
    null_vector_signs: tuple[str, ...] | None
    mu_positive: bool | None
    count: int
    representative: DerivedMechanism

    def to_dict(self) -> dict:
        return {
            "sign_pattern": ["".join(_sign_char(x) for x in row) for row in self.sign_pattern],
            "null_vector_signs": None if self.null_vector_signs is None else list(self.null_vector_signs),
            "mu_positive": self.mu_positive,
            "count": self.count,
            "fewest_wheels": self.representative.wheels,
            "representative": self.representative.id,
        }


def _sorted_signs(pattern: Pattern, signs: tuple[tuple[int, ...], ...]) -> tuple[tuple[int, ...], ...]:
    """The sign pattern with the columns of identical drives sorted (drives are interchangeable)."""
    columns = [tuple(row[j] for row in signs) for j in range(pattern.drives)]
    groups: dict = {}
    for j, c in enumerate(pattern.columns):
        groups.setdefault(c, []).append(j)
    for members in groups.values():
        for j, col in zip(members, sorted((columns[j] for j in members), reverse=True)):
            columns[j] = col
    return tuple(tuple(columns[j][i] for j in range(pattern.drives)) for i in range(pattern.dof))


@dataclass(frozen=True)
class Atlas:
    """The derived mechanisms of a pattern up to a wheel budget, grouped by sign pattern.

    Examples
    --------
    >>> a = build_atlas("g2s-2", wheels=1)
    >>> len(a.mechanisms), [g.to_dict()["sign_pattern"] for g in a.groups]
    (3, [['++0', '-0+'], ['++0', '+0+']])
    """

    pattern: Pattern
    wheels: int
    bevel: bool
    mechanisms: tuple[DerivedMechanism, ...]

    @cached_property
    def groups(self) -> tuple[SignGroup, ...]:
        """One :class:`SignGroup` per sign pattern, by fewest wheels, then first in atlas order."""
        found: dict = {}
        for m in self.mechanisms:
            found.setdefault(_sorted_signs(self.pattern, m.sign_pattern), []).append(m)
        groups = []
        for signs, members in found.items():
            mu = _mu_signs(signs)
            best = min(members, key=lambda m: m.wheels)
            groups.append(SignGroup(signs, mu, _mu_positive(mu), len(members), best))
        return tuple(sorted(groups, key=lambda g: (g.representative.wheels, self.mechanisms.index(g.representative))))

    def counts(self) -> dict[int, int]:
        """The number of mechanisms with each number of added wheels."""
        out = {w: 0 for w in range(self.wheels + 1)}
        for m in self.mechanisms:
            out[m.added_wheels] += 1
        return out

    def summary(self) -> dict:
        """The counts and the sign groups (what a catalog entry carries)."""
        return {
            "wheels": self.wheels,
            "bevel": self.bevel,
            "count": len(self.mechanisms),
            "counts_by_added_wheels": {str(w): c for w, c in self.counts().items()},
            "mu_positive_as_built": sum(1 for m in self.mechanisms if m.mu_positive),
            "sign_patterns": [g.to_dict() for g in self.groups],
        }

    def to_dict(self, *, definitions: bool = True) -> dict:
        """The JSON contract of ``synthesis atlas``."""
        p = self.pattern
        return {"pattern": p.name, "columns": [list(c) for c in p.columns], "dof": p.dof, "drives": p.drives,
                **self.summary(), "mechanisms": [m.to_dict(definitions=definitions) for m in self.mechanisms]}

    def to_text(self) -> str:
        """The groups, then one line a mechanism."""
        p = self.pattern
        columns = " ".join(f"[{s},{e}]" for s, e in p.columns)
        out = [f"atlas of {p.name} ({columns}), up to {self.wheels} added wheels"
               + (" with bevel meshes" if self.bevel else "")
               + f": {len(self.mechanisms)} mechanisms, {len(self.groups)} sign patterns",
               "counts by added wheels: " + ", ".join(f"{w}: {c}" for w, c in self.counts().items()),
               "sign patterns (mu > 0 as built; fewest wheels):"]
        for g in self.groups:
            d = g.to_dict()
            mu = " ".join(d["null_vector_signs"] or ["-"])
            out.append(f"  {' / '.join(d['sign_pattern'])}  mu [{mu}] > 0: {_yes(g.mu_positive):<7} "
                       f"{g.count:>5} mechanism{'s' if g.count > 1 else ' '}, fewest {g.representative.wheels} wheels: "
                       f"{g.representative.id}")
        out.append("mechanisms:")
        out.append(f"  {'id':<16}  wheels  added  mu>0     signs       A(rho); operations")
        for m in self.mechanisms:
            signs = "/".join("".join(_sign_char(x) for x in row) for row in m.sign_pattern)
            rows = "[" + "; ".join(", ".join(row) for row in exact_rows(m.structure_matrix_ratios)) + "]"
            out.append(f"  {m.id}  {m.wheels:>6}  {m.added_wheels:>5}  {_yes(m.mu_positive):<7}  {signs:<10}  "
                       f"{rows}; {m.describe()}")
        return "\n".join(out) + "\n"

    def to_latex(self) -> str:
        """A standalone LaTeX document: the groups and every A(ρ)."""
        from ..render.templates import render

        names = lambda m: {sympy.Symbol(k, positive=True): rf"\rho_{{{k[3:].replace('_', ',')}}}"  # noqa: E731
                           for k in (str(s) for s in m.structure_matrix_ratios.free_symbols)}
        rows = [{"id": m.id, "wheels": m.wheels, "added": m.added_wheels, "mu": _yes(m.mu_positive),
                 "operations": m.describe(),
                 "matrix": latex(m.structure_matrix_ratios, mat_str="bmatrix", mat_delim="", symbol_names=names(m))}
                for m in self.mechanisms]
        groups = [{**g.to_dict(), "mu": _yes(g.mu_positive)} for g in self.groups]
        return render("atlas.tex", pattern=self.pattern.name, wheels=self.wheels, count=len(self.mechanisms),
                      groups=groups, mechanisms=rows)


def _yes(value: bool | None) -> str:
    return "depends" if value is None else "yes" if value else "no"


def read_pattern(pattern) -> Pattern:
    """A Pattern from itself, a catalog name (``g2s-2``) or a 0/1 matrix (JSON text or nested lists).

    >>> read_pattern("[[1,1,0],[1,0,1]]").name
    'g2s-2'
    """
    if isinstance(pattern, Pattern):
        return pattern
    if isinstance(pattern, str) and not pattern.lstrip().startswith("["):
        return pattern_from_name(pattern)
    if isinstance(pattern, str):
        try:
            pattern = json.loads(pattern)
        except json.JSONDecodeError as err:
            raise InputError(f"not a pattern name or a JSON matrix: {pattern!r} ({err.msg})") from None
    result = check_pattern(pattern)
    if not result.admissible:
        raise InputError(f"the pattern is not admissible: {result.rule} fails: {result.reason}")
    return result.pattern


def _kinds(bevel: bool) -> tuple[str, ...]:
    return ("internal", "bevel", "bevel+") if bevel else ("internal",)


def _check_budget(wheels) -> None:
    if isinstance(wheels, bool) or not isinstance(wheels, int) or wheels < 0:
        raise InputError(f"wheels must be an integer >= 0, got {wheels!r}")


def atlas_size(pattern, wheels: int, *, bevel: bool = False) -> int:
    """The number of operation combinations an atlas builds (before removing isomorphic ones).

    Drives on identical columns are interchangeable, so their lines' operation
    sets are taken as a multiset.

    >>> atlas_size("g2s-2", 16)
    17645
    """
    _check_budget(wheels)
    p = read_pattern(pattern)
    reductions = [1 if w % 2 == 0 else 0 for w in range(wheels + 1)]
    total = [1] + [0] * wheels  # combinations by added wheels
    for (s, e), copies in sorted(Counter(p.columns).items()):
        line = reductions
        for _ in range(s, e):
            line = convolve(line, step_counts(_kinds(bevel), wheels))
        total = convolve(total, multisets(line, copies))
    return sum(total)


def _column_signs(column: list) -> tuple[int, ...]:
    return tuple(1 if x.is_positive else -1 if x.is_negative else 0 for x in column)


def derived_mechanisms(pattern, *, wheels: int = 2, bevel: bool = False, on_mechanism=None) -> tuple[DerivedMechanism, ...]:
    """Every derived mechanism of a pattern with at most ``wheels`` added wheels, up to isomorphism.

    Parameters
    ----------
    pattern : Pattern, str or matrix
        A catalog name (``"g2s-2"``), a 0/1 matrix, or a Pattern.
    wheels : int, optional (default 2)
        The budget of added wheels (simple idler 1, compound idler 2,
        reduction 2; internal and bevel meshes 0).
    bevel : bool, optional (default False)
        Let a step be a bevel mesh too (spatial arms).
    on_mechanism : callable, optional
        Called once per operation combination (for progress).

    Returns
    -------
    tuple of DerivedMechanism
        In atlas order (see the module notes); the first is the basic mechanism.

    Raises
    ------
    InputError
        A bad pattern or budget, or more than :data:`MAX_COMBINATIONS` combinations.

    Examples
    --------
    >>> [m.describe() for m in derived_mechanisms("g2s-2", wheels=1)]
    ['basic', '1: internal mesh on L1', '1: simple idler on L1']
    """
    p = read_pattern(pattern)
    size = atlas_size(p, wheels, bevel=bevel)
    if size > MAX_COMBINATIONS:
        fits = next(w for w in range(wheels, -1, -1) if atlas_size(p, w, bevel=bevel) <= MAX_COMBINATIONS)
        raise InputError(f"{wheels} added wheels make {size} operation combinations for {p.name}, more than "
                         f"the limit of {MAX_COMBINATIONS}; at most {fits} wheels fit")
    states = [line_states(j, c, wheels, _kinds(bevel)) for j, c in enumerate(p.columns, start=1)]
    memo: dict = {}
    lines = [[_line_data(p.dof, line, memo) for line in per] for per in states]
    combos = []

    def walk(j: int, chosen: tuple, left: int) -> None:
        if j == len(states):
            combos.append((wheels - left, chosen))
            return
        # drives on identical columns are interchangeable: their states in non-decreasing order only
        same = [chosen[i] for i in range(j) if p.columns[i] == p.columns[j]]
        for i in range(same[-1] if same else 0, len(states[j])):
            line = states[j][i]
            if line.added_wheels <= left:
                walk(j + 1, chosen + (i,), left - line.added_wheels)

    walk(0, (), wheels)
    found: dict[str, DerivedMechanism] = {}
    for _, chosen in sorted(combos):
        if on_mechanism is not None:
            on_mechanism()
        picked = [lines[j][i] for j, i in enumerate(chosen)]
        joints: dict[int, int] = {}
        for data in picked:
            if data["joint"]:
                joints[data["joint"]] = joints.get(data["joint"], 0) + 1
        text = certificate_text(p.dof, [c for data in picked for c in data["codes"]], joints)
        if text in found:
            continue
        signs = tuple(zip(*(data["signs"] for data in picked)))
        mu = _mu_signs(signs)
        A = sympy.ImmutableMatrix(p.dof, len(picked), [x for row in zip(*(data["column"] for data in picked)) for x in row])
        found[text] = DerivedMechanism(digest(text), p, tuple(states[j][i] for j, i in enumerate(chosen)),
                                       A, signs, mu, _mu_positive(mu))
    return tuple(found.values())


def _line_data(dof: int, line: LineOperations, memo: dict) -> dict:
    """What one line brings to every combination: its component codes, arm joint, column and signs.

    The line is built alone on the arm as drive 1 (codes do not depend on the
    drive), each operation set from its parent in ``memo`` by one operation:
    ``r`` reductions from ``r − 1``, otherwise the last idler from the chain
    without it.
    """
    column = line.ratio_column(dof)
    return {**_line_codes(dof, line, memo), "column": column, "signs": _column_signs(column)}


def _line_codes(dof: int, line: LineOperations, memo: dict) -> dict:
    key = (line.column, line.meshes, line.idlers, line.reductions)
    if key not in memo:
        if line.reductions:
            parent = LineOperations(1, line.column, line.meshes, line.idlers, line.reductions - 1)
            alone = add_reduction(_line_codes(dof, parent, memo)["mechanism"], 1)
        elif line.idlers:
            parent = LineOperations(1, line.column, line.meshes, line.idlers[:-1])
            alone = add_idler(_line_codes(dof, parent, memo)["mechanism"], 1, *line.idlers[-1])
        else:
            alone = line.apply(transmission_line(line.column, dof), drive=1)
        found, joints = codes(alone)
        memo[key] = {"mechanism": alone, "codes": found, "joint": next((i for i, c in joints.items() if c), None)}
    return memo[key]


def build_atlas(pattern, *, wheels: int = 2, bevel: bool = False, on_mechanism=None) -> Atlas:
    """The :class:`Atlas` of a pattern: :func:`derived_mechanisms` and their sign groups.

    >>> build_atlas("g2s-2", wheels=0).groups[0].to_dict()["sign_pattern"]
    ['++0', '-0+']
    """
    p = read_pattern(pattern)
    return Atlas(p, wheels, bevel, derived_mechanisms(p, wheels=wheels, bevel=bevel, on_mechanism=on_mechanism))


def atlas_summary(pattern, wheels: int, *, bevel: bool = False) -> dict:
    """The atlas of a pattern in brief: counts and sign groups (for a catalog entry, n ≤ 3).

    >>> s = atlas_summary("g2s-2", 2)
    >>> s["count"], s["counts_by_added_wheels"], s["mu_positive_as_built"]
    (11, {'0': 2, '1': 1, '2': 8}, 2)
    """
    p = read_pattern(pattern)
    if p.dof > 3:
        raise InputError(f"the atlas summary is for n <= 3 (the cost grows fast), not n = {p.dof}")
    return build_atlas(p, wheels=wheels, bevel=bevel).summary()
