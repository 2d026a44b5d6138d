"""The one analysis of a structure matrix (synthesis.analysis), and the stages that take it."""

import itertools
import random

import pytest
import sympy
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import linprog
from sympy import Rational as R

import synthesis.analysis as analysis_module
from random_matrices import rational_matrix
from synthesis import InputError
from synthesis.analysis import Analysis, analyze
from synthesis.cli import main
from synthesis.domain import torque_domain
from synthesis.report import report_data
from synthesis.sizing import box_vertices, size_actuators
from synthesis.spec import spec_from_text
from synthesis.statics import normalize_signs, solve_torques, statics_report

EQ16 = [[R(1024, 25), R(1024, 25), 0], [R(128, 25), 0, -24]]
EQ17 = sympy.Matrix([[R(1024, 25), -R(1024, 25), 0], [R(128, 25), 0, -24]])


def _has_positive_null_vector(A) -> bool:
    """An independent float LP: some x ≥ 1 with A x = 0."""
    rows = [[float(x) for x in A.row(i)] for i in range(A.rows)]
    res = linprog([0] * A.cols, A_eq=rows, b_eq=[0] * A.rows, bounds=[(1, None)] * A.cols, method="highs")
    return res.status == 0


def test_eq_16_to_17_and_the_original_mu_is_kept():
    a = analyze(EQ16)
    assert list(a.null_vector) == [75, -75, 16] and a.flipped_drives == (2,)
    assert a.normalized_matrix == EQ17 and list(a.normalized_null_vector) == [75, 75, 16]
    assert a.why_not is None and not a.is_normalized and a.controllability.controllable
    assert normalize_signs(EQ16).given_null_vector == a.null_vector
    b = a.sign_normalized()
    assert isinstance(b, Analysis) and b.is_normalized and b.structure_matrix == EQ17
    assert b.null_vector == analyze(EQ17).null_vector  # the same as analysing Eq. 17 afresh
    assert b.pseudo_inverse == EQ17.pinv()
    data = a.to_dict()
    assert data["null_space"] == [["75", "-75", "16"]] and data["flipped_drives"] == [2]
    assert data["normalized_matrix"] == [["1024/25", "-1024/25", "0"], ["128/25", "0", "-24"]]
    assert "redefining drive 2" in a.to_text() and r"A' &=" in a.to_latex()


def test_why_not_names_the_reason():
    assert analyze([[1, 1, 1], [1, 1, 2]]).why_not == "null vector entry 3 is zero: drive 3 cannot be kept unidirectional"
    a, b = sympy.symbols("a b")
    assert "not determined" in analyze([[a, b, 0], [1, 0, 1]]).why_not
    assert "zero on drive 3" in analyze([[1, 1, 0, 0], [0, 0, 1, 0]]).why_not
    with pytest.raises(InputError, match="entry 3 is zero"):
        analyze([[1, 1, 1], [1, 1, 2]]).sign_normalized()


@pytest.mark.slow
@settings(max_examples=40, deadline=None)
@given(st.tuples(st.integers(1, 3), st.integers(1, 3), st.integers(0, 10**6)))
def test_sign_normalisation_against_brute_force_over_all_senses(case):
    n, extra, seed = case
    A = rational_matrix(random.Random(seed), n, n + extra)
    k = A.cols
    a = analyze(A)
    assert A * a.null_space == sympy.zeros(n, extra) and a.null_space.rank() == extra
    # brute force: the sense patterns in which a positive null vector exists
    good = {flips for r in range(k + 1) for flips in itertools.combinations(range(1, k + 1), r)
            if _has_positive_null_vector(A * sympy.diag(*[-1 if j in flips else 1 for j in range(1, k + 1)]))}
    assert good  # every n-subset is non-singular, so no drive is dead
    assert a.why_not is None and a.flipped_drives in good
    assert (a.flipped_drives == ()) == (() in good)
    N = a.normalized_null_vector
    assert all(x > 0 for x in N) and a.normalized_matrix * N == sympy.zeros(n, 1)
    if extra == 1:  # Eq. 17 exactly: flip where μ < 0
        mu = A.nullspace()[0]
        mu = mu if next(x for x in mu if x != 0) > 0 else -mu
        assert a.flipped_drives == tuple(j + 1 for j in range(k) if mu[j] < 0)


@pytest.mark.parametrize("matrix, drives", [("[[1,1,0,0],[0,0,1,1]]", "1, 3"), ("[[1,1,1,0],[0,1,1,1]]", "2")])
def test_issue_17_size_with_k_n_plus_2_says_what_to_do(capsys, matrix, drives):
    status = main(["size", "--matrix", matrix, "--box", "[1,1]"])
    err = capsys.readouterr().err
    assert status == 2 and err.count("\n") == 1 and "Traceback" not in err
    assert f"redefine drive {drives} (negate those columns)" in err
    A = sympy.Matrix(sympy.sympify(matrix))
    with pytest.raises(InputError, match=f"redefine drive {drives}"):
        size_actuators(A, box_vertices([1, 1]))
    # following the advice sizes the arm, and every box corner lies in the resulting domain
    flipped = analyze(A).sign_normalized()
    sizing = size_actuators(flipped, box_vertices([1, 1]))
    domain = torque_domain(flipped, sizing.actuator_limits)
    assert all(domain.contains(t) for t in box_vertices([1, 1]))
    assert domain.senses.startswith("as given, sign-normalised")


def test_issue_17_domain_and_size_agree_on_the_senses():
    D = torque_domain(EQ16)
    assert D.senses == "as given; not sign-normalised: redefining drive 2 makes the null vector positive (Eq. 17)"
    assert D.to_dict()["senses"] == D.senses
    with pytest.raises(InputError, match="redefine motor 2"):
        size_actuators(EQ16, box_vertices([1, 1]))
    normal = torque_domain(analyze(EQ16).sign_normalized())
    assert normal.inequalities == torque_domain(EQ17).inequalities and "sign-normalised:" in normal.senses
    assert "both senses" in torque_domain([[1, 0], [0, 1]], both_senses=True).senses


def test_an_analysis_is_not_redone_downstream(monkeypatch):
    calls = []
    real = analysis_module.null_basis
    monkeypatch.setattr(analysis_module, "null_basis", lambda A: calls.append(A) or real(A))
    a = analyze(EQ17)
    assert len(calls) == 1
    r = statics_report(a, [100, 50], 1)
    solve_torques(a, [1, 1])
    size_actuators(a, box_vertices([100, 50]))
    torque_domain(a)
    assert len(calls) == 1 and r.to_dict()["drive_torques"] == ["925/64", "3075/256", "1"]
    spec = spec_from_text('pattern = "g2s-2"\n[teeth]\nN1 = 20\nN2 = 40\n[requirements]\nbox = [1, 1]\n')
    calls.clear()
    data = report_data(spec)
    assert len(calls) == 1 and data["flipped"] == [2]  # one analysis of the spec's A, handed on
