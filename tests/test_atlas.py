"""The atlas of derived mechanisms (synthesis.atlas): counts against a VF2 brute force, A against the graphs, IDs."""

import functools
import json
import random
import shutil
import subprocess
import sys
from collections import Counter
from pathlib import Path

import networkx as nx
import pytest
import sympy
from atlas_brute_force import brute_force, colour, graph_key, matching, same, vf2_graph, vf2_same

from synthesis import InputError
from synthesis.analysis import analyze
from synthesis.atlas import (
    MAX_COMBINATIONS,
    atlas_size,
    build_atlas,
    certificate,
    derived_mechanisms,
    mechanism_id,
)
from synthesis.cli import main
from synthesis.construction import add_idler, add_reduction, basic_mechanism, set_mesh_kind
from synthesis.kinematics import circuit_equations, joint_angles, structure_matrix_ratios, tooth_symbol
from synthesis.mechanism import Mechanism, wheels
from synthesis.patterns import admissible_patterns, pattern_from_name
from synthesis.spec import load_spec, spec_from_text

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"


# --- the counts against an independent brute force (tests/atlas_brute_force.py: every sequence, checked maps, VF2)


@functools.cache
def atlas_of(name, wheels, bevel=False):
    """derived_mechanisms of a named pattern, once a process: several tests read one atlas (and its graphs)."""
    return derived_mechanisms(pattern_from_name(name), wheels=wheels, bevel=bevel)


def check_against_brute_force(pattern, budget, bevel=False):
    found = brute_force(pattern, budget, bevel)
    atlas = atlas_of(pattern.name, budget, bevel)
    assert len(atlas) == len(found), pattern.name
    assert Counter(m.added_wheels for m in atlas) == Counter(found.added)
    ids = [{mechanism_id(m) for m in members} for members in found.members]
    assert all(len(i) == 1 for i in ids)  # isomorphic mechanisms, built in different orders, get one ID
    class_ids = [i.pop() for i in ids]
    assert len(set(class_ids)) == len(found)  # non-isomorphic mechanisms get different IDs
    assert set(class_ids) == {m.id for m in atlas}
    for m in atlas:  # an entry's ID is that of its own graph
        assert mechanism_id(m.mechanism) == m.id


def coloured(m):
    return colour(vf2_graph(graph_key(m)))


def test_the_brute_force_keeps_identical_graphs_apart_from_isomorphic_ones():
    b = basic_mechanism(pattern_from_name("g2s-2"))
    sc, cs = (add_idler(add_idler(b, 1, 1, one), 1, 1, two)
              for one, two in [("simple", "compound"), ("compound", "simple")])
    assert graph_key(sc) != graph_key(cs) and not same(coloured(sc), coloured(cs))  # two different trains
    g = pattern_from_name("g3e-1")  # three identical columns: an idler on line 1 or 2 is one mechanism, two graphs
    one, two = (add_idler(basic_mechanism(g), j, 1) for j in (1, 2))
    assert graph_key(one) != graph_key(two) and same(coloured(one), coloured(two))
    steps = basic_mechanism(pattern_from_name("g2se-6"))  # idlers in two steps of one line, either order: one graph
    assert graph_key(add_idler(add_idler(steps, 1, 1), 1, 2)) == graph_key(add_idler(add_idler(steps, 1, 2), 1, 1))
    found = brute_force(g, 1)
    assert found.distinct > len(found) and found.comparisons >= found.distinct - len(found)
    # a merge is proved by a map: relabelling the graph by it gives the class's first graph, labels and all
    for first, *rest in found.members:
        for m in rest:
            g1, g2 = coloured(m), coloured(first)
            image = matching(g1, g2)
            moved = nx.relabel_nodes(g1, image)
            assert nx.utils.nodes_equal(moved.nodes(data="label"), g2.nodes(data="label"))
            assert nx.utils.edges_equal(moved.edges(data="label"), g2.edges(data="label")) and vf2_same(g1, g2)
    assert matching(coloured(sc), coloured(cs)) is None  # no map between different trains: VF2 says no


@pytest.mark.parametrize("budget", [0, 1, 2, 3])
@pytest.mark.slow
def test_counts_equal_a_vf2_brute_force_for_n2(budget):
    for p in admissible_patterns(2):
        check_against_brute_force(p, budget)


@pytest.mark.slow
def test_counts_with_bevel_meshes_equal_the_brute_force():
    for p in admissible_patterns(2):
        check_against_brute_force(p, 3, bevel=True)


def test_counts_for_some_3dof_patterns_equal_the_brute_force():
    # g2se-6 is Fig. 4's; g3e-1 has three identical columns (interchangeable drives)
    for name in ("g2se-6", "g3e-1"):
        check_against_brute_force(pattern_from_name(name), 1)


@pytest.mark.slow
def test_counts_for_3dof_with_bevel_meshes_equal_the_brute_force():
    check_against_brute_force(pattern_from_name("g2se-6"), 2, bevel=True)


@pytest.mark.slow
@pytest.mark.parametrize("name", [p.name for p in admissible_patterns(3)])
def test_counts_for_every_3dof_pattern_equal_the_brute_force(name):
    # the budget, m = 2 (the counts by added wheels are compared: m = 0 and 1 in it); one test a
    # pattern, so that the cores share the 34
    check_against_brute_force(pattern_from_name(name), 2)


# --- A(N) against the graph's own circuit equations -----------------------------------------------------------


def solve_circuits(eqs, unknowns):
    """The unique solution of linear equations for the unknowns: {unknown: value}, exactly.

    Back-substitution, the textbook way for the sparse circuit equations: an equation with one unknown left
    whose coefficient is a monomial (N1, -N3, 2) gives that unknown (the rest divided by the coefficient,
    expanded: a sum of monomial quotients, exact), which is put into the other equations.  What is left (no
    equation with a single unknown, or a coefficient that is a sum) goes to ``sympy.linsolve`` whole, with
    the values found so far in it; so does a system that comes out contradictory or underdetermined.
    Independent of synthesis.kinematics (which solves the same graph by its own forms).
    """
    pending = set(unknowns)
    eqs = [(e, e.free_symbols & pending) for e in map(sympy.expand, eqs)]  # each with its unknowns left
    values = {}
    while True:
        found = None
        for i, (e, left) in enumerate(eqs):
            if len(left) == 1:
                (u,) = left
                c = e.coeff(u)
                if c != 0 and not isinstance(c, sympy.Add) and not c.free_symbols & pending:
                    found = i, u, c
                    break
        if found is None:
            break
        i, u, c = found
        e, _ = eqs.pop(i)
        values[u] = sympy.expand(-(e - c * u) / c)  # free of unknowns: the others were put in before
        pending.discard(u)
        eqs = [(sympy.expand(f.xreplace({u: values[u]})), left - {u}) if u in left else (f, left) for f, left in eqs]
        eqs = [(f, left) for f, left in eqs if f != 0]
    eqs = [e for e, _ in eqs]
    if eqs or pending:  # the rest to linsolve, the values found so far with it: one solution or none
        order = sorted(pending, key=str)
        (rest,) = sympy.linsolve(eqs + [u - x for u, x in values.items()], order + sorted(values, key=str))
        values = dict(zip(order + sorted(values, key=str), rest))
    return values


def check_circuits(m):
    """Solve the circuit equations of the entry's graph (solve_circuits) and compare with its A(ρ)."""
    mech = m.mechanism
    assert structure_matrix_ratios(mech) == m.structure_matrix_ratios
    thetas = joint_angles(mech.dof)
    eqs = circuit_equations(mech)
    unknowns = sorted({s for e in eqs for s in e.free_symbols if s.name.startswith("r_")}, key=str)
    values = solve_circuits(eqs, unknowns)
    assert set(values) == set(unknowns)
    A = m.structure_matrix()  # A(ρ) with ρ in the tooth numbers of the graph
    for j, (parent, child) in enumerate(mech.actuators):
        joint = child.startswith("L") and parent == f"L{int(child[1:]) - 1}"
        phi = thetas[int(child[1:]) - 1] if joint else values[sympy.Symbol(f"r_{child}")]
        d = phi - sum(A[i, j] * thetas[i] for i in range(mech.dof))
        assert sympy.expand(d) == 0 or sympy.cancel(d) == 0  # equal rational functions (expand is the quick proof)
    assert [[1 if x.is_positive else -1 if x.is_negative else 0 for x in row]
            for row in m.structure_matrix_ratios.tolist()] == [list(r) for r in m.sign_pattern]


def test_solve_circuits_agrees_with_linsolve():
    # the back-substitution of check_circuits against sympy.linsolve: on a sample of atlas entries (every one
    # solved by substitution alone) and on systems that need linsolve (no equation with a single unknown; a
    # coefficient that is a sum), the same values, exactly
    x, y, a, b, n1, n2 = sympy.symbols("r_x r_y theta1 theta2 N1 N2")
    systems = [([x + y - a, x - y - b], [x, y]), ([(n1 - n2) * x - n1 * a, n2 * y - x], [x, y])]
    for m in atlas_of("g2se-6", 2)[::3] + atlas_of("g3e-1", 2)[::9]:
        eqs = circuit_equations(m.mechanism)
        systems.append((eqs, sorted({s for e in eqs for s in e.free_symbols if s.name.startswith("r_")}, key=str)))
    for eqs, unknowns in systems:
        (expected,) = sympy.linsolve(eqs, unknowns)
        values = solve_circuits(eqs, unknowns)
        assert set(values) == set(unknowns)
        assert all(sympy.cancel(values[u] - e) == 0 for u, e in zip(unknowns, expected))


def test_every_entry_matches_the_circuit_equations_n2():
    for p in admissible_patterns(2):
        for m in atlas_of(p.name, 2):
            check_circuits(m)


@pytest.mark.slow
def test_sampled_3dof_entries_match_the_circuit_equations():
    rng = random.Random(24)
    for p in list(admissible_patterns(3))[::5]:
        check_circuits(rng.choice(derived_mechanisms(p, wheels=2, bevel=True)))


@pytest.mark.slow
@pytest.mark.parametrize("name, wheels, bevel", [(p.name, 3, True) for p in admissible_patterns(2)]
                         + [(p.name, 2, False) for p in admissible_patterns(3)])
def test_every_entry_matches_the_circuit_equations(name, wheels, bevel):
    # the budgets, n = 2 at m = 3 (with bevel meshes) and n = 3 at m = 2; one test a pattern, so that
    # the cores share them (one sympy linsolve an entry)
    for m in atlas_of(name, wheels, bevel):
        check_circuits(m)


# --- signs of μ and Eq. 17 ------------------------------------------------------------------------------------


def numeric(m, rng):
    teeth = {tooth_symbol(w): rng.randint(10, 120) for w in wheels(m.mechanism)}
    return m.structure_matrix().xreplace(teeth)


def test_mu_positive_as_built_agrees_with_the_analysis_of_numeric_matrices():
    rng = random.Random(17)
    seen = Counter()
    for p, budget in [(p, 2) for p in admissible_patterns(2)] + [(pattern_from_name("g2se-6"), 1)]:
        for m in atlas_of(p.name, budget):
            outcomes = set()
            for _ in range(6 if m.mu_positive is None else 2):
                a = analyze(numeric(m, rng))
                mu = list(a.null_vector)
                for s, x in zip(m.null_vector_signs, mu):
                    if s in "+-":  # a fixed sign, relative to the first fixed one
                        first = next(x2 for s2, x2 in zip(m.null_vector_signs, mu) if s2 in "+-")
                        assert (x * first > 0) == (s == "+")
                outcomes.add(a.why_not is None and not a.flipped_drives)
            if m.mu_positive is not None:
                assert outcomes == {m.mu_positive}
            seen[m.mu_positive] += 1
    assert seen[True] and seen[False] and seen[None]  # all three answers occur


def test_basic_mechanisms_have_the_catalog_signs():
    from synthesis.catalog import catalog_entry

    for p in admissible_patterns(2):
        basic = derived_mechanisms(p, wheels=0)[0]
        assert basic.describe() == "basic"
        assert list(basic.null_vector_signs) == [
            s if s in "+-" else "±" for s in catalog_entry(p)["data"]["null_vector_signs"]]


def test_groups_have_the_fewest_wheels_representative():
    atlas = build_atlas("g2s-2", wheels=3)
    assert sum(g.count for g in atlas.groups) == len(atlas.mechanisms)
    for g in atlas.groups:
        members = [m for m in atlas.mechanisms if m.sign_pattern == g.sign_pattern]
        assert len(members) == g.count and g.representative.wheels == min(m.wheels for m in members)
    # mu > 0 as built: exactly the sign patterns of Eq. 17's A, up to the sign of each row (tau_i -> -tau_i)
    eq17 = ((1, -1, 0), (1, 0, -1))
    rows = {tuple(tuple(r * x for x in row) for r, row in zip(signs, eq17)) for signs in [(1, 1), (1, -1), (-1, 1), (-1, -1)]}
    assert {g.sign_pattern for g in atlas.groups if g.mu_positive} == rows & {g.sign_pattern for g in atlas.groups} != set()


# --- IDs: order, relabelling, processes -----------------------------------------------------------------------


def relabelled(m: Mechanism, rng) -> Mechanism:
    """The same mechanism with shuffled tooth symbols and gear bodies renamed."""
    symbols = list(wheels(m))
    new = dict(zip(symbols, rng.sample(symbols, len(symbols))))
    bodies = {b: b if b.startswith("L") else f"X{i}" for i, b in enumerate(rng.sample(sorted(m.graph), len(m.graph)))}
    g = nx.MultiGraph()
    for u, v, k, d in m.graph.edges(keys=True, data=True):
        d = dict(d)
        for key in ("parent", "child", "p", "q", "carrier"):
            if key in d:
                d[key] = bodies[d[key]]
        if k != "pair":
            d["wheel_p"], d["wheel_q"] = new[d["wheel_p"]], new[d["wheel_q"]]
            k = f"mesh:{d['p']}-{d['q']}"
        if d.get("axis") in bodies:
            d["axis"] = bodies[d["axis"]]
        g.add_edge(bodies[u], bodies[v], k, **d)
    return Mechanism(m.dof, g, tuple((bodies[a], bodies[b]) for a, b in m.actuators))


def test_isomorphic_mechanisms_get_one_id():
    rng = random.Random(3)
    p = pattern_from_name("g2s-2")
    b = basic_mechanism(p)
    one = add_reduction(add_idler(set_mesh_kind(b, 1, 1, "external"), 1, 1, "compound"), 3)
    two = add_idler(add_reduction(b, 3), 1, 1, "compound")
    assert certificate(one) == certificate(two)
    assert mechanism_id(relabelled(one, rng)) == mechanism_id(one)
    assert mechanism_id(add_idler(one, 1, 1, "simple")) != mechanism_id(add_idler(two, 1, 1, "compound"))
    # simple-then-compound and compound-then-simple idlers in one step are different trains
    sc = add_idler(add_idler(b, 1, 1, "simple"), 1, 1, "compound")
    cs = add_idler(add_idler(b, 1, 1, "compound"), 1, 1, "simple")
    assert mechanism_id(sc) != mechanism_id(cs)
    # interchangeable drives (identical columns): an idler on either line is one mechanism
    q = next(p for p in admissible_patterns(2) if len(set(p.columns)) < len(p.columns))
    j1, j2 = [j for j, c in enumerate(q.columns, 1) if q.columns.count(c) > 1][:2]
    s = q.columns[j1 - 1][0]
    assert mechanism_id(add_idler(basic_mechanism(q), j1, s)) == mechanism_id(add_idler(basic_mechanism(q), j2, s))
    for m in derived_mechanisms("g2se-6", wheels=2)[::7]:
        assert mechanism_id(relabelled(m.mechanism, rng)) == m.id


def classic_refinement(adjacency, colour):
    """Colour refinement in its textbook form: every vertex every round, colours ranked by (colour, neighbours)."""
    classes = len(set(colour.values()))
    while True:
        signature = {v: (colour[v], tuple(sorted((label, colour[u]) for u, label in adjacency[v]))) for v in colour}
        rank = {s: i for i, s in enumerate(sorted(set(signature.values())))}
        colour = {v: rank[signature[v]] for v in colour}
        if len(rank) == classes:
            return colour
        classes = len(rank)


def test_refinement_gives_the_classic_partitions():
    # the codes (and so the pinned IDs) rest on the ordered partitions of colour refinement: the canonical
    # module's refinement, which compares only the cells next to a changed colour, must give those of the
    # textbook refinement, on whole labelled graphs (identical lines: cells of several vertices) and after
    # putting each vertex of the first such cell before the rest of it (the search's branches)
    from synthesis.atlas import canonical

    graphs = [m.mechanism for m in atlas_of("g3e-1", 2)[::9]] + [m.mechanism for m in atlas_of("g2se-6", 2)]
    branched = 0
    for mech in graphs:
        labels, near = canonical._labels(mech)
        number = {v: i for i, v in enumerate(labels)}
        adjacency = [[(number[u], label) for u, label in near[v].items()] for v in labels]
        rank = {s: i for i, s in enumerate(sorted(set(labels.values())))}
        start = {number[v]: rank[label] for v, label in labels.items()}

        def ranks(partition):
            order = sorted(set(partition.colour))
            return {v: order.index(c) for v, c in enumerate(partition.colour)}

        cells = [[v for v in start if start[v] == c] for c in sorted(set(start.values()))]
        partition = canonical._refine(adjacency, canonical._Partition(cells), None)
        stable = classic_refinement(dict(enumerate(adjacency)), start)
        assert ranks(partition) == stable
        first = min((c for c in set(stable.values()) if list(stable.values()).count(c) > 1), default=None)
        for v in [u for u in stable if stable[u] == first]:
            branch = partition.copy()
            target = partition.colour[v]
            changed = branch.split(target, [[v], [u for u in partition.cells[target] if u != v]])
            expected = classic_refinement(dict(enumerate(adjacency)),
                                          {u: 2 * c + (c == first and u != v) for u, c in stable.items()})
            assert ranks(canonical._refine(adjacency, branch, changed)) == expected
            branched += 1
    assert branched > 0


def test_ids_are_pinned():
    # the ID is a function of the graph alone: these values must never change
    # (another run, platform, Python or networkx version gives the same bytes)
    assert mechanism_id(basic_mechanism(pattern_from_name("g2s-2"))) == "6e9709562965efcf"
    assert derived_mechanisms("g2se-6", wheels=0)[0].id == mechanism_id(basic_mechanism(pattern_from_name("g2se-6")))


@pytest.mark.slow
def test_two_processes_give_the_same_ids():
    code = ("import json, sys; from synthesis.atlas import derived_mechanisms; "
            "print(json.dumps([m.id for n in ('g2s-2', 'g3-1', 'g2se-6') for m in derived_mechanisms(n, wheels=2)]))")
    runs = [subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=ROOT,
                           env={"PYTHONHASHSEED": seed, "PATH": "/usr/bin:/bin"}).stdout for seed in ("1", "2")]
    assert runs[0] == runs[1]
    here = [m.id for n in ("g2s-2", "g3-1", "g2se-6") for m in derived_mechanisms(n, wheels=2)]
    assert json.loads(runs[0]) == here and len(set(here)) == len(here)


# --- the paper's mechanisms -----------------------------------------------------------------------------------


def test_fig3_train_is_in_the_atlas():
    # Fig. 3 without its motor reductions: line 1 with a compound idler on link 1
    spec = spec_from_text('pattern = "g2s-2"\n[[line]]\ndrive = 1\nidlers = [{ link = 1, kind = "compound" }]')
    atlas = derived_mechanisms("g2s-2", wheels=2)
    (hit,) = [m for m in atlas if m.id == mechanism_id(spec.mechanism)]
    assert hit.describe() == "1: compound idler on L1" and hit.wheels == 4
    assert hit.structure_matrix() == spec.structure_matrix()


@pytest.mark.slow
def test_experimental_arm_of_eq15_is_in_the_atlas():
    spec = load_spec(EXAMPLES / "experimental-arm.toml")
    atlas = derived_mechanisms("g2s-2", wheels=16)
    arm = mechanism_id(spec.mechanism)  # once, not once an entry
    (hit,) = [m for m in atlas if m.id == arm]
    assert hit.added_wheels == 16 and hit.wheels == 18
    assert hit.structure_matrix() == spec.structure_matrix()  # Eq. 15, the same tooth symbols
    A = hit.structure_matrix().xreplace({tooth_symbol(k): v for k, v in spec.teeth.items()})
    assert A == sympy.Matrix([[sympy.Rational(1024, 25), sympy.Rational(1024, 25), 0], [sympy.Rational(128, 25), 0, -24]])
    assert hit.null_vector_signs == ("+", "-", "+") and hit.mu_positive is False  # Eq. 16: [75, -75, 16]


def test_spec_text_builds_the_entry():
    for m in derived_mechanisms("g2se-6", wheels=2, bevel=True)[::11]:
        assert mechanism_id(spec_from_text(m.spec_text()).mechanism) == m.id


# --- input and limits -----------------------------------------------------------------------------------------


def test_bad_input_and_the_limit():
    with pytest.raises(InputError, match="integer >= 0"):
        derived_mechanisms("g2s-2", wheels=-1)
    with pytest.raises(InputError, match="not admissible"):
        derived_mechanisms([[1, 0, 0], [0, 1, 1]])
    with pytest.raises(InputError, match=f"limit of {MAX_COMBINATIONS}"):
        derived_mechanisms("g2s-2", wheels=20)
    assert atlas_size("g2s-2", 19) <= MAX_COMBINATIONS < atlas_size("g2s-2", 20)
    assert derived_mechanisms("[[1,1,0],[1,0,1]]", wheels=1) == derived_mechanisms("g2s-2", wheels=1)


def test_atlas_size_counts_the_combinations():
    import itertools

    from synthesis.atlas import _kinds
    from synthesis.atlas.lines import line_states as _line_states

    for p in list(admissible_patterns(2)) + [pattern_from_name("g2se-6")]:
        for budget in range(4):
            for bevel in (False, True):
                states = [list(enumerate(_line_states(1, c, budget, _kinds(bevel)))) for c in p.columns]
                combos = {  # drives on identical columns interchangeable: a multiset of their states
                    tuple(sorted((col, i) for col, (i, _) in zip(p.columns, c)))
                    for c in itertools.product(*states) if sum(x.added_wheels for _, x in c) <= budget}
                assert atlas_size(p, budget, bevel=bevel) == len(combos)


# --- the command ----------------------------------------------------------------------------------------------


def run(*args):
    return subprocess.run([sys.executable, "-m", "synthesis", "atlas", *args], capture_output=True, text=True, cwd=ROOT)


def run_here(capsys, *args):
    """``synthesis atlas`` in this process (for its output, where the process itself is not what is checked)."""
    status = main(["atlas", *args])
    out, err = capsys.readouterr()
    return subprocess.CompletedProcess(["synthesis", "atlas", *args], status, out, err)


@pytest.mark.slow
def test_cli_formats_and_errors(tmp_path, capsys):
    text = run_here(capsys, "g2s-2", "--wheels", "2")
    assert text.returncode == 0 and "11 mechanisms, 8 sign patterns" in text.stdout
    data = json.loads(run_here(capsys, "[[1,1,0],[1,0,1]]", "--wheels", "2", "--format", "json").stdout)
    assert data["count"] == 11 and data["mechanisms"][0]["definitions"] == {"rho1_1": "N2/N1"}
    assert [m["id"] for m in data["mechanisms"]] == [m.id for m in derived_mechanisms("g2s-2", wheels=2)]
    for bad in (["g2s-2", "--wheels", "30"], ["g2s-9"], ["[[1,0,0],[0,1,1]]"], ["g2s-2", "--wheels", "-2"]):
        r = run(*bad)
        assert r.returncode == 2 and r.stderr.count("\n") == 1 and "Traceback" not in r.stderr, bad
    tex = run_here(capsys, "g2s-2", "--wheels", "2", "--format", "latex").stdout
    if shutil.which("pdflatex"):
        from synthesis.render.latex import compile_latex

        (tmp_path / "atlas.tex").write_text(tex)
        assert compile_latex(tmp_path / "atlas.tex", runs=1).stat().st_size > 1000


@pytest.mark.slow
def test_cli_out_folder(tmp_path, capsys):
    out = tmp_path / "atlas"
    r = run_here(capsys, "g2s-2", "--wheels", "1", "--out", str(out))
    assert r.returncode == 0, r.stderr
    ids = [m.id for m in derived_mechanisms("g2s-2", wheels=1)]
    assert sorted(p.stem for p in (out / "sketches").iterdir()) == sorted(ids)
    assert {p.name for p in (out / "graphs").iterdir()} == {f"{i}.{x}" for i in ids for x in ("dot", "svg")}
    assert (out / "atlas.txt").read_text().startswith("atlas of g2s-2")
    first = {p.name: p.read_bytes() for p in out.rglob("*") if p.is_file()}
    assert run_here(capsys, "g2s-2", "--wheels", "1", "--out", str(out)).returncode == 0  # its own folder: replaced
    assert {p.name: p.read_bytes() for p in out.rglob("*") if p.is_file()} == first  # the same bytes
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("keep")
    r = run("g2s-2", "--out", str(mine))
    assert r.returncode == 2 and (mine / "notes.txt").read_text() == "keep"


def test_catalog_atlas_hook(tmp_path):
    from synthesis.catalog import build_catalog, catalog_schema

    jsonschema = pytest.importorskip("jsonschema")
    build_catalog(2, tmp_path / "cat", pdf=False, sketches=False, atlas=1)
    data = json.loads((tmp_path / "cat" / "catalog.json").read_text())
    jsonschema.validate(data, catalog_schema())
    for e in data["entries"]:
        assert e["atlas"]["count"] == len(derived_mechanisms(e["name"], wheels=1))
    with pytest.raises(InputError, match="n <= 3"):
        build_catalog(4, tmp_path / "cat4", atlas=1)


@pytest.mark.slow
def test_guide_table_and_example_are_current(capsys):
    r = subprocess.run([sys.executable, "scripts/atlas_table.py", "--check"], capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    guide = (ROOT / "docs" / "guides" / "mechanisms.md").read_text()
    block = guide.split("$ synthesis atlas g2s-2 --wheels 2\n", 1)[1].split("\n...\n", 1)[0]
    assert run_here(capsys, "g2s-2", "--wheels", "2").stdout.startswith(block + "\n")
