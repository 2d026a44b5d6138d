"""The mechanism graph of a gear-coupled arm (DESIGN.md §3, Freudenstein–Buchsbaum / Tsai).

Vertices are rigid bodies: the ground ``L0``, the arm links ``L1`` … ``Ln``
and gear bodies (``G``: a line's gear on a joint axis, ``I``: an idler, ``M``:
a motor shaft with its pinion).  Edges of a :class:`networkx.MultiGraph`:

turning pair (thin edge), key ``"pair"``
    attributes ``parent``, ``child`` (the child turns relative to the parent,
    positive about the axis) and ``axis`` (a label: ``"1"`` … ``"n"`` for the
    joint axes, a body's name for an axis of its own);
gear mesh (thick edge), key ``"mesh:<p>-<q>"``
    attributes ``p``, ``q`` (the driving and the driven body), ``wheel_p``,
    ``wheel_q`` (tooth symbols such as ``"N3"``), ``carrier`` (the body that
    holds both axes), ``kind`` (``external``, ``internal`` or ``bevel``),
    ``sign`` (``-1``, ``+1``, and for a bevel mesh the sign of the axis
    convention), ``line`` (the drive whose transmission line it belongs to)
    and ``segment`` (the arm link m that carries the line's step from axis m
    to axis m+1, 0 for a motor reduction).

A body's wheels are the tooth symbols on its meshes: a simple idler has one
wheel in two meshes, a compound gear several.  Actuators are driven turning
pairs, kept in drive order on :class:`Mechanism`; input φ_j is the child's
rotation relative to the parent across that pair.

:meth:`Mechanism.turning_pairs` and :meth:`Mechanism.meshes` hand out small
frozen views of the edges (:class:`TurningPair`, :class:`Mesh`): their
attributes are the edge attributes, read as ``mesh.kind`` or ``mesh["kind"]``.

References
----------
.. [1] Chang, S.-L., Tsai, L.-W., "Topological synthesis of articulated gear
   mechanisms", IEEE Trans. Robotics and Automation 6(1), 1990 (the graph).
.. [2] Chang, S.-L., Tsai, L.-W., "On the Redundant-Drive Backlash-Free
   Robotic Mechanisms", ASME J. Mech. Design 115(2), 1993: Fig. 2–4, Eq. 15.

See Also
--------
synthesis.construction : builds basic and derived mechanisms.
synthesis.kinematics : A(N) from this graph's fundamental circuits.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass

import networkx as nx

from .io import InputError

__all__ = ["Mechanism", "TurningPair", "Mesh", "MESH_SIGNS", "link", "validate", "wheels", "graph_dict"]

#: The sign of ω_{q/c} = ±(N_p/N_q)·ω_{p/c} for each mesh kind.  A bevel
#: mesh's sign depends on the axis directions: −1 when both axes point toward
#: the pitch-cone apex, +1 when one of them points away.
MESH_SIGNS = {"external": (-1,), "internal": (1,), "bevel": (-1, 1)}


def link(i: int) -> str:
    """The name of arm link i (``L0`` is the ground).

    >>> link(0), link(2)
    ('L0', 'L2')
    """
    return f"L{i}"


class _EdgeView(Mapping):
    """Read-only mapping over a frozen dataclass's fields (``view["axis"]`` is ``view.axis``)."""

    def __getitem__(self, key: str):
        if key not in self.__dataclass_fields__:
            raise KeyError(key)
        return getattr(self, key)

    def __iter__(self) -> Iterator[str]:
        return iter(self.__dataclass_fields__)

    def __len__(self) -> int:
        return len(self.__dataclass_fields__)

    @classmethod
    def of(cls, data: dict):
        """The view of one edge's attribute dict.

        The fields are set as the generated ``__init__`` sets them (these
        dataclasses have no defaults and no ``__post_init__``), without its
        call: views are made by the hundred thousand in an atlas brute force.
        """
        view = object.__new__(cls)
        view.__dict__.update({name: data[name] for name in cls.__dataclass_fields__})
        return view


@dataclass(frozen=True, eq=False)
class TurningPair(_EdgeView):
    """A thin edge: ``child`` turns relative to ``parent`` about ``axis``.

    >>> TurningPair("L0", "L1", "1")["axis"]
    '1'
    """

    parent: str
    child: str
    axis: str


@dataclass(frozen=True, eq=False)
class Mesh(_EdgeView):
    """A thick edge: wheel ``wheel_p`` of body ``p`` drives ``wheel_q`` of ``q`` on ``carrier``.

    ``kind`` and ``sign`` as in :data:`MESH_SIGNS`; ``line`` the drive, ``segment``
    the link carrying the step (0 for a motor reduction), ``order`` its place
    along the line, (line, position) from the motor.
    """

    p: str
    q: str
    wheel_p: str
    wheel_q: str
    carrier: str
    kind: str
    sign: int
    line: int
    segment: int
    order: tuple


@dataclass(frozen=True)
class Mechanism:
    """A gear-coupled arm: its graph and its actuators.

    Parameters
    ----------
    dof : int
        The number of arm joints n.
    graph : networkx.MultiGraph
        Bodies and their turning pairs and meshes (see the module notes).
    actuators : tuple of (str, str)
        For drive j (1-based, in order) the driven turning pair
        ``(parent, child)``.

    Examples
    --------
    >>> from synthesis.construction import basic_mechanism
    >>> from synthesis.patterns import pattern_from_name
    >>> m = basic_mechanism(pattern_from_name("g2s-2"))
    >>> m.actuators
    (('L0', 'G1.1'), ('L0', 'L1'), ('L1', 'L2'))
    >>> [mesh["wheel_p"] + "->" + mesh["wheel_q"] for mesh in m.meshes()]
    ['N1->N2']
    """

    dof: int
    graph: nx.MultiGraph
    actuators: tuple[tuple[str, str], ...]

    @property
    def drives(self) -> int:
        """The number of drives k."""
        return len(self.actuators)

    def bodies(self) -> list[str]:
        """The bodies: links first (ground up), then gear bodies by name."""
        links = [link(i) for i in range(self.dof + 1)]
        return links + sorted(b for b in self.graph if b not in links)

    def turning_pairs(self) -> list[TurningPair]:
        """The thin edges, by (parent, child) name."""
        pairs = [TurningPair.of(d) for k, d in _edges(self.graph) if k == "pair"]
        return sorted(pairs, key=lambda d: (_body_key(d.child), d.parent))

    def meshes(self) -> list[Mesh]:
        """The thick edges, line by line, from the motor outward."""
        found = [Mesh.of(d) for k, d in _edges(self.graph) if k != "pair"]
        return sorted(found, key=lambda d: d.order)


def _edges(g: nx.MultiGraph) -> Iterator[tuple[str, dict]]:
    """``(key, data)`` of every edge once, in the order of ``g.edges(keys=True, data=True)``, read off its dicts."""
    seen = set()
    for u, nbrs in g._adj.items():
        for v, keys in nbrs.items():
            if v not in seen:
                yield from keys.items()
        seen.add(u)


def _body_key(name: str):
    return (name[0] != "L", name)


def wheels(mechanism: Mechanism) -> dict[str, str]:
    """Each tooth symbol and the body that carries the wheel, in symbol order.

    >>> from synthesis.construction import transmission_line
    >>> wheels(transmission_line((1, 2)))
    {'N1': 'G1.1', 'N2': 'L2'}
    """
    found = {}
    for d in mechanism.meshes():
        found.setdefault(d["wheel_p"], d["p"])
        found.setdefault(d["wheel_q"], d["q"])
    return dict(sorted(found.items(), key=lambda item: int(item[0][1:])))


def _path_axes(parent: dict, a: str, b: str) -> set[str]:
    """The axes of the turning pairs on the tree path between bodies a and b."""
    up_a, up_b = [a], [b]
    while up_a[-1] in parent:
        up_a.append(parent[up_a[-1]]["parent"])
    while up_b[-1] in parent:
        up_b.append(parent[up_b[-1]]["parent"])
    common = set(up_a) & set(up_b)
    return {parent[x]["axis"] for x in up_a + up_b if x not in common}


def validate(mechanism: Mechanism) -> Mechanism:
    """Check the rules of DESIGN.md §3; return the mechanism unchanged.

    Checked: the arm joints ``(L(i-1), Li)`` on axes 1..n; the turning pairs
    form a spanning tree (every body held, no closed loop of pairs); every
    mesh has a known kind and sign and the coaxial rule of its fundamental
    circuit (the pair path from each geared body to the carrier lies on one
    axis); every actuator is a turning pair; DOF = pairs − meshes = n.  That
    every input is determined by the joint angles is checked where the
    circuit equations are solved (:func:`synthesis.kinematics.input_relations`).

    Raises
    ------
    InputError
        Naming the first broken rule.

    Examples
    --------
    >>> from synthesis.construction import basic_mechanism
    >>> from synthesis.patterns import pattern_from_name
    >>> validate(basic_mechanism(pattern_from_name("g2se-6"))).drives
    4
    """
    g, n = mechanism.graph, mechanism.dof
    pairs = mechanism.turning_pairs()
    for i in range(1, n + 1):
        if not any(d["parent"] == link(i - 1) and d["child"] == link(i) and d["axis"] == str(i) for d in pairs):
            raise InputError(f"arm joint {i} (turning pair {link(i - 1)}-{link(i)} on axis {i}) is missing")
    tree = nx.Graph((d["parent"], d["child"]) for d in pairs)
    tree.add_nodes_from(g)
    if not nx.is_connected(tree):
        loose = sorted(set(g) - nx.node_connected_component(tree, link(0)))
        raise InputError(f"bodies not held by turning pairs to the ground: {', '.join(loose)}")
    if tree.number_of_edges() != len(pairs) or not nx.is_tree(tree):
        raise InputError("the turning pairs close a loop: each body must be held by exactly one pair")
    parent = {d["child"]: d for d in pairs}
    for d in mechanism.meshes():
        _check_mesh(parent, d)
    for j, (parent, child) in enumerate(mechanism.actuators, start=1):
        if not g.has_edge(parent, child, "pair"):
            raise InputError(f"actuator {j} is on {parent}-{child}, which is not a turning pair")
    dof = len(pairs) - len(mechanism.meshes())
    if dof != n:
        raise InputError(f"the mechanism has {dof} degrees of freedom (pairs - meshes), not {n}")
    return mechanism


def _check_mesh(parent: dict, d: dict) -> None:
    name = f"mesh {d['wheel_p']}-{d['wheel_q']} ({d['p']}-{d['q']})"
    if d["sign"] not in MESH_SIGNS.get(d["kind"], ()):
        raise InputError(f"{name}: a {d['kind']} mesh cannot have sign {d['sign']:+d}")
    for body in (d["p"], d["q"]):
        axes = _path_axes(parent, body, d["carrier"])
        if len(axes) != 1:
            raise InputError(
                f"{name}: the pairs from {body} to the carrier {d['carrier']} lie on axes "
                f"{', '.join(sorted(axes))}, not on one axis (coaxial rule)"
            )


def graph_dict(mechanism: Mechanism, teeth: dict | None = None) -> dict:
    """The graph as plain data: bodies, turning pairs and meshes.

    Tooth numbers are ``None`` where ``teeth`` does not give them.

    Examples
    --------
    >>> from synthesis.construction import transmission_line
    >>> graph_dict(transmission_line((1, 2)), {"N1": 64})["meshes"]
    [{'bodies': ['G1.1', 'L2'], 'wheels': [{'symbol': 'N1', 'teeth': 64}, {'symbol': 'N2', 'teeth': None}], 'carrier': 'L1', 'kind': 'external', 'sign': -1, 'line': 1}]
    """
    teeth = teeth or {}
    drives = {pair: j for j, pair in enumerate(mechanism.actuators, start=1)}
    on = wheels(mechanism)
    return {
        "bodies": [
            {
                "name": b,
                "kind": "ground" if b == link(0) else "link" if b.startswith("L") else "gear",
                "wheels": [{"symbol": w, "teeth": teeth.get(w)} for w, body in on.items() if body == b],
            }
            for b in mechanism.bodies()
        ],
        "turning_pairs": [
            {"bodies": [d["parent"], d["child"]], "axis": d["axis"], "actuator": drives.get((d["parent"], d["child"]))}
            for d in mechanism.turning_pairs()
        ],
        "meshes": [
            {
                "bodies": [d["p"], d["q"]],
                "wheels": [{"symbol": w, "teeth": teeth.get(w)} for w in (d["wheel_p"], d["wheel_q"])],
                "carrier": d["carrier"],
                "kind": d["kind"],
                "sign": d["sign"],
                "line": d["line"],
            }
            for d in mechanism.meshes()
        ],
    }
