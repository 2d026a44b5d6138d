"""The structure matrix in tooth numbers, from the mechanism graph (Eq. 4–5, 15).

Every mesh (p, q) with carrier c closes a fundamental circuit, whose
equation is ω_{q/c} = sign·(N_p/N_q)·ω_{p/c} (DESIGN.md §3), ω_{x/c} being
the sum of the relative rotations along the coaxial pair path from c to x.
The unknowns are the rotations of the gear bodies' turning pairs; the joint
angles θ1 … θn are given.  Each equation is linear, and in a gear train
they can be solved one at a time: a mesh with a single unknown left is
solved and substituted into the rest, the output end of every line first.
Whatever is left (a train that is not a chain) goes to
:func:`sympy.linsolve`.  The inputs φ = B θ give B(N) and A(N) = Bᵀ (Eq. 4–5).

Stage ratios (DESIGN.md §9): every gear stage of line j gets a ratio
ρ_{j,s} = N_driven / N_driving, s = 1, 2, … from the motor outward.  A
motor reduction and each mesh of a compound idler are stages of their own;
a simple idler does not make one (its wheel cancels).  Each circuit
equation depends on its mesh's ratio only, so A(N) is A(ρ) with every ratio
put back, and A(ρ) is a signed product of ratios entry by entry.

References
----------
Chang & Tsai (1993), Eq. 4–5 (φ = Bθ, A = Bᵀ) and Eq. 15 (A in tooth numbers).

See Also
--------
synthesis.construction : the mechanisms whose A this computes.
synthesis.statics, synthesis.minors : what is done with A next.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import sympy

from .io import InputError
from .mechanism import Mechanism, validate

__all__ = [
    "tooth_symbol",
    "joint_angles",
    "circuit_equations",
    "input_relations",
    "structure_matrix",
    "StageRatio",
    "stage_ratios",
    "structure_matrix_ratios",
    "substitute_teeth",
    "singular_drives",
]


@functools.lru_cache(maxsize=None)
def tooth_symbol(name: str) -> sympy.Symbol:
    """The tooth number of a wheel as a positive symbol.

    It is not declared an integer: sympy would then call N2/N1 rational,
    and a test such as ``is_rational`` could not tell a symbolic entry of A
    from a number.

    >>> tooth_symbol("N3").is_positive
    True
    """
    return sympy.Symbol(name, positive=True)


def joint_angles(dof: int) -> list[sympy.Symbol]:
    """The joint angles θ1 … θn.

    >>> joint_angles(2)
    [theta1, theta2]
    """
    return [sympy.Symbol(f"theta{i}") for i in range(1, dof + 1)]


def _pair_variable(pair: dict, thetas: list[sympy.Symbol]) -> sympy.Symbol:
    child = pair["child"]
    if child.startswith("L") and pair["parent"] == f"L{int(child[1:]) - 1}":
        return thetas[int(child[1:]) - 1]
    return sympy.Symbol(f"r_{child}")


def _circuit_forms(mechanism: Mechanism) -> list[dict]:
    """Each mesh's equation as a linear form {pair variable: coefficient}."""
    thetas = joint_angles(mechanism.dof)
    parent = {d["child"]: d for d in mechanism.turning_pairs()}

    def rotation(body: str) -> dict:
        form = {}
        while body in parent:
            v = _pair_variable(parent[body], thetas)
            form[v] = form.get(v, 0) + 1
            body = parent[body]["parent"]
        return form

    def relative(x: str, c: str) -> dict:
        out = rotation(x)
        for v, n in rotation(c).items():
            out[v] = out.get(v, 0) - n
        return out

    forms = []
    for d in mechanism.meshes():
        q, p = relative(d["q"], d["carrier"]), relative(d["p"], d["carrier"])
        n_q, n_p = tooth_symbol(d["wheel_q"]), -d["sign"] * tooth_symbol(d["wheel_p"])
        form = {v: n_q * q.get(v, 0) + n_p * p.get(v, 0) for v in sorted(q.keys() | p.keys(), key=str)}
        forms.append({v: x for v, x in form.items() if x != 0})
    return forms


def circuit_equations(mechanism: Mechanism) -> list[sympy.Expr]:
    """One expression per mesh that vanishes: N_q·ω_{q/c} − sign·N_p·ω_{p/c}.

    Examples
    --------
    >>> from synthesis.construction import transmission_line
    >>> circuit_equations(transmission_line((1, 2)))
    [N1*r_G1.1 - N1*theta1 + N2*theta2]
    """
    return [sympy.Add(*(x * v for v, x in form.items())) for form in _circuit_forms(mechanism)]


def _solve(forms: list[dict], unknowns: set[sympy.Symbol]) -> dict:
    """Solve the linear forms for the unknowns; each value a form in the joint angles.

    A form with one unknown left is solved and substituted into the forms
    that hold that unknown only; a remainder goes to :func:`sympy.linsolve`.
    """
    forms = [dict(f) for f in forms]
    solution: dict = {}
    while True:
        index = next((i for i, f in enumerate(forms) if len(f.keys() & unknowns) == 1), None)
        if index is None:
            break
        form = forms.pop(index)
        (u,) = form.keys() & unknowns
        pivot = form.pop(u)
        solution[u] = {v: -x / pivot for v, x in form.items()}
        unknowns = unknowns - {u}
        for f in forms:
            if u in f:
                weight = f.pop(u)
                for v, x in solution[u].items():
                    f[v] = f.get(v, 0) + weight * x
                    if f[v] == 0 or (isinstance(f[v], sympy.Add) and sympy.cancel(f[v]) == 0):
                        del f[v]
        if any(f and not (f.keys() & unknowns) for f in forms):
            raise InputError("the meshes lock the joints: a circuit equation constrains the joint angles")
        forms = [f for f in forms if f]
    if forms:
        order = sorted(unknowns, key=str)
        rest = sympy.linsolve([sympy.Add(*(x * v for v, x in f.items())) for f in forms], order)
        if not rest:
            raise InputError("the meshes lock the joints: the circuit equations have no solution")
        values = dict(zip(order, next(iter(rest))))
        for u, value in list(solution.items()) + [(u, {u: 1}) for u in order]:
            expr = sympy.expand(sympy.Add(*(x * v for v, x in value.items())).xreplace(values))
            solution[u] = {v: expr.coeff(v) for v in expr.free_symbols if v.name.startswith(("theta", "r_"))}
    return solution


def _input_forms(mechanism: Mechanism) -> list[dict]:
    validate(mechanism)
    thetas = joint_angles(mechanism.dof)
    pairs = {(d["parent"], d["child"]): d for d in mechanism.turning_pairs()}
    unknowns = {_pair_variable(d, thetas) for d in pairs.values()} - set(thetas)
    solution = _solve(_circuit_forms(mechanism), unknowns)
    out = []
    for j, actuator in enumerate(mechanism.actuators, start=1):
        v = _pair_variable(pairs[actuator], thetas)
        form = solution.get(v, {v: sympy.Integer(1)})
        if any(w not in thetas for w in form):
            raise InputError(f"input {j} (actuator {actuator[0]}-{actuator[1]}) is not determined by the joint angles")
        out.append(form)
    return out


def input_relations(mechanism: Mechanism) -> sympy.ImmutableMatrix:
    """The inputs φ1 … φk in terms of the joint angles: φ = B(N)·θ (Eq. 4).

    Raises
    ------
    InputError
        When the mechanism is invalid (:func:`synthesis.mechanism.validate`)
        or an input is not determined by the joint angles.

    Examples
    --------
    Fig. 1, two pinions on one follower:

    >>> from synthesis.construction import add_reduction, basic_mechanism
    >>> from synthesis.patterns import pattern_from_name
    >>> m = basic_mechanism(pattern_from_name("g2-1"))
    >>> input_relations(add_reduction(add_reduction(m, 1), 2)).T
    Matrix([[-N2*theta1/N1, -N4*theta1/N3]])
    """
    thetas = joint_angles(mechanism.dof)
    return sympy.ImmutableMatrix([sympy.Add(*(f.get(t, 0) * t for t in thetas)) for f in _input_forms(mechanism)])


def _entry(c) -> sympy.Expr:
    c = sympy.sympify(c)
    return sympy.factor(c) if isinstance(c, sympy.Add) else c


def structure_matrix(mechanism: Mechanism) -> sympy.ImmutableMatrix:
    """The structure matrix A(N) = B(N)ᵀ of a mechanism, exactly (Eq. 5, 15).

    Examples
    --------
    >>> from synthesis.construction import transmission_line
    >>> structure_matrix(transmission_line((1, 2)))
    Matrix([
    [     1],
    [-N2/N1]])
    """
    forms = _input_forms(mechanism)
    return sympy.ImmutableMatrix([[_entry(f.get(t, 0)) for f in forms] for t in joint_angles(mechanism.dof)])


@dataclass(frozen=True)
class StageRatio:
    """One gear stage of a transmission line and its ratio ρ_{j,s}.

    Attributes
    ----------
    line, stage : int
        j (the drive) and s (1 at the motor).
    driving, driven : str
        The tooth symbols of the stage's first and last wheel.
    idlers : tuple of str
        The wheels of simple idlers inside the stage (they cancel).
    """

    line: int
    stage: int
    driving: str
    driven: str
    idlers: tuple[str, ...] = ()

    @property
    def symbol(self) -> sympy.Symbol:
        """``rho<j>_<s>``, a positive symbol."""
        return sympy.Symbol(f"rho{self.line}_{self.stage}", positive=True)

    @property
    def teeth(self) -> sympy.Expr:
        """N_driven / N_driving."""
        return tooth_symbol(self.driven) / tooth_symbol(self.driving)

    @property
    def latex(self) -> str:
        r"""``\rho_{j,s}``."""
        return rf"\rho_{{{self.line},{self.stage}}}"


def stage_ratios(mechanism: Mechanism) -> tuple[StageRatio, ...]:
    """The gear stages of every line, drive by drive, from the motor outward.

    Examples
    --------
    >>> from synthesis.construction import add_idler, add_reduction, transmission_line
    >>> stage_ratios(add_reduction(transmission_line((1, 2)), 1))
    (StageRatio(line=1, stage=1, driving='N1', driven='N2', idlers=()), StageRatio(line=1, stage=2, driving='N3', driven='N4', idlers=()))
    >>> [(r.symbol, r.teeth) for r in stage_ratios(add_idler(transmission_line((1, 2)), 1, 1))]
    [(rho1_1, N3/N1)]
    """
    out: list[StageRatio] = []
    stage: list[dict] = []

    def close() -> None:
        if stage:
            inner = tuple(d["wheel_q"] for d in stage[:-1])
            s = sum(1 for r in out if r.line == stage[0]["line"]) + 1
            out.append(StageRatio(stage[0]["line"], s, stage[0]["wheel_p"], stage[-1]["wheel_q"], inner))
        stage.clear()

    for d in mechanism.meshes():
        if not (stage and stage[-1]["line"] == d["line"] and stage[-1]["wheel_q"] == d["wheel_p"]):
            close()
        stage.append(d)
    close()
    return tuple(out)


def structure_matrix_ratios(mechanism: Mechanism, A: sympy.Matrix | None = None) -> sympy.ImmutableMatrix:
    """A in the stage ratios: every entry a signed product of ρ_{j,s}.

    Each driving wheel is put to 1 and each driven wheel to its ratio (a
    simple idler's wheel to 1), which leaves A unchanged because every
    circuit equation depends on its mesh's ratio only.

    Parameters
    ----------
    mechanism : Mechanism
    A : sympy.Matrix, optional
        Its :func:`structure_matrix`, when already computed.

    Examples
    --------
    >>> from synthesis.construction import basic_mechanism
    >>> from synthesis.patterns import pattern_from_name
    >>> structure_matrix_ratios(basic_mechanism(pattern_from_name("g2s-2")))
    Matrix([
    [      1, 1, 0],
    [-rho1_1, 0, 1]])
    """
    A = structure_matrix(mechanism) if A is None else A
    put = {}
    for r in stage_ratios(mechanism):
        put.update({tooth_symbol(w): sympy.Integer(1) for w in (r.driving, *r.idlers)})
        put[tooth_symbol(r.driven)] = r.symbol
    return sympy.ImmutableMatrix(A.xreplace(put).applyfunc(_entry))


def substitute_teeth(A: sympy.Matrix, teeth: dict[str, int]) -> sympy.ImmutableMatrix:
    """Put a designer's tooth numbers into A(N): an exact rational matrix.

    Raises
    ------
    InputError
        Naming the tooth symbols of A that ``teeth`` leaves out.

    Examples
    --------
    >>> from synthesis.construction import transmission_line
    >>> substitute_teeth(structure_matrix(transmission_line((1, 2))), {"N1": 64, "N2": 12}).T
    Matrix([[1, -3/16]])
    """
    missing = sorted((s.name for s in A.free_symbols if s.name not in teeth), key=lambda n: (len(n), n))
    if missing:
        raise InputError(f"tooth numbers missing for {', '.join(missing)}")
    return sympy.ImmutableMatrix(A.xreplace({tooth_symbol(k): sympy.Integer(v) for k, v in teeth.items()}))


def singular_drives(A: sympy.Matrix) -> tuple[int, ...]:
    """The drives whose loss leaves A short of rank n (R2 broken numerically).

    A pattern admissible by R2 is only *generically* non-singular; unlucky
    tooth numbers can still make an n × n sub-matrix singular.

    Examples
    --------
    >>> singular_drives(sympy.Matrix([[1, 1, 0], [2, 0, 1]]))
    ()
    >>> singular_drives(sympy.Matrix([[1, 2, 0], [1, 2, 1]]))
    (3,)
    """
    n, k = A.shape
    return tuple(j + 1 for j in range(k) if A[:, [c for c in range(k) if c != j]].rank() < n)
