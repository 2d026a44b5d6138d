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
"""

from __future__ import annotations

import functools

import sympy

from .io import InputError
from .mechanism import Mechanism, validate

__all__ = [
    "tooth_symbol",
    "joint_angles",
    "circuit_equations",
    "input_relations",
    "structure_matrix",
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


def circuit_equations(mechanism: Mechanism) -> list[sympy.Expr]:
    """One expression per mesh that vanishes: N_q·ω_{q/c} − sign·N_p·ω_{p/c}.

    Examples
    --------
    >>> from synthesis.construction import transmission_line
    >>> circuit_equations(transmission_line((1, 2)))
    [N1*(r_G1.1 - theta1) + N2*theta2]
    """
    thetas = joint_angles(mechanism.dof)
    parent = {d["child"]: d for d in mechanism.turning_pairs()}

    def rotation(body: str) -> tuple[sympy.Expr, list[str]]:
        total, chain = sympy.Integer(0), []
        while body in parent:
            total += _pair_variable(parent[body], thetas)
            chain.append(body)
            body = parent[body]["parent"]
        return total, chain

    def relative(x: str, c: str) -> sympy.Expr:
        return rotation(x)[0] - rotation(c)[0]

    return [
        tooth_symbol(d["wheel_q"]) * relative(d["q"], d["carrier"])
        - d["sign"] * tooth_symbol(d["wheel_p"]) * relative(d["p"], d["carrier"])
        for d in mechanism.meshes()
    ]


def _solve(equations: list[sympy.Expr], unknowns: set[sympy.Symbol]) -> dict:
    solution: dict[sympy.Symbol, sympy.Expr] = {}
    pending = [sympy.expand(e) for e in equations]
    while pending:
        index = next((i for i, e in enumerate(pending) if len(e.free_symbols & unknowns) == 1), None)
        if index is None:
            break
        eq = pending.pop(index)
        (u,) = eq.free_symbols & unknowns
        coefficient = eq.coeff(u)
        solution[u] = sympy.expand(-(eq - coefficient * u) / coefficient)
        unknowns = unknowns - {u}
        pending = [sympy.expand(e.xreplace({u: solution[u]})) for e in pending]
        pending = [e for e in pending if e != 0]
        if any(not (e.free_symbols & unknowns) for e in pending):
            raise InputError("the meshes lock the joints: a circuit equation constrains the joint angles")
    if pending:
        rest = sympy.linsolve(pending, sorted(unknowns, key=str))
        if not rest:
            raise InputError("the meshes lock the joints: the circuit equations have no solution")
        values = dict(zip(sorted(unknowns, key=str), next(iter(rest))))
        solution = {u: sympy.expand(v.xreplace(values)) for u, v in solution.items()} | values
    return solution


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
    validate(mechanism)
    thetas = joint_angles(mechanism.dof)
    pairs = {(d["parent"], d["child"]): d for d in mechanism.turning_pairs()}
    unknowns = {_pair_variable(d, thetas) for d in pairs.values()} - set(thetas)
    solution = _solve(circuit_equations(mechanism), unknowns)
    phis = []
    for j, actuator in enumerate(mechanism.actuators, start=1):
        phi = _pair_variable(pairs[actuator], thetas).xreplace(solution)
        if any(s.name.startswith("r_") for s in phi.free_symbols):
            raise InputError(f"input {j} (actuator {actuator[0]}-{actuator[1]}) is not determined by the joint angles")
        phis.append(phi)
    return sympy.ImmutableMatrix(phis)


def _entry(phi: sympy.Expr, theta: sympy.Symbol) -> sympy.Expr:
    c = phi.coeff(theta)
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
    phis = input_relations(mechanism)
    thetas = joint_angles(mechanism.dof)
    return sympy.ImmutableMatrix([[_entry(phi, t) for phi in phis] for t in thetas])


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
