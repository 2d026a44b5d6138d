"""The canonical certificate and ID of a mechanism graph (issue 24).

See :mod:`synthesis.atlas` (module notes, "Isomorphism and the ID") for the
labelled graph and the canonical form.
"""

from __future__ import annotations

import functools
import hashlib
import json
from collections import Counter

import networkx as nx

from ..mechanism import Mechanism, link

__all__ = ["labelled_graph", "certificate", "mechanism_id", "codes", "certificate_text", "digest"]



def _labels(mechanism: Mechanism) -> tuple[dict, dict]:
    """The labelled graph as plain dicts: ``{vertex: label}`` and ``{vertex: {neighbour: edge label}}``."""
    links = {link(i): i for i in range(mechanism.dof + 1)}
    labels = {("body", b): f"link {links[b]}" if b in links else "gear" for b in mechanism.graph}
    adjacency: dict = {v: {} for v in labels}

    def join(v, u, label: str) -> None:
        adjacency.setdefault(v, {})[u] = label
        adjacency.setdefault(u, {})[v] = label

    drives = Counter(mechanism.actuators)
    meshes = []
    for _, _, key, d in mechanism.graph.edges(keys=True, data=True):
        if key != "pair":
            meshes.append(d)
            continue
        axis = d["axis"] if d["axis"].isdigit() else "own"
        pair = ("pair", d["parent"], d["child"])
        labels[pair] = f"pair {axis} {drives[(d['parent'], d['child'])]}"
        join(pair, ("body", d["parent"]), "parent")
        join(pair, ("body", d["child"]), "child")
    meshes.sort(key=lambda d: d["order"])
    on: dict = {}
    for d in meshes:
        on.setdefault(d["wheel_p"], d["p"])
        on.setdefault(d["wheel_q"], d["q"])
    for w, b in on.items():
        labels["wheel", w] = "wheel"
        join(("wheel", w), ("body", b), "on")
    for d in meshes:
        mesh = ("mesh", d["wheel_p"], d["wheel_q"])
        labels[mesh] = f"mesh {d['kind']} {d['sign']}"
        join(mesh, ("wheel", d["wheel_p"]), "wheel")
        join(mesh, ("wheel", d["wheel_q"]), "wheel")
        join(mesh, ("body", d["carrier"]), "carrier")
    return labels, adjacency


def labelled_graph(mechanism: Mechanism) -> nx.Graph:
    """The labelled graph of a mechanism, the one isomorphism is decided on (see the module notes).

    Every vertex has a ``label``, every edge a ``label``; links are ``link i``.

    >>> from synthesis.construction import transmission_line
    >>> g = labelled_graph(transmission_line((1, 2)))
    >>> sorted(d["label"] for _, d in g.nodes(data=True))
    ['gear', 'link 0', 'link 1', 'link 2', 'mesh external -1', 'pair 1 0', 'pair 1 1', 'pair 2 0', 'wheel', 'wheel']
    """
    labels, adjacency = _labels(mechanism)
    g = nx.Graph()
    g.add_nodes_from((v, {"label": label}) for v, label in labels.items())
    g.add_edges_from((v, u, {"label": label}) for v, near in adjacency.items() for u, label in near.items())
    return g


def _fixed(labels: dict, adjacency: dict, v) -> bool:
    """Links, and the arm's joint pairs (between two links): their labels name them."""
    if labels[v].startswith("link "):
        return True
    return v[0] == "pair" and all(labels[u].startswith("link ") for u in adjacency[v])


class _Partition:
    """An ordered partition of the vertices 0 … n−1: each cell named by the place of its first vertex.

    A vertex's colour is its cell's name, so splitting one cell leaves every
    other vertex's colour as it was, and colours compare as the cells' order.
    """

    def __init__(self, cells: list[list[int]]):
        self.cells: dict[int, list[int]] = {}
        self.colour = [0] * sum(len(c) for c in cells)
        place = 0
        for members in cells:
            self._put(place, members)
            place += len(members)

    def _put(self, place: int, members: list[int]) -> None:
        self.cells[place] = members
        for v in members:
            self.colour[v] = place

    def copy(self) -> _Partition:
        new = _Partition.__new__(_Partition)
        new.cells, new.colour = dict(self.cells), list(self.colour)
        return new

    def split(self, place: int, parts: list[list[int]]) -> list[int]:
        """Replace a cell by its parts, in order; the vertices whose colour changed."""
        changed = []
        for members in parts:
            self._put(place, members)
            if members is not parts[0]:
                changed += members
            place += len(members)
        return changed


def _refine(adjacency: list, partition: _Partition, changed) -> _Partition:
    """Colour refinement: split cells by the labelled colours of the neighbours until stable.

    Each round splits every cell whose vertices differ in the sorted
    ``(edge label, colour)`` of their neighbours, the parts in the order of
    those lists, all cells against the colours of the round before (the
    classic synchronous refinement, and its result).  Only a cell next to a
    vertex whose colour changed in the round before can split (the others'
    neighbour lists are those that were equal then), so only those are
    compared; ``changed`` is None in the first round (every cell compared).
    """
    colour, cells = partition.colour, partition.cells
    while True:
        if changed is None:
            touched = {c: members for c, members in cells.items() if len(members) > 1}
        else:
            touched = {}
            for u in {u for v in changed for u, _ in adjacency[v]}:
                if len(cells[colour[u]]) > 1:
                    touched.setdefault(colour[u], []).append(u)
        splits = [(c, parts) for c, near in touched.items() if (parts := _split(adjacency, colour, cells[c], near))]
        if not splits:
            return partition
        changed = [v for c, parts in splits for v in partition.split(c, parts)]


def _split(adjacency: list, colour: list, members: list[int], touched: list[int]) -> list[list[int]] | None:
    """The parts of a cell by neighbour lists, in their order (None if one part).

    Only the ``touched`` members (next to a changed vertex) are looked at one
    by one: the others keep the list they all had, read from one of them.
    """
    def signature(v: int) -> tuple:
        return tuple(sorted([(label, colour[u]) for u, label in adjacency[v]]))

    found = {v: signature(v) for v in touched}
    if len(touched) < len(members):
        rest = [v for v in members if v not in found]
        part = {signature(rest[0]): rest}
    else:
        part = {}
    for v, s in found.items():
        part.setdefault(s, []).append(v)
    if len(part) == 1:
        return None
    return [part[s] for s in sorted(part)]


def _least(adjacency: list, start: list, partition: _Partition, changed) -> tuple:
    """The least encoding over the individualisation-refinement search tree.

    Refine; if every cell is one vertex, encode the vertices in cell order
    (each vertex's start label, then the sorted edges by place and label);
    otherwise take the first cell of several vertices and, for each of them
    in turn, put it in a cell of its own before the rest of its cell, and
    keep the least encoding of the branches.
    """
    partition = _refine(adjacency, partition, changed)
    cells = partition.cells
    target = min((c for c, members in cells.items() if len(members) > 1), default=None)
    if target is None:
        place = partition.colour
        order = sorted(range(len(place)), key=place.__getitem__)
        edges = sorted({(min(place[v], place[u]), max(place[v], place[u]), label)
                        for v in order for u, label in adjacency[v]})
        return tuple(start[v] for v in order), tuple(edges)
    best = None
    for v in cells[target]:
        branch = partition.copy()
        found = _least(adjacency, start, branch,
                       branch.split(target, [[v], [u for u in cells[target] if u != v]]))
        best = found if best is None else min(best, found)
    return best


def _component_code(labels: dict, adjacency: dict, component: list) -> str:
    """The canonical code of one component, its edges to fixed vertices written with their labels.

    The component is written as plain values, each vertex by its place in
    ``component``: its start label (its own label and its labelled edges to
    fixed vertices) and its edges inside; :func:`_code` is a function of
    those alone.
    """
    number = {v: i for i, v in enumerate(component)}
    start, inside = [], []
    for v in component:
        near = adjacency[v]
        start.append((labels[v], tuple(sorted([(label, labels[u]) for u, label in near.items() if u not in number]))))
        inside.append(tuple((number[u], label) for u, label in near.items() if u in number))
    return _code(tuple(start), tuple(inside))


@functools.lru_cache(maxsize=1 << 14)
def _code(start: tuple, inside: tuple) -> str:
    """The canonical code of a component given as plain values (see :func:`_component_code`).

    The labels are numbered in their sorted order (the numbers compare as
    the labels do) for the search and written back in the code.  Cached:
    the lines a set of mechanisms share give equal values again and again.
    """
    edge_labels = sorted({label for near in inside for _, label in near})
    edge_rank = {label: i for i, label in enumerate(edge_labels)}
    inside = [[(u, edge_rank[label]) for u, label in near] for near in inside]
    start_labels = sorted(set(start))
    start_rank = {s: i for i, s in enumerate(start_labels)}
    cells: dict = {}
    for v, s in enumerate(start):
        cells.setdefault(start_rank[s], []).append(v)
    ranks, edges = _least(inside, [start_rank[s] for s in start], _Partition([cells[c] for c in sorted(cells)]), None)
    code = [[start_labels[r] for r in ranks], [(i, j, edge_labels[label]) for i, j, label in edges]]
    return json.dumps(code, separators=(",", ":"))


def codes(mechanism: Mechanism) -> tuple[list[str], dict[int, int]]:
    """The component codes and the actuators on each arm joint."""
    labels, adjacency = _labels(mechanism)
    fixed = {v for v in labels if _fixed(labels, adjacency, v)}
    joints = {int(labels[v].split()[1]): int(labels[v].split()[2]) for v in fixed if v[0] == "pair"}
    found, seen = [], set(fixed)
    for v in labels:
        if v in seen:
            continue
        seen.add(v)
        component, i = [v], 0
        while i < len(component):
            for u in adjacency[component[i]]:
                if u not in seen:
                    seen.add(u)
                    component.append(u)
            i += 1
        found.append(_component_code(labels, adjacency, component))
    return found, joints


def certificate_text(dof: int, components: list[str], joints: dict[int, int]) -> str:
    """The certificate from the component codes and the actuators on each arm joint."""
    return json.dumps([dof, [joints.get(i, 0) for i in range(1, dof + 1)], sorted(components)], separators=(",", ":"))


def certificate(mechanism: Mechanism) -> str:
    """The canonical certificate of a mechanism: equal exactly for isomorphic mechanisms.

    Examples
    --------
    >>> from synthesis.construction import add_idler, add_reduction, basic_mechanism
    >>> from synthesis.patterns import pattern_from_name
    >>> m = basic_mechanism(pattern_from_name("g2s-2"))
    >>> certificate(add_idler(add_reduction(m, 1), 1, 1)) == certificate(add_reduction(add_idler(m, 1, 1), 1))
    True
    """
    found, joints = codes(mechanism)
    return certificate_text(mechanism.dof, found, joints)


def digest(text: str) -> str:
    """16 hex digits of the SHA-256 of a certificate."""
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:16]


def mechanism_id(mechanism: Mechanism) -> str:
    """The mechanism's ID: 16 hex digits of the SHA-256 of its :func:`certificate`.

    >>> from synthesis.construction import basic_mechanism
    >>> from synthesis.patterns import pattern_from_name
    >>> len(mechanism_id(basic_mechanism(pattern_from_name("g2s-2"))))
    16
    """
    return digest(certificate(mechanism))


