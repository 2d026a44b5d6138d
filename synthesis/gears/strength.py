"""Load capacity of spur and helical meshes after the structure of ISO 6336-2/-3 (method B), each simplification stated.

**The torque of a mesh** (DESIGN.md §12).  Drive j's torque lies in
[0, ξ̂_j] over the whole required domain, bias λμ_j included (Eq. 25 sizes
ξ̂ for ξ = ξ_particular + λμ), so the driving wheel of the line's i-th mesh
carries at most T_i = ξ̂_j Π_{l<i} z_q,l / z_p,l: the rating times the
ratios of the meshes before it, in the walk order from the motor
(:func:`mesh_torques`).  An idler body passes its tooth force on, so the
same product runs through compound and simple idlers.  Friction losses
are neglected (they would only lower the torque downstream).

**Contact (ISO 6336-2).**  σ_H = Z_H Z_E Z_ε Z_β √(F_t (u ± 1) / (d_1 b u)) ·
√(K_A K_v K_Hβ K_Hα), with F_t = 2000 T_1 / d_1 (N; T in N m, d in mm),
Z_H = √(2 cos β_b cos α_wt / (cos²α_t sin α_wt)), Z_E = √(1 / (π((1 − ν_1²)/E_1 +
(1 − ν_2²)/E_2))), Z_ε = √((4 − ε_α)/3) (spur), √((4 − ε_α)(1 − ε_β)/3 +
ε_β/ε_α) (ε_β < 1), √(1/ε_α) (ε_β >= 1), Z_β = 1/√cos β; S_H = σ_Hlim / σ_H.
A spur mesh has β = β_b = 0, α_t = α, so these are the spur forms.
**Bending (ISO 6336-3).**  σ_F = F_t / (b m_n) · Y_Fa Y_Sa Y_ε Y_β · K_A K_v K_Fβ
K_Fα, with the form and stress-correction factors for load at the tip
(:func:`form_factors`, the 30° tangent of method B for a rack of the ISO 53
profile A: h_fP = 1.25 m, ρ_fP = 0.38 m, unless ``rack`` says otherwise) on the
virtual spur gear z_n = z / (cos²β_b cos β), d_an = d_n + d_a − d,
Y_ε = 0.25 + 0.75 / ε_αn (ε_αn = ε_α / cos²β_b) and Y_β = 1 − ε_β β/120°
(ε_β at most 1, β at most 30°, Y_β >= 0.75); S_F = σ_Flim Y_ST / σ_F.
``bending="single-contact"`` takes instead ISO 6336-3:2019 method B as we read
it: Y_F and Y_S for load at the outer point of single contact of the virtual
gear, f_ε in Y_F (:func:`single_contact_factors`), no Y_ε, and
Y_β = (1 − ε_β β/120°) / cos³β.  This is the path ISO/TR 6336-30:2022
Example 1 is reproduced with (tests/test_iso_tr_6336_30.py); for that
helical pair the default load-at-tip path gives σ_F about 20 % and 12 %
higher.  :func:`face_load_factor` computes K_Hβ by ISO 6336-1:2019 method C
(with :func:`mesh_stiffness`) when the shaft and the helix tolerances are
known, and :func:`dynamic_factor` K_v by method B below resonance when the
pitch and profile deviations are; the sizing keeps the constant K_Hβ and
the simplified K_v below.

Simplifications, each deliberate:

* Z_B = Z_D = 1 (single-pair contact factors; for ε_β >= 1 ISO 6336-2:2019
  sets them to √f_ZCa, which is 1 when the load distribution is verified
  and up to √1.2 without tip relief);
* life, lubricant, roughness, speed, size and work-hardening factors all 1
  (Z_NT, Z_L, Z_v, Z_R, Z_W, Z_X, Y_NT, Y_δrelT, Y_RrelT, Y_X): the
  safety factors are against the endurance limits of the material table;
* K_A = 1.25 by default (uniform motor, light shocks), given by the caller;
* K_v = 1 + (K_1/(K_A F_t/b) + K_2) (z_1 v/100) √(u²/(1+u²)) with
  K_1 = 26.8, K_2 = 0.0193 (spur, accuracy grade 7, K_A F_t/b at least
  100 N/mm) — the simplified form of ISO 6336-1 as we read it; helical
  meshes with ε_β >= 1 take the helical row K_1 = 23.9, K_2 = 0.0087, and
  K_v − ε_β (K_v,spur − K_v,helical) below; v, the pitch-line speed, is 0
  (K_v = 1) when no motor speed is given; the caller may give K_v;
* K_Hβ = 1.15 by default (a constant: stiff, adjusted gearhead), K_Fβ =
  K_Hβ^N_F with N_F = (b/h)² / (1 + b/h + (b/h)²) (ISO 6336-3), h = (1 +
  h_fP*) m = 2.25 m for the ISO 53 rack;
* K_Hβ of :func:`face_load_factor`: no helix modification, contact pattern
  not verified, f_ma at average quality control, a solid pinion on a
  shaft of one diameter, single helical or spur (B* = 1);
* K_v of :func:`dynamic_factor`: subcritical range only (N <= N_S), solid
  blanks, the running-in relief C_ay when no tip relief is given;
* K_Hα = K_Fα = 1 (accuracy grade 7 or better at full load; for ISO/TR
  6336-30 Example 1 method B gives below 1, that is 1);
* helical meshes are external; their face width is b for both wheels;
* bevel meshes are rated as their virtual spur pair (z_v = z / cos δ),
  internal meshes with u − 1 in place of u + 1 and the pinion's factors.

**Sizing** (:func:`size_mesh`): the smallest module of :data:`MODULES`
and the narrowest face width b = c·m, c in [b/m min, b/m max] (default
6 … 12, whole numbers), with S_F ≥ S_F,min and S_H ≥ S_H,min (defaults
1.4 and 1.0); a wheel is a solid steel disc of its pitch diameter and face
width for its mass and inertia (:func:`wheel_inertia`).

References
----------
.. [1] ISO 6336-1:2019, -2:2019, -3:2019 (and the 1996 edition's Y_Fa,
   Y_Sa, Y_ε for load at the tooth tip), Calculation of load capacity of
   spur and helical gears.
.. [2] ISO 54:1996, modules for cylindrical gears (series I).
.. [3] ISO 6336-5:2016, strength and quality of materials (the order of
   magnitude of the steel values in :data:`MATERIALS`).
.. [4] ISO/TR 6336-30:2022, calculation examples, Example 1 (Table 4):
   σ_H0, σ_H, σ_F0, σ_F of a case-carburized helical pair.

See Also
--------
synthesis.gears.geometry : the mesh geometry rated here.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import sympy

from ..io import InputError, exact_str
from .geometry import HF, Mesh, cached_mesh_geometry, involute, mesh_geometry

__all__ = ["Material", "MATERIALS", "MODULES", "Rating", "FaceLoad", "form_factors", "single_contact_factors",
           "mesh_rating", "mesh_stiffness", "dynamic_factor", "face_load_factor", "size_mesh", "mesh_torques",
           "wheel_inertia", "K_A", "K_HBETA", "S_F_MIN", "S_H_MIN"]


@dataclass(frozen=True)
class Material:
    """A gear material: endurance limits σ_Flim, σ_Hlim (MPa), E (MPa), ν, density (kg/m³), Y_ST."""

    name: str
    sigma_flim: float
    sigma_hlim: float
    E: float
    nu: float
    density: float
    y_st: float = 2.0


#: Indicative endurance limits (ISO 6336-5 quality MQ order of magnitude; POM after VDI 2736-style data).
#: Check them against the supplier's data before a drawing is released.
MATERIALS = {
    "42CrMo4": Material("42CrMo4 through-hardened", 320.0, 750.0, 206000.0, 0.3, 7850.0),
    "18CrNiMo7-6": Material("18CrNiMo7-6 case-hardened", 500.0, 1500.0, 206000.0, 0.3, 7850.0),
    "C45": Material("C45 normalised", 220.0, 550.0, 206000.0, 0.3, 7850.0),
    "POM": Material("POM (acetal)", 40.0, 50.0, 2800.0, 0.35, 1410.0, y_st=1.0),
}
#: ISO 54 series I modules (mm), extended below 1 mm by DIN 780's 0.5, 0.6, 0.8.
MODULES = tuple(sympy.Rational(m) for m in ("0.5", "0.6", "0.8", "1", "1.25", "1.5", "2", "2.5", "3", "4", "5",
                                            "6", "8", "10", "12", "16", "20", "25", "32", "40", "50"))
#: Default application and face load factors, and least safety factors.
K_A, K_HBETA, S_F_MIN, S_H_MIN = 1.25, 1.15, 1.4, 1.0
#: The rack of ISO 53 profile A in modules: root radius and dedendum.
RHO_FP = 0.38


def _root_section(z: float, x: float, alpha: float, h_fp: float, rho_fp: float) -> tuple:
    """(θ, G, s_Fn/m, ρ_F/m) of the 30° tangent section, ISO 6336-3 method B, for a rack of h_fP*, ρ_fP*."""
    E = math.pi / 4 - h_fp * math.tan(alpha) - (1 - math.sin(alpha)) * rho_fp / math.cos(alpha)
    G = rho_fp - h_fp + x
    H = 2 / z * (math.pi / 2 - E) - math.pi / 3
    theta = math.pi / 6
    for _ in range(100):
        new = 2 * G / z * math.tan(theta) - H
        if abs(new - theta) < 1e-14:
            break
        theta = new
    s_fn = z * math.sin(math.pi / 3 - theta) + math.sqrt(3) * (G / math.cos(theta) - rho_fp)
    rho_f = rho_fp + 2 * G**2 / (math.cos(theta) * (z * math.cos(theta) ** 2 - 2 * G))
    return theta, G, s_fn, rho_f


def _load_point_factors(z, x, alpha, d_over_m, alpha_load, section, rho_fp) -> tuple[float, float]:
    """(6 h_F cos α_F / (s_Fn² cos α), Y_S) for the load applied at diameter ``d_over_m`` (modules), angle α_load."""
    theta, G, s_fn, rho_f = section
    gamma = (math.pi / 2 + 2 * x * math.tan(alpha)) / z + involute(alpha) - involute(alpha_load)
    alpha_f = alpha_load - gamma
    h_f = 0.5 * ((math.cos(gamma) - math.sin(gamma) * math.tan(alpha_f)) * d_over_m
                 - z * math.cos(math.pi / 3 - theta) - G / math.cos(theta) + rho_fp)
    y_f = 6 * h_f * math.cos(alpha_f) / (s_fn**2 * math.cos(alpha))
    L, q = s_fn / h_f, s_fn / (2 * rho_f)
    y_s = (1.2 + 0.13 * L) * q ** (1 / (1.21 + 2.3 / L))
    return y_f, y_s


def form_factors(z: float, x: float, d_a_over_m: float, pressure_angle: float = 20.0, *, h_fp=HF,
                 rho_fp: float = RHO_FP) -> tuple[float, float]:
    """(Y_Fa, Y_Sa) for load at the tooth tip: ISO 6336-3 method B, the 30° tangent, rack of ISO 53 profile A.

    z may be a virtual number of teeth; ``d_a_over_m`` is the tip diameter in
    modules; ``h_fp`` and ``rho_fp`` are the rack's dedendum and root radius in
    modules (default 1.25, 0.38).

    >>> [round(v, 2) for v in form_factors(20, 0.0, 22.0)]
    [2.8, 1.55]
    """
    alpha = math.radians(pressure_angle)
    section = _root_section(z, x, alpha, float(h_fp), rho_fp)
    alpha_an = math.acos(z * math.cos(alpha) / d_a_over_m)
    return _load_point_factors(z, x, alpha, d_a_over_m, alpha_an, section, rho_fp)


def single_contact_factors(z: float, x: float, d_a_over_m: float, eps_alpha_n: float, eps_beta: float = 0.0,
                           pressure_angle: float = 20.0, *, h_fp=HF, rho_fp: float = RHO_FP) -> tuple[float, float]:
    """(Y_F, Y_S) of ISO 6336-3:2019 method B: load at the outer point of single contact, f_ε included.

    On the virtual spur gear z (= z_n) with tip d_an / m_n = ``d_a_over_m``:
    the load acts at d_en = 2 √((√(r_an² − r_bn²) − (ε_αn − 1) π m_n cos α_n)²
    + r_bn²); h_Fe and α_Fen follow as for the tip load, and
    Y_F = 6 (h_Fe/m_n) cos α_Fen / ((s_Fn/m_n)² cos α_n) · f_ε with
    f_ε = √(1 − ε_β + ε_β/ε_αn) (ε_αn < 2) or √((1 − ε_β)/2 + ε_β/ε_αn)
    (ε_αn ≥ 2), ε_β at most 1 (as we read the 2019 edition); Y_S of the same
    section and load point.

    >>> [round(v, 3) for v in single_contact_factors(20, 0.0, 22.0, 1.635)]
    [1.594, 1.816]
    """
    alpha = math.radians(pressure_angle)
    section = _root_section(z, x, alpha, float(h_fp), rho_fp)
    r_bn, r_an = z * math.cos(alpha) / 2, d_a_over_m / 2
    reach = math.sqrt(r_an**2 - r_bn**2) - (eps_alpha_n - 1) * math.pi * math.cos(alpha)
    d_en = 2 * math.sqrt(reach**2 + r_bn**2)
    y_f, y_s = _load_point_factors(z, x, alpha, d_en, math.acos(2 * r_bn / d_en), section, rho_fp)
    eb = min(eps_beta, 1.0)
    f_eps = math.sqrt((1 - eb if eps_alpha_n < 2 else (1 - eb) / 2) + eb / eps_alpha_n)
    return y_f * f_eps, y_s


@dataclass(frozen=True)
class Rating:
    """The load capacity of one mesh: stresses (MPa), safety factors, the factors used, torque (N m), b (mm)."""

    mesh: Mesh
    torque: float
    face_width: sympy.Rational
    sigma_h: float
    sigma_f: tuple
    s_h: float
    s_f: tuple
    factors: dict
    materials: tuple

    @property
    def safety(self) -> float:
        """The least of S_F (both wheels) and S_H."""
        return min(self.s_h, *self.s_f)

    def masses(self) -> tuple:
        """The two wheels' masses in kg (solid discs of the pitch diameter)."""
        return tuple(wheel_inertia(d, self.face_width, m.density)[0] for d, m in zip(self.mesh.d, self.materials))

    def to_dict(self) -> dict:
        return {**self.mesh.to_dict(), "b_mm": exact_str(self.face_width), "torque_Nm": self.torque,
                "sigma_H_MPa": self.sigma_h, "sigma_F_MPa": list(self.sigma_f), "S_H": self.s_h, "S_F": list(self.s_f),
                "mass_kg": list(self.masses()), "materials": [m.name for m in self.materials], "factors": self.factors}


def _virtual(mesh: Mesh) -> tuple:
    """The teeth and tip diameters (in modules) of the spur pair a mesh is rated as."""
    if mesh.helix_angle:  # z_n = z / (cos²β_b cos β), d_an = d_n + d_a − d (ISO 6336-3)
        k = math.cos(math.radians(mesh.base_helix_angle)) ** 2 * math.cos(math.radians(float(mesh.helix_angle)))
        zn = tuple(z / k for z in mesh.z)
        return zn, tuple(n + (float(da) - float(d)) / float(mesh.module) for n, da, d in zip(zn, mesh.d_a, mesh.d))
    if mesh.cone_angles is None:
        return mesh.z, tuple(float(d / mesh.module) for d in mesh.d_a)
    zv = tuple(z / math.cos(math.radians(c)) for z, c in zip(mesh.z, mesh.cone_angles))
    return zv, tuple(z + 2 * (1 + float(x)) for z, x in zip(zv, mesh.x))


def _dynamic_factor(line_load: float, z1: int, v: float, u: float, eps_beta: float) -> float:
    """K_v, the simplified form of ISO 6336-1 at accuracy grade 7 (module notes): spur row, helical row at ε_β >= 1."""
    load = max(line_load, 100.0)

    def row(k_1, k_2):
        return 1 + (k_1 / load + k_2) * (z1 * v / 100) * math.sqrt(u**2 / (1 + u**2))

    spur = row(26.8, 0.0193)
    if not eps_beta:
        return spur
    helical = row(23.9, 0.0087)
    return helical if eps_beta >= 1 else spur - eps_beta * (spur - helical)


def _contact_ratio_factor(eps_alpha: float, eps_beta: float) -> float:
    """Z_ε of ISO 6336-2: √((4 − ε_α)/3) spur, √((4 − ε_α)(1 − ε_β)/3 + ε_β/ε_α) for ε_β < 1, √(1/ε_α) beyond."""
    if not eps_beta:
        return math.sqrt((4 - eps_alpha) / 3)
    if eps_beta < 1:
        return math.sqrt((4 - eps_alpha) / 3 * (1 - eps_beta) + eps_beta / eps_alpha)
    return math.sqrt(1 / eps_alpha)


def mesh_rating(mesh: Mesh, torque: float, face_width, *, materials=("42CrMo4", "42CrMo4"), motor_speed: float = 0.0,
                k_a: float = K_A, k_hbeta: float = K_HBETA, k_v: float | None = None, bending: str = "tip",
                rack=(HF, RHO_FP), root_shifts=None) -> Rating:
    """σ_H, σ_F and the safety factors of a mesh whose driving wheel carries ``torque`` N m (module notes).

    Parameters
    ----------
    mesh : Mesh
        Its geometry (spur, helical, internal or bevel).
    torque : float
        The driving wheel's torque T_1 in N m.
    face_width : number
        b in mm.
    materials : (str or Material, str or Material), optional (default 42CrMo4 on both)
    motor_speed : float, optional (default 0)
        The driving wheel's speed in rad/s (for K_v; 0 gives K_v = 1).
    k_a, k_hbeta : float, optional (default 1.25, 1.15)
        K_A and K_Hβ, given by the caller (:func:`face_load_factor` computes K_Hβ by method C).
    k_v : float, optional
        K_v given; default the simplified form of the module notes.
    bending : {"tip", "single-contact"}, optional (default "tip")
        Y_Fa Y_Sa Y_ε for load at the tip (ISO 6336-3:1996), or Y_F Y_S at the outer point of
        single contact with the 2019 helix factor (ISO 6336-3:2019); see the module notes.
    rack : (h_fP*, ρ_fP*), optional (default (1.25, 0.38))
        The tool's basic rack in modules, for the root and K_Fβ's tooth depth.
    root_shifts : (x_1, x_2), optional
        The shifts the roots are generated with (e.g. the generating x_E that include the
        thickness allowances); default ``mesh.x``.

    Examples
    --------
    >>> g = mesh_geometry(20, 40, 2)
    >>> r = mesh_rating(g, 20.0, 20)
    >>> round(r.sigma_h, 1), [round(s, 1) for s in r.sigma_f]
    (690.2, [107.4, 99.2])
    """
    mats = tuple(MATERIALS[m] if isinstance(m, str) else m for m in materials)
    b, m = float(face_width), float(mesh.module)
    if b <= 0 or torque < 0:
        raise InputError(f"the face width must be positive and the torque not negative, got {b}, {torque}")
    if bending not in ("tip", "single-contact"):
        raise InputError(f"bending must be 'tip' or 'single-contact', got {bending!r}")
    (z1, z2), tips = _virtual(mesh)
    helical = bool(mesh.helix_angle)
    alpha_w, alpha_t = math.radians(mesh.alpha_w), math.radians(mesh.transverse_pressure_angle)
    beta = math.radians(float(mesh.helix_angle))
    cos_bb = math.cos(math.radians(mesh.base_helix_angle))
    d1 = float(mesh.d[0]) if helical else m * z1
    u = mesh.z[1] / mesh.z[0] if helical else z2 / z1
    f_t = 2000 * torque / float(mesh.d[0])
    v = motor_speed * float(mesh.d[0]) / 2000
    eps, eps_b = mesh.contact_ratio, mesh.overlap_ratio(b)
    if k_v is None:
        k_v = _dynamic_factor(k_a * f_t / b, mesh.z[0], v, u, eps_b)
    h = (1 + float(rack[0])) * m
    n_f = (b / h) ** 2 / (1 + b / h + (b / h) ** 2)
    k_fbeta = k_hbeta**n_f
    z_h = math.sqrt(2 * cos_bb * math.cos(alpha_w) / (math.cos(alpha_t) ** 2 * math.sin(alpha_w)))
    z_e = math.sqrt(1 / (math.pi * sum((1 - mat.nu**2) / mat.E for mat in mats)))
    z_eps, z_beta = _contact_ratio_factor(eps, eps_b), 1 / math.sqrt(math.cos(beta))
    inner = mesh.kind == "internal"
    sigma_h = z_h * z_e * z_eps * z_beta * math.sqrt(f_t / (d1 * b) * ((u - 1) if inner else (u + 1)) / u) \
        * math.sqrt(k_a * k_v * k_hbeta)
    shifts = mesh.x if root_shifts is None else root_shifts
    wheels = [(z1, float(shifts[0]), tips[0])] + ([] if inner else [(z2, float(shifts[1]), tips[1])])
    eps_n, slope = eps / cos_bb**2, min(eps_b, 1.0) * min(float(mesh.helix_angle), 30.0) / 120
    rack_kw = {"h_fp": rack[0], "rho_fp": float(rack[1])}
    if bending == "tip":
        yf = [form_factors(z, x, tip, float(mesh.pressure_angle), **rack_kw) for z, x, tip in wheels]
        y_eps, y_beta = 0.25 + 0.75 / eps_n, max(1 - slope, 0.75)
    else:
        yf = [single_contact_factors(z, x, tip, eps_n, eps_b, float(mesh.pressure_angle), **rack_kw)
              for z, x, tip in wheels]
        y_eps, y_beta = 1.0, (1 - slope) / math.cos(beta) ** 3
    sigma_f = tuple(f_t / (b * m) * y_fa * y_sa * y_eps * y_beta * k_a * k_v * k_fbeta for y_fa, y_sa in yf)
    if inner:  # the ring's thick root is not the limit; rate it as the pinion
        sigma_f = (sigma_f[0], sigma_f[0])
    s_f = tuple(mat.sigma_flim * mat.y_st / s if s > 0 else math.inf for mat, s in zip(mats, sigma_f))
    s_h = min(mat.sigma_hlim for mat in mats) / sigma_h if sigma_h > 0 else math.inf
    names = ("Y_Fa", "Y_Sa") if bending == "tip" else ("Y_F", "Y_S")
    factors = {"Z_H": z_h, "Z_E": z_e, "Z_eps": z_eps, names[0]: [f for f, _ in yf], names[1]: [s for _, s in yf],
               "Y_eps": y_eps, "K_A": k_a, "K_v": k_v, "K_Hbeta": k_hbeta, "K_Fbeta": k_fbeta, "K_Halpha": 1.0,
               "F_t_N": f_t}
    if helical or bending != "tip":
        factors.update({"Z_beta": z_beta, "Y_beta": y_beta, "eps_beta": eps_b})
    return Rating(mesh, torque, sympy.Rational(face_width), sigma_h, sigma_f, s_h, s_f, factors, mats)


@dataclass(frozen=True)
class FaceLoad:
    """K_Hβ by ISO 6336-1:2019 method C with its steps: f_sh, f_ma, F_βx, y_β (μm), c_γβ (N/(mm μm))."""

    f_sh: float
    f_ma: float
    F_beta_x: float
    y_beta: float
    c_gamma_beta: float
    k_hbeta: float


def mesh_stiffness(mesh: Mesh, line_load: float, *, materials=("42CrMo4", "42CrMo4"), h_fp=HF) -> tuple:
    """(c', c_γα) in N/(mm μm): single and mesh stiffness after ISO 6336-1:2019 method B, solid blanks, external.

    c'_th = 1/q' with q' = 0.04723 + 0.15551/z_n1 + 0.25791/z_n2 − 0.00635 x_1
    − 0.11654 x_1/z_n1 − 0.00193 x_2 − 0.24188 x_2/z_n2 + 0.00529 x_1² + 0.00182 x_2²
    (z_n = z / cos³β); c' = c'_th C_M C_R C_B cos β (E/E_steel) with C_M = 0.8,
    C_R = 1, C_B = (1 + 0.5 (1.2 − h_fP*)) (1 − 0.02 (20° − α_n)), times
    (``line_load``/100)^0.25 below 100 N/mm; c_γα = c' (0.75 ε_α + 0.25).

    >>> c, c_ga = mesh_stiffness(mesh_geometry(20, 40, 2), 200.0)
    >>> round(c, 2), round(c_ga, 2)
    (12.69, 18.74)
    """
    if mesh.kind != "external":
        raise InputError(f"the mesh stiffness is implemented for external meshes, got {mesh.kind}")
    mats = tuple(MATERIALS[m] if isinstance(m, str) else m for m in materials)
    beta = math.radians(float(mesh.helix_angle))
    (n1, n2), (x1, x2) = (z / math.cos(beta) ** 3 for z in mesh.z), (float(x) for x in mesh.x)
    q = (0.04723 + 0.15551 / n1 + 0.25791 / n2 - 0.00635 * x1 - 0.11654 * x1 / n1 - 0.00193 * x2 - 0.24188 * x2 / n2
         + 0.00529 * x1**2 + 0.00182 * x2**2)
    c_b = (1 + 0.5 * (1.2 - float(h_fp))) * (1 - 0.02 * (20 - float(mesh.pressure_angle)))
    e = 2 * mats[0].E * mats[1].E / (mats[0].E + mats[1].E)
    single = 0.8 * c_b * math.cos(beta) / q * e / 206000.0 * min(1.0, (line_load / 100) ** 0.25)
    return single, single * (0.75 * mesh.contact_ratio + 0.25)


def dynamic_factor(mesh: Mesh, face_width, line_load: float, speed: float, *, f_pb: float, f_falpha: float,
                   tip_relief: float = 0.0, materials=("42CrMo4", "42CrMo4"), case_hardened=(False, False),
                   h_fp=HF) -> float:
    """K_v by ISO 6336-1:2019 method B in the subcritical range, for solid external wheels.

    ``face_width`` b in mm (for ε_γ), ``line_load`` K_A F_t / b (N/mm), ``speed`` the pinion's in rad/s,
    ``f_pb`` and ``f_falpha`` the larger pitch and profile form deviations
    (μm), ``tip_relief`` C_a (μm; 0: the running-in relief C_ay =
    (σ_Hlim/97 − 18.45)²/18 + 1.5 of the softer wheel, as we read it).

    m_red = π/8 (d_m1/d_b1)² d_m1² / (1/ρ_1 + 1/(ρ_2 u²)) with d_m = (d_a + d_f)/2,
    n_E1 = 30000/(π z_1) √(c_γα/m_red) (min⁻¹), N = n_1/n_E1 at most N_S
    (0.85, or 0.5 + 0.35 √(K_A F_t/(100 b)) below 100 N/mm), and
    K_v = 1 + N (C_v1 B_p + C_v2 B_f + C_v3 B_k) with B_p = c' (f_pb − y_α)/(K_A F_t/b),
    B_f = c' (f_fα − y_α)/(K_A F_t/b), B_k = |1 − c' C_a/(K_A F_t/b)|, C_v1 = 0.32,
    C_v2 = 0.34 and C_v3 = 0.23 (ε_γ <= 2) or 0.57/(ε_γ − 0.3) and 0.096/(ε_γ − 1.56);
    y_α the two wheels' mean: 0.075 f up to 3 μm (case-hardened), 160/σ_Hlim f up to
    12800/σ_Hlim (5 < v <= 10 m/s) or 6400/σ_Hlim (v > 10 m/s) through-hardened.
    Above N_S (resonance and beyond) it raises InputError.

    >>> g = mesh_geometry(17, 103, 8, helix_angle=sympy.Rational(158, 10), shifts=(sympy.Rational("0.14522"), 0))
    >>> eh = Material("Eh", 500.0, 1500.0, 206000.0, 0.3, 7830.0)
    >>> round(dynamic_factor(g, 100, 1273.5, 37.7, f_pb=9.0, f_falpha=9.5, tip_relief=70, materials=(eh, eh),
    ...                      case_hardened=(True, True), h_fp=1.4), 4)
    1.003
    """
    mats = tuple(MATERIALS[m] if isinstance(m, str) else m for m in materials)
    c, c_ga = mesh_stiffness(mesh, line_load, materials=mats, h_fp=h_fp)
    u = mesh.z[1] / mesh.z[0]
    d_m = tuple((float(a) + float(f)) / 2 for a, f in zip(mesh.d_a, mesh.d_f))
    m_red = math.pi / 8 * (d_m[0] / mesh.d_b[0]) ** 2 * d_m[0] ** 2 \
        / (1e9 / mats[0].density + 1e9 / (mats[1].density * u**2))
    n = speed * 30 / math.pi / (30000 / (math.pi * mesh.z[0]) * math.sqrt(c_ga / m_red))
    n_s = 0.85 if line_load >= 100 else 0.5 + 0.35 * math.sqrt(line_load / 100)
    if n > n_s:
        raise InputError(f"K_v by method B is implemented below resonance only, N = {n:.3f} > N_S = {n_s:.3f}")
    v = speed * float(mesh.d[0]) / 2000

    def running_in(dev):
        def one(mat, hard):
            if hard:
                return min(0.075 * dev, 3.0, dev)
            cap = math.inf if v <= 5 else (12800 if v <= 10 else 6400) / mat.sigma_hlim
            return min(160 / mat.sigma_hlim * dev, cap, dev)
        return sum(one(mat, hard) for mat, hard in zip(mats, case_hardened)) / 2

    relief = tip_relief or (min(mat.sigma_hlim for mat in mats) / 97 - 18.45) ** 2 / 18 + 1.5
    b_p, b_f = (c * (dev - running_in(dev)) / line_load for dev in (f_pb, f_falpha))
    b_k = abs(1 - c * relief / line_load)
    eps_g = mesh.contact_ratio + mesh.overlap_ratio(face_width)
    c_v2, c_v3 = (0.34, 0.23) if eps_g <= 2 else (0.57 / (eps_g - 0.3), 0.096 / (eps_g - 1.56))
    return 1 + n * (0.32 * b_p + c_v2 * b_f + c_v3 * b_k)


def _running_in(f_beta_x: float, mat: Material, case_hardened: bool, speed: float) -> float:
    """y_β of one wheel (ISO 6336-1:2019 7.5.3.2): 0.15 F_βx up to 6 μm case-hardened, 320/σ_Hlim F_βx through-hardened."""
    if case_hardened:
        return min(0.15 * f_beta_x, 6.0, f_beta_x)
    cap = math.inf if speed <= 5 else (25600 if speed <= 10 else 12800) / mat.sigma_hlim
    return min(320 / mat.sigma_hlim * f_beta_x, cap, f_beta_x)


def face_load_factor(mesh: Mesh, face_width, line_load: float, *, f_hbeta: tuple, bearing_span: float,
                     shaft_diameter: float, offset: float = 0.0, k_prime: float = 0.48,
                     materials=("42CrMo4", "42CrMo4"), case_hardened=(False, False), speed: float = 0.0,
                     h_fp=HF) -> FaceLoad:
    """K_Hβ by ISO 6336-1:2019 method C for a pinion on its shaft, no helix modification, contact not verified.

    ``line_load`` is F_m/b = F_t K_A K_v / b in N/mm; ``f_hbeta`` the two
    wheels' helix slope tolerances f_Hβ (μm); ``bearing_span`` l, ``offset`` s
    and ``shaft_diameter`` d_sh in mm, ``k_prime`` K' of the arrangement;
    ``speed`` the pitch-line speed in m/s (for y_β of through-hardened steel).

    f_sh = 0.023 F_m/b (|1 + K' l s/d_1² (d_1/d_sh)⁴ − 0.3| + 0.3) (b/d_1)² (eq. 59,
    spur and single helical, B* = 1); f_ma = √(f_Hβ1² + f_Hβ2²) (eq. 66, average
    quality control); F_βx = 1.33 f_sh + f_ma (eq. 54, B_1 = B_2 = 1) at least
    max(0.005 F_m/b, 0.5 f_Hβ) (eq. 58); F_βy = F_βx − y_β, y_β the two wheels'
    mean; c_γβ = 0.85 c_γα (:func:`mesh_stiffness`); K_Hβ = 1 + F_βy c_γβ/(2 F_m/b)
    below 2, else √(2 F_βy c_γβ/(F_m/b)) (eqs. 41, 43).  The equation numbers are
    those a public implementation cites for the 2019 edition; we had no copy of
    the standard.

    >>> g = mesh_geometry(17, 103, 8, helix_angle=sympy.Rational(158, 10), shifts=(sympy.Rational("0.14522"), 0))
    >>> f = face_load_factor(g, 100, 1273.5, f_hbeta=(8.0, 9.0), bearing_span=125, shaft_diameter=100,
    ...                      case_hardened=(True, True), h_fp=1.4)
    >>> round(f.f_sh, 2), round(f.F_beta_x, 2), round(f.k_hbeta, 3)
    (14.66, 31.54, 1.156)
    """
    mats = tuple(MATERIALS[m] if isinstance(m, str) else m for m in materials)
    b, d1 = float(face_width), float(mesh.d[0])
    f_sh = 0.023 * line_load * (abs(1 + k_prime * bearing_span * offset / d1**2 * (d1 / shaft_diameter) ** 4 - 0.3)
                                + 0.3) * (b / d1) ** 2
    f_ma = math.hypot(*f_hbeta)
    f_bx = max(1.33 * f_sh + f_ma, 0.005 * line_load, 0.5 * max(f_hbeta))
    y_beta = sum(_running_in(f_bx, mat, hard, speed) for mat, hard in zip(mats, case_hardened)) / 2
    c_gb = 0.85 * mesh_stiffness(mesh, line_load, materials=mats, h_fp=h_fp)[1]
    q = (f_bx - y_beta) * c_gb / (2 * line_load)
    return FaceLoad(f_sh, f_ma, f_bx, y_beta, c_gb, 1 + q if q < 1 else 2 * math.sqrt(q))


def size_mesh(z1: int, z2: int, torque: float, *, kind: str = "external", pressure_angle=20, module=None,
              materials=("42CrMo4", "42CrMo4"), min_safety=(S_F_MIN, S_H_MIN), width=(6, 12), motor_speed: float = 0.0,
              fits=None) -> Rating | str:
    """The smallest module of :data:`MODULES` (or ``module``) and narrowest b = c·m that carry ``torque`` safely.

    ``fits(module)`` may refuse a module (the link offsets); ``width`` is the
    range of b/m (whole numbers).  Returns the :class:`Rating`, or the
    reason there is none.

    >>> r = size_mesh(20, 40, 20.0)
    >>> r.mesh.module, r.face_width, r.s_f[0] >= 1.4 and r.s_h >= 1.0
    (2, 18, True)
    """
    s_f_min, s_h_min = min_safety
    lo, hi = width
    if not 1 <= lo <= hi:
        raise InputError(f"the b/m range must be 1 <= min <= max, got {lo}..{hi}")
    candidates = MODULES if module is None else (sympy.Rational(module),)
    last = None
    for m in candidates:
        if fits is not None and not fits(m):
            continue
        mesh = cached_mesh_geometry(z1, z2, m, kind=kind, pressure_angle=pressure_angle)
        for c in range(lo, hi + 1):
            rating = mesh_rating(mesh, torque, m * c, materials=materials, motor_speed=motor_speed)
            last = rating
            if min(rating.s_f) >= s_f_min and rating.s_h >= s_h_min:
                return rating
    if last is None:
        return "no module of the series fits the link offsets"
    return (f"no module up to {exact_str(last.mesh.module)} mm with b/m <= {hi} carries {torque:.4g} N m "
            f"(S_F {min(last.s_f):.2f}, S_H {last.s_h:.2f} at the widest)")


def wheel_inertia(d, b, density: float) -> tuple[float, float]:
    """(mass kg, inertia kg m² about its axis) of a solid disc of diameter d and width b (mm).

    >>> [round(v, 6) for v in wheel_inertia(100, 10, 7850)]
    [0.616538, 0.000771]
    """
    r, w = float(d) / 2000, float(b) / 1000
    mass = density * math.pi * r**2 * w
    return mass, mass * r**2 / 2


def mesh_torques(spec, ratings) -> list[tuple]:
    """Per mesh in walk order: (mesh record, driving wheel's torque in N m) from drive ratings ξ̂ (module notes).

    >>> from pathlib import Path
    >>> import synthesis
    >>> from synthesis.spec import load_spec
    >>> arm = load_spec(Path(synthesis.__file__).parents[1] / "examples" / "experimental-arm.toml")
    >>> ratings = [sympy.Rational(625, 64), sympy.Rational(3125, 256), sympy.Rational(125, 48)]
    >>> [str(t) for _, t in mesh_torques(arm, ratings)][-3:]
    ['125/48', '125/24', '25/2']
    """
    out, torque, line = [], None, None
    for record in spec.mechanism.meshes():
        if record.line != line:
            line, torque = record.line, sympy.sympify(ratings[record.line - 1])
        out.append((record, torque))
        torque = torque * sympy.Rational(spec.teeth[record.wheel_q], spec.teeth[record.wheel_p])
    return out
