"""Tooth geometry of every mesh: profile shifts against undercut, diameters, working centre distance, ε_α.

Symbols after ISO 21771 / ISO 6336 (DESIGN.md §12): z teeth, m module
(mm), α pressure angle of the basic rack (default 20°, ISO 53 profile:
addendum h_a* = 1, dedendum h_f* = 1.25), x profile shift coefficient.

* **Undercut.**  A rack-generated wheel undercuts below
  z_min = 2 / sin²α (17.1 at 20°); a wheel with fewer teeth is shifted by
  at least x_min = (z_min − z) / z_min (:func:`min_shift`).
* **Shifts, balanced.**  :func:`balanced_shifts` gives the smaller wheel
  x_1 = x_min (rounded up to 0.01, so that the shifts are exact decimals)
  and the other x_2 = −x_1 when that keeps it above its own x_min (a
  V-zero pair: the working centre distance stays m(z_1 + z_2)/2, the one the
  explorer's offset check uses); otherwise both take their x_min (a V-plus
  pair, a_w > a).  An internal ring takes its pinion's shift, x_2 = x_1
  (KHK's sign for rings: x_2 − x_1 = 0 keeps a_w = a).
* **Diameters.**  d = m z, d_b = d cos α, d_f = d − 2m(h_f* − x) and
  d_a = d + 2m(h_a* + x − k) with the tip shortening
  k = x_1 + x_2 − (a_w − a)/m that keeps the standard clearance (k = 0 for
  a V-zero pair).  Internal ring: d_a = d − 2m(h_a* − x), d_f = d + 2m(h_f* + x).
* **Working pressure angle and centre distance** from the involute function
  inv α = tan α − α: inv α_w = inv α + 2 tan α (x_1 ± x_2)/(z_2 ± z_1),
  a_w = a cos α / cos α_w (:func:`involute`, :func:`inverse_involute`).
* **Transverse contact ratio** ε_α = (√(r_a1² − r_b1²) ± √(r_a2² − r_b2²)
  ∓ a_w sin α_w) / (π m cos α) (+ external, − internal); a mesh below the
  minimum (default 1.2) is flagged.
* **Internal meshes**: involute (tip) interference when the ring's tip
  contact lies inside the pinion's base circle, √(r_a2² − r_b2²) <
  a_w sin α_w, and trochoid interference by the KHK condition
  θ_1 z_1/z_2 + inv α_w − inv α_a2 − θ_2 < 0 (KHK, *Gear Technical
  Reference*, "internal gears").
* **Helical meshes** (external, helix angle β > 0): the pair is worked in
  its transverse section (ISO 21771): m_t = m_n / cos β, tan α_t =
  tan α_n / cos β, d = m_t z, d_b = d cos α_t, sin β_b = sin β cos α_n;
  inv α_wt = inv α_t + 2 tan α_n (x_1 + x_2)/(z_1 + z_2), a_w = a cos α_t /
  cos α_wt; d_a and d_f add the normal addendum and dedendum m_n (h* ± x);
  ε_α takes the transverse base pitch p_bt = π m_t cos α_t, and the overlap
  ratio ε_β = b sin β / (π m_n) follows from the face width
  (:meth:`Mesh.overlap_ratio`).  Undercut: x_min = h_a* − z sin²α_t /
  (2 cos β), the transverse form of the spur limit.  β = 0 is the spur
  pair, computed exactly as before; helical diameters are floats.
* **Bevel meshes** (shaft angle 90°): cone angles δ_1 = atan(z_1/z_2),
  δ_2 = 90° − δ_1; the shifts, diameters and ε_α are those of the virtual
  spur pair z_v = z / cos δ (Tredgold's approximation), d = m z at the
  outer end.

Exact where the input is exact: d, d_a, d_f, a and the shifts are sympy
rationals; d_b, a_w, α_w and ε_α are floats (trigonometry enters).

References
----------
.. [1] ISO 21771:2007, Gears — cylindrical involute gears and gear pairs —
   concepts and geometry.
.. [2] ISO 53:1998, the standard basic rack tooth profile.
.. [3] KHK Gears, *Gear Technical Reference*: the profile-shifted spur pair
   m = 3, z = 12/24, x = 0.6/0.36 (tests/test_gear_geometry.py), and the
   internal-gear interference conditions.
.. [4] ISO/TR 6336-30:2022, Example 1 (Table 4): the helical pair
   z = 17/103, m_n = 8, β = 15.8° (tests/test_iso_tr_6336_30.py).

See Also
--------
synthesis.gears.strength : the load capacity that uses this geometry.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import sympy

from ..io import InputError, exact_str

__all__ = ["HA", "HF", "MIN_CONTACT", "Mesh", "involute", "inverse_involute", "undercut_limit", "min_shift",
           "undercut_teeth", "balanced_shifts", "mesh_geometry"]

#: Addendum and dedendum of the basic rack, in modules (ISO 53).
HA, HF = sympy.Integer(1), sympy.Rational(5, 4)
#: The least transverse contact ratio accepted by default.
MIN_CONTACT = 1.2


def involute(alpha: float) -> float:
    """inv α = tan α − α (radians).

    >>> round(involute(math.radians(20)), 6)
    0.014904
    """
    return math.tan(alpha) - alpha


def inverse_involute(value: float) -> float:
    """The α in [0, π/2) with inv α = value, by Newton's method.

    >>> round(math.degrees(inverse_involute(0.034317)), 3)
    26.089
    """
    if value < 0:
        raise InputError(f"the involute function is not negative, got {value}")
    alpha = (3 * value) ** (1 / 3) if value < 1 else 1.4
    for _ in range(60):
        step = (involute(alpha) - value) / math.tan(alpha) ** 2
        alpha -= step
        if abs(step) < 1e-15:
            break
    return alpha


def undercut_limit(pressure_angle=20) -> float:
    """z_min = 2 / sin²α: the fewest teeth a rack-generated, unshifted wheel has without undercut.

    >>> round(undercut_limit(), 1), round(undercut_limit(25), 2)
    (17.1, 11.2)
    """
    return 2 / math.sin(math.radians(float(pressure_angle))) ** 2


def min_shift(z: int, pressure_angle=20) -> float:
    """x_min = (z_min − z) / z_min: the least profile shift that avoids undercut (negative above z_min).

    >>> round(min_shift(10), 4), min_shift(40) < 0
    (0.4151, True)
    """
    z_min = undercut_limit(pressure_angle)
    return (z_min - z) / z_min


def _up(x: float) -> sympy.Rational:
    """x rounded up to 0.01, exact (a shift a drawing states)."""
    return sympy.Rational(math.ceil(round(x * 100, 9)), 100)


def _transverse(alpha: float, beta: float) -> float:
    """α_t = atan(tan α_n / cos β), radians in and out: the transverse pressure angle of a helix β."""
    return math.atan(math.tan(alpha) / math.cos(beta))


def undercut_teeth(z, pressure_angle=20, helix_angle=0) -> float:
    """The spur teeth whose undercut limit a helical wheel of z teeth shares: z sin²α_t / (cos β sin²α_n).

    :func:`min_shift` of it is x_min = h_a* − z sin²α_t / (2 cos β) (module
    notes); it equals the virtual number of teeth z / (cos²β_b cos β), and
    β = 0 gives z itself.

    >>> undercut_teeth(17), round(undercut_teeth(17, 20, 15.8), 3)
    (17, 18.905)
    """
    if not helix_angle:
        return z
    alpha, beta = math.radians(float(pressure_angle)), math.radians(float(helix_angle))
    return z * math.sin(_transverse(alpha, beta)) ** 2 / (math.cos(beta) * math.sin(alpha) ** 2)


def balanced_shifts(z1: int, z2: int, kind: str = "external", pressure_angle=20, helix_angle=0) -> tuple:
    """Profile shifts (x_1, x_2) against undercut, balanced between the wheels (module notes).

    ``helix_angle`` (degrees) takes the undercut limit of the transverse
    section (:func:`undercut_teeth`).

    >>> balanced_shifts(10, 40)
    (21/50, -21/50)
    >>> balanced_shifts(10, 12)
    (21/50, 3/10)
    >>> balanced_shifts(20, 40)
    (0, 0)
    """
    if helix_angle:
        z1, z2 = undercut_teeth(z1, pressure_angle, helix_angle), undercut_teeth(z2, pressure_angle, helix_angle)
    if kind.startswith("bevel"):
        d1 = math.atan2(z1, z2)
        z1, z2 = z1 / math.cos(d1), z2 / math.sin(d1)
    need1, need2 = _up(min_shift(z1, pressure_angle)), _up(min_shift(z2, pressure_angle))
    if kind == "internal":  # the ring takes the pinion's shift: x_2 − x_1 = 0 keeps α_w = α (KHK's sign for rings)
        x = max(need1, sympy.Integer(0))
        return x, x
    if need1 <= 0 and need2 <= 0:
        return sympy.Integer(0), sympy.Integer(0)
    small, other = (need1, need2) if need1 >= need2 else (need2, need1)
    if -small >= other:
        pair = (small, -small)
    else:
        pair = (small, other)
    return pair if need1 >= need2 else pair[::-1]


@dataclass(frozen=True)
class Mesh:
    """The geometry of one mesh: wheel 1 drives wheel 2.  Lengths in mm, angles in degrees.

    ``d``, ``d_a``, ``d_f`` and ``x`` are exact (pairs, wheel 1 then 2);
    ``d_b``, ``a_w``, ``alpha_w`` and ``contact_ratio`` are floats.  ``a`` is
    the reference centre distance (exact); ``cone_angles`` only for bevel
    meshes; ``problems`` lists undercut, contact-ratio and interference
    findings, empty when the mesh is sound.  A helical mesh
    (``helix_angle`` β > 0) has float diameters and centre distance, its
    ``module`` is the normal module m_n and ``alpha_w`` the transverse
    working pressure angle α_wt.
    """

    kind: str
    z: tuple
    module: sympy.Rational
    pressure_angle: sympy.Rational
    x: tuple
    d: tuple
    d_a: tuple
    d_f: tuple
    d_b: tuple
    a: sympy.Rational
    a_w: float
    alpha_w: float
    contact_ratio: float
    cone_angles: tuple | None = None
    problems: tuple = ()
    helix_angle: sympy.Rational = sympy.Integer(0)

    @property
    def ratio(self) -> sympy.Rational:
        """u = z_2 / z_1."""
        return sympy.Rational(self.z[1], self.z[0])

    @property
    def transverse_pressure_angle(self) -> float:
        """α_t = atan(tan α_n / cos β) in degrees (α itself for a spur mesh)."""
        if not self.helix_angle:
            return float(self.pressure_angle)
        alpha, beta = math.radians(float(self.pressure_angle)), math.radians(float(self.helix_angle))
        return math.degrees(_transverse(alpha, beta))

    @property
    def base_helix_angle(self) -> float:
        """β_b = asin(sin β cos α_n) in degrees."""
        alpha, beta = math.radians(float(self.pressure_angle)), math.radians(float(self.helix_angle))
        return math.degrees(math.asin(math.sin(beta) * math.cos(alpha)))

    def overlap_ratio(self, face_width) -> float:
        """ε_β = b sin β / (π m_n) for a face width b in mm (0 for a spur mesh).

        >>> g = mesh_geometry(17, 103, 8, helix_angle=sympy.Rational(158, 10), shifts=(0, 0))
        >>> round(g.overlap_ratio(100), 3)
        1.083
        """
        return float(face_width) * math.sin(math.radians(float(self.helix_angle))) / (math.pi * float(self.module))

    def to_dict(self) -> dict:
        """The mesh as JSON: exact values as strings, floats as numbers."""
        out = {"kind": self.kind, "z": list(self.z), "module_mm": exact_str(self.module),
               "pressure_angle_deg": exact_str(self.pressure_angle), "x": [exact_str(v) for v in self.x],
               "d_mm": [exact_str(v) for v in self.d], "d_a_mm": [exact_str(v) for v in self.d_a],
               "d_f_mm": [exact_str(v) for v in self.d_f], "d_b_mm": list(self.d_b), "a_mm": exact_str(self.a),
               "a_w_mm": self.a_w, "alpha_w_deg": self.alpha_w, "contact_ratio": self.contact_ratio,
               "problems": list(self.problems)}
        if self.cone_angles is not None:
            out["cone_angles_deg"] = list(self.cone_angles)
        if self.helix_angle:
            out.update({"helix_angle_deg": exact_str(self.helix_angle), "base_helix_angle_deg": self.base_helix_angle,
                        "transverse_pressure_angle_deg": self.transverse_pressure_angle})
        return out


def mesh_geometry(z1: int, z2: int, module, *, kind: str = "external", pressure_angle=20, shifts=None,
                  min_contact: float = MIN_CONTACT, helix_angle=0, tip_shortening: bool = True) -> Mesh:
    """The geometry of the mesh z_1 → z_2 (module notes): shifts, diameters, a_w, α_w, ε_α, findings.

    Parameters
    ----------
    z1, z2 : int
        Teeth of the driving and the driven wheel (for ``"internal"`` z_2 is the ring).
    module : number
        m in mm (exact).
    kind : {"external", "internal", "bevel", "bevel+"}, optional (default "external")
    pressure_angle : number, optional (default 20)
        α in degrees.
    shifts : (x_1, x_2), optional
        Profile shifts; default :func:`balanced_shifts`.
    min_contact : float, optional (default 1.2)
        The least ε_α; below it the mesh is flagged.
    helix_angle : number, optional (default 0)
        β in degrees (exact); above 0 an external helical pair, worked in the transverse section.
    tip_shortening : bool, optional (default True)
        Shorten the tips of a V-plus pair by k m to keep the standard clearance; False keeps
        d_a = d + 2 m (h_a* + x) (as ISO/TR 6336-30 Example 1 does).

    Examples
    --------
    >>> g = mesh_geometry(12, 24, 3, shifts=(sympy.Rational(3, 5), sympy.Rational(9, 25)))
    >>> [round(float(v), 2) for v in g.d_a], round(g.a_w, 3), round(g.alpha_w, 3), round(g.contact_ratio, 3)
    ([44.84, 79.4], 56.5, 26.089, 1.202)
    >>> h = mesh_geometry(17, 103, 8, helix_angle=sympy.Rational(158, 10), shifts=(sympy.Rational("0.14522"), 0))
    >>> round(h.a_w, 2), round(h.alpha_w, 3), round(h.transverse_pressure_angle, 3), round(h.contact_ratio, 2)
    (500.0, 21.066, 20.72, 1.55)
    """
    m, alpha_deg, beta_deg = sympy.Rational(module), sympy.Rational(pressure_angle), sympy.Rational(helix_angle)
    if m <= 0 or not 0 < alpha_deg < 45:
        raise InputError(f"the module must be positive and the pressure angle in (0, 45) degrees, got {m}, {alpha_deg}")
    if not 0 <= beta_deg < 45 or (beta_deg and kind != "external"):
        raise InputError(f"the helix angle must lie in [0, 45) degrees, and only external meshes are helical here, "
                         f"got {beta_deg} for a {kind} mesh")
    if kind == "internal" and z2 <= z1:
        raise InputError(f"an internal mesh needs a ring with more teeth than its pinion, got {z1} and {z2}")
    alpha = math.radians(float(alpha_deg))
    x1, x2 = (balanced_shifts(z1, z2, kind, alpha_deg, beta_deg) if shifts is None
              else tuple(sympy.Rational(v) for v in shifts))
    if beta_deg:
        return _helical(z1, z2, m, alpha_deg, beta_deg, (x1, x2), min_contact, tip_shortening)
    bevel = kind.startswith("bevel")
    cone = None
    zv1, zv2 = z1, z2
    if bevel:
        d1 = math.degrees(math.atan2(z1, z2))
        cone = (d1, 90 - d1)
        zv1, zv2 = z1 / math.cos(math.radians(d1)), z2 / math.cos(math.radians(90 - d1))
    inner = kind == "internal"
    d = (m * z1, m * z2)
    a = m * (z2 - z1) / 2 if inner else m * (z1 + z2) / 2
    shift_sum, teeth = (x2 - x1, z2 - z1) if inner else (x1 + x2, zv1 + zv2)
    working = involute(alpha) + 2 * math.tan(alpha) * float(shift_sum) / teeth
    if working <= 0:
        raise InputError(f"the shifts {exact_str(x1)}, {exact_str(x2)} leave no working pressure angle for z = {z1}/{z2}")
    alpha_w = inverse_involute(working)
    a_ref = float(m) * (zv2 - zv1) / 2 if inner else float(m) * (zv1 + zv2) / 2
    a_w = a_ref * math.cos(alpha) / math.cos(alpha_w)
    if inner:
        d_a = (d[0] + 2 * m * (HA + x1), d[1] - 2 * m * (HA - x2))
        d_f = (d[0] - 2 * m * (HF - x1), d[1] + 2 * m * (HF + x2))
    elif bevel:  # the outer end of the cones: addendum and dedendum projected by cos δ
        cos = tuple(math.cos(math.radians(c)) for c in cone)
        d_a = tuple(float(dd) + 2 * float(m * (HA + x)) * c for dd, x, c in zip(d, (x1, x2), cos))
        d_f = tuple(float(dd) - 2 * float(m * (HF - x)) * c for dd, x, c in zip(d, (x1, x2), cos))
    else:
        y = sympy.Rational(a_w - a_ref).limit_denominator(10**6) / m if shift_sum else sympy.Integer(0)
        k = sympy.Rational(round(float(max(shift_sum - y, 0)), 4)).limit_denominator(10**4) \
            if shift_sum and tip_shortening else 0
        d_a = tuple(dd + 2 * m * (HA + x - k) for dd, x in zip(d, (x1, x2)))
        d_f = tuple(dd - 2 * m * (HF - x) for dd, x in zip(d, (x1, x2)))
    r_b = tuple(float(m) * zv * math.cos(alpha) / 2 for zv in (zv1, zv2))
    if bevel:  # the virtual spur pair z_v (Tredgold): tip radii m z_v / 2 + m (h_a* + x)
        r_a = tuple(float(m) * (zv / 2 + HA + x) for zv, x in ((zv1, x1), (zv2, x2)))
    else:
        r_a = tuple(float(da) / 2 for da in d_a)
    reach1, reach2 = (math.sqrt(max(ra**2 - rb**2, 0.0)) for ra, rb in zip(r_a, r_b))
    line = a_w * math.sin(alpha_w)
    pitch = math.pi * float(m) * math.cos(alpha)
    eps = (reach1 - reach2 + line) / pitch if inner else (reach1 + reach2 - line) / pitch
    problems = []
    for z, zv, x in ((z1, zv1, x1), (z2, zv2, x2)):
        if not (inner and z == z2) and float(x) < min_shift(zv, alpha_deg) - 1e-9:
            problems.append(f"z = {z} undercuts: x = {exact_str(x)} < x_min = {min_shift(zv, alpha_deg):.3f} "
                            f"(z_min = {undercut_limit(alpha_deg):.1f})")
    if eps < min_contact:
        problems.append(f"contact ratio {eps:.3f} < {min_contact}")
    if inner:
        problems += _internal_interference(z1, z2, r_a, r_b, a_w, alpha_w, line)
    return Mesh(kind, (z1, z2), m, alpha_deg, (x1, x2), d, d_a, d_f, tuple(2 * rb for rb in r_b), a, a_w,
                math.degrees(alpha_w), eps, cone, tuple(problems))


@functools.lru_cache(maxsize=1024, typed=True)
def cached_mesh_geometry(z1: int, z2: int, module, kind: str = "external", pressure_angle=20,
                         min_contact: float = MIN_CONTACT) -> Mesh:
    """:func:`mesh_geometry` with the balanced shifts, remembered: the module searches of
    :mod:`synthesis.gears.table` and :mod:`synthesis.gears.strength` ask for the same meshes again
    (a :class:`Mesh` is frozen, so one value serves every caller; arguments of other types are other keys).

    >>> cached_mesh_geometry(12, 24, 3) is cached_mesh_geometry(12, 24, 3) == mesh_geometry(12, 24, 3)
    True
    """
    return mesh_geometry(z1, z2, module, kind=kind, pressure_angle=pressure_angle, min_contact=min_contact)


def _helical(z1, z2, m, alpha_deg, beta_deg, shifts, min_contact, tip_shortening) -> Mesh:
    """An external helical pair in its transverse section (module notes, ISO 21771); floats throughout."""
    alpha, beta = math.radians(float(alpha_deg)), math.radians(float(beta_deg))
    m_n = float(m)
    m_t = m_n / math.cos(beta)
    alpha_t = _transverse(alpha, beta)
    x = tuple(float(v) for v in shifts)
    working = involute(alpha_t) + 2 * math.tan(alpha) * (x[0] + x[1]) / (z1 + z2)
    if working <= 0:
        raise InputError(f"the shifts {x} leave no working pressure angle for z = {z1}/{z2}")
    alpha_wt = inverse_involute(working)
    d = (m_t * z1, m_t * z2)
    a = (d[0] + d[1]) / 2
    a_w = a * math.cos(alpha_t) / math.cos(alpha_wt)
    k = max(x[0] + x[1] - (a_w - a) / m_n, 0.0) if tip_shortening else 0.0
    d_a = tuple(dd + 2 * m_n * (float(HA) + xx - k) for dd, xx in zip(d, x))
    d_f = tuple(dd - 2 * m_n * (float(HF) - xx) for dd, xx in zip(d, x))
    d_b = tuple(dd * math.cos(alpha_t) for dd in d)
    reach = sum(math.sqrt(max((da / 2) ** 2 - (db / 2) ** 2, 0.0)) for da, db in zip(d_a, d_b))
    eps = (reach - a_w * math.sin(alpha_wt)) / (math.pi * m_t * math.cos(alpha_t))
    problems = []
    for z, xx in zip((z1, z2), shifts):
        need = min_shift(undercut_teeth(z, alpha_deg, beta_deg), alpha_deg)
        if float(xx) < need - 1e-9:
            problems.append(f"z = {z} undercuts: x = {exact_str(xx)} < x_min = {need:.3f} "
                            f"(z_min = {2 * math.cos(beta) / math.sin(alpha_t) ** 2:.1f} at β = {exact_str(beta_deg)}°)")
    if eps < min_contact:
        problems.append(f"contact ratio {eps:.3f} < {min_contact}")
    return Mesh("external", (z1, z2), m, alpha_deg, tuple(shifts), d, d_a, d_f, d_b, a, a_w, math.degrees(alpha_wt),
                eps, None, tuple(problems), beta_deg)


def _internal_interference(z1, z2, r_a, r_b, a_w, alpha_w, line) -> list[str]:
    """Involute (tip) and trochoid interference of an internal mesh (KHK's conditions)."""
    out = []
    if math.sqrt(max(r_a[1] ** 2 - r_b[1] ** 2, 0.0)) < line:
        out.append("involute interference: the ring's tip meets the pinion inside its base circle")
    alpha_a1, alpha_a2 = math.acos(min(1.0, r_b[0] / r_a[0])), math.acos(min(1.0, r_b[1] / r_a[1]))
    c1 = (r_a[1] ** 2 - r_a[0] ** 2 - a_w**2) / (2 * a_w * r_a[0])
    c2 = (a_w**2 + r_a[1] ** 2 - r_a[0] ** 2) / (2 * a_w * r_a[1])
    if abs(c1) <= 1 and abs(c2) <= 1:
        theta1 = math.acos(c1) + involute(alpha_a1) - involute(alpha_w)
        theta2 = math.acos(c2)
        if theta1 * z1 / z2 + involute(alpha_w) - involute(alpha_a2) - theta2 < 0:
            out.append("trochoid interference: the pinion's tip cuts the ring's tooth")
    return out
