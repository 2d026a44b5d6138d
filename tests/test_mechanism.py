"""Mechanism graphs, construction and the structure matrix in tooth numbers (Eq. 15-17)."""

import random
import re
import shutil
import subprocess
from fractions import Fraction
from pathlib import Path

import pytest
import sympy
from sympy import Rational as R

from synthesis import InputError
from synthesis.construction import add_idler, add_reduction, basic_mechanism, set_mesh_kind, transmission_line
from synthesis.diagrams import to_dot
from synthesis.kinematics import (
    input_relations,
    joint_angles,
    singular_drives,
    structure_matrix,
    substitute_teeth,
    tooth_symbol,
)
from synthesis.mechanism import Mechanism, graph_dict, validate, wheels
from synthesis.patterns import admissible_patterns, pattern_from_name
from synthesis.spec import load_spec
from synthesis.statics import normalize_signs, null_vector

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
N = tooth_symbol
t1, t2, t3 = sympy.symbols("theta1 theta2 theta3")


def test_line_1_2_of_design_section_3():
    (phi,) = input_relations(transmission_line((1, 2)))
    assert sympy.expand(phi - (t1 - N("N2") / N("N1") * t2)) == 0
    assert wheels(transmission_line((1, 2))) == {"N1": "G1.1", "N2": "L2"}


def test_line_with_intermediate_gear():
    # [1, 3]: G on axis 1, G on axis 2 (compound, two wheels), wheel on link 3.
    (phi,) = input_relations(transmission_line((1, 3)))
    expected = t1 - N("N2") / N("N1") * t2 + N("N2") * N("N4") / (N("N1") * N("N3")) * t3
    assert sympy.expand(phi - expected) == 0


def _is_ratio_product(entry) -> bool:
    """± a product of tooth numbers to integer powers."""
    factors = sympy.Mul.make_args(-entry if entry.could_extract_minus_sign() else entry)
    return all(f == 1 or f.is_Symbol or (f.is_Pow and f.base.is_Symbol and f.exp.is_Integer) for f in factors)


@pytest.mark.parametrize("dof, count", [(1, 1), (2, 4), (3, 34), (4, 442)])
def test_round_trip_every_admissible_pattern(dof, count):
    seen = 0
    for p in admissible_patterns(dof):
        m = basic_mechanism(p)
        A = structure_matrix(m)
        assert tuple(tuple(int(x != 0) for x in A.row(i)) for i in range(dof)) == p.rows, p.name
        assert len(wheels(m)) == 2 * len(m.meshes()), p.name  # no wheel shared between lines
        assert all(_is_ratio_product(x) for x in A if x != 0), p.name
        seen += 1
    assert seen == count


def _shifted(A, after: int, by: int):
    """A with every tooth symbol N_k, k > after, renamed N_(k+by) (the numbering rule)."""
    return A.xreplace({s: N(f"N{int(s.name[1:]) + by}") for s in A.free_symbols if int(s.name[1:]) > after})


@pytest.mark.parametrize("name", ["g2s-2", "g3-1", "g2se-6", "g3s-2", "g2s2-3"])
def test_idlers_keep_the_pattern(name):
    p = pattern_from_name(name)
    base = basic_mechanism(p)
    A = structure_matrix(base)
    for j, (s, e) in enumerate(p.columns, start=1):
        for m in range(s, e):
            mesh = next(d for d in base.meshes() if d["line"] == j and d["segment"] == m)
            k = int(mesh["wheel_p"][1:])
            rows_after = [i for i in range(p.dof) if i + 1 > m]
            simple = _shifted(A, k, 1)
            expected = sympy.Matrix(simple)
            for i in rows_after:
                expected[i, j - 1] = -simple[i, j - 1]
            assert structure_matrix(add_idler(base, j, m, "simple")) == expected, (name, j, m)
            compound = _shifted(A, k, 2)
            ratio = N(f"N{k + 1}") / N(f"N{k + 2}")
            expected = sympy.Matrix(compound)
            for i in rows_after:
                expected[i, j - 1] = -ratio * compound[i, j - 1]
            assert (structure_matrix(add_idler(base, j, m, "compound")) - expected).expand() == sympy.zeros(*A.shape)


def test_simple_idler_is_one_wheel_in_two_meshes():
    m = add_idler(transmission_line((1, 2)), 1, 1, "simple")
    assert wheels(m) == {"N1": "G1.1", "N2": "I1.1", "N3": "L2"}
    assert [(d["wheel_p"], d["wheel_q"]) for d in m.meshes()] == [("N1", "N2"), ("N2", "N3")]
    (phi,) = input_relations(m)
    assert sympy.expand(phi - (t1 + N("N3") / N("N1") * t2)) == 0


def test_reduction_and_internal_gear():
    m = add_reduction(transmission_line((1, 2)), 1)
    (phi,) = input_relations(m)
    assert sympy.expand(phi + N("N2") / N("N1") * (t1 - N("N4") / N("N3") * t2)) == 0
    (phi,) = input_relations(set_mesh_kind(transmission_line((1, 2)), 1, 1, "internal"))
    assert sympy.expand(phi - (t1 + N("N2") / N("N1") * t2)) == 0
    with pytest.raises(InputError, match="idlers go into external meshes"):
        add_idler(set_mesh_kind(transmission_line((1, 2)), 1, 1, "bevel"), 1, 1)
    with pytest.raises(InputError, match="cannot have sign"):
        set_mesh_kind(transmission_line((1, 2)), 1, 1, "internal", -1)


def test_numbering_does_not_depend_on_the_order_of_operations():
    base = basic_mechanism(pattern_from_name("g2s-2"))
    a = add_reduction(add_idler(add_reduction(base, 3), 1, 1, "compound"), 1)
    b = add_idler(add_reduction(add_reduction(base, 1), 3), 1, 1, "compound")
    assert to_dot(a) == to_dot(b)
    assert structure_matrix(a) == structure_matrix(b)


def test_eq_16_and_17_from_the_experimental_arm():
    spec = load_spec(EXAMPLES / "experimental-arm.toml")
    A = spec.numeric_structure_matrix()
    assert A == sympy.Matrix([[R(1024, 25), R(1024, 25), 0], [R(128, 25), 0, -24]])
    assert list(null_vector(A)) == [75, -75, 16]
    out = normalize_signs(A)
    assert out.structure_matrix == sympy.Matrix([[R(1024, 25), R(-1024, 25), 0], [R(128, 25), 0, -24]])
    assert list(out.null_vector) == [75, 75, 16] and out.flipped_drives == (2,)
    # The closed form has Eq. 15's shape: reductions (N2 N4)/(N1 N3), (N10 N12)/(N9 N11),
    # the compound idler (N6 N8)/(N5 N7), and line 3's three stages.
    n = {k: N(k) for k in wheels(spec.mechanism)}
    eq15 = sympy.Matrix([
        [n["N2"] * n["N4"] / (n["N1"] * n["N3"]), n["N10"] * n["N12"] / (n["N9"] * n["N11"]), 0],
        [n["N2"] * n["N4"] * n["N6"] * n["N8"] / (n["N1"] * n["N3"] * n["N5"] * n["N7"]), 0,
         -n["N14"] * n["N16"] * n["N18"] / (n["N13"] * n["N15"] * n["N17"])],
    ])
    assert spec.structure_matrix() == eq15
    assert spec.requirements["box"] == [100, 50] and spec.arm["type"] == "planar"


def test_one_dof_train_of_fig_1():
    spec = load_spec(EXAMPLES / "one-dof.toml")
    assert spec.structure_matrix() == sympy.Matrix([[-N("N2") / N("N1"), -N("N4") / N("N3")]])
    A = spec.numeric_structure_matrix()
    assert A == sympy.Matrix([[-3, -2]]) and list(null_vector(A)) == [2, -3]


def test_spatial_arm_on_g2se_6():
    spec = load_spec(EXAMPLES / "spatial-arm.toml")
    assert spec.pattern.name == "g2se-6"
    kinds = [d["kind"] for d in spec.mechanism.meshes() if d["line"] == 1 and d["segment"]]
    assert kinds == ["bevel", "bevel"]
    A = spec.numeric_structure_matrix()
    assert tuple(tuple(int(x != 0) for x in A.row(i)) for i in range(3)) == spec.pattern.rows
    assert singular_drives(A) == ()
    assert all(x > 0 for x in normalize_signs(A).null_vector)


# --------------------------------------------------------------------------
# Independent check: a numeric kinematic simulation, body by body


def simulate(mechanism: Mechanism, teeth: dict, theta: list[Fraction]) -> list[Fraction]:
    """Turn the joints and propagate every mesh from the output end back to the motors.

    Plain Fractions and the plain graph data, no sympy: each body's rotation
    relative to its parent is found from a mesh whose other body is known.
    """
    data = graph_dict(mechanism)
    parent = {pair["bodies"][1]: pair["bodies"][0] for pair in data["turning_pairs"]}
    rel = {f"L{i}": theta[i - 1] for i in range(1, mechanism.dof + 1)}

    def absolute(body):  # the sum of relative rotations from the ground; None when unknown
        total = Fraction(0)
        while body != "L0":
            if body not in rel:
                return None
            total, body = total + rel[body], parent[body]
        return total

    pending = list(data["meshes"])
    while pending:
        for mesh in pending:
            (p, q), c = mesh["bodies"], mesh["carrier"]
            n_p, n_q = (teeth[w["symbol"]] for w in mesh["wheels"])
            ap, aq, ac = absolute(p), absolute(q), absolute(c)
            if ac is None:
                continue
            if aq is not None and ap is None and absolute(parent[p]) is not None:
                # ω_{p/c} = ω_{q/c}·N_q/(sign·N_p); p's own pair takes the rest.
                rel[p] = (aq - ac) * n_q / (mesh["sign"] * n_p) + ac - absolute(parent[p])
            elif ap is not None and aq is None and absolute(parent[q]) is not None:
                rel[q] = (ap - ac) * mesh["sign"] * n_p / n_q + ac - absolute(parent[q])
            else:
                continue
            pending.remove(mesh)
            break
        else:
            raise AssertionError("the simulation is stuck")
    return [rel[child] for _, child in mechanism.actuators]


def _random_derived(rng: random.Random):
    p = rng.choice(list(admissible_patterns(rng.choice([1, 2, 3]))))
    m = basic_mechanism(p)
    for j, (s, e) in enumerate(p.columns, start=1):
        for seg in range(s, e):
            if rng.random() < 0.3:
                m = set_mesh_kind(m, j, seg, rng.choice(["internal", "bevel"]), None)
            elif rng.random() < 0.5:
                m = add_idler(m, j, seg, rng.choice(["simple", "compound"]))
        for _ in range(rng.randrange(3)):
            m = add_reduction(m, j)
    return m


@pytest.mark.parametrize("seed", range(30))
def test_structure_matrix_agrees_with_simulation(seed):
    rng = random.Random(seed)
    m = _random_derived(rng)
    teeth = {w: rng.randrange(8, 121) for w in wheels(m)}
    theta = [Fraction(rng.randrange(-90, 91), rng.randrange(1, 7)) for _ in range(m.dof)]
    A = substitute_teeth(structure_matrix(m), teeth)
    predicted = A.T * sympy.Matrix([R(t.numerator, t.denominator) for t in theta])
    assert [R(x.numerator, x.denominator) for x in simulate(m, teeth, theta)] == list(predicted)


@pytest.mark.parametrize("name", ["experimental-arm", "one-dof", "spatial-arm"])
def test_examples_agree_with_simulation(name):
    spec = load_spec(EXAMPLES / f"{name}.toml")
    theta = [Fraction(3 * i + 1, 7) for i in range(spec.pattern.dof)]
    phi = simulate(spec.mechanism, spec.teeth, theta)
    assert list(spec.numeric_structure_matrix().T * sympy.Matrix(theta)) == [R(x.numerator, x.denominator) for x in phi]


# --------------------------------------------------------------------------
# Validation


def _broken(edit) -> Mechanism:
    """The g2s-2 basic mechanism after ``edit(graph, actuators)``, which returns the actuators."""
    m = basic_mechanism(pattern_from_name("g2s-2"))
    g = m.graph.copy()
    actuators = edit(g, list(m.actuators))
    return Mechanism(m.dof, g, tuple(actuators))


def test_validation_messages():
    with pytest.raises(InputError, match="coaxial rule"):
        validate(_broken(lambda g, a: g.edges["G1.1", "L2", "mesh:G1.1-L2"].update(carrier="L0") or a))
    with pytest.raises(InputError, match="degrees of freedom"):
        validate(_broken(lambda g, a: g.add_edge("L0", "L2", "mesh:L0-L2", p="L0", q="L2", wheel_p="N8",
                                                 wheel_q="N9", carrier="L1", kind="external", sign=-1,
                                                 line=2, segment=1, order=(9, 0)) and a))
    with pytest.raises(InputError, match="not held by turning pairs"):
        validate(_broken(lambda g, a: g.add_node("X") or a))
    with pytest.raises(InputError, match="arm joint 2"):
        validate(_broken(lambda g, a: g.remove_edge("L1", "L2", "pair") or a))
    with pytest.raises(InputError, match="not a turning pair"):
        validate(_broken(lambda g, a: [("L0", "L2")] + a[1:]))
    with pytest.raises(InputError, match="cannot have sign"):
        validate(_broken(lambda g, a: g.edges["G1.1", "L2", "mesh:G1.1-L2"].update(sign=1) or a))


def _mesh(g, p, q, wp, wq, carrier, line, order):
    g.add_edge(p, q, f"mesh:{p}-{q}:{wp}", p=p, q=q, wheel_p=wp, wheel_q=wq, carrier=carrier,
               kind="external", sign=-1, line=line, segment=1, order=(line, order))


def test_meshes_that_lock_the_joints_are_reported():
    def edit(g, a):
        g.remove_edge("G1.1", "L2", "mesh:G1.1-L2")
        _mesh(g, "L0", "L2", "N1", "N2", "L1", 1, 0)
        return a

    with pytest.raises(InputError, match="lock the joints"):
        input_relations(_broken(edit))


def test_undetermined_input_is_reported():
    # Drive 1's gear meshes nothing; two idlers X, Y on link 1 are locked by three
    # meshes (a system the one-at-a-time order cannot peel: sympy.linsolve solves it).
    def edit(g, a):
        g.remove_edge("G1.1", "L2", "mesh:G1.1-L2")
        for body in ("X", "Y"):
            g.add_edge("L1", body, "pair", parent="L1", child=body, axis=body)
        for i, (wp, wq) in enumerate([("N1", "N2"), ("N5", "N6"), ("N7", "N8")]):
            _mesh(g, "X", "Y", wp, wq, "L1", 9, i)
        return a

    m = validate(_broken(edit))
    with pytest.raises(InputError, match="input 1 .* is not determined"):
        input_relations(m)


def test_coupled_circuit_equations_go_to_linsolve():
    from synthesis.kinematics import _solve

    a, b = sympy.symbols("r_a r_b")
    solution = _solve([{a: 1, b: 1, t1: -1}, {a: 1, b: -1, t2: -1}], {a, b})
    assert solution == {a: {t1: R(1, 2), t2: R(1, 2)}, b: {t1: R(1, 2), t2: R(-1, 2)}}


def test_singular_submatrix_behind_an_admissible_pattern():
    # g3-2 has two lines [1, 2]: equal ratios make A without the third drive singular.
    p = pattern_from_name("g3-2")
    assert p.columns == ((1, 2), (1, 2), (1, 1))
    A = structure_matrix(basic_mechanism(p))
    assert A == sympy.Matrix([[1, 1, 1], [-N("N2") / N("N1"), -N("N4") / N("N3"), 0]])
    assert singular_drives(substitute_teeth(A, {"N1": 40, "N2": 20, "N3": 40, "N4": 20})) == (3,)
    assert singular_drives(substitute_teeth(A, {"N1": 40, "N2": 20, "N3": 40, "N4": 30})) == ()


def test_substitute_teeth_names_what_is_missing():
    A = structure_matrix(transmission_line((1, 2)))
    with pytest.raises(InputError, match="missing for N2"):
        substitute_teeth(A, {"N1": 10})


# --------------------------------------------------------------------------
# DOT


def test_dot_is_deterministic_and_complete():
    spec = load_spec(EXAMPLES / "experimental-arm.toml")
    text = to_dot(spec.mechanism, spec.teeth, spec.name)
    assert text == to_dot(load_spec(EXAMPLES / "experimental-arm.toml").mechanism, spec.teeth, spec.name)
    assert len(re.findall(r"penwidth=4", text)) == 2 * len(spec.mechanism.meshes())
    assert text.count("φ") == 3 and '"L0" -- "L1" [label="axis 1"]' in text
    assert len(re.findall(r"c = L\d", text)) == len(spec.mechanism.meshes())


@pytest.mark.skipif(shutil.which("dot") is None, reason="Graphviz dot is not installed")
@pytest.mark.parametrize("name", ["experimental-arm", "one-dof", "spatial-arm"])
def test_dot_renders_to_svg(name):
    spec = load_spec(EXAMPLES / f"{name}.toml")
    svg = subprocess.run(["dot", "-Tsvg"], input=to_dot(spec.mechanism, spec.teeth).encode(),
                         capture_output=True, check=True).stdout.decode()
    assert svg.lstrip().startswith("<?xml") and "</svg>" in svg
    assert svg.count('class="node"') == len(spec.mechanism.bodies()) + len(spec.mechanism.meshes())


def test_joint_angles():
    assert joint_angles(3) == [t1, t2, t3]


# ---- mutation-testing additions (issue 15): circuit equations and stage ratios by hand ----

from synthesis.kinematics import StageRatio, circuit_equations, stage_ratios, structure_matrix_ratios  # noqa: E402


def test_circuit_equations_of_a_line_over_three_axes():
    # mesh 1 (carrier L1): N2·ω(G1.2/L1) + N1·ω(G1.1/L1) = 0, ω(G1.1/L1) = r_G1.1 − θ1, ω(G1.2/L1) = r_G1.2;
    # mesh 2 (carrier L2): N4·ω(L3/L2) + N3·ω(G1.2/L2) = 0, ω(L3/L2) = θ3, ω(G1.2/L2) = r_G1.2 − θ2
    r1, r2 = sympy.symbols("r_G1.1 r_G1.2")
    eqs = circuit_equations(transmission_line((1, 3)))
    assert [sympy.expand(e) for e in eqs] == [
        sympy.expand(N("N2") * r2 + N("N1") * (r1 - t1)), sympy.expand(N("N4") * t3 + N("N3") * (r2 - t2))]


def test_a_simple_idler_flips_the_sign_and_is_not_a_stage():
    m = add_idler(transmission_line((1, 3)), 1, 2, "simple")
    # stage 2 runs N3 → idler N4 → N5: ratio N5/N3, the sign of the θ3 entry flips (two meshes instead of one)
    assert stage_ratios(m)[1] == StageRatio(1, 2, "N3", "N5", ("N4",))
    assert structure_matrix(m) == sympy.Matrix([1, -N("N2") / N("N1"), -N("N2") * N("N5") / (N("N1") * N("N3"))])
    rho11, rho12 = sympy.symbols("rho1_1 rho1_2", positive=True)
    assert structure_matrix_ratios(m) == sympy.Matrix([1, -rho11, -rho11 * rho12])
    assert stage_ratios(m)[1].teeth == N("N5") / N("N3") and stage_ratios(m)[1].latex == r"\rho_{1,2}"
    assert stage_ratios(m)[1].symbol == rho12 and rho12.is_positive


def test_a_compound_idler_is_a_stage_of_its_own():
    m = add_idler(basic_mechanism(pattern_from_name("g2s-2")), 1, 1, "compound")
    # −N2/N1 becomes +(N2/N1)(N4/N3): one more external mesh and the idler's two wheels as a second stage
    assert [(r.line, r.stage, r.driving, r.driven) for r in stage_ratios(m)] == [(1, 1, "N1", "N2"), (1, 2, "N3", "N4")]
    assert structure_matrix(m) == sympy.Matrix([[1, 1, 0], [N("N2") * N("N4") / (N("N1") * N("N3")), 0, 1]])
    rho11, rho12 = sympy.symbols("rho1_1 rho1_2", positive=True)
    assert structure_matrix_ratios(m, structure_matrix(m)) == sympy.Matrix([[1, 1, 0], [rho11 * rho12, 0, 1]])


def test_missing_teeth_are_listed_in_natural_order():
    A = sympy.Matrix([[N("N10") / N("N2"), 1, N("N3")]])
    with pytest.raises(InputError, match="^tooth numbers missing for N2, N3, N10$"):
        substitute_teeth(A, {})
    assert substitute_teeth(A, {"N10": 5, "N2": 10, "N3": 7}) == sympy.Matrix([[R(1, 2), 1, 7]])
    assert tooth_symbol("N7") is tooth_symbol("N7") and tooth_symbol("N7").is_positive
