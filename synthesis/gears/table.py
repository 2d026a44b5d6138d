"""The gear table of a train: every mesh sized and rated, wheel masses, the gearbox mass and reflected inertias.

:func:`gear_table` takes a spec and its drive ratings ξ̂ (N m) and, mesh by
mesh in walk order, the torque of :func:`~synthesis.gears.strength.mesh_torques`,
then:

* **module** — the spec's (or a given) module for every mesh, or ``"auto"``:
  per step the smallest module of ISO 54 (series I) that carries every mesh
  of the step; a step across a link offset (segment m ≥ 1, not bevel) must
  also close its centre-distance polygon with the working centre distances
  (the explorer's check, :func:`synthesis.gears.search.fits`); the motor
  reductions (segment 0) sit on their own axes and are sized mesh by mesh;
* **face width** — the narrowest b = c·m, c in the b/m range, that meets
  S_F,min and S_H,min; with a fixed module that cannot, the widest, flagged;
* **wheel masses** — solid discs of the pitch diameter and the widest face
  of the wheel's meshes; the gearbox mass is their sum over distinct wheels;
* **reflected inertia** — per line, the motor-side wheels (the reductions
  and the motor pinion) reflected to the line's first joint,
  Σ J_w (ω_w / θ̇_s)² with ω_w / θ̇_s the tooth ratios from the wheel to the
  joint gear (rotor inertia not included; the wheels past the first joint
  turn at joint-like speeds and are left out of this figure);
  :func:`joint_inertia` turns these into a diagonal joint-side inertia for
  the dynamics and the simulation (:meth:`synthesis.arm.Arm.with_joint_inertia`).

Lengths in mm, torques in N m, masses in kg, inertias in kg m² (DESIGN.md §12).

See Also
--------
synthesis.gears.geometry, synthesis.gears.strength : the geometry and load capacity of one mesh.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import sympy

from ..io import InputError, exact_str
from .geometry import MIN_CONTACT, cached_mesh_geometry
from .strength import MATERIALS, MODULES, S_F_MIN, S_H_MIN, Rating, mesh_rating, mesh_torques, size_mesh, wheel_inertia

__all__ = ["GearRow", "GearTable", "gear_table", "joint_inertia", "GEAR_COLUMNS"]

#: The columns of the printed gear table, with units.
GEAR_COLUMNS = ("line", "mesh", "kind", "z", "x", "m mm", "b mm", "d mm", "d_a mm", "a_w mm", "eps_a", "S_F", "S_H",
                "T N m", "mass kg")


@dataclass(frozen=True)
class GearRow:
    """One mesh of the table: the line, its wheels (symbols) and its :class:`~synthesis.gears.strength.Rating`."""

    line: int
    segment: int
    wheels: tuple
    rating: Rating

    def cells(self) -> list[str]:
        g, r = self.rating.mesh, self.rating
        pair = lambda v, f: "/".join(f(x) for x in v)  # noqa: E731
        dec = lambda x: f"{float(x):.4g}"  # noqa: E731
        return [str(self.line), "→".join(self.wheels), g.kind, pair(g.z, str), pair(g.x, dec), exact_str(g.module),
                exact_str(r.face_width), pair(g.d, dec), pair(g.d_a, dec), "-" if g.cone_angles else f"{g.a_w:.4g}",
                f"{g.contact_ratio:.3f}", f"{min(r.s_f):.2f}", f"{r.s_h:.2f}", f"{r.torque:.4g}",
                f"{sum(r.masses()):.3g}"]

    def to_dict(self) -> dict:
        return {"line": self.line, "segment": self.segment, "wheels": list(self.wheels), **self.rating.to_dict()}


@dataclass(frozen=True)
class GearTable:
    """Every mesh of a train sized and rated, with the wheel masses and each line's reflected inertia."""

    rows: tuple
    wheel_masses: dict
    reflected_inertia: tuple
    material: str
    min_safety: tuple
    problems: tuple
    warnings: tuple = ()

    @property
    def gearbox_mass(self) -> float:
        """Σ over distinct wheels of their masses, kg."""
        return float(sum(self.wheel_masses.values()))

    @property
    def wheels(self) -> int:
        return len(self.wheel_masses)

    @property
    def safe(self) -> bool:
        """Every mesh meets S_F,min and S_H,min, without undercut, interference or an open offset (a contact ratio
        below the minimum is a warning, not a refusal: ε_α > 1 still runs, with less margin)."""
        return not self.problems

    def to_dict(self) -> dict:
        return {"meshes": [r.to_dict() for r in self.rows], "wheels": self.wheels, "gearbox_mass_kg": self.gearbox_mass,
                "wheel_masses_kg": dict(self.wheel_masses), "reflected_inertia_kgm2": list(self.reflected_inertia),
                "material": self.material, "min_safety": {"S_F": self.min_safety[0], "S_H": self.min_safety[1]},
                "problems": list(self.problems), "warnings": list(self.warnings)}

    def _lines(self) -> list[list[str]]:
        return [list(GEAR_COLUMNS)] + [r.cells() for r in self.rows]

    def to_text(self) -> str:
        """A fixed-width table with units, then the totals and findings."""
        lines = self._lines()
        widths = [max(len(row[i]) for row in lines) for i in range(len(GEAR_COLUMNS))]
        out = ["  ".join(c.ljust(w) for c, w in zip(row, widths)).rstrip() for row in lines]
        return "\n".join(out + self._footer()) + "\n"

    def to_markdown(self) -> str:
        lines = self._lines()
        out = ["| " + " | ".join(lines[0]) + " |", "|" + "---|" * len(GEAR_COLUMNS)]
        out += ["| " + " | ".join(row) + " |" for row in lines[1:]]
        return "\n".join(out + [""] + [f"- {t}" for t in self._footer()]) + "\n"

    def to_latex(self) -> str:
        """A tabular scaled to the text width (15 columns), then the totals and findings."""
        head = ["line", "mesh", "kind", "$z$", "$x$", "$m$ [mm]", "$b$ [mm]", "$d$ [mm]", "$d_a$ [mm]", "$a_w$ [mm]",
                r"$\varepsilon_\alpha$", "$S_F$", "$S_H$", r"$T$ [N\,m]", "mass [kg]"]
        body = [" & ".join(c.replace("→", r"$\to$").replace("_", r"\_") for c in r.cells()) + r" \\" for r in self.rows]
        foot = [_tex(t) for t in self._footer()]
        return ("\\begin{center}\\resizebox{\\textwidth}{!}{\\begin{tabular}{" + "l" * len(head) + "}\n"
                + " & ".join(head) + r" \\ \hline" + "\n" + "\n".join(body) + "\n\\end{tabular}}\\end{center}\n"
                + "\n\n".join(foot) + "\n")

    def _footer(self) -> list[str]:
        inertia = ", ".join(f"{v:.3g}" for v in self.reflected_inertia)
        out = [f"{self.wheels} wheels, gearbox mass {self.gearbox_mass:.3g} kg ({self.material}); "
               f"reflected inertia at each line's first joint [{inertia}] kg m^2; "
               f"S_F,min = {self.min_safety[0]}, S_H,min = {self.min_safety[1]}"]
        return out + [f"problem: {p}" for p in self.problems] + [f"warning: {w}" for w in self.warnings]


def _tex(text: str) -> str:
    r"""Plain text as LaTeX: the few characters a footer line has, and the safety factors as math.

    >>> print(_tex("S_F,min = 1.4; line 1: S_F 1.11 < 1.4, 2 kg m^2"))
    $S_{F,\min}$ = 1.4; line 1: $S_F$ 1.11 $<$ 1.4, 2 kg m$^2$
    """
    for a, b in (("\\", r"\textbackslash{}"), ("_", r"\_"), ("^", r"\^{}"), ("%", r"\%"), ("&", r"\&"), ("#", r"\#"),
                 ("→", r"$\to$"), ("≥", r"$\ge$"), ("<=", r"$\le$"), ("<", "$<$"), (">", "$>$"), ("m\\^{}2", r"m$^2$")):
        text = text.replace(a, b)
    return re.sub(r"\bS\\_([FH])(,min)?", _safety_factor, text)


def _safety_factor(m: re.Match) -> str:
    """``S\\_F`` as ``$S_F$``, ``S\\_F,min`` as ``$S_{F,\\min}$``."""
    return f"$S_{{{m[1]},\\min}}$" if m[2] else f"$S_{m[1]}$"


def _fits_polygon(meshes: list, offset) -> bool:
    """The centre-distance polygon of one step closes with the working centre distances (a_w) and the offset."""
    sides = [g.a_w for g in meshes] + [float(offset)]
    return 2 * max(sides) <= sum(sides) + 1e-9


def gear_table(spec, ratings, *, module=None, material: str = "42CrMo4", pressure_angle=20,
               min_safety=(S_F_MIN, S_H_MIN), width=(6, 12), motor_speeds=None, min_contact: float = MIN_CONTACT) -> GearTable:
    """Size and rate every mesh of ``spec`` for drive ratings ``ratings`` (N m); see the module notes.

    Parameters
    ----------
    spec : MechanismSpec
    ratings : sequence of numbers
        ξ̂_j per drive, N m.
    module : number or "auto", optional
        Default: the spec's module, else "auto".
    material : str, optional (default "42CrMo4")
        A key of :data:`synthesis.gears.strength.MATERIALS`, for every wheel.
    pressure_angle : number, optional (default 20)
    min_safety : (S_F,min, S_H,min), optional (default (1.4, 1.0))
    width : (low, high), optional (default (6, 12))
        The b/m range.
    motor_speeds : sequence of numbers, optional
        Each drive's largest speed in rad/s (for K_v); default none (K_v = 1).

    Examples
    --------
    >>> from pathlib import Path
    >>> import synthesis
    >>> from synthesis.spec import load_spec
    >>> arm = load_spec(Path(synthesis.__file__).parents[1] / "examples" / "experimental-arm.toml")
    >>> t = gear_table(arm, [sympy.Rational(625, 64), sympy.Rational(3125, 256), sympy.Rational(125, 48)], module="auto")
    >>> t.wheels, len(t.rows), [r.rating.mesh.module for r in t.rows if r.line == 3]
    (18, 9, [3/2, 5/4, 5/4])
    >>> print(t.problems[0])
    line 1, link 1: no module up to 2 mm with b/m <= 12 carries 400 N m (S_F 1.11, S_H 0.47 at the widest)

    Drive 1's body on axis 1 carries 9.766 · (96/15)² = 400 N m, and the
    idler step on link 1 closes its 50 mm offset only up to m = 2 mm.
    """
    if material not in MATERIALS:
        raise InputError(f"unknown gear material {material!r} (known: {', '.join(MATERIALS)})")
    module = spec.module if module is None else module
    module = "auto" if module is None else module
    if module != "auto":
        module = sympy.Rational(module)
        if module <= 0:
            raise InputError(f"the module must be positive, got {module}")
    torques = mesh_torques(spec, ratings)
    steps: dict = {}
    for record, torque in torques:
        steps.setdefault((record.line, record.segment if record.segment else (0, len(steps))), []).append((record, torque))
    rows, problems, warnings = [], [], []
    mats = (material, material)
    for (line, segment), members in steps.items():
        seg = segment if isinstance(segment, int) else 0
        offset = spec.offsets[seg - 1] if spec.offsets and seg >= 1 else None
        speeds = [_wheel_speed(spec, record, motor_speeds) for record, _ in members]
        rated, why = _size_step(spec, members, speeds, module, mats, pressure_angle, min_safety, width, offset, min_contact)
        if why:
            problems.append(f"line {line}, {'motor reductions' if seg == 0 else f'link {seg}'}: {why}")
        for (record, _), rating in zip(members, rated):
            rows.append(GearRow(line, seg, (record.wheel_p, record.wheel_q), rating))
            for p in rating.mesh.problems:
                (warnings if p.startswith("contact ratio") else problems).append(f"line {line}, {record.wheel_p}→{record.wheel_q}: {p}")
    masses = _wheel_masses(rows, MATERIALS[material].density)
    inertia = _reflected(spec, rows, MATERIALS[material].density)
    return GearTable(tuple(rows), masses, inertia, material, tuple(min_safety), tuple(problems), tuple(warnings))


def _wheel_speed(spec, record, motor_speeds) -> float:
    """The driving wheel's largest speed (rad/s): the motor's divided by the ratios before it (0 when unknown)."""
    if motor_speeds is None:
        return 0.0
    speed = float(motor_speeds[record.line - 1])
    for other in spec.mechanism.meshes():
        if other.line == record.line and other.order < record.order:
            speed *= spec.teeth[other.wheel_p] / spec.teeth[other.wheel_q]
    return speed


def _size_step(spec, members, speeds, module, mats, pressure_angle, min_safety, width, offset, min_contact):
    """The ratings of one step's meshes at the smallest module that carries them all (and closes the polygon)."""
    kinds = [r.kind if not (r.kind == "bevel" and r.sign > 0) else "bevel+" for r, _ in members]
    teeth = [(spec.teeth[r.wheel_p], spec.teeth[r.wheel_q]) for r, _ in members]
    # an internal mesh is rated pinion → ring; a ring driving its pinion passes the pinion's torque
    members = [(r, t * sympy.Rational(q, p_)) if k == "internal" and p_ > q else (r, t)
               for (r, t), k, (p_, q) in zip(members, kinds, teeth)]
    teeth = [(q, p_) if k == "internal" and p_ > q else (p_, q) for k, (p_, q) in zip(kinds, teeth)]
    polygon = offset is not None and not any(k.startswith("bevel") for k in kinds)
    candidates = MODULES if module == "auto" else (module,)

    def meshes_of(m):
        return [cached_mesh_geometry(z1, z2, m, kind=k, pressure_angle=pressure_angle, min_contact=min_contact)
                for (z1, z2), k in zip(teeth, kinds)]

    widest = None
    for m in candidates:
        geometries = meshes_of(m)
        if polygon and not _fits_polygon(geometries, offset):
            if module == "auto":
                continue
        found = [size_mesh(z1, z2, float(t), kind=k, pressure_angle=pressure_angle, module=m, materials=mats,
                           min_safety=min_safety, width=width, motor_speed=v)
                 for (z1, z2), k, (_, t), v in zip(teeth, kinds, members, speeds)]
        if all(not isinstance(f, str) for f in found):
            why = "" if not polygon or _fits_polygon(geometries, offset) else \
                f"the centre distances do not close with the offset {exact_str(offset)} mm at module {exact_str(m)}"
            return found, why
        widest = (m, geometries, found)
    if widest is None:
        m = candidates[0]
        geometries = meshes_of(m)
        widest = (m, geometries, ["no module of the series closes the centre-distance polygon"] * len(teeth))
    m, geometries, found = widest
    rated = [f if not isinstance(f, str) else mesh_rating(g, float(t), m * width[1], materials=mats, motor_speed=v)
             for f, g, (_, t), v in zip(found, geometries, members, speeds)]
    return rated, next(f for f in found if isinstance(f, str))


def _wheel_masses(rows, density: float) -> dict:
    """Each distinct wheel's mass (kg): its pitch diameter and the widest face of its meshes."""
    size: dict = {}
    for row in rows:
        for wheel, d in zip(row.wheels, row.rating.mesh.d):
            b = row.rating.face_width
            size[wheel] = (d, max(b, size.get(wheel, (0, 0))[1]))
    return {w: wheel_inertia(d, b, density)[0] for w, (d, b) in sorted(size.items(), key=lambda kv: int(kv[0][1:]))}


def _reflected(spec, rows, density: float) -> tuple:
    """Per line: Σ J_body (ω_body/θ̇_s)² over the motor shaft and the compound reduction bodies, kg m².

    The reductions r_0 … r_{K−1} (pinion p_i → wheel q_i, walk order) make
    the bodies {p_0} and {q_{i−1}, p_i}; body i turns at
    Π_{l ≥ i} z_q,l / z_p,l times the joint gear q_{K−1}.
    """
    size: dict = {}
    for row in rows:
        for wheel, d in zip(row.wheels, row.rating.mesh.d):
            size[wheel] = (d, max(row.rating.face_width, size.get(wheel, (0, 0))[1]))
    inertia = {w: wheel_inertia(d, b, density)[1] for w, (d, b) in size.items()}
    out = []
    for j in range(1, len(spec.pattern.columns) + 1):
        stages = [r.wheels for r in rows if r.line == j and r.segment == 0]
        total, ratio = 0.0, 1.0
        for i in range(len(stages) - 1, -1, -1):
            p, q = stages[i]
            ratio *= spec.teeth[q] / spec.teeth[p]
            body = inertia[p] + (inertia[stages[i - 1][1]] if i else 0.0)
            total += body * ratio**2
        out.append(total)
    return tuple(out)


def joint_inertia(spec, table: GearTable) -> tuple:
    """The gear table's reflected inertias as a diagonal joint-side inertia J_i (kg m²), one per joint.

    Line j's motor turns at φ̇_j = Σ_i A_ij θ̇_i (Eq. 4) and its joint gear
    R_j times slower, R_j = Π z_q/z_p over the line's motor reductions, so
    the joint gear turns at Σ_i (A_ij/R_j) θ̇_i and the wheels reflected to
    it (:attr:`GearTable.reflected_inertia`, J_j) add ½ J_j (Σ_i (A_ij/R_j) θ̇_i)²
    to the kinetic energy, that is the constant matrix A diag(J_j/R_j²) Aᵀ
    to M.  This is its diagonal,

        J_i = Σ_j (A_ij / R_j)² J_j;

    the couplings of a line that spans several joints (off the diagonal)
    and the turning of a motor's carrier link are left out.

    Examples
    --------
    The experimental arm: line 1 (A column [1024/25, 128/25], R = 1024/25)
    reaches joint 2 at 1/8 of its joint gear's speed, line 3 (R = 24) only joint 2.

    >>> from pathlib import Path
    >>> import synthesis
    >>> from synthesis.spec import load_spec
    >>> arm = load_spec(Path(synthesis.__file__).parents[1] / "examples" / "experimental-arm.toml")
    >>> t = gear_table(arm, [sympy.Rational(625, 64), sympy.Rational(3125, 256), sympy.Rational(125, 48)])
    >>> J = joint_inertia(arm, t)
    >>> round(J[0] / t.reflected_inertia[0], 12), round((J[1] - t.reflected_inertia[2]) / t.reflected_inertia[0], 12)
    (2.0, 0.015625)
    """
    A = spec.numeric_structure_matrix()
    out = [0.0] * A.rows
    for j, inertia in enumerate(table.reflected_inertia):
        ratio = sympy.Integer(1)
        for row in table.rows:
            if row.line == j + 1 and row.segment == 0:
                p, q = row.wheels
                ratio *= sympy.Rational(spec.teeth[q], spec.teeth[p])
        for i in range(A.rows):
            out[i] += float((A[i, j] / ratio) ** 2) * inertia
    return tuple(out)
