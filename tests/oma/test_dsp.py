"""The analysis' own signal routines give what ``scipy.signal`` gives (to rounding), on the
shapes and dtypes the analysis feeds them; and the analysis path never imports
``scipy.signal`` (a second of every fresh process)."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
from scipy import signal

from damper_report.oma import dsp

RNG = np.random.default_rng(7)


@pytest.mark.parametrize("n", [1, 2, 7, 64, 1000])
def test_hann_is_the_periodic_hann_window(n):
    assert np.array_equal(dsp.hann(n), signal.get_window("hann", n))


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
@pytest.mark.parametrize("shape, axis, nperseg", [((6000,), -1, 512), ((6000, 4), 0, 2048),
                                                   ((3, 999), -1, 256), ((100,), -1, 512)])
def test_welch_equals_scipy(dtype, shape, axis, nperseg):
    x = RNG.normal(size=shape).astype(dtype) + 0.3
    f, p = dsp.welch(x, 100.0, nperseg, axis=axis)
    f_ref, p_ref = signal.welch(x, 100.0, nperseg=min(nperseg, x.shape[axis]), axis=axis)
    assert np.allclose(f, f_ref, rtol=1e-12) and p.dtype == p_ref.dtype
    # scipy transforms float32 data in single precision (relative error ~1e-5), this in double
    assert np.allclose(p, p_ref, rtol=1e-4 if dtype == np.float32 else 1e-10, atol=0)


@pytest.mark.parametrize("fs, high, q", [(100.0, 3.0, 8), (1000.0, 3.0, 83), (200.0, 2.5, 20)])
def test_anti_alias_filter_and_decimation_equal_scipy(fs, high, q):
    nyquist = fs / 2
    low_edge, stop_edge = high, fs / q - high
    taps, beta = dsp.kaiser_order(60.0, (stop_edge - low_edge) / nyquist)
    assert (taps, beta) == signal.kaiserord(60.0, (stop_edge - low_edge) / nyquist)
    taps += 1 - taps % 2
    fir = dsp.lowpass_fir(taps, (low_edge + stop_edge) / 2, beta, fs)
    ref = signal.firwin(taps, (low_edge + stop_edge) / 2, window=("kaiser", beta), fs=fs)
    assert np.allclose(fir, ref, rtol=1e-12, atol=1e-16)
    x = RNG.normal(size=(4, 20_000 + q // 2))
    y = dsp.decimate_fir(x, q, fir)
    y_ref = signal.resample_poly(x, 1, q, axis=-1, window=fir)
    assert y.shape == y_ref.shape
    assert np.allclose(y, y_ref, rtol=1e-10, atol=1e-12)


def test_peaks_and_prominences_equal_scipy():
    x = np.abs(RNG.normal(size=400)).cumsum() % 3.0
    x[50:53] = x[50]                                    # a flat top
    peaks, prominences = dsp.find_peaks(x)
    ref, props = signal.find_peaks(x, prominence=0.0)
    assert np.array_equal(peaks, ref)
    assert np.allclose(prominences, props["prominences"], rtol=1e-14)


def test_transfer_function_and_response_equal_scipy():
    c = 1 / (2 * np.pi)
    num = 0.588 * np.array([0.25 * c**2, 1.3824 * c, 0.0])
    den = np.array([0.0368 * c**3, 0.277 * c**2, 1.563 * c, 1.0])
    z, p, k = dsp.tf_to_zpk(num, den)
    z_ref, p_ref, k_ref = signal.tf2zpk(num, den)
    assert np.allclose(np.sort_complex(z), np.sort_complex(z_ref))
    assert np.allclose(np.sort_complex(p), np.sort_complex(p_ref)) and k == pytest.approx(k_ref)
    w = np.linspace(0.1, 500, 50)
    assert np.allclose(dsp.zpk_response(z, p, k, w), signal.freqs_zpk(z, p, k, w)[1], rtol=1e-12)


def test_the_analysis_does_not_import_scipy_signal(worn_trip_csv):
    code = ("import sys\nfrom damper_report.analysis import analyse_file\n"
            "from damper_report.assessment.ruleset import load_rules\n"
            f"analyse_file({str(worn_trip_csv)!r}, load_rules('sample-vehicle'))\n"
            "print('scipy.signal' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
