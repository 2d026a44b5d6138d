"""Random rational structure matrices for the statics, domain and sizing tests."""

from __future__ import annotations

import itertools
import random

import sympy
from sympy import Rational as R


def rational_matrix(rng: random.Random, n: int, k: int) -> sympy.ImmutableMatrix:
    """An n × k matrix of small rationals whose every n-column subset is non-singular."""
    while True:
        A = sympy.ImmutableMatrix(n, k, lambda i, j: R(rng.randint(-12, 12), rng.randint(1, 4)))
        if all(A[:, list(S)].det() != 0 for S in itertools.combinations(range(k), n)):
            return A


def rational_vector(rng: random.Random, length: int, low=-20, high=20) -> sympy.ImmutableMatrix:
    return sympy.ImmutableMatrix([R(rng.randint(low, high), rng.randint(1, 3)) for _ in range(length)])


def biased_matrix(rng: random.Random, n: int, k: int) -> sympy.ImmutableMatrix:
    """A random n × k matrix with a positive null vector (so a bias loads every drive)."""
    while True:
        B = rational_matrix(rng, n, k - 1)
        mu = [R(rng.randint(1, 9), rng.randint(1, 3)) for _ in range(k)]
        last = -(B * sympy.Matrix(mu[:-1])) / mu[-1]
        A = sympy.ImmutableMatrix.hstack(B, last)
        if all(A[:, list(S)].det() != 0 for S in itertools.combinations(range(k), n)):
            return A
