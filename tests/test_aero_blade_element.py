"""BEM solver and performance tables: momentum-theory identities, Betz limit, published NREL 5-MW
values (Jonkman et al. 2009, NREL/TP-500-38060), table file I/O."""
import math

import numpy as np
import pytest

from fowtbench.aero import blade_element as bem
from fowtbench.aero.rotor import NREL5MW_TABLE
from fowtbench.aero.tables import (TableFileError, optimal_point, read_performance_table,
                                   write_performance_table)
from conftest import CASES

BLADE = CASES / "rotors" / "nrel5mw" / "blade.toml"


@pytest.fixture(scope="module")
def blade():
    return bem.load_blade(BLADE)


@pytest.fixture(scope="module")
def table():
    return read_performance_table(NREL5MW_TABLE)


def test_blade_definition_matches_published_span(blade):
    # Jonkman 2009 Table 2-1: 17 elements covering hub radius 1.5 m to tip 63 m exactly
    assert len(blade.span) == 17
    edges = np.concatenate([blade.span - blade.dspan / 2, blade.span[-1:] + blade.dspan[-1:] / 2])
    assert edges[0] == pytest.approx(1.5, abs=1e-3) and edges[-1] == pytest.approx(63.0, abs=1e-3)
    assert np.allclose(edges[1:-1], blade.span[1:] - blade.dspan[1:] / 2, atol=1e-3)  # contiguous


@pytest.mark.parametrize("i, tsr", [(8, 7.0), (12, 7.55), (15, 5.0)])
def test_element_satisfies_momentum_balance(blade, i, tsr):
    """In the momentum region (a < 0.4) the solved element obeys blade-element = momentum for both
    thrust and torque (Hansen 2008, eqs. 6.22-6.25 with tip loss F):
    dT: B c cn W^2 / 2 = 4 pi r U^2 a (1 - a) F,  dQ: B c ct W^2 r / 2 = 4 pi r^3 U Omega a' (1 - a) F."""
    U = 1.0
    omega = tsr * U / blade.tip_radius
    e = bem.solve_element(blade, i, U, omega, 0.0)
    assert 0.0 < e.a < 0.4
    c = math.cos(blade.precone)
    r = blade.span[i] * c
    Vx = U * c
    B, ch = blade.n_blades, blade.chord[i]
    dT_be = 0.5 * B * ch * e.cn * e.W**2
    dT_mom = 4 * math.pi * r * Vx**2 * e.a * (1 - e.a) * e.F
    dQ_be = 0.5 * B * ch * e.ct * e.W**2 * r
    dQ_mom = 4 * math.pi * r**3 * Vx * omega * e.ap * (1 - e.a) * e.F
    assert dT_be == pytest.approx(dT_mom, rel=1e-8)
    assert dQ_be == pytest.approx(dQ_mom, rel=1e-8)
    # the inflow angle is consistent with the induced velocities
    assert math.tan(e.phi) == pytest.approx(Vx * (1 - e.a) / (omega * r * (1 + e.ap)), rel=1e-8)


def test_heavily_loaded_element_follows_buhl(blade):
    """Above a = 0.4 the local thrust coefficient follows Buhl's empirical curve
    Ct = 8/9 + (4F - 40/9) a + (50/9 - 4F) a^2 (Buhl 2005, eq. 12) instead of momentum theory."""
    U = 1.0
    omega = 10.0 * U / blade.tip_radius
    i = 15
    e = bem.solve_element(blade, i, U, omega, 0.0)  # a = 0.56, F = 0.93
    assert 0.4 < e.a < 0.7 and e.F < 0.95
    c = math.cos(blade.precone)
    r = blade.span[i] * c
    sigma = blade.n_blades * blade.chord[i] / (2 * math.pi * r)
    ct_loc = sigma * e.cn * e.W**2 / (U * c) ** 2
    buhl = 8 / 9 + (4 * e.F - 40 / 9) * e.a + (50 / 9 - 4 * e.F) * e.a**2
    assert ct_loc == pytest.approx(buhl, rel=1e-8)
    # and the correction is active: momentum theory would give a clearly smaller thrust
    assert ct_loc - 4 * e.a * (1 - e.a) * e.F > 0.05


def test_buhl_is_tangent_to_momentum_at_a_04():
    # continuity of a(k) across the switch at k = 2/3 (a = 0.4) for any F
    for F in (0.3, 0.7, 1.0):
        lo = bem.axial_induction(2 / 3 - 1e-9, F, 0.3)
        hi = bem.axial_induction(2 / 3 + 1e-9, F, 0.3)
        assert lo == pytest.approx(0.4, abs=1e-8)
        assert hi == pytest.approx(lo, abs=1e-6)


def test_table_respects_betz_limit_and_cp_equals_cq_tsr(table):
    assert table.cp.max() < 16 / 27
    lam = table.tsr[:, None]
    # definitions; the file has 6 decimals, so Cq's rounding (5e-7) is amplified by TSR (<= 20)
    assert np.allclose(table.cp, table.cq * lam, atol=5e-7 * (1 + lam.max()) + 5e-7)


def test_table_is_the_bem_solution(blade, table):
    # the stored file is what the solver computes (regeneration is reproducible)
    for lam, p in [(7.5, 0.0), (4.5, 15.0), (3.25, 23.0), (0.0, 90.0)]:
        cp, ct, cq = bem.rotor_performance(blade, lam, math.radians(p))
        i = int(np.argmin(abs(table.tsr - lam)))
        j = int(np.argmin(abs(table.pitch - math.radians(p))))
        assert (table.cp[i, j], table.ct[i, j], table.cq[i, j]) == pytest.approx((cp, ct, cq), abs=1e-6)


def test_peak_power_coefficient_against_published(table):
    """Jonkman 2009 sec. 7.2: Cp peaks at 0.482 at TSR 7.55 and zero pitch (FAST/AeroDyn 13 with
    elastic blades). Our rigid-rotor BEM gives 0.492 (+2.0 %); accepted within 3 %, the optimum TSR
    within 0.5 (the table step is 0.25)."""
    lam, cp = optimal_point(table, 0.0)
    assert cp == pytest.approx(0.482, rel=0.03)
    assert lam == pytest.approx(7.55, abs=0.5)
    assert table.coefficients(7.55, 0.0)[0] == pytest.approx(0.482, rel=0.03)


def test_rated_thrust_against_published(table):
    """Rated point 11.4 m/s, 12.1 rpm, 0 deg pitch: Jonkman 2009 (Fig. 9-1) shows a rotor thrust of
    about 800 kN. The rigid BEM gives 748 kN (-6.5 %): FAST's value includes the blades' elastic
    deflection and is read from a figure, so 10 % is the tolerance we can defend."""
    U, om = 11.4, 12.1 * 2 * math.pi / 60
    ct = table.coefficients(om * 63.0 / U, 0.0)[1]
    T = 0.5 * 1.225 * math.pi * 63.0**2 * U**2 * ct
    assert T == pytest.approx(800e3, rel=0.10)


@pytest.mark.parametrize("U, pitch_pub", [(13.0, 6.60), (18.0, 14.92), (25.0, 23.47)])
def test_region3_pitch_against_published(table, U, pitch_pub):
    """Jonkman 2009 Table 7-1: blade pitch that gives rated mechanical power 5.296610 MW at rated
    rotor speed 12.1 rpm, with the 5 deg shaft tilt (inflow U cos 5 deg along the shaft, the skew
    law of fowtbench.aero.rotor). Agreement within 0.5 deg."""
    from scipy.optimize import brentq

    Un = U * math.cos(math.radians(5.0))
    om = 12.1 * 2 * math.pi / 60
    qAU = 0.5 * 1.225 * math.pi * 63.0**2 * Un**3

    def excess(p):
        return table.coefficients(om * 63.0 / Un, p)[0] * qAU - 5296610.0

    p = brentq(excess, 0.0, math.radians(40.0))
    assert math.degrees(p) == pytest.approx(pitch_pub, abs=0.5)


def test_reads_the_iea15_rosco_table(shared_data):
    t = read_performance_table(shared_data / "IEA-15-240-RWT" / "Cp_Ct_Cq.IEA15MW.txt")
    assert t.cp.shape == (26, 36) and t.ct.shape == (26, 36) and t.cq.shape == (26, 36)
    assert t.cp.max() < 16 / 27
    # ROSCO's Cq is referred to the coned radius: Cp = cos(precone) Cq TSR, precone 4 deg for the IEA-15
    assert np.allclose(t.cp, math.cos(math.radians(4.0)) * t.cq * t.tsr[:, None], rtol=2e-3, atol=2e-5)
    lam, cp = optimal_point(t)
    assert 7.0 < lam < 10.0 and 0.44 < cp < 0.5


def test_table_round_trip(tmp_path, table):
    p = tmp_path / "t.txt"
    write_performance_table(p, table.tsr, np.degrees(table.pitch), table.cp, table.ct, table.cq)
    t2 = read_performance_table(p)
    assert np.allclose(t2.tsr, table.tsr) and np.allclose(t2.pitch, table.pitch, atol=1e-6)
    assert np.array_equal(t2.cp, table.cp) and np.array_equal(t2.ct, table.ct)


def test_bad_table_files_name_file_and_line(tmp_path, table):
    p = tmp_path / "bad.txt"
    write_performance_table(p, table.tsr, np.degrees(table.pitch), table.cp, table.ct, table.cq)
    lines = p.read_text().splitlines()
    k = next(i for i, s in enumerate(lines) if "Thrust" in s) + 3
    lines[k] = lines[k].rsplit(" ", 1)[0]  # drop one column
    p.write_text("\n".join(lines))
    with pytest.raises(TableFileError, match=rf"bad.txt: line {k + 1}: .* columns, expected"):
        read_performance_table(p)
    p.write_text("# nothing\n1 2 3\n")
    with pytest.raises(TableFileError, match="bad.txt"):
        read_performance_table(p)
    with pytest.raises(TableFileError, match="not found"):
        read_performance_table(tmp_path / "missing.txt")


def test_bad_airfoil_and_blade_files(tmp_path):
    a = tmp_path / "af.dat"
    a.write_text("-180 0 0.5\n0 x 0.5\n180 0 0.5\n")
    with pytest.raises(bem.BladeFileError, match=r"af.dat: line 2"):
        bem.read_polar(a)
    a.write_text("-10 0 0.5\n10 0 0.5\n")
    with pytest.raises(bem.BladeFileError, match="-180..180"):
        bem.read_polar(a)
    b = tmp_path / "b.toml"
    b.write_text('n_blades = 3\ntip_radius = 10.0\nhub_radius = 1.0\n[airfoil_files]\n[[element]]\nspan = 5.0\n')
    with pytest.raises(bem.BladeFileError, match=r"element\[0\]\] missing key 'dspan'"):
        bem.load_blade(b)


def _ideal_blade(n_el=40, B=60, tsr=7.0, alpha_d=math.radians(6.0)):
    """A drag-free blade designed by momentum theory for a = 1/3 in every annulus (the actuator-disc
    optimum, Betz/Glauert): with k = sigma' cl cos(phi) / (4 sin^2 phi) = 1/2 (so a = k / (1 + k)
    = 1/3) and k' = sigma' cl / (4 cos phi) = tan^2(phi) / 2, a' = k' / (1 - k'), and
    tan(phi) = (1 - a) / (lambda_r (1 + a')) solved by fixed point. Many blades make the Prandtl
    factor 1 away from the tip; cl = 2 pi alpha (thin aerofoil), cd = 0."""
    R, rh = 50.0, 2.0
    edges = np.linspace(0.15 * R, 0.85 * R, n_el + 1)
    span = 0.5 * (edges[1:] + edges[:-1])
    a_ = np.radians(np.linspace(-180, 180, 3601))
    polar = bem.Polar("thin", a_, 2 * math.pi * np.clip(a_, -0.4, 0.4), np.zeros_like(a_))
    chord, twist = [], []
    for r in span:
        lr = tsr * r / R
        ap = 0.0
        for _ in range(200):
            phi = math.atan((2 / 3) / (lr * (1 + ap)))
            kp = math.tan(phi) ** 2 / 2
            ap = kp / (1 - kp)
        sig_cl = 2 * math.sin(phi) ** 2 / math.cos(phi)
        cl = 2 * math.pi * alpha_d
        chord.append(sig_cl / cl * 2 * math.pi * r / B)
        twist.append(phi - alpha_d)
    blade = bem.Blade("ideal", span, np.diff(edges), np.array(chord), np.array(twist), (polar,) * n_el, B, R, rh, 0.0)
    return blade, edges


def test_momentum_limit_ideal_rotor_has_a_one_third_and_ct_eight_ninths():
    """Actuator-disc limit (Hansen 2008, ch. 4): a rotor loaded for a = 1/3 everywhere has the local
    thrust coefficient 4 a (1 - a) = 8/9 and, without drag and wake rotation losses, approaches the Betz
    power coefficient. The solver, given only the geometry and the polar, must find a = 1/3."""
    tsr = 7.0
    blade, edges = _ideal_blade(tsr=tsr)
    R = blade.tip_radius
    for i in range(len(blade.span)):
        e = bem.solve_element(blade, i, 1.0, tsr / R, 0.0)
        assert e.F == pytest.approx(1.0, abs=1e-9)
        assert e.a == pytest.approx(1 / 3, abs=1e-9)
    cp, ct, cq = bem.rotor_performance(blade, tsr, 0.0)
    annulus = (edges[-1] ** 2 - edges[0] ** 2) / R**2  # fraction of the disc covered by the blade
    assert ct == pytest.approx(8 / 9 * annulus, rel=1e-3)  # midpoint rule over 40 annuli
    # power from the blade-element torque equals the momentum-theory power of the annuli,
    # dCp = 8 a' (1 - a) lambda_r^3 dlambda_r / lambda^2 (Hansen 2008, eq. 4.38, midpoint sums)
    cp_mom = 0.0
    for i in range(len(blade.span)):
        e = bem.solve_element(blade, i, 1.0, tsr / R, 0.0)
        lr, dl = tsr * blade.span[i] / R, tsr * blade.dspan[i] / R
        cp_mom += 8 * e.ap * (1 - e.a) * lr**3 * dl / tsr**2
    assert cp == pytest.approx(cp_mom, rel=1e-9)
    # below Betz' 16/27 of the covered area by the wake-rotation loss (a' ~ 0.01 at TSR 7): 2 %
    assert 0.97 * 16 / 27 * annulus < cp < 16 / 27 * annulus
