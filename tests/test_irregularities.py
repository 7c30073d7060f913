"""Track irregularities: PSD synthesis against its target, exact file evaluation, validation.

The bogie-level check "a sinusoidal alignment excites the wheelset at V/λ" belongs to the
integration with the detailed model (a linear toy wheelset forced at V/λ would only test
the ODE solver); here the evaluator that the contact will call is tested against closed forms.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from trambogie import irregularities as ir
from trambogie.params import ParameterError

LENGTH, DS = 40_000.0, 0.25  # m: 160 001 samples, 77 Welch segments of 1024 m
SEGMENT = 1024.0  # m


@pytest.fixture(scope="module")
def erri_low():
    return ir.generate("erri-low", LENGTH, seed=11, ds=DS)


@pytest.fixture(scope="module")
def fra6():
    return ir.generate("fra-6", LENGTH, seed=5, ds=DS)


def _band_ratios(track, spectrum, channel):
    """Welch estimate / target, averaged over log-spaced groups of frequency bins.

    Statistical tolerance: for a Gaussian process Welch's estimate with a Hann window and
    50 % overlap has a relative variance of 1.056/K per bin (Welch 1967), K the number of
    segments; adjacent Hann bins are correlated (squared coherence 4/9 at one bin, 1/36 at
    two), so a mean over M bins has a relative variance of about 1.944·1.056/(K M).  The
    random-phase synthesis has deterministic amplitudes and scatters less than that, so
    4 standard deviations of the Gaussian case bound the estimate.  The groups keep clear
    of the band edges (within a bin or two the estimate sees the cut-off through the
    window's main lobe).
    """
    omega, est = ir.welch_psd(track.channel(channel)[:-1], track.ds, SEGMENT)
    lo, hi = ir._band_omegas(ir.DEFAULT_BAND)
    edges = np.geomspace(2.0 * lo, 0.9 * hi, 7)
    k_segments = 2 * int(LENGTH / SEGMENT) - 1
    out = []
    for a, b in zip(edges[:-1], edges[1:], strict=True):
        sel = (omega >= a) & (omega < b)
        m = int(sel.sum())
        assert m >= 8
        ratio = est[sel].mean() / ir.psd(spectrum, channel, omega[sel]).mean()
        out.append((ratio, 4.0 * math.sqrt(1.944 * 1.056 / (k_segments * m))))
    return out


@pytest.mark.parametrize("channel", ir.CHANNELS)
def test_welch_psd_matches_erri_low(erri_low, channel):
    for ratio, tol in _band_ratios(erri_low, "erri-low", channel):
        assert abs(ratio - 1.0) < tol, (ratio, tol)


@pytest.mark.parametrize("channel", ["alignment", "gauge"])
def test_welch_psd_matches_fra_class_6(fra6, channel):
    for ratio, tol in _band_ratios(fra6, "fra-6", channel):
        assert abs(ratio - 1.0) < tol, (ratio, tol)


@pytest.mark.parametrize("channel", ir.CHANNELS)
def test_periodogram_of_the_record_is_the_target(erri_low, channel):
    # Deterministic amplitudes on the record's harmonics: |X_k|² = (n a_k / 2)² whatever
    # the phases, so S_k = 2|X_k|²/(n² ΔΩ) equals S(Ω_k) to rounding in the band and is
    # zero outside it.
    x = erri_low.channel(channel)[:-1]
    n = x.size
    d_omega = 2.0 * math.pi / (n * erri_low.ds)
    s_k = 2.0 * np.abs(np.fft.rfft(x)) ** 2 / (n * n * d_omega)
    omega = d_omega * np.arange(s_k.size)
    lo, hi = ir._band_omegas(ir.DEFAULT_BAND)
    band = (omega >= lo) & (omega <= hi)
    target = ir.psd("erri-low", channel, omega[band])
    assert np.allclose(s_k[band], target, rtol=1e-8, atol=0.0)
    assert np.max(s_k[~band]) < 1e-20 * np.max(target)


@pytest.mark.parametrize(("spectrum", "fixture"), [("erri-low", "erri_low"), ("fra-6", "fra6")])
def test_variance_is_the_psd_integral(spectrum, fixture, request):
    track = request.getfixturevalue(fixture)
    n = track.n - 1
    d_omega = 2.0 * math.pi / (n * track.ds)
    omega = d_omega * np.arange(1, n // 2)
    lo, hi = ir._band_omegas(ir.DEFAULT_BAND)
    omega = omega[(omega >= lo) & (omega <= hi)]
    for i, channel in enumerate(ir.CHANNELS):
        s = ir.psd(spectrum, channel, omega)
        # over the whole period the cosines are orthogonal: var = Σ S_k ΔΩ to rounding
        assert track.variance()[i] == pytest.approx(np.sum(s) * d_omega, rel=1e-9)
        # Σ S_k ΔΩ is the midpoint rule of ∫ S dΩ; its cells overhang the band by up to
        # ΔΩ/2 at each end, and the midpoint error is ΔΩ²/24 ∫|S''| (S'' ≤ 20 S/Ω² here)
        exact = ir.band_variance(spectrum, channel)
        edge = 0.5 * d_omega * (ir.psd(spectrum, channel, lo) + ir.psd(spectrum, channel, hi))
        curvature = d_omega**2 / 24.0 * 20.0 * np.sum(s / omega**2) * d_omega
        assert abs(track.variance()[i] - exact) <= edge + curvature


def test_same_seed_same_track_and_channels_independent():
    a = ir.generate("erri-high", 600.0, seed=3)
    b = ir.generate("erri-high", 600.0, seed=3)
    c = ir.generate("erri-high", 600.0, seed=4)
    only = ir.generate("erri-high", 600.0, seed=3, channels=["level"])
    assert np.array_equal(a.values, b.values)
    assert not np.allclose(a.values, c.values)
    assert np.array_equal(only.channel("level"), a.channel("level"))
    assert not np.any(only.channel("alignment"))
    # channels are independent realisations: sample correlation ~ N(0, 1/dof), small
    corr = np.corrcoef(a.values[:, :-1])
    assert np.max(np.abs(corr - np.eye(4))) < 0.5


def test_spectra_tables_are_ordered():
    # FRA class 6 is the best track: A_v falls with the class number; ERRI high > low
    omega = np.geomspace(0.05, 2.0, 20)
    for c in range(1, 6):
        assert np.all(ir.psd(f"fra-{c}", "level", omega) > ir.psd(f"fra-{c + 1}", "level", omega))
    for ch in ir.CHANNELS:
        assert np.all(ir.psd("erri-high", ch, omega) > ir.psd("erri-low", ch, omega))
    # FRA cross level and gauge share one form; class 6 alignment = level (A_a = A_v)
    assert np.array_equal(ir.psd("fra-3", "gauge", omega), ir.psd("fra-3", "cross_level", omega))
    assert np.allclose(ir.psd("fra-6", "alignment", omega), ir.psd("fra-6", "level", omega))
    # short waves: ERRI level → A_v Ω_c²/Ω⁴; cross level (height) → 4 A_v Ω_c²/Ω⁴
    big = np.array([200.0])
    assert ir.psd("erri-low", "level", big)[0] == pytest.approx(4.032e-7 * 0.8246**2 / 200**4,
                                                               rel=1e-4)
    assert ir.psd("erri-low", "cross_level", big)[0] == pytest.approx(
        4 * 4.032e-7 * 0.8246**2 / 200**4, rel=1e-4)


# ---- files and the evaluator --------------------------------------------------------------
AMP, WAVE = 0.004, 10.0  # m


def _sine_rows(step=0.1, n=1001):
    s = step * np.arange(n)
    return s, AMP * np.sin(2.0 * math.pi * s / WAVE)


def _write_csv(path, header, rows, comment=True):
    with path.open("w") as fh:
        if comment:
            fh.write("# survey\n")
        fh.write(",".join(header) + "\n")
        for r in rows:
            fh.write(",".join(str(v) for v in r) + "\n")
    return path


def _check_sine(track):
    s_nodes, y_nodes = _sine_rows()
    k = 2.0 * math.pi / WAVE
    h = track.ds
    # at the samples the spline is exact (to the rounding of s - s_i)
    assert np.allclose(track.evaluate(s_nodes).channel("alignment"), y_nodes, rtol=0.0,
                       atol=1e-15 * AMP)
    # between them the cubic-spline bounds (Hall & Meyer 1976): |f - s| <= 5/384 h⁴ |f⁗|,
    # |f' - s'| <= h³/24 |f⁗|, |f⁗| = A k⁴; away from the ends, where the not-a-knot
    # condition's effect has decayed (factor 2 - √3 per cell)
    s = np.linspace(20.0, 80.0, 6007)
    smp = track.evaluate(s)
    assert np.max(np.abs(smp.channel("alignment") - AMP * np.sin(k * s))) <= \
        5.0 / 384.0 * h**4 * AMP * k**4
    assert np.max(np.abs(smp.channel("alignment", 1) - AMP * k * np.cos(k * s))) <= \
        h**3 / 24.0 * AMP * k**4
    for other in ("level", "cross_level", "gauge"):
        assert not np.any(smp.channel(other))


def test_sinusoidal_alignment_from_csv_is_evaluated_exactly(tmp_path):
    s, y = _sine_rows()
    path = _write_csv(tmp_path / "sine.csv", ["s", "alignment"],
                      [(repr(float(a)), repr(float(b))) for a, b in zip(s, y, strict=True)])
    track = ir.read_irregularities(path)
    assert track.ds == pytest.approx(0.1, rel=1e-12)
    _check_sine(track)


def test_sinusoidal_alignment_from_parquet_and_mm(tmp_path):
    pa = pytest.importorskip("pyarrow")
    pq = pytest.importorskip("pyarrow.parquet")
    s, y = _sine_rows()
    pq.write_table(pa.table({"s": s, "alignment": y * 1e3}), str(tmp_path / "sine.parquet"))
    track = ir.read_irregularities(tmp_path / "sine.parquet", unit="mm")
    assert np.allclose(track.channel("alignment"), y, rtol=1e-15, atol=1e-18)
    _check_sine(ir.Irregularities(track.s0, track.ds, track.values))


def test_write_read_round_trip(tmp_path):
    track = ir.generate("fra-5", 400.0, seed=9)
    for path in (track.write_csv(tmp_path / "t.csv"), track.write_parquet(tmp_path / "t.parquet")):
        back = ir.read_irregularities(path)
        assert np.array_equal(back.values, track.values)
        assert back.s0 == track.s0 and back.ds == pytest.approx(track.ds, rel=1e-12)


def test_compiled_kernel_equals_numpy_evaluation():
    track = ir.generate("erri-high", 500.0, seed=1, start=-20.0)
    rng = np.random.default_rng(0)
    s = np.concatenate([rng.uniform(-20.0, track.s_end, 200), [-30.0, track.s_end + 5.0]])
    smp = track.evaluate(s)
    for j, sj in enumerate(s):
        got = np.array(ir.evaluate_nb(track.coefficients, track.s0, track.ds, float(sj)))
        assert np.allclose(got[:4], smp.values[:, j], rtol=1e-12, atol=1e-17)
        assert np.allclose(got[4:8], smp.first[:, j], rtol=1e-10, atol=1e-15)
        # second derivatives: the spline's (piecewise linear, continuous); the absolute
        # tolerance is round-off of the cubic coefficients (1e-12 of values ~1e-3 m)
        assert np.allclose(got[8:], smp.second[:, j], rtol=1e-8, atol=1e-13)
    # outside the samples: end values, zero slope
    assert np.array_equal(smp.values[:, -2], track.values[:, 0])
    assert not np.any(smp.first[:, -2:])


def test_rail_deviations_split_gauge_and_cross_level():
    track = ir.generate("erri-low", 300.0, seed=2)
    s = np.linspace(0.0, 300.0, 101)
    rails = track.rail_deviations(s)
    smp = track.evaluate(s)
    (yl, zl), (yr, zr) = rails["left"], rails["right"]
    assert np.allclose(yl - yr, smp.channel("gauge"), atol=1e-18)
    assert np.allclose(zl - zr, smp.channel("cross_level"), atol=1e-18)
    assert np.allclose(0.5 * (yl + yr), smp.channel("alignment"), atol=1e-18)
    assert np.allclose(0.5 * (zl + zr), smp.channel("level"), atol=1e-18)


@pytest.mark.parametrize(("header", "rows", "message"), [
    (["x", "alignment"], [(0, 0)] * 5, "unknown column(s) 'x'"),
    (["alignment", "level"], [(0, 0)] * 5, "missing column 's'"),
    (["s"], [(0,), (1,), (2,), (3,)], "no irregularity column"),
    (["s", "level"], [(0, 0), (1, 0), (2, "abc"), (3, 0)], "line 5, column 'level': 'abc'"),
    (["s", "level"], [(0, 0), (1, 0), (1, 0), (3, 0)], "line 5, column 's'"),
    (["s", "level"], [(0, 0), (1, 0), (2.5, 0), (3, 0), (4, 0)], "resample"),
    (["s", "level"], [(0, 0), (1, 0), (2, 12.0), (3, 0)], "unit='mm'"),
    (["s", "gauge"], [(0, 1.435), (1, 1.435), (2, 1.435), (3, 1.435)], "absolute gauge"),
    (["s", "level"], [(0, 0), (1, 0), (2, "nan"), (3, 0)], "not finite"),
    (["s", "level"], [(0, 0), (1, 0)], "at least 4 samples"),
])
def test_bad_csv_names_file_line_and_column(tmp_path, header, rows, message):
    path = _write_csv(tmp_path / "bad.csv", header, rows)
    with pytest.raises(ParameterError) as err:
        ir.read_irregularities(path)
    assert str(path) in str(err.value) and message in str(err.value)


def test_bad_parquet_and_other_inputs(tmp_path):
    pa = pytest.importorskip("pyarrow")
    pq = pytest.importorskip("pyarrow.parquet")
    pq.write_table(pa.table({"s": [0.0, 1.0, 2.0, 3.0], "level": [0.0, None, 0.0, 0.0]}),
                   str(tmp_path / "null.parquet"))
    with pytest.raises(ParameterError, match=r"null.parquet: row 2, column 'level'"):
        ir.read_irregularities(tmp_path / "null.parquet")
    pq.write_table(pa.table({"s": [0.0, 1.0, 2.0, 3.0], "level": ["a", "b", "c", "d"]}),
                   str(tmp_path / "text.parquet"))
    with pytest.raises(ParameterError, match="column 'level' has type string"):
        ir.read_irregularities(tmp_path / "text.parquet")
    (tmp_path / "junk.parquet").write_text("not parquet")
    with pytest.raises(ParameterError, match="junk.parquet: not a readable Parquet"):
        ir.read_irregularities(tmp_path / "junk.parquet")
    with pytest.raises(ParameterError, match="file not found"):
        ir.read_irregularities(tmp_path / "missing.csv")
    (tmp_path / "x.json").write_text("{}")
    with pytest.raises(ParameterError, match="unknown irregularity file type"):
        ir.read_irregularities(tmp_path / "x.json")
    with pytest.raises(ParameterError, match="unit"):
        ir.read_irregularities(tmp_path / "x.json", unit="inch")


def test_generation_input_errors():
    with pytest.raises(ParameterError, match="unknown spectrum 'erri-medium'"):
        ir.generate("erri-medium", 500.0, seed=1)
    with pytest.raises(ParameterError, match="length"):
        ir.generate("erri-low", 100.0, seed=1)
    with pytest.raises(ParameterError, match="ds"):
        ir.generate("erri-low", 500.0, seed=1, ds=2.0)
    with pytest.raises(ParameterError, match="seed"):
        ir.generate("erri-low", 500.0, seed=-1)
    with pytest.raises(ParameterError, match="unknown channel"):
        ir.generate("erri-low", 500.0, seed=1, channels=["twist"])
    track = ir.generate("erri-low", 500.0, seed=1)
    with pytest.raises(ParameterError, match="needs 10 … 600 m"):
        track.require_covers(10.0, 600.0)
