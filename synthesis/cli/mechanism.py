"""``synthesis mechanism``: a mechanism's graph and its structure matrix in tooth numbers."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import sympy

from ..diagrams import to_dot
from ..io import InputError, exact_rows, exact_str
from ..kinematics import singular_drives
from ..mechanism import graph_dict
from ..spec import MechanismSpec, load_spec, spec_from_text
from ..statics import normalize_signs, null_vector
from ..templating import render
from ._common import add_output, emit, to_json


def register(commands) -> None:
    p = commands.add_parser(
        "mechanism",
        help="build a mechanism and derive its structure matrix A(N)",
        description="Build the basic mechanism of a catalog pattern (e.g. g2s-2), or the derived mechanism of a "
        "TOML spec file, and derive its structure matrix in tooth numbers from the circuit equations (Eq. 15); "
        "with the spec's tooth numbers also the exact numeric matrix (Eq. 16), its null vector and the sign "
        "normalisation (Eq. 17).",
    )
    p.add_argument("source", metavar="NAME_OR_SPEC", help="a pattern name such as g2s-2, or a spec file (a name ending in .toml, or any existing file)")
    add_output(p, ["text", "json", "latex", "dot"])
    p.set_defaults(func=run_mechanism)


def _read(source: str) -> MechanismSpec:
    if source.endswith(".toml") or Path(source).is_file():
        return load_spec(source)
    return spec_from_text(f"pattern = {json.dumps(source)}", source)


def _matrices(spec: MechanismSpec) -> tuple:
    """A(N); A with the teeth (``None`` unless all are known); μ and Eq. 17 where determined."""
    symbolic, numeric = spec.known_structure_matrix()
    A = symbolic if numeric is None else numeric
    if A.cols != A.rows + 1:
        return symbolic, numeric, None, None
    mu = null_vector(A)
    try:
        normalized = normalize_signs(A, mu)
    except InputError:
        normalized = None
    return symbolic, numeric, mu, normalized


def report(spec: MechanismSpec) -> dict:
    """The data of ``--format json``.

    >>> data = report(spec_from_text('pattern = "g2s-2"\\n[teeth]\\nN1 = 64\\nN2 = 16'))
    >>> data["structure_matrix"]["numeric"], data["null_vector"], data["normalized"]["flipped_drives"]
    ([['1', '1', '0'], ['-1/4', '0', '1']], ['4', '-4', '1'], [2])
    """
    symbolic, numeric, mu, normalized = _matrices(spec)
    data = {
        "name": spec.name or spec.pattern.name,
        "pattern_name": spec.pattern.name,
        "columns": [list(c) for c in spec.pattern.columns],
        "pattern": [list(r) for r in spec.pattern.rows],
        "structure_matrix": {"symbolic": exact_rows(symbolic)},
        "singular_without_drives": None if numeric is None else list(singular_drives(numeric)),
        "null_vector": None if mu is None else [exact_str(x) for x in mu],
        "normalized": None,
        "graph": graph_dict(spec.mechanism, spec.teeth),
    }
    if numeric is not None:
        data["structure_matrix"]["numeric"] = exact_rows(numeric)
    if normalized is not None:
        data["normalized"] = {
            "structure_matrix": exact_rows(normalized.structure_matrix),
            "null_vector": [exact_str(x) for x in normalized.null_vector],
            "flipped_drives": list(normalized.flipped_drives),
        }
    return data


def _text(data: dict) -> str:
    out = [f"{data['name']}  (pattern {data['pattern_name']}, columns "
           + " ".join(f"[{s},{e}]" for s, e in data["columns"]) + ")"]
    out.append("A(N) =")
    out += ["  [" + ", ".join(row) + "]" for row in data["structure_matrix"]["symbolic"]]
    if "numeric" in data["structure_matrix"]:
        out.append("A =")
        out += ["  [" + ", ".join(row) + "]" for row in data["structure_matrix"]["numeric"]]
    if data["singular_without_drives"]:
        out.append("warning: singular after losing drive(s) "
                   + ", ".join(map(str, data["singular_without_drives"])) + " (R2 fails for these tooth numbers)")
    if data["null_vector"] is not None:
        out.append("null vector = [" + ", ".join(data["null_vector"]) + "]")
    if data["normalized"]:
        norm = data["normalized"]
        flipped = ", ".join(map(str, norm["flipped_drives"])) or "none"
        out.append(f"normalized (drives flipped: {flipped}):")
        out += ["  [" + ", ".join(row) + "]" for row in norm["structure_matrix"]]
        out.append("  null vector = [" + ", ".join(norm["null_vector"]) + "]")
    out.append("meshes:")
    for m in data["graph"]["meshes"]:
        p, q = (f"{w['symbol']}" + (f"={w['teeth']}" if w["teeth"] is not None else "") for w in m["wheels"])
        kind = "" if m["kind"] == "external" else f", {m['kind']} {m['sign']:+d}"
        out.append(f"  line {m['line']}: {m['bodies'][0]} {p} -> {q} {m['bodies'][1]}  (carrier {m['carrier']}{kind})")
    return "\n".join(out) + "\n"


def _latex(spec: MechanismSpec) -> str:
    def tex(matrix):
        return None if matrix is None else sympy.latex(matrix, mat_str="bmatrix", mat_delim="")

    symbolic, numeric, mu, normalized = _matrices(spec)
    return render(
        "mechanism.tex",
        title=spec.name or spec.pattern.name,
        pattern=spec.pattern.name,
        symbolic=tex(symbolic),
        numeric=tex(numeric),
        null_vector=tex(mu),
        normalized=normalized and tex(normalized.structure_matrix),
        normalized_null_vector=normalized and tex(normalized.null_vector),
        flipped=normalized.flipped_drives if normalized else (),
    )


def run_mechanism(args: argparse.Namespace) -> int:
    spec = _read(args.source)
    if args.format == "dot":
        emit(to_dot(spec.mechanism, spec.teeth, spec.name or spec.pattern.name), args.out)
        return 0
    if args.format == "latex":
        emit(_latex(spec), args.out)
    elif args.format == "json":
        emit(to_json(report(spec)), args.out)
    else:
        emit(_text(report(spec)), args.out)
    return 0
