"""The peak-to-peak extractor on synthetic packets, and the theoretical signals."""

import math

import numpy as np
import pytest

import pochhammer as ph
import signals as sg

L = 1.0
C = 5000.0
T = np.arange(0, 1.5e-3, 5e-8)


def packets(t1, t2, width=1.5e-5, f=100e3, amp2=0.7):
    def p(t0, a):
        return a * np.exp(-((T - t0) / width) ** 2) * np.cos(2 * np.pi * f * (T - t0))
    return p(t1, 1.0) + p(t2, amp2)


@pytest.mark.parametrize("bad,name", [
    (dict(speed_range=(5e3, 2e4)), "speed_range"),
    (dict(speed_range=(-1.0, 2e3)), "speed_range"),
    (dict(speed_range="fast"), "speed_range"),
    (dict(speed_range=(4e3, 6e3), separation=1.5), "separation"),
])
def test_bad_parameters_raise(bad, name):
    with pytest.raises(ValueError, match=name):
        sg.peak_to_peak_velocity(T, packets(2e-4, 6e-4), L, **bad)
    with pytest.raises(ValueError, match="travel_length"):
        sg.peak_to_peak_velocity(T, packets(2e-4, 6e-4), -1.0, speed_range=(4e3, 6e3))
    with pytest.raises(ValueError, match="uniformly"):
        sg.peak_to_peak_velocity(T ** 1.01, packets(2e-4, 6e-4), L, speed_range=(4e3, 6e3))


def test_known_delays_are_recovered_to_subsample_precision():
    delay = 2.5e-5
    t1 = delay + L / C + 1.234e-8  # off the sample grid on purpose
    t2 = t1 + 2 * L / C
    r = sg.peak_to_peak_velocity(T, packets(t1, t2), L, speed_range=(4e3, 6e3), delay=delay)
    assert r.ok
    # Gaussian envelopes: the log-parabola peak is exact up to the Hilbert transform's
    # own error on a finite record (1e-9 s here, against a 5e-8 s sample step)
    assert r.t_direct == pytest.approx(t1, abs=1e-9)
    assert r.t_echo == pytest.approx(t2, abs=1e-9)
    assert r.velocity == pytest.approx(C, rel=1e-5)


def test_noise_moves_the_answer_by_little():
    rng = np.random.default_rng(1)
    t1 = 2.5e-5 + L / C
    x = packets(t1, t1 + 2 * L / C) + 0.02 * rng.normal(size=T.size)
    r = sg.peak_to_peak_velocity(T, x, L, speed_range=(4e3, 6e3), delay=2.5e-5)
    assert r.ok and r.velocity == pytest.approx(C, rel=2e-3)


def test_overlapping_packets_are_flagged_never_a_wrong_number():
    t1 = 2.5e-5 + L / C
    x = packets(t1, t1 + 2 * L / C, width=0.5 * 2 * L / C, amp2=1.0)  # long packets: they merge
    r = sg.peak_to_peak_velocity(T, x, L, speed_range=(4e3, 6e3), delay=2.5e-5)
    assert not r.ok and math.isnan(r.velocity) and "overlap" in r.reason
    with pytest.raises(sg.PacketError, match="overlap"):
        sg.peak_to_peak_velocity(T, x, L, speed_range=(4e3, 6e3), delay=2.5e-5, strict=True)


def test_packet_outside_the_speed_range_is_flagged():
    t1 = 2.5e-5 + L / C
    r = sg.peak_to_peak_velocity(T, packets(t1, t1 + 2 * L / C), L, speed_range=(2e3, 3e3),
                                 delay=2.5e-5)
    assert not r.ok and "window" in r.reason


def test_theoretical_signal_non_dispersive_limit_is_the_delayed_bursts():
    rod = ph.PAPER_ROD
    c = rod.c_bar
    x = sg.theoretical_signal(rod, T, 100e3, L, wavenumber=lambda w: w / c)
    ref = sum(sg.tone_burst(T - (2 * j + 1) * L / c, 100e3) for j in range(4))
    # the burst's spectrum decays as omega^-3 (a Hann window): what lies above the
    # Nyquist frequency of the 5e-8 s grid is missing, about 1e-8 of the peak
    assert np.max(np.abs(x - ref)) < 1e-7


def test_extractor_bias_on_theoretical_signals_is_small_where_dispersion_is_weak():
    rod = ph.PAPER_ROD
    t = np.arange(0, 1.5e-3, 2e-7)
    for f, tol in ((50e3, 5e-4), (100e3, 5e-3)):
        x = sg.theoretical_signal(rod, t, f, L)
        r = sg.peak_to_peak_velocity(t, x, L, speed_range=(3e3, 6e3), delay=2.5 / f)
        cg = ph.group_velocity(rod, [f])[0]
        assert r.ok and r.velocity == pytest.approx(cg, rel=tol)


def test_a_precomputed_envelope_gives_the_same_result():
    x = packets(2e-4, 6e-4)
    a = sg.peak_to_peak_velocity(T, x, L, speed_range=(4e3, 6e3), delay=2.5e-5)
    env = sg.envelope(np.stack([x, 2 * x]), axis=-1)[0]  # from a batched call
    b = sg.peak_to_peak_velocity(T, x, L, speed_range=(4e3, 6e3), delay=2.5e-5, envelope_of_x=env)
    assert a == b
    with pytest.raises(ValueError, match="envelope_of_x has 3 samples"):
        sg.peak_to_peak_velocity(T, x, L, speed_range=(4e3, 6e3), envelope_of_x=[1.0, 2.0, 3.0])


@pytest.mark.parametrize("shift", [+1e-4, -1e-4, +2e-6, -2e-6])
def test_one_uneven_step_is_refused_either_way(shift):
    """The uniform-spacing test looks at the largest and the smallest step: one sample
    moved by more than 1e-6 of a step, later or earlier, is refused; a record's own
    rounding (the steps of arange) is not. The record and the signal are not modified."""
    t = T.copy()
    t[T.size // 2] += shift * (T[1] - T[0])
    x = packets(2e-4, 6e-4)
    t0, x0 = t.copy(), x.copy()
    with pytest.raises(ValueError, match="uniformly"):
        sg.peak_to_peak_velocity(t, x, L, speed_range=(4e3, 6e3))
    assert np.array_equal(t, t0) and np.array_equal(x, x0)
    assert sg.peak_to_peak_velocity(T, x, L, speed_range=(4e3, 6e3)).ok
    assert np.array_equal(x, x0)
