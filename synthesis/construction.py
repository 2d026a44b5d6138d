"""Mechanisms built from a pattern: transmission lines, basic and derived mechanisms (Sec. 3).

A *transmission line* realises one column ``(s, e)`` of a pattern
(DESIGN.md §3): the motor on link s−1 turns a gear body ``G<j>.s`` on axis
s; there is one gear body ``G<j>.m`` on each axis m = s+1 … e−1, held on link
m−1; the step from axis m to axis m+1 is a mesh carried by link m, and the
last mesh turns a wheel fixed to link e.  For s = e the motor turns link e
directly.  The *basic mechanism* merges the k lines on the shared links
L0 … Ln (Fig. 2).  A *derived mechanism* adds, each keeping the zero
pattern (Fig. 3, Fig. 5):

* :func:`add_idler` — a simple idler (one wheel: the sign flips, the
  magnitude stays, the centre distance grows) or a compound idler (two
  wheels: the ratio is multiplied by their quotient) in a line's step;
* :func:`add_reduction` — a pinion on the motor shaft, the motor moved onto
  an axis of its own on the same link (ratio −N_wheel/N_pinion);
* :func:`set_mesh_kind` — an internal gear or a bevel mesh (spatial arms)
  for a line's step.

Tooth-symbol rule
-----------------
After every operation the wheels are renumbered ``N1, N2, …``: line by line
in drive order, each line walked from its motor to its output link, and on
each mesh the driving wheel before the driven one; a wheel met again (a
simple idler's) keeps its number.  The numbers therefore depend only on the
finished mechanism, never on the order of the operations.

References
----------
Chang & Tsai 1993, Sec. 3: the basic mechanisms of a pattern (Fig. 2, Fig. 4), the
derived mechanisms with idlers and input reductions (Fig. 3), bevel
meshes for the spatial arm (Fig. 5); the train of Eq. 15.

See Also
--------
synthesis.patterns : the admissible patterns a mechanism realises (the stage before).
synthesis.mechanism : the mechanism graph these functions build and check.
synthesis.kinematics : A(N) from the finished mechanism (the stage after).
synthesis.spec : the TOML spec that names these operations.
"""

from __future__ import annotations

import networkx as nx

from .io import InputError
from .mechanism import MESH_SIGNS, Mechanism, link
from .patterns import Pattern

__all__ = ["transmission_line", "basic_mechanism", "add_idler", "add_reduction", "set_mesh_kind"]


def _arm(dof: int) -> nx.MultiGraph:
    g = nx.MultiGraph()
    g.add_nodes_from(link(i) for i in range(dof + 1))
    for i in range(1, dof + 1):
        g.add_edge(link(i - 1), link(i), "pair", parent=link(i - 1), child=link(i), axis=str(i))
    return g


def _copy(g: nx.MultiGraph) -> nx.MultiGraph:
    """``g.copy()`` built on networkx's dicts: the same nodes, edges, keys, data and orders, a few times faster.

    As ``MultiGraph.copy`` does, every node and edge data dict is copied
    (shallow) and each pair's key dict is shared by its two directions; the
    pairs are met in the same order, so every iteration order is the same.
    """
    h = nx.MultiGraph()
    h.graph.update(g.graph)
    h._node.update((n, d.copy()) for n, d in g._node.items())
    adj = h._adj
    adj.update((n, {}) for n in g._adj)
    for u, nbrs in g._adj.items():
        new = adj[u]
        for v, keys in nbrs.items():
            if v not in new:  # a pair not met from v before
                new[v] = adj[v][u] = {k: d.copy() for k, d in keys.items()}
    return h


def _add_mesh(g, p, q, wheel_p, wheel_q, carrier, line, segment, kind="external", sign=-1) -> None:
    g.add_edge(
        p, q, f"mesh:{p}-{q}", p=p, q=q, wheel_p=wheel_p, wheel_q=wheel_q, carrier=carrier,
        kind=kind, sign=sign, line=line, segment=segment, order=(line, 0),
    )


def _add_line(g: nx.MultiGraph, column: tuple[int, int], drive: int, dof: int) -> tuple[str, str]:
    """Add the bodies and meshes of one line to ``g``; return its actuator."""
    s, e = column
    if not 1 <= s <= e <= dof:
        raise InputError(f"column [{s}, {e}] does not fit a {dof}-DOF arm: need 1 <= s <= e <= n")
    gears = [f"G{drive}.{m}" for m in range(s, e)]
    for m, gear in zip(range(s, e), gears):
        g.add_edge(link(m - 1), gear, "pair", parent=link(m - 1), child=gear, axis=str(m))
    chain = gears + [link(e)]
    for m, p, q in zip(range(s, e), chain, chain[1:]):
        _add_mesh(g, p, q, f"{p}:out", f"{q}:from-{p}", link(m), drive, m)
    return (link(s - 1), gears[0] if gears else link(e))


def transmission_line(column: tuple[int, int], dof: int | None = None) -> Mechanism:
    """The transmission line of one column ``(s, e)``, alone on an arm of ``dof`` joints.

    Parameters
    ----------
    column : (int, int)
        The rows ``(s, e)``, 1-based, of the column's non-zeros.
    dof : int, optional
        The arm's joints n (default e).

    Examples
    --------
    DESIGN.md §3, line [1, 2]: φ = θ1 − (N2/N1)·θ2:

    >>> from synthesis.kinematics import input_relations
    >>> input_relations(transmission_line((1, 2)))
    Matrix([[theta1 - N2*theta2/N1]])
    """
    n = column[1] if dof is None else dof
    g = _arm(n)
    return _renumber(Mechanism(n, g, (_add_line(g, column, 1, n),)))


def basic_mechanism(pattern: Pattern) -> Mechanism:
    """The basic mechanism of a pattern: its k transmission lines merged (Fig. 2).

    Gear bodies stay distinct (``G<drive>.<axis>``); the lines share the
    links L0 … Ln.

    Examples
    --------
    >>> from synthesis.patterns import pattern_from_name
    >>> from synthesis.kinematics import structure_matrix
    >>> structure_matrix(basic_mechanism(pattern_from_name("g2s-2")))
    Matrix([
    [     1, 1, 0],
    [-N2/N1, 0, 1]])
    """
    g = _arm(pattern.dof)
    actuators = tuple(_add_line(g, c, j, pattern.dof) for j, c in enumerate(pattern.columns, start=1))
    return _renumber(Mechanism(pattern.dof, g, actuators))


def _line_meshes(mechanism: Mechanism, drive: int, segment: int) -> list[dict]:
    if not 1 <= drive <= mechanism.drives:
        raise InputError(f"drive {drive} does not exist: the mechanism has drives 1..{mechanism.drives}")
    found = [d for d in mechanism.meshes() if d["line"] == drive and d["segment"] == segment]
    if not found:
        raise InputError(f"line {drive} has no mesh carried by link {segment}")
    return found


def add_idler(mechanism: Mechanism, drive: int, segment: int, kind: str = "simple") -> Mechanism:
    """Insert an idler into the step of line ``drive`` carried by link ``segment``.

    The idler is a new gear body ``I<j>.<count>`` on a new axis of the
    carrier, placed after the idlers already in that step.  A ``simple``
    idler has one wheel meshing both neighbours; a ``compound`` one has two.

    Examples
    --------
    >>> from synthesis.kinematics import input_relations
    >>> input_relations(add_idler(transmission_line((1, 2)), 1, 1, "compound"))
    Matrix([[theta1 + N2*N4*theta2/(N1*N3)]])
    """
    if kind not in ("simple", "compound"):
        raise InputError(f"unknown idler kind {kind!r}: use simple or compound")
    old = _line_meshes(mechanism, drive, segment)[-1]
    if old["kind"] != "external":
        raise InputError(f"line {drive}, link {segment}: idlers go into external meshes, not a {old['kind']} one")
    g = _copy(mechanism.graph)
    idler = f"I{drive}.{sum(1 for b in g if b.startswith(f'I{drive}.')) + 1}"
    c = old["carrier"]
    g.remove_edge(old["p"], old["q"], f"mesh:{old['p']}-{old['q']}")
    g.add_edge(c, idler, "pair", parent=c, child=idler, axis=idler)
    _add_mesh(g, old["p"], idler, old["wheel_p"], f"{idler}:in", c, drive, segment)
    second = f"{idler}:in" if kind == "simple" else f"{idler}:out"
    _add_mesh(g, idler, old["q"], second, old["wheel_q"], c, drive, segment)
    return _renumber(Mechanism(mechanism.dof, g, mechanism.actuators))


def add_reduction(mechanism: Mechanism, drive: int) -> Mechanism:
    """Put a pinion on the motor shaft of ``drive``: an input reduction.

    The motor moves onto a new axis of the same link, on a body
    ``M<j>.<count>`` whose pinion meshes a new wheel on the body it turned
    before (external mesh), so φ_new = −(N_wheel/N_pinion)·φ_old.

    Examples
    --------
    >>> from synthesis.kinematics import input_relations
    >>> input_relations(add_reduction(transmission_line((1, 1)), 1))
    Matrix([[-N2*theta1/N1]])
    """
    if not 1 <= drive <= mechanism.drives:
        raise InputError(f"drive {drive} does not exist: the mechanism has drives 1..{mechanism.drives}")
    mount, driven = mechanism.actuators[drive - 1]
    g = _copy(mechanism.graph)
    motor = f"M{drive}.{sum(1 for b in g if b.startswith(f'M{drive}.')) + 1}"
    g.add_edge(mount, motor, "pair", parent=mount, child=motor, axis=motor)
    _add_mesh(g, motor, driven, f"{motor}:out", f"{driven}:from-{motor}", mount, drive, 0)
    actuators = list(mechanism.actuators)
    actuators[drive - 1] = (mount, motor)
    return _renumber(Mechanism(mechanism.dof, g, tuple(actuators)))


def set_mesh_kind(mechanism: Mechanism, drive: int, segment: int, kind: str, sign: int | None = None) -> Mechanism:
    """Make the step of line ``drive`` carried by link ``segment`` internal or bevel.

    ``sign`` is the mesh's sign (internal: +1; bevel: −1 when both axes
    point toward the pitch-cone apex, the default, +1 when one points away).

    Examples
    --------
    >>> from synthesis.kinematics import input_relations
    >>> input_relations(set_mesh_kind(transmission_line((1, 2)), 1, 1, "internal"))
    Matrix([[theta1 + N2*theta2/N1]])
    """
    if kind not in MESH_SIGNS:
        raise InputError(f"unknown mesh kind {kind!r}: use {', '.join(MESH_SIGNS)}")
    sign = MESH_SIGNS[kind][0] if sign is None else sign
    if sign not in MESH_SIGNS[kind]:
        raise InputError(f"a {kind} mesh cannot have sign {sign:+d}")
    found = _line_meshes(mechanism, drive, segment)
    if len(found) != 1:
        raise InputError(f"line {drive}, link {segment}: set the mesh kind before adding idlers")
    d = found[0]
    g = _copy(mechanism.graph)
    g.edges[d["p"], d["q"], f"mesh:{d['p']}-{d['q']}"].update(kind=kind, sign=sign)
    return Mechanism(mechanism.dof, g, mechanism.actuators)


def _renumber(mechanism: Mechanism) -> Mechanism:
    """Number the wheels N1, N2, … by the rule of the module notes."""
    g = mechanism.graph
    meshes = [d for _, _, k, d in g.edges(keys=True, data=True) if k != "pair"]
    leaving = {(d["line"], d["p"]): d for d in meshes}
    names: dict[str, str] = {}
    walked = 0
    for j, (_, motor) in enumerate(mechanism.actuators, start=1):
        body, position = motor, 0
        while (j, body) in leaving and walked <= len(meshes):
            d = leaving[j, body]
            for wheel in (d["wheel_p"], d["wheel_q"]):
                names.setdefault(wheel, f"N{len(names) + 1}")
            d["order"] = (j, position)
            body, position, walked = d["q"], position + 1, walked + 1
    if walked != len(meshes):
        raise InputError("some meshes are on no line's path from its motor to its output")
    for d in meshes:
        d["wheel_p"], d["wheel_q"] = names[d["wheel_p"]], names[d["wheel_q"]]
    return mechanism
