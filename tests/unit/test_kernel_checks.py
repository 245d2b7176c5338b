"""Tests of sphrun.kernels.checks: property verdicts, delta-property order, lattice sums, accuracy study.

Expected values are independent of the code under test: the verdict pattern and special values
stated by the issue / theory reference (theta'(0) = -3/4, jump e^-9), closed-form Fourier
transforms of B-splines and the Gaussian, B-spline variances n/12, lattice sums of sph-theory.md
§2.3, brute-force lattice counting written here, and exactness statements of SPH consistency
theory (first-order corrected gradients reproduce linear fields; symmetric lattices cancel odd
moments).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from sphrun import kernels as K
from sphrun.kernels import checks as KC


# ---------------------------------------------------------------- verdict pattern
EXPECTED_FAILURES = {
    (K.QUADRATIC, "smoothness"),  # theta'(0) = -3/4
    (K.GAUSSIAN, "smoothness"),  # jump e^-9 at 3h
    (K.GAUSSIAN_PAPER, "compact_support"),  # untruncated
}


@pytest.fixture(scope="module")
def props():
    return {kid: KC.check_properties(kid) for kid in K.KERNELS}


def test_verdict_pattern(props):
    for kid, p in props.items():
        assert set(p) == set(KC.PROPERTY_NAMES)
        for name, res in p.items():
            assert res.ok == ((kid, name) not in EXPECTED_FAILURES), (K.KERNELS[kid].name, name, res.detail)


def test_measured_values_of_the_failures(props):
    sq = props[K.QUADRATIC]["smoothness"]
    assert sq.extra["dtheta0"] == pytest.approx(-0.75, abs=1e-12)
    assert sq.value == pytest.approx(0.75, abs=1e-9)
    sg = props[K.GAUSSIAN]["smoothness"]
    jump3 = [j for j in sg.extra["jumps"] if j["q"] == 3.0][0]
    assert jump3["theta"] == pytest.approx(math.exp(-9.0), rel=1e-5)
    assert jump3["dtheta"] == pytest.approx(6.0 * math.exp(-9.0), rel=1e-5)  # |theta'(3)| = 6 e^-9
    assert sg.extra["continuity_class"] == -1
    cg = props[K.GAUSSIAN_PAPER]["compact_support"]
    assert cg.value == pytest.approx(6.0 * math.exp(-9.0), rel=1e-6)  # largest |theta'| beyond 3h


def test_cubic_passes_everything_but_c3(props):
    assert all(r.ok for r in props[K.CUBIC].values())
    assert props[K.CUBIC]["smoothness"].extra["continuity_class"] == 2


def test_continuity_classes():
    """Known smoothness: M4 C2, M5 C3, M6 C4, Lucy/Wendland C2 C2, Wendland C4/C6 >= C4."""
    expected = {K.CUBIC: 2, K.QUARTIC: 3, K.QUINTIC: 3, K.LUCY: 2, K.WENDLAND_C2: 2, K.WENDLAND_C4: 3,
                K.WENDLAND_C6: 3, K.QUADRATIC: 0, K.GAUSSIAN: -1, K.GAUSSIAN_PAPER: 3}
    for kid, cls in expected.items():
        assert min(KC.continuity_class(kid, d) for d in (1, 2, 3)) == cls, K.KERNELS[kid].name


def test_normalisation_integrals(props):
    for kid in K.KERNELS:
        for d in (1, 2, 3):
            assert KC.normalisation_integral(kid, d) == pytest.approx(1.0, abs=1e-12)


def test_second_moments_of_b_splines_and_gaussian():
    """1D variance of the B-spline M_n with unit knots is n/12; of exp(-q^2)/sqrt(pi) it is 1/2."""
    assert KC.second_moment(K.CUBIC, 1) == pytest.approx(4 / 12, rel=1e-12)
    assert KC.second_moment(K.QUARTIC, 1) == pytest.approx(5 / 12, rel=1e-12)
    assert KC.second_moment(K.QUINTIC, 1) == pytest.approx(6 / 12, rel=1e-12)
    for d in (1, 2, 3):
        assert KC.second_moment(K.GAUSSIAN_PAPER, d) == pytest.approx(0.5, rel=1e-10)


# ---------------------------------------------------------------- delta property
def _sinc(x):
    return np.sinc(x / np.pi)  # sin(x)/x


@pytest.mark.parametrize("kid,ft", [
    (K.CUBIC, lambda k: _sinc(k / 2) ** 4),  # M4 = box^*4
    (K.QUARTIC, lambda k: _sinc(k / 2) ** 5),
    (K.QUINTIC, lambda k: _sinc(k / 2) ** 6),
    (K.GAUSSIAN_PAPER, lambda k: np.exp(-k * k / 4)),
])
def test_convolution_rule_reproduces_fourier_transform_1d(kid, ft):
    """<cos(k x)> = W_hat(k h) cos(k x): the smoothing integral against closed-form transforms."""
    y, c = KC.convolution_rule(kid, 1)
    for kh in (0.05, 0.3, 1.0, 2.5):
        assert np.sum(c * np.cos(kh * y[:, 0])) == pytest.approx(ft(kh), abs=1e-12)


@pytest.mark.parametrize("dim", [2, 3])
def test_convolution_rule_gaussian_plane_wave_2d_3d(dim):
    y, c = KC.convolution_rule(K.GAUSSIAN_PAPER, dim)
    kvec = np.array([0.7, -0.4, 0.5])[:dim]
    for scale in (0.1, 1.0, 2.0):
        k = scale * kvec
        assert np.sum(c * np.cos(y @ k)) == pytest.approx(math.exp(-(k @ k) / 4), abs=1e-10)


def test_delta_order_of_cubic_is_two():
    for d in (1, 2, 3):
        s = KC.delta_study(K.CUBIC, d)
        assert s.order == pytest.approx(2.0, abs=0.05)
        ratios = np.array(s.errors[:-1]) / np.array(s.errors[1:])
        assert np.all(np.abs(ratios[1:] - 4.0) < 0.15)  # halving h quarters the error
        assert s.errors[-1] < 1e-3


def test_delta_order_all_kernels_second_order(props):
    """Every even, positive, normalised kernel has a second-order smoothing error."""
    for kid, p in props.items():
        assert p["delta"].value == pytest.approx(2.0, abs=0.05), K.KERNELS[kid].name


# ---------------------------------------------------------------- lattice sums
@pytest.mark.parametrize("kid,h,nb,shep,mxx", [
    (K.CUBIC, 1.2, 56, 1.00081, 0.98169),
    (K.CUBIC, 1.3, 80, 0.99726, 0.99348),
    (K.CUBIC, 1.5, 92, 1.00179, 1.01012),
    (K.QUINTIC, 1.2, 178, 1.00001, 0.99907),
    (K.QUINTIC, 1.3, 250, 0.99988, 0.99983),
])
def test_lattice_sums_reference_values(kid, h, nb, shep, mxx):
    s = KC.lattice_sums(kid, 3, h)
    assert s.neighbours == nb
    assert s.shepard == pytest.approx(shep, abs=6e-6)
    assert s.mxx == pytest.approx(mxx, abs=6e-6)


@pytest.mark.parametrize("kid", [k for k in K.KERNELS if k != K.GAUSSIAN_PAPER])
def test_neighbour_counts_brute_force(kid):
    R = K.KERNELS[kid].support * 1.2
    m = int(R) + 2
    counts = KC.neighbour_counts(kid, 1.2)
    for d in (1, 2, 3):
        g = np.stack(np.meshgrid(*[np.arange(-m, m + 1)] * d, indexing="ij"), -1).reshape(-1, d)
        r2 = (g.astype(float) ** 2).sum(1)
        inside = int(np.count_nonzero((r2 > 0) & (r2 < R * R - 1e-9)))
        on = int(np.count_nonzero(np.abs(r2 - R * R) < 1e-9))
        assert counts[d].neighbours == inside
        assert counts[d].on_support == on
    assert KC.neighbour_counts(K.GAUSSIAN_PAPER)[3].neighbours is None


# ---------------------------------------------------------------- accuracy study
@pytest.fixture(scope="module")
def study():
    return KC.accuracy_study(kids=(K.CUBIC, K.QUINTIC), dims=(2, 3), hs=(1.2, 1.5), block={2: 15, 3: 13})


def _one(recs, **kw):
    sel = KC.select(recs, **kw)
    assert len(sel) == 1, kw
    return sel[0]


def test_study_record_layout(study):
    # 2 kernels x 2 dims x 2 lattices x 2 h x 2 regions x 2 functions x 2 quantities x 2 corrections
    assert len(study) == 256
    keys = {"kernel", "code", "dim", "lattice", "h_over_dx", "function", "quantity", "corrected", "region",
            "max_err", "rms_err", "n_eval", "fallbacks"}
    assert all(keys <= set(r) for r in study)
    assert all(r["rms_err"] <= r["max_err"] + 1e-300 for r in study)


def test_corrected_gradient_exact_for_linear_field(study):
    for r in KC.select(study, function="linear", quantity="gradient", corrected=True):
        assert r["max_err"] < 1e-12, r
        assert r["fallbacks"] == 0


def test_regular_interior_exactness_by_symmetry(study):
    for r in KC.select(study, lattice="regular", region="interior"):
        if r["quantity"] == "gradient" and r["corrected"]:
            assert r["max_err"] < 1e-12, r  # odd moments vanish: quadratic gradient exact too
        if r["quantity"] == "value" and r["corrected"] and r["function"] == "linear":
            assert r["max_err"] < 1e-12, r  # Shepard reproduces linear fields on a symmetric stencil


def test_uncorrected_gradient_equals_lattice_moment_deficit(study):
    """Interior of a regular cubic lattice: <grad f> = M_xx grad f for linear f, so the error is |1 - M_xx|."""
    r = _one(study, kernel="cubic_spline", dim=3, lattice="regular", region="interior", function="linear",
             quantity="gradient", corrected=False, h_over_dx=1.2)
    assert r["max_err"] == pytest.approx(1.0 - 0.98169, abs=6e-6)  # sph-theory.md §2.3
    r = _one(study, kernel="quintic", dim=3, lattice="regular", region="interior", function="linear",
             quantity="gradient", corrected=False, h_over_dx=1.2)
    assert r["max_err"] == pytest.approx(1.0 - 0.99907, abs=6e-6)


def test_surface_and_disorder_degrade_plain_sums(study):
    for r in KC.select(study, region="surface", quantity="value", corrected=False):
        assert r["max_err"] > 0.3  # about half the support (an eighth at corners) is missing
    for kid in ("cubic_spline", "quintic"):
        reg = _one(study, kernel=kid, dim=3, lattice="regular", region="interior", function="linear",
                   quantity="gradient", corrected=False, h_over_dx=1.2)
        jit = _one(study, kernel=kid, dim=3, lattice="jittered", region="interior", function="linear",
                   quantity="gradient", corrected=False, h_over_dx=1.2)
        assert jit["max_err"] > 5 * reg["max_err"]


def test_kernel_report_json_ready():
    rep = KC.kernel_report(K.GAUSSIAN_PAPER)
    assert rep["support"] is None
    assert rep["alpha"] == pytest.approx([math.pi**-0.5, 1 / math.pi, math.pi**-1.5])
    assert rep["neighbours"]["3d"] is None
    import json

    json.dumps(rep, allow_nan=False)
