"""Chapter 5 benchmark: the rms normal force of a propeller in isotropic turbulence to 1 %.

A user who wants the rms loads can take Barlow's series, the time-averaged load spectrum of
`flightlib.propeller.disk_load_spectrum` (its variance comes from the wave-number integral
directly), or simulate: sample an isotropic gust field, sweep the blades through it in the time
domain (`simulate_gust_response`, eq. (57)) and average. The script times both at the accuracy
the user asks for, 1 % in the rms of Z (2 % in its variance), for the generic three-blade
propeller, sigma = 3 m/s, L_u = 15 m:

* series: one call on a fresh propeller (its disk integrals included), quasi-static, and for
  comparison with the per-line Sears factor, whose disk integrals depend on frequency;
* Monte Carlo, plain: each record is an independent field of 64 random Fourier modes (|k| from
  E(k), Gaussian amplitudes), swept over one revolution (64 instants); the variance is the mean
  of the records' mean squares, its standard error the records' scatter / sqrt(n). The script
  runs a fixed number of records and extrapolates, with standard error ~ 1/sqrt(n), the time to
  reach 2 %;
* Monte Carlo, variance-reduced (the chapter's check): one random mode per sample, whose mean
  square over a revolution is exact, so only the mode sampling scatters.

Prints the times and their ratios; asserts nothing.
"""

from __future__ import annotations

import time

import numpy as np
from _timing import best_of, explorer_updates

from flightlib import propeller as pr
from flightlib.explorers.propeller import PropellerGustExplorer
from flightlib.turbulence import random_fourier_modes

SIGMA, SCALE = 3.0, 15.0          # m/s, m
TARGET = 0.02                     # relative standard error of the variance: 1 % in the rms


def _mode_sampler(prop, rng, k_max=10.0):
    """Draw isotropic Fourier modes: |k| from E(k) below k_max [cycles/R], direction uniform,
    velocity direction uniform in the plane normal to k; and the energy share kept."""
    sig, ell = SIGMA / prop.tip_speed, SCALE / prop.radius
    kept = random_fourier_modes(1, sig, ell, k_max, 0).energy_fraction

    def draw(n):
        modes = random_fourier_modes(n, sig, ell, k_max, rng)
        return modes.wavevector, modes.direction

    return draw, sig, kept


def plain_monte_carlo(prop, rng, n_records, n_modes=64, n_t=64):
    """Mean square of Z over records of independent sampled fields: (estimate, std error)."""
    draw, sig, kept = _mode_sampler(prop, rng)
    t1 = 2 * np.pi * np.arange(n_t) / n_t
    means = np.empty(n_records)
    for i in range(n_records):
        k, e = draw(n_modes)
        # complex Gaussian amplitudes, E|amp|^2 = 6 sigma^2 / n_modes: the real part of the sum
        # has variance sigma^2 in each component (|e_i|^2 averages 1/3, Re halves)
        amp = (rng.standard_normal(n_modes) + 1j * rng.standard_normal(n_modes)) \
            * np.sqrt(3 * sig**2 * kept / n_modes)
        start = rng.uniform(0, 2 * np.pi)              # the record starts at a random azimuth
        z = np.zeros(n_t)
        for m in range(n_modes):
            z += np.real(amp[m] * np.einsum("jt,j->t", pr.simulate_gust_response(
                prop, k[m], 0.0, start + t1)[2], e[m]))
        means[i] = np.mean(z**2)
    return means.mean(), means.std() / np.sqrt(n_records)


def reduced_monte_carlo(prop, rng, n_modes):
    """The chapter's estimator: one mode per sample, its mean square over a revolution."""
    draw, sig, kept = _mode_sampler(prop, rng)
    theta = 2 * np.pi * np.arange(192) / 192
    k, e = draw(n_modes)
    terms = np.array([0.5 * 6 * sig**2 * kept * np.mean(np.abs(np.einsum(
        "jt,j->t", pr.simulate_gust_response(prop, k[n], 0.0, theta)[2], e[n])) ** 2)
        for n in range(n_modes)])
    return terms.mean(), terms.std() / np.sqrt(n_modes)


def _cpu(fn):
    t0 = time.process_time()
    value = fn()
    return time.process_time() - t0, value


def main():
    base = pr.generic_three_blade(sears="none")
    print(f"rms normal force Z, sigma = {SIGMA} m/s, L_u = {SCALE} m, to 1 % "
          f"(variance to {100 * TARGET:.0f} %); CPU seconds")
    t_series, S = _cpu(lambda: pr.disk_load_spectrum(base.replace(), [0.0], sigma=SIGMA,
                                                     scale=SCALE))
    var = S.variance[2]
    print(f"  series (disk_load_spectrum, fresh propeller): {t_series:8.3f} s   "
          f"rms Z / T = {100 * S.rms_fraction[2]:.3f} %")
    t_pl, S_pl = _cpu(lambda: pr.disk_load_spectrum(base.replace(sears="per-line"), [0.0],
                                                    sigma=SIGMA, scale=SCALE))
    print(f"  series with the per-line Sears factor (no Monte Carlo counterpart: the blade sweep "
          f"is quasi-static): {t_pl:8.3f} s   rms Z / T = {100 * S_pl.rms_fraction[2]:.3f} %")
    rng = np.random.default_rng(1)
    n_rec = 40
    t_plain, (mean, se) = _cpu(lambda: plain_monte_carlo(base, rng, n_rec))
    need = n_rec * (se / mean / TARGET) ** 2
    t_need = t_plain * need / n_rec
    print(f"  plain Monte Carlo: {n_rec} records in {t_plain:.2f} s give variance "
          f"{mean / var:.3f} x series +- {100 * se / mean:.1f} %; 2 % needs ~{need:.0f} records, "
          f"~{t_need:.0f} s (extrapolated)")
    n_red = 300
    t_red, (mean_r, se_r) = _cpu(lambda: reduced_monte_carlo(base, rng, n_red))
    need_r = n_red * (se_r / mean_r / TARGET) ** 2
    t_need_r = t_red * need_r / n_red
    print(f"  variance-reduced Monte Carlo: {n_red} modes in {t_red:.2f} s give variance "
          f"{mean_r / var:.3f} x series +- {100 * se_r / mean_r:.1f} %; 2 % needs "
          f"~{need_r:.0f} modes, ~{t_need_r:.1f} s (extrapolated)")
    print(f"  time ratio at 1 % in rms: plain Monte Carlo / series = {t_need / t_series:.0f}, "
          f"variance-reduced Monte Carlo / series = {t_need_r / t_series:.0f}")
    # corners(3) is timed for every explorer by benchmarks/run.py; here, a slider drag
    explorer = PropellerGustExplorer()
    drag = [{"J": float(j)} for j in np.linspace(0.3, 1.5, 25)]
    print(explorer_updates(explorer, drag).line(
        "PropellerGustExplorer update (compute + redraw), a drag of the advance-ratio slider"))
    t_lines, _ = best_of(lambda: pr.propeller_transfer_lines(base, [0.05, 2.0, 0.0], 0.3))
    print(f"one wave's lines by the series, eq. (75): {1e3 * t_lines:.2f} ms (wall)")


if __name__ == "__main__":
    main()
