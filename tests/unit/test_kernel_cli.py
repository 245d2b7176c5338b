"""Tests of ``sphrun kernels`` (table, --json, --plot) and of the plots, against independent numbers.

Independent answers used here (none produced by sphrun):

* the kernel constants alpha_d and supports of /work/shared/reference/sph-theory.md §2.1 (recomputed
  symbolically there; Lucy and Wendland with R = 2h: alpha_R / 2^d; the cut Gaussian renormalised
  exactly: 1/erf(3), 1/(1 - e^-9), 1/(erf(3) - 6 e^-9/sqrt(pi)));
* theta(q) written out below from the published formulas (numpy polynomials, exact derivatives and
  antiderivatives; the Gaussian in closed form with erf), giving the normalisation integrals, the
  second moments, the Gaussians' truncation jumps and the curves a plot must show;
* lattice sums done here by brute force over a simple cubic lattice, and the values of
  sph-theory.md §2.3 (cubic: 56 neighbours, Shepard 1.00081, M_xx 0.98169; quintic: 178, 1.00001,
  0.99907 at h = 1.2 dx);
* the delta-property order p = 2 (any even, positive, normalised kernel: E = O(h^2)).
"""

from __future__ import annotations

import json
import math
import re
import sys
from fractions import Fraction

import numpy as np
import pytest
from click.testing import CliRunner
from numpy.polynomial import Polynomial as Poly

from sphrun import kernels as K
from sphrun.kernels import checks as KC
from sphrun.cli.kernels import kernels
from sphrun.errors import SphrunError

PI = math.pi
E9 = math.exp(-9.0)

# ------------------------------------------------------------------ the reference kernels, written here
_q = Poly([0.0, 1.0])


def _half(p: Poly) -> Poly:
    """p(q/2): the shapes defined on s = r/R with R = 2h, in q = r/h."""
    return Poly(p.coef / 2.0 ** np.arange(len(p.coef)))


def _same(pieces):
    return {1: pieces, 2: pieces, 3: pieces}


def _wendland(p1, p23):
    return {1: [(0.0, 2.0, _half(p1))], 2: [(0.0, 2.0, _half(p23))], 3: [(0.0, 2.0, _half(p23))]}


_t = 1 - _q
# name: (pieces per dimension [(a, b, theta on [a, b))], alpha (1D, 2D, 3D), support R/h)
POLY = {
    "cubic_spline": (_same([(0.0, 1.0, 1 - 1.5 * _q**2 + 0.75 * _q**3), (1.0, 2.0, 0.25 * (2 - _q) ** 3)]),
                     (2 / 3, 10 / (7 * PI), 1 / PI), 2.0),
    "quintic": (_same([(0.0, 1.0, (3 - _q) ** 5 - 6 * (2 - _q) ** 5 + 15 * (1 - _q) ** 5),
                       (1.0, 2.0, (3 - _q) ** 5 - 6 * (2 - _q) ** 5), (2.0, 3.0, (3 - _q) ** 5)]),
                (1 / 120, 7 / (478 * PI), 1 / (120 * PI)), 3.0),
    "quadratic": (_same([(0.0, 2.0, 3 / 16 * _q**2 - 0.75 * _q + 0.75)]), (1.0, 2 / PI, 5 / (4 * PI)), 2.0),
    "quartic": (_same([(0.0, 0.5, (2.5 - _q) ** 4 - 5 * (1.5 - _q) ** 4 + 10 * (0.5 - _q) ** 4),
                       (0.5, 1.5, (2.5 - _q) ** 4 - 5 * (1.5 - _q) ** 4), (1.5, 2.5, (2.5 - _q) ** 4)]),
                (1 / 24, 96 / (1199 * PI), 1 / (20 * PI)), 2.5),
    "lucy": (_same([(0.0, 2.0, _half((1 + 3 * _q) * _t**3))]), (5 / 8, 5 / (4 * PI), 105 / (128 * PI)), 2.0),
    "wendland_c2": (_wendland(_t**3 * (1 + 3 * _q), _t**4 * (1 + 4 * _q)), (5 / 8, 7 / (4 * PI), 21 / (16 * PI)), 2.0),
    "wendland_c4": (_wendland(_t**5 * (1 + 5 * _q + 8 * _q**2), _t**6 * (1 + 6 * _q + 35 / 3 * _q**2)),
                    (3 / 4, 9 / (4 * PI), 495 / (256 * PI)), 2.0),
    "wendland_c6": (_wendland(_t**7 * (1 + 7 * _q + 19 * _q**2 + 21 * _q**3),
                              _t**8 * (1 + 8 * _q + 25 * _q**2 + 32 * _q**3)),
                    (55 / 64, 78 / (28 * PI), 1365 / (512 * PI)), 2.0),
    "lucy_paper": (_same([(0.0, 1.0, (1 + 3 * _q) * _t**3)]), (5 / 4, 5 / PI, 105 / (16 * PI)), 1.0),
    "cubic_liu_liu": (_same([(0.0, 1.0, 2 / 3 - _q**2 + 0.5 * _q**3), (1.0, 2.0, (2 - _q) ** 3 / 6)]),
                      (1.0, 15 / (7 * PI), 3 / (2 * PI)), 2.0),
}
_CUT = (1 / math.erf(3.0), 1 / (1 - E9), 1 / (math.erf(3.0) - 6 / math.sqrt(PI) * E9))
GAUSS = {"gaussian": (3.0, tuple(PI ** (-d / 2) * _CUT[d - 1] for d in (1, 2, 3))),
         "gaussian_paper": (math.inf, (PI**-0.5, 1 / PI, PI**-1.5))}
SPHERE = {1: 2.0, 2: 2 * PI, 3: 4 * PI}
NAMES = {"cubic_spline": 0, "quintic": 1, "quadratic": 2, "quartic": 3, "lucy": 10, "gaussian": 11,
         "wendland_c2": 12, "wendland_c4": 13, "wendland_c6": 14, "lucy_paper": 100, "gaussian_paper": 101,
         "cubic_liu_liu": 102}  # SPHKERN codes (conventions.md) and sphrun's reference ids


def ref_alpha(name):
    return POLY[name][1] if name in POLY else GAUSS[name][1]


def ref_support(name):
    return POLY[name][2] if name in POLY else GAUSS[name][0]


def ref_theta(name, q, dim, nder=0):
    """theta^(nder)(q) of the published formula (0 at and beyond the support)."""
    q = np.asarray(q, float)
    if name in GAUSS:
        e = np.exp(-q * q)
        return np.where(q < GAUSS[name][0], [e, -2 * q * e, (4 * q * q - 2) * e][nder], 0.0)
    out = np.zeros_like(q)
    for a, b, p in POLY[name][0][dim]:
        m = (q >= a) & (q < b)
        out[m] = p.deriv(nder)(q[m]) if nder else p(q[m])
    return out


def ref_moment(name, dim, k):
    """int_0^R theta(q) q^k dq, exactly (antiderivatives; the Gaussian by the erf recursion)."""
    if name in GAUSS:
        c = GAUSS[name][0]
        if math.isinf(c):
            return [math.sqrt(PI) / 2, 0.5, math.sqrt(PI) / 4, 0.5, 3 * math.sqrt(PI) / 8][k]
        e = math.exp(-c * c)
        m = [math.sqrt(PI) / 2 * math.erf(c), (1 - e) / 2]
        for j in range(2, k + 1):
            m.append((j - 1) / 2 * m[j - 2] - c ** (j - 1) * e / 2)
        return m[k]
    total = 0.0
    for a, b, p in POLY[name][0][dim]:
        anti = (p * _q**k).integ()
        total += anti(b) - anti(a)
    return total


def _runner():
    try:
        return CliRunner(mix_stderr=False)
    except TypeError:  # click >= 8.2 always keeps stderr apart
        return CliRunner()


@pytest.fixture(scope="module")
def doc():
    res = _runner().invoke(kernels, ["--json"])
    assert res.exit_code == 0, res.output  # conventions: a command that succeeds exits 0
    d = json.loads(res.stdout)  # stdout holds the JSON document alone (conventions: --json)
    return {k["name"]: k for k in d}


def test_json_lists_every_kernel_with_its_code_constants_and_support(doc):
    assert set(doc) == set(NAMES) and len(doc) == len(NAMES)  # the kernels of conventions.md + the paper's three
    for name, k in doc.items():
        assert k["code"] == NAMES[name]  # SPHKERN codes 0-3, 10-14; reference ids >= 100
        # alpha_d: sph-theory.md §2.1 (the cut Gaussian renormalised exactly)
        assert k["alpha"] == pytest.approx(ref_alpha(name), rel=1e-13), name
        # support R/h: sph-theory.md §2.1 (null for the untruncated Gaussian)
        assert k["support"] == (None if math.isinf(ref_support(name)) else ref_support(name)), name
    # the reference's 7-digit truncation factors of the Gaussian cut at 3h (sph-theory.md §2.1)
    assert np.array(doc["gaussian"]["alpha"]) / np.array(ref_alpha("gaussian_paper")) == \
        pytest.approx([1.0000221, 1.0001234, 1.0004400], abs=6e-8)


def test_json_normalisation_and_second_moment_against_exact_integrals(doc):
    for name, k in doc.items():
        p = k["properties"]["normalisation"]
        # I_d = S_d alpha_d int theta q^(d-1) dq computed exactly here; 1e-11: round-off of the expanded
        # Wendland C6 polynomial (degree 11) in the monomial basis
        mine = [abs(SPHERE[d] * k["alpha"][d - 1] * ref_moment(name, d, d - 1) - 1.0) for d in (1, 2, 3)]
        assert max(mine) < 1e-11, (name, mine)  # normalised: the exact integral of the published kernel is 1
        reported = [float(v) for v in re.findall(r"[-+]?\d\.\d+e[-+]\d+", p["detail"])]
        assert len(reported) == 3 and p["value"] == pytest.approx(max(reported), rel=0.06)  # detail: 2 digits
        # the reported |I_d - 1| are those deviations: both zero to round-off, far below the 1e-6 criterion
        assert all(abs(r - m) < 1e-11 for r, m in zip(reported, mine)), (name, reported, mine)
        assert p["ok"] is True and p["value"] < KC.NORMALISATION_TOL  # far below the reported 1e-6 criterion
        # sigma/h = sqrt(S_d alpha_d int theta q^(d+1) dq / d), exact integrals (Gaussian: 1/sqrt(2))
        sig = [math.sqrt(SPHERE[d] * k["alpha"][d - 1] * ref_moment(name, d, d + 1) / d) for d in (1, 2, 3)]
        assert k["sigma_over_h"] == pytest.approx(sig, rel=1e-10), name  # exact second moments, computed here
    # the Gaussian exp(-q²): σ² = h²/2 per coordinate
    assert doc["gaussian_paper"]["sigma_over_h"] == pytest.approx([1 / math.sqrt(2)] * 3, rel=1e-14)


def test_json_property_values_against_hand_values(doc):
    for name, k in doc.items():
        pr = k["properties"]
        # every kernel is positive, decreasing, even, O(h²)
        assert all(pr[n]["ok"] is True for n in ("positivity", "monotonic", "evenness", "delta")), name
        # delta property: E(h) = O(h^2) for an even, positive, normalised kernel; 0.05 for the O(h^4)
        # terms in a fit over h = 0.4 ... 0.025 (measured 1.987-1.998)
        orders = [s["order"] for s in pr["delta"]["studies"]]
        assert orders == pytest.approx([2.0, 2.0, 2.0], abs=0.05), name  # E = O(h²), see the comment above
        if math.isfinite(ref_support(name)):  # compact: W and W' exactly 0 at and beyond R
            assert pr["compact_support"]["value"] == 0.0 and pr["compact_support"]["ok"] is True, name
    # the untruncated Gaussian beyond its nominal 3h: the largest of e^-q^2, |d/dq e^-q^2| there is
    # |theta'(3)| = 6 e^-9 (2q e^-q^2 decreases for q > 1/sqrt 2)
    cs = doc["gaussian_paper"]["properties"]["compact_support"]
    assert cs["ok"] is False and cs["value"] == pytest.approx(6 * E9, rel=1e-12)  # |θ'(3)| = 6 e^-9
    # the Gaussian cut at 3h jumps there by theta = e^-9, theta' = 6 e^-9, theta'' = 34 e^-9
    sm = doc["gaussian"]["properties"]["smoothness"]
    assert sm["ok"] is False and sm["value"] == pytest.approx(34 * E9, rel=1e-4)  # one-sided limits, 1e-6 steps
    # the Johnson quadratic: theta'(0) = -3/4, a cusp at the origin (sph-theory.md §2.1 notes)
    sm = doc["quadratic"]["properties"]["smoothness"]
    assert sm["ok"] is False and sm["value"] == pytest.approx(0.75, rel=1e-12)  # |θ'(0)| = 3/4
    for name in ("cubic_spline", "quintic", "quartic", "wendland_c2", "wendland_c4", "wendland_c6"):
        assert doc[name]["properties"]["smoothness"]["ok"] is True  # C2 splines / Wendland C2-C6


def _lattice(dim, m):
    g = np.arange(-m, m + 1)
    return np.stack(np.meshgrid(*([g] * dim), indexing="ij"), -1).reshape(-1, dim)


def test_json_lattice_neighbours_and_sums_by_brute_force(doc):
    cslh = Fraction(6, 5)  # the JSON reports CSLH 1.2
    for name, k in doc.items():
        nb = k["neighbours"]
        assert nb["cslh"] == 1.2  # the CLI's documented CSLH
        R = ref_support(name)
        for d in (1, 2, 3):
            if math.isinf(R):
                assert nb[f"{d}d"] is None  # every lattice point interacts
                continue
            r2 = (_lattice(d, 8) ** 2).sum(axis=1)
            R2 = (Fraction(R) * cslh) ** 2  # exact: a point at r = R counts separately (zero weight)
            assert nb[f"{d}d"] == sum(1 for x in r2 if 0 < x < R2), (name, d)  # brute-force count
            if d == 3:
                assert nb["on_support_3d"] == sum(1 for x in r2 if x == R2), name  # lattice points exactly at r = R
        # Shepard sum sum_j V_j W_ij (self included) and M_xx = sum_j V_j dW/dx_i (x_j - x_i), dx = 1
        x = _lattice(3, 8).astype(float)
        r = np.sqrt((x**2).sum(axis=1))
        h = 1.2
        a3 = ref_alpha(name)[2]
        shep = (a3 / h**3 * ref_theta(name, r / h, 3)).sum()
        dw = a3 / h**4 * ref_theta(name, r / h, 3, 1)
        mxx = (-dw[r > 0] * x[r > 0, 0] ** 2 / r[r > 0]).sum()
        assert nb["shepard_3d"] == pytest.approx(shep, rel=1e-11), name  # brute-force lattice sum above
        assert nb["mxx_3d"] == pytest.approx(mxx, rel=1e-11), name  # brute-force lattice sum above
    # the published table (sph-theory.md §2.3), to its last digit
    assert doc["cubic_spline"]["neighbours"]["3d"] == 56 and doc["quintic"]["neighbours"]["3d"] == 178
    assert doc["cubic_spline"]["neighbours"]["shepard_3d"] == pytest.approx(1.00081, abs=5e-6)  # sph-theory.md §2.3
    assert doc["cubic_spline"]["neighbours"]["mxx_3d"] == pytest.approx(0.98169, abs=5e-6)  # sph-theory.md §2.3
    assert doc["quintic"]["neighbours"]["shepard_3d"] == pytest.approx(1.00001, abs=5e-6)  # sph-theory.md §2.3
    assert doc["quintic"]["neighbours"]["mxx_3d"] == pytest.approx(0.99907, abs=5e-6)  # sph-theory.md §2.3


def test_table_output(doc):
    res = _runner().invoke(kernels, [], env={"COLUMNS": "200"})
    assert res.exit_code == 0, res.output  # conventions: a command that succeeds exits 0
    out = res.stdout
    for name, k in doc.items():
        # each kernel's row: name, code, R/h and alpha_1D..3D to 6 digits (sph-theory.md §2.1)
        row = next(ln for ln in out.splitlines() if ln.split() and ln.split()[0] == name)
        cells = row.split()
        assert int(cells[cells.index("*") + 1 if "*" in cells else 1]) == NAMES[name]  # the SPHKERN code
        shown = [float(c) for c in cells[-6:-3]]
        assert shown == pytest.approx(ref_alpha(name), rel=5e-6), (name, row)  # §2.1 constants, 6 digits
    # the failed checks are spelled out: the quadratic's cusp theta'(0) = -3/4 (sph-theory.md §2.1)
    assert "FAIL" in out and "theta'(0) = -0.75" in out


# ------------------------------------------------------------------ plots
def _rgb(hex_colour):
    return np.array([int(hex_colour[i:i + 2], 16) for i in (1, 3, 5)]) / 255.0


MPL_CYCLE = ("#1f77b4", "#ff7f0e", "#2ca02c")  # matplotlib's default colours C0-C2: W, W', W''


def _has_colour(img, hex_colour, min_pixels):
    return int((np.abs(img[..., :3] - _rgb(hex_colour)).max(axis=-1) < 1.5 / 255).sum()) >= min_pixels


def _check_lines_are_the_published_kernel(fig, name):
    """The figure's three curves are h^3 W, h^4 W', h^5 W'' = alpha_3D theta^(j)(q) of the published
    kernel (3D normalisation), compared away from the knots where theta'' jumps (one-sided there)."""
    ax = fig.axes[0]
    lines = [ln for ln in ax.get_lines() if len(ln.get_xdata()) > 2]  # the curves, not the marker lines
    assert len(lines) == 3, name
    a3 = ref_alpha(name)[2]
    knots = [a for a, _, _ in POLY[name][0][3]] if name in POLY else []
    for j, ln in enumerate(lines):
        q, y = np.asarray(ln.get_xdata(), float), np.asarray(ln.get_ydata(), float)
        ok = np.min(np.abs(q[:, None] - np.array(knots + [ref_support(name)])[None, :]), axis=1) > 1e-9
        ref = a3 * ref_theta(name, q, 3, j)
        # 1e-11: round-off of the expanded polynomials (degree up to 11)
        assert np.abs(y[ok] - ref[ok]).max() <= 1e-11 * np.abs(ref).max(), (name, j)


def _curves_drawn_where_expected(fig, img, name):
    """Fraction of points (q, alpha_3 theta^(j)(q)) of the published kernel, placed by the figure's axes
    transform at the PNG's resolution, at which the PNG shows curve j's colour (3 x 3 pixels); points
    under the legend or within 4 px of a curve drawn later are not counted."""
    fig.set_dpi(img.shape[1] / fig.get_size_inches()[0])
    ax = fig.axes[0]
    leg = ax.get_legend().get_window_extent()
    R = ref_support(name) if math.isfinite(ref_support(name)) else 3.5
    a3 = ref_alpha(name)[2]
    dense = np.linspace(0.0, 1.15 * R, 1500)
    lines = [ax.transData.transform(np.c_[dense, a3 * ref_theta(name, dense, 3, j)]) for j in range(3)]
    qs = np.linspace(0.01, 0.99 * R, 200)
    H = img.shape[0]
    out = []
    for j in range(3):
        pts = ax.transData.transform(np.c_[qs, a3 * ref_theta(name, qs, 3, j)])
        use = ~((pts[:, 0] >= leg.x0 - 3) & (pts[:, 0] <= leg.x1 + 3) & (pts[:, 1] >= leg.y0 - 3)
                & (pts[:, 1] <= leg.y1 + 3))
        for m in range(j + 1, 3):
            d = np.hypot(pts[:, None, 0] - lines[m][None, :, 0], pts[:, None, 1] - lines[m][None, :, 1]).min(axis=1)
            use &= d >= 4
        hit = 0
        for px, py in pts[use]:
            r, c = int(round(H - py)), int(round(px))
            win = img[r - 1:r + 2, c - 1:c + 2, :3]
            hit += bool((np.abs(win - _rgb(MPL_CYCLE[j])).max(axis=-1) < 0.1).any())
        out.append(hit / int(use.sum()))
    return out


def test_plot_directory(tmp_path, monkeypatch):
    mpimg = pytest.importorskip("matplotlib.image")
    import matplotlib.pyplot as plt

    from sphrun.kernels import plots as KP

    full = KC.accuracy_study
    monkeypatch.setattr(KC, "accuracy_study",
                        lambda: full(kids=(K.CUBIC, K.WENDLAND_C2), hs=(1.2, 2.0), block={1: 15, 2: 13, 3: 11}))
    out = tmp_path / "out"
    res = _runner().invoke(kernels, ["--plot", str(out)])
    assert res.exit_code == 0, res.output  # conventions: a command that succeeds exits 0
    pngs = sorted(p.name for p in out.glob("*.png"))
    # one plot per kernel, the overlay and the accuracy study in 1D, 2D, 3D (sphrun.cli.kernels docstring)
    assert pngs == sorted([f"kernel_{c:03d}_{n}.png" for n, c in NAMES.items()]
                          + ["kernels_overlay.png", "accuracy_1d.png", "accuracy_2d.png", "accuracy_3d.png"])
    for kid, info in K.KERNELS.items():
        fig = KP.kernel_figure(kid)
        # titled and labelled
        assert info.name in fig.axes[0].get_title() and fig.axes[0].get_xlabel() and fig.axes[0].get_ylabel()
        _check_lines_are_the_published_kernel(fig, info.name)
        img = mpimg.imread(out / f"kernel_{kid:03d}_{info.name}.png")
        # and the PNG shows those curves where the axes put them (a 5 % error in the values drops at
        # least one curve of every kernel below 0.65; measured >= 0.94 for every curve of every kernel)
        frac = _curves_drawn_where_expected(fig, img, info.name)
        assert min(frac) >= 0.9, (info.name, frac)  # the published curves, found in the PNG
        plt.close(fig)
    img = mpimg.imread(out / "kernels_overlay.png")
    for kid in K.KERNELS:  # every kernel drawn in its own colour (sphrun.kernels.plots: same colour in every plot)
        assert _has_colour(img, KP._style(kid)["color"], 100), K.KERNELS[kid].name
    for d in (1, 2, 3):
        img = mpimg.imread(out / f"accuracy_{d}d.png")
        assert (img[..., :3].min(axis=-1) < 0.95).mean() > 0.02  # not blank: axes, markers, text
        for kid in (K.CUBIC, K.WENDLAND_C2):  # the two kernels of the (reduced) study are drawn
            assert _has_colour(img, KP._style(kid)["color"], 1000), (d, kid)


def test_overlay_figure_has_the_three_quantities_of_every_kernel():
    pytest.importorskip("matplotlib")
    import matplotlib.pyplot as plt

    from sphrun.kernels import plots as KP

    fig = KP.overlay_figure(list(K.KERNELS))
    assert len(fig.axes) == 3 and all(ax.get_xlabel() and ax.get_ylabel() for ax in fig.axes)  # W, W', W''
    assert len(fig.axes[0].get_legend().get_texts()) == len(K.KERNELS)
    for j, ax in enumerate(fig.axes):
        curves = [ln for ln in ax.get_lines() if len(ln.get_xdata()) > 2]
        assert len(curves) == len(K.KERNELS)  # one curve per kernel, in registry order
        for info, ln in zip(K.KERNELS.values(), curves):
            q, y = np.asarray(ln.get_xdata(), float), np.asarray(ln.get_ydata(), float)
            ref = ref_alpha(info.name)[2] * ref_theta(info.name, q, 3, j)  # the published kernel, 3D scaling
            knots = [a for a, _, _ in POLY[info.name][0][3]] if info.name in POLY else []
            ok = np.min(np.abs(q[:, None] - np.array(knots + [ref_support(info.name)])[None, :]), axis=1) > 1e-9
            assert np.abs(y[ok] - ref[ok]).max() <= 1e-11 * np.abs(ref).max(), (info.name, j)  # as above
    plt.close(fig)


def test_missing_matplotlib_message(monkeypatch):
    from sphrun.kernels import plots as KP

    monkeypatch.setitem(sys.modules, "matplotlib", None)  # import now raises ImportError
    with pytest.raises(SphrunError, match=r"pip install 'sphrun\[plot\]'"):
        KP.write_all("unused-dir")
