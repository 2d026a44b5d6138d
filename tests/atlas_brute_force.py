"""A brute force for the atlas (issue 24): every operation sequence, isomorphism proved by a checked map or VF2.

Nothing here calls :mod:`synthesis.atlas` (its line states, codes or
certificate): only the operations of :mod:`synthesis.construction` on whole
mechanisms, and networkx.

1. Every operation sequence within the budget is applied, breadth first: each
   distinct graph met is extended by every operation on every line and step
   (but a mesh set to the kind and sign it has: that gives the same graph
   back).
   Sequences that build the *identical* graph are met once (:func:`graph_key`:
   the labelled graph with the wheels named by their tooth symbols, which
   depend only on the finished mechanism, and each gear body by its wheels),
   since identical graphs have identical continuations.
2. The distinct graphs are bucketed by isomorphism invariants
   (:func:`invariant`: label counts, the degree sequence by label, and the
   multiset of Weisfeiler–Lehman node colours over node and edge labels,
   :func:`colour`).  Graphs in different buckets are certainly not isomorphic.
3. Inside a bucket each graph is compared with the classes found so far:
   first by an explicit isomorphism, built greedily along the colours and
   checked edge by edge (:func:`matching`; one that checks is a proof), and
   where none is found by VF2 (``networkx.is_isomorphic`` with node and edge
   matches on the labels, and on the colours, which only prunes its search).
   So a merge is proved by a checked map, and VF2 alone decides the rest.

The cost (``benchmarks/bench_atlas.py --brute-force``) is in applying the
operations (graph copies), the keys and the comparisons, one for nearly
every distinct graph; g4-1 at m = 2: 28 928 operations, 6 144 distinct
graphs, 475 classes.

The graph (:func:`vf2_graph`) is a model of our own: bodies and wheels as
vertices (a link labelled by its name, so the links are fixed; every other
body ``gear``), and as labelled edges the wheel mounts, the turning pairs
(joint axis or an axis of its own, and how many actuators drive it) and the
meshes (kind, sign, carrier link).
"""

from __future__ import annotations

from collections import Counter, deque
from dataclasses import dataclass, field

import networkx as nx
from networkx.algorithms import isomorphism as iso

from synthesis import InputError
from synthesis.construction import add_idler, add_reduction, basic_mechanism, set_mesh_kind
from synthesis.mechanism import Mechanism, wheels

__all__ = ["graph_key", "vf2_graph", "colour", "invariant", "matching", "same", "vf2_same", "operations", "brute_force",
           "Classes"]


def graph_key(m: Mechanism) -> tuple:
    """The labelled graph of a mechanism as sorted node and edge lists: ``((node, label), ...), ((u, v, label), ...)``.

    Nodes: every wheel ``("wheel", "N3")``, labelled ``wheel``; every body,
    labelled by its name for a link (the links are fixed) and ``gear``
    otherwise, a gear body named by its wheels (``("body", "N3+N4")``).
    Edges: ``on`` (a wheel to its body), ``pair <axis> <drives>`` (a turning
    pair: joint axis ``1`` … ``n`` or ``own``, and the actuators on it) and
    ``mesh <kind> <sign> <carrier>``.

    Tooth symbols number the wheels by the finished mechanism alone (see
    :mod:`synthesis.construction`) and every gear body carries a wheel, so two
    sequences that build one mechanism in different orders (idler bodies
    ``I1.1``/``I1.2`` swapped) give one key, and equal keys mean identical
    labelled graphs, never merely isomorphic ones.
    """
    links = {f"L{i}" for i in range(m.dof + 1)}
    driven = Counter(m.actuators)
    mounted, edges, pairs = {}, [], []
    for _, _, k, d in m.graph.edges(keys=True, data=True):
        if k == "pair":
            pairs.append(d)
            continue
        assert d["carrier"] in links  # every carrier the operations make is an arm link
        mounted.setdefault(d["p"], set()).add(d["wheel_p"])
        mounted.setdefault(d["q"], set()).add(d["wheel_q"])
        edges.append((("wheel", d["wheel_p"]), ("wheel", d["wheel_q"]), f"mesh {d['kind']} {d['sign']} {d['carrier']}"))
    by_number = lambda w: int(w[1:])  # noqa: E731
    name = {b: ("body", b if b in links else "+".join(sorted(ws, key=by_number))) for b, ws in mounted.items()}
    assert set(m.graph) - links <= set(name)  # every gear body carries a wheel
    name.update({b: ("body", b) for b in links})
    for d in pairs:
        assert d["parent"] in links  # a pair's parent is a link (an undirected edge loses nothing)
        axis = d["axis"] if d["axis"].isdigit() else "own"
        edges.append((name[d["parent"]], name[d["child"]], f"pair {axis} {driven[(d['parent'], d['child'])]}"))
    edges += [(("wheel", w), name[b], "on") for b, ws in mounted.items() for w in ws]
    nodes = [(name[b], b if b in links else "gear") for b in m.graph]
    nodes += [(("wheel", w), "wheel") for ws in mounted.values() for w in ws]
    return tuple(sorted(nodes)), tuple(sorted((u, v, label) if u <= v else (v, u, label) for u, v, label in edges))


def vf2_graph(key: tuple) -> nx.Graph:
    """The graph of a :func:`graph_key`: node and edge attribute ``label``."""
    nodes, edges = key
    g = nx.Graph()
    g.add_nodes_from((v, {"label": label}) for v, label in nodes)
    g.add_edges_from((u, v, {"label": label}) for u, v, label in edges)
    assert g.number_of_edges() == len(edges)  # no two edges on one pair of vertices
    return g


#: Weisfeiler–Lehman rounds for the node colours (the graphs' diameter is small: the links are hubs).
ROUNDS = 5

#: Every colour signature met in this process, numbered in order met: one table for all graphs, so that colours
#: of different graphs compare (a signature is a node's colour and its neighbours' edge labels and colours).
_COLOURS: dict = {}


def colour(g: nx.Graph) -> nx.Graph:
    """Give every node a ``colour``: its Weisfeiler–Lehman colour over node and edge labels after :data:`ROUNDS`.

    A node starts with its label; each round its colour becomes the number of
    the signature (its colour, the sorted (edge label, neighbour colour) pairs)
    in one table for the whole process, so equal signatures in any two graphs
    get equal numbers.  The colour is an isomorphism invariant of the node (any
    label-keeping isomorphism maps a node to one of the same colour), so VF2
    may match on it too: it finds an isomorphism exactly when one keeping the
    labels exists, and it no longer tries to match the gear bodies of lines
    that differ further out (the cause of its slowness on g4-1's four
    identical lines).  The graph's ``plain`` attribute keeps its edge labels
    and the (label, colour) of each node as plain dicts, for :func:`matching`.
    """
    table, number = _COLOURS, _COLOURS.setdefault  # number(signature, len(table)): its number, a new one if new
    colours = {v: number(label, len(table)) for v, label in g.nodes(data="label")}
    around = {v: [(d["label"], u) for u, d in near.items()] for v, near in g.adj.items()}
    for _ in range(ROUNDS):
        colours = {v: number((colours[v], tuple(sorted([(label, colours[u]) for label, u in near]))), len(table))
                   for v, near in around.items()}
    nx.set_node_attributes(g, colours, "colour")
    g.graph["plain"] = (  # for matching: the edge labels and the (label, colour) of every node, as plain dicts
        {v: {u: d["label"] for u, d in g[v].items()} for v in g},
        {v: (d["label"], colours[v]) for v, d in g.nodes(data=True)})
    return g


def invariant(g: nx.Graph) -> tuple:
    """Isomorphism invariants to bucket coloured graphs: different values mean not isomorphic (VF2 decides the rest).

    The label counts, the degree sequence by label and the multiset of node
    colours (what a Weisfeiler–Lehman graph hash would hash, here kept whole).
    """
    labels = Counter(d["label"] for _, d in g.nodes(data=True))
    edge_labels = Counter(d["label"] for *_, d in g.edges(data=True))
    degrees = Counter((g.nodes[v]["label"], g.degree(v)) for v in g)
    colours = Counter(d["colour"] for _, d in g.nodes(data=True))
    return tuple(tuple(sorted(c.items())) for c in (labels, edge_labels, degrees, colours))


_NODE = iso.categorical_node_match(["label", "colour"], [None, None])
_EDGE = iso.categorical_edge_match("label", None)


def matching(g: nx.Graph, h: nx.Graph) -> dict | None:
    """A candidate isomorphism g → h, built greedily; returned only if it keeps every label and edge.

    A node whose label and colour no other node of g has goes to the one node
    of h with them (the links, labelled by name, among them).  The others are
    walked breadth first, never through those hubs, so that the walk follows
    one line at a time: each node goes to a free node of h with its label and
    colour that is joined, by edges of the same labels, to the images of its
    neighbours mapped so far.  The map is then checked edge by edge: a
    bijection that keeps the node labels and takes every edge to an edge of h
    with the same label, between graphs with as many edges, is an
    isomorphism.  None says only that the greedy walk found none (VF2 decides
    then).
    """
    if len(g) != len(h) or g.number_of_edges() != h.number_of_edges():
        return None
    (near_g, key_g), (near_h, key_h) = g.graph["plain"], h.graph["plain"]
    free: dict = {}
    for u in h:
        free.setdefault(key_h[u], set()).add(u)
    image: dict = {}

    def take(v, candidates) -> bool:
        fits = sorted(w for w in candidates if all(
            near_h[w].get(image[u]) == label for u, label in near_g[v].items() if u in image))
        if fits:
            image[v] = fits[0]
            free[key_g[v]].remove(fits[0])
        return bool(fits)

    counts = Counter(key_g.values())
    hubs = {v for v in g if counts[key_g[v]] == 1}
    for v in hubs:
        if not take(v, free.get(key_g[v], ())):
            return None
    for root in sorted(g, key=lambda v: (counts[key_g[v]], v)):
        if root in image:
            continue
        if not take(root, free.get(key_g[root], ())):
            return None
        queue = deque([root])
        while queue:
            v = queue.popleft()
            for u in near_g[v]:
                if u in image:  # the hubs among them
                    continue
                if not take(u, [w for w in near_h[image[v]] if w in free.get(key_g[u], ())]):
                    return None
                queue.append(u)
    for a, b, d in g.edges(data=True):
        if near_h[image[a]].get(image[b]) != d["label"]:
            return None
    return image


def same(g: nx.Graph, h: nx.Graph) -> bool:
    """Whether coloured graphs are isomorphic, keeping every node and edge label (links are labelled by name: fixed).

    True if :func:`matching` finds an isomorphism; otherwise VF2 decides
    (:func:`vf2_same`).
    """
    return matching(g, h) is not None or vf2_same(g, h)


def vf2_same(g: nx.Graph, h: nx.Graph) -> bool:
    """VF2 on coloured graphs: an isomorphism keeping every node and edge label."""
    return nx.is_isomorphic(g, h, node_match=_NODE, edge_match=_EDGE)


def operations(pattern, bevel: bool = False):
    """Every single operation of the construction module on every line and step: (wheels it adds, operation, mesh).

    ``mesh`` is ``(drive, link, kind, sign)`` for a mesh kind set on a step, None otherwise.
    """
    kinds = [("internal", 1)] + ([("bevel", -1), ("bevel", 1)] if bevel else [])
    for j, (s, e) in enumerate(pattern.columns, start=1):
        yield 2, lambda m, j=j: add_reduction(m, j), None
        for seg in range(s, e):
            yield 1, lambda m, j=j, seg=seg: add_idler(m, j, seg, "simple"), None
            yield 2, lambda m, j=j, seg=seg: add_idler(m, j, seg, "compound"), None
            for kind, sign in kinds:
                yield 0, lambda m, j=j, seg=seg, kind=kind, sign=sign: set_mesh_kind(m, j, seg, kind, sign), \
                    (j, seg, kind, sign)


def _steps(m: Mechanism) -> dict:
    """The (kind, sign) of every mesh of each step of each line: ``{(drive, link): [(kind, sign), ...]}``."""
    found: dict = {}
    for _, _, k, d in m.graph.edges(keys=True, data=True):
        if k != "pair":
            found.setdefault((d["line"], d["segment"]), []).append((d["kind"], d["sign"]))
    return found


@dataclass
class Classes:
    """The isomorphism classes the brute force found.

    Attributes
    ----------
    members : list of list of Mechanism
        One list per class: every distinct graph of the class, the first met first.
    added : list of int
        Each class's added wheels.
    applied : int
        Operations applied (each the last step of a sequence; those that built a graph met before included;
        a mesh set to the kind and sign it has is not applied).
    distinct : int
        Distinct graphs (exact keys) met.
    comparisons : int
        Pairs of graphs compared (a distinct graph with a class of its bucket).
    vf2_calls : int
        Comparisons VF2 decided (those where :func:`matching` found no isomorphism).
    """

    members: list = field(default_factory=list)
    added: list = field(default_factory=list)
    applied: int = 0
    distinct: int = 0
    comparisons: int = 0
    vf2_calls: int = 0

    def __len__(self) -> int:
        return len(self.members)


def brute_force(pattern, budget: int, bevel: bool = False) -> Classes:
    """Apply every operation sequence within the budget; one class per VF2 isomorphism class.

    Examples
    --------
    >>> from synthesis.patterns import pattern_from_name
    >>> found = brute_force(pattern_from_name("g2s-2"), 1)
    >>> len(found), sorted(found.added)
    (3, [0, 0, 1])
    """
    ops = list(operations(pattern, bevel))
    start = basic_mechanism(pattern)
    base = len(wheels(start))
    found, seen, buckets = Classes(), set(), {}

    def place(m: Mechanism, added: int) -> bool:
        key = graph_key(m)
        if key in seen:
            return False
        seen.add(key)
        g = vf2_graph(key)
        assert sum(1 for v in g if v[0] == "wheel") == base + added  # the operation added what it costs
        found.distinct += 1
        bucket = buckets.setdefault(invariant(colour(g)), [])
        for h, c in bucket:
            found.comparisons += 1
            if matching(g, h) is None:
                found.vf2_calls += 1
                if not vf2_same(g, h):
                    continue
            found.members[c].append(m)
            return True
        bucket.append((g, len(found.members)))
        found.members.append([m])
        found.added.append(added)
        return True

    place(start, 0)
    queue = deque([(start, 0)])
    while queue:
        m, added = queue.popleft()
        steps = _steps(m)
        for cost, op, mesh in ops:
            if added + cost > budget:
                continue
            if mesh is not None and steps.get(mesh[:2]) == [mesh[2:]]:
                continue  # the step's one mesh has that kind and sign already: the same graph again, met before
            try:
                m2 = op(m)
            except InputError:
                continue  # e.g. an idler in an internal mesh, a mesh kind after idlers
            found.applied += 1
            if place(m2, added + cost):
                queue.append((m2, added + cost))
    return found
