"""Cable-law polynomial fits (runner.analysis.cable_fit; thesis Ch. 2, Fig. 3.7B, Tables 4.2/5.2/6.1)."""

from __future__ import annotations

import numpy as np
import pytest

from fmu_src.model import CableGeometry, CableTorque, PolynomialTorque
from runner.analysis.cable_fit import (THESIS_CASES, fit_basis, fit_cubic, sign_change_pretension,
                                        thesis_implied_basis, thesis_table, torque_curve)

K = 2800.0  # N/m (2.8 N/mm)


def test_fit_recovers_exact_cubic_with_unit_r2():
    fit = fit_cubic(PolynomialTorque(3.0, -1.5), half_range=0.9)
    assert fit.a == pytest.approx(3.0, rel=1e-13)
    assert fit.y == pytest.approx(-1.5, rel=1e-12)
    assert fit.r2 == pytest.approx(1.0, abs=1e-14)
    assert np.max(np.abs(fit.residual)) < 1e-13


def test_r2_and_residuals_of_cable_fit_are_consistent():
    law = CableTorque(3, K, 20.0)
    fit = fit_cubic(law, half_range=0.9)
    tau = law.torque(fit.delta)
    np.testing.assert_allclose(fit.residual, tau - (fit.a * fit.delta + fit.y * fit.delta**3), atol=1e-15)
    r2 = 1.0 - np.sum(fit.residual**2) / np.sum((tau - tau.mean()) ** 2)
    assert fit.r2 == pytest.approx(r2, rel=1e-12)
    assert 0.99 < fit.r2 < 1.0  # a good but not exact cubic (Fig. 2.5 quotes R^2 = 0.9974)


def test_stiffness_curve_is_derivative_of_torque():
    curve = torque_curve(CableTorque(1, K, 74.0), half_range=0.9, n=4001)
    np.testing.assert_allclose(curve.stiffness[1:-1], np.gradient(curve.torque, curve.delta)[1:-1],
                               rtol=2e-6, atol=1e-9)


def test_hardening_to_softening_with_pretension_as_fig_3_7b():
    # Thesis Fig. 3.7B (N = 1, k = 2.8 N/mm): hardening at low F0, softening as F0 rises.
    ys = [fit_cubic(CableTorque(1, K, f0)).y for f0 in (0.0, 20.0, 74.0, 150.0, 300.0)]
    assert ys[1] > 0 > ys[3]
    assert np.all(np.diff(ys) < 0)
    assert fit_cubic(CableTorque(1, K, 20.0)).behaviour == "hardening"
    assert fit_cubic(CableTorque(1, K, 150.0)).behaviour == "softening"


def test_sign_change_by_brentq_matches_closed_form_and_brackets_thesis_cases():
    f0 = sign_change_pretension(1, K, half_range=0.9)
    assert f0 == pytest.approx(fit_basis(half_range=0.9).sign_change_pretension(1, K), rel=1e-9)
    assert abs(fit_cubic(CableTorque(1, K, f0)).y) < 1e-9 * fit_cubic(CableTorque(1, K, 20.0)).y
    assert 20.0 < f0 < 150.0
    # Linear in N k: the N = 3 transition sits at three times the N = 1 one.
    assert sign_change_pretension(3, K, half_range=0.9) == pytest.approx(3 * f0, rel=1e-9)


def test_sign_change_raises_without_transition():
    with pytest.raises(ValueError, match="does not change sign"):
        sign_change_pretension(1, K, f0_max=10.0)


def test_small_range_fit_tends_to_taylor_coefficients():
    # Independent reference: l''(0) = 2 l1 l3 / (l3 - l1) (model.md 2.2), so as the range
    # shrinks a_f -> l''(0) and y_k -> l''(0)^2 / 2 (dl = l'' th^2/2, J1 = l'' th).
    g = CableGeometry()
    l2 = 2 * g.l1 * g.l3 / (g.l3 - g.l1)
    assert l2 == pytest.approx(49.09e-3, rel=1e-4)
    basis = fit_basis(g, half_range=0.01)
    assert basis.a_f == pytest.approx(l2, rel=1e-4)
    assert basis.y_k == pytest.approx(l2**2 / 2, rel=1e-3)
    assert abs(basis.a_k) < 1e-4 * l2**2


def test_thesis_table_reports_every_case_in_si():
    rows = thesis_table()
    assert [r.case.name for r in rows] == [c.name for c in THESIS_CASES]
    tau1 = rows[0]
    assert tau1.case.a == pytest.approx(1.3734157)  # 1373.4157 N*mm/rad
    assert tau1.case.k == pytest.approx(2800.0)
    assert tau1.a_rel_diff == pytest.approx((tau1.fit.a - 1.3734157) / 1.3734157)
    assert np.isnan(rows[1].y_rel_diff)  # tau2: y set to 0 by hand
    for r in rows:
        # an independent least squares: numpy.polyfit of a full cubic on the same samples (on a symmetric grid
        # the even terms of an odd law vanish, so its odd coefficients are the fit's a and y)
        law = CableTorque(r.case.N, r.case.k, r.case.F0)
        d = np.linspace(-0.9, 0.9, 2001)
        y3, y2, a1, y0 = np.polyfit(d, law.torque(d), 3)
        assert r.fit.a == pytest.approx(a1, rel=1e-9)
        assert r.fit.y == pytest.approx(y3, rel=1e-9, abs=1e-12)
        assert abs(y2) < 1e-9 * abs(y3) + 1e-12 and abs(y0) < 1e-12


def test_thesis_tables_come_from_one_linear_fit_procedure():
    # The seven fitted rows (three N, two k, six F0) lie on one basis a = N^2 k a_k + N F0 a_f
    # (same for y) to their printed digits: a check on the transcription and the units.
    basis = thesis_implied_basis()
    for c in THESIS_CASES:
        a = c.N**2 * c.k * basis.a_k + c.N * c.F0 * basis.a_f
        assert a == pytest.approx(c.a, abs=1e-7)
        if not c.y_by_hand:
            assert c.N**2 * c.k * basis.y_k + c.N * c.F0 * basis.y_f == pytest.approx(c.y, abs=1e-7)
