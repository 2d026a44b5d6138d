"""The frozen views of a mechanism's turning pairs and meshes (synthesis.mechanism)."""

import dataclasses

import pytest

from synthesis.construction import add_idler, basic_mechanism
from synthesis.mechanism import Mesh, TurningPair
from synthesis.patterns import pattern_from_name


def test_views_read_the_graph_and_cannot_change_it():
    m = add_idler(basic_mechanism(pattern_from_name("g2s-2")), 1, 1, "compound")
    edges = {(d["p"], d["q"]): d for _, _, k, d in m.graph.edges(keys=True, data=True) if k != "pair"}
    meshes = m.meshes()
    assert all(isinstance(x, Mesh) for x in meshes) and len(meshes) == len(edges) == 2
    for x in meshes:  # the same attributes as the edge, by name or by key
        assert dict(x) == edges[(x.p, x.q)]
        assert x["wheel_q"] == x.wheel_q and x.get("colour") is None
    assert [(x.wheel_p, x.wheel_q) for x in meshes] == [("N1", "N2"), ("N3", "N4")]
    pairs = m.turning_pairs()
    assert all(isinstance(x, TurningPair) for x in pairs) and pairs[0] == {"parent": "L0", "child": "L1", "axis": "1"}
    with pytest.raises(dataclasses.FrozenInstanceError):
        meshes[0].kind = "internal"
    with pytest.raises(TypeError):
        meshes[0]["kind"] = "internal"
    with pytest.raises(KeyError):
        meshes[0]["colour"]
