"""Chapter 5 benchmark: the rms normal force of a propeller in isotropic turbulence, one accuracy.

A user who wants the rms loads can take Barlow's series, the time-averaged load spectrum of
`flightlib.propeller.disk_load_spectrum` (its variance comes from the wave-number integral
directly), or simulate: sample an isotropic gust field, sweep the blades through it in the time
domain (`simulate_gust_response`, eq. (57)) and average. The script times both at one stated
accuracy, **1 % in the rms of Z with 95 % confidence, bias included**, for the chapter's model
(the generic three-blade propeller with quasi-static sections, `sears="none"`), sigma = 3
m/s, L_u = 15 m:

* series: one call on a fresh propeller (its disk integrals included); its own error is shown
  by the change when the number of lines kept is doubled (p_max 18, the default at f = 0, to 36);
* Monte Carlo: one random Fourier mode per sample (|k| from E(k) up to K_MAX, direction
  uniform), its velocity direction averaged exactly (simulate_gust_response returns all three
  input columns z, and the mean over a unit direction uniform in the plane normal to k is (1/2)
  z^H (I - k k^T / |k|^2) z), and the Y and Z rows averaged (sigma_Y = sigma_Z for three blades
  in axial flight, the chapter's rotation argument); its mean square over one revolution is
  exact when no pair of its lines aliases: lines p (multiples of B = 3) reach |p| ~ 2 pi k_a +
  27, and a mean over n_t equally spaced instants confuses lines whose difference is a multiple
  of lcm(3, n_t), so n_t is chosen per band of |k| with lcm(3, n_t) above twice the largest
  line; the radial nodes grow with |k| likewise. The resolution error is then estimated by
  doubling both on a subsample, and the modes above K_MAX are bounded by their energy share
  times the response per unit energy of the top band (an assumption, stated with the numbers:
  that response falls from band to band). The control variate is the point approximation of each
  mode (its exact mean is the point-approximation variance of `point_load_spectrum`), with its
  coefficient from a pilot run; the pilot and the subsample count in the Monte Carlo's time. The
  pilot sizes the main run and its modes are kept in the estimate (their coefficient is fitted
  on them: a bias of order 1/n_pilot of the variance-reduction term, negligible beside 1 %); the
  main run is extended (same random stream) while the standard error of all the modes leaves the
  95 % bound above the target.

Prints the times, the ratio, and the Monte Carlo's achieved error against the target and
against its own 95 % bound; asserts nothing. It also prints the costs that the
`disk_load_spectrum` docstring refers to (per-line against the other Sears modes).
"""

from __future__ import annotations

import math
import time

import numpy as np
from _timing import best_of, explorer_updates

from flightlib import propeller as pr
from flightlib.explorers.propeller import PropellerGustExplorer
from flightlib.turbulence import random_fourier_modes

SIGMA, SCALE = 3.0, 15.0          # m/s, m
RMS_TARGET = 0.01                 # 1 % in the rms ...
Z95 = 1.96                        # ... with 95 % confidence (normal quantile)
K_MAX = 60.0                      # largest wave number sampled [cycles per radius]
# bands of |k| [cycles/R]: upper edge, radial nodes, instants (lcm(3, n_t) > 2 (2 pi k + 27))
BANDS = ((1.0, 24, 32), (10.0, 48, 64), (K_MAX, 160, 272))
BLOCK = 400                       # modes per simulate_gust_response call


def _band_of(kmag):
    return np.searchsorted([b[0] for b in BANDS], kmag, side="left").clip(0, len(BANDS) - 1)


def mode_terms(prop, modes, index, refine=1):
    """Per-mode contributions to the variance of Z (their mean estimates it) for the modes
    ``index``, each band at its resolution times ``refine``; and the point approximation's."""
    sig = SIGMA / prop.tip_speed
    scale = 3 * sig**2 * modes.energy_fraction       # a real mode: mean square 3 sigma^2 fr |z|^2
    kvec = modes.wavevector[index]
    kmag = np.linalg.norm(kvec, axis=1)
    # E[e e^T] over a unit direction uniform in the plane normal to k: (I - k k^T/|k|^2) / 2
    proj = 0.5 * (np.eye(3) - np.einsum("ni,nj->nij", kvec, kvec) / kmag[:, None, None] ** 2)
    band = _band_of(kmag)
    terms = np.empty(index.size)
    for b, (_, n_r, n_t) in enumerate(BANDS):
        sel = np.flatnonzero(band == b)
        if sel.size == 0:
            continue
        p_b = prop.replace(n_radial=min(400, n_r * refine))
        t1 = 2 * np.pi * np.arange(n_t * refine) / (n_t * refine)
        for i in range(0, sel.size, BLOCK):
            rows = sel[i:i + BLOCK]
            z = pr.simulate_gust_response(p_b, modes.wavevector[index[rows]], 0.0,
                                          t1)[:, 1:3]                    # (n, Y|Z, 3, t)
            quad = np.einsum("nrit,nij,nrjt->n", np.conj(z), proj[rows], z).real
            terms[rows] = scale * quad / (2 * n_t * refine)          # mean of Y and Z, over t
    A_YZ = pr.point_lines(prop)[1][1:3, :, 0]              # B = 3, axial flight: the p = 0 line
    control = scale * 0.5 * np.einsum("ri,nij,rj->n", A_YZ.conj(), proj, A_YZ).real
    return terms, control, kmag


def _cpu(fn):
    t0 = time.process_time()
    value = fn()
    return time.process_time() - t0, value


def main():
    prop = pr.generic_three_blade(sears="none")
    sig, ell = SIGMA / prop.tip_speed, SCALE / prop.radius
    print(f"rms normal force Z, sigma = {SIGMA} m/s, L_u = {SCALE} m, quasi-static sections; "
          f"target {100 * RMS_TARGET:.0f} % in rms with 95 % confidence, bias included; "
          "CPU seconds")
    t_series, S = _cpu(lambda: pr.disk_load_spectrum(prop.replace(), [0.0], sigma=SIGMA,
                                                     scale=SCALE))
    var = S.variance[2]
    S2 = pr.disk_load_spectrum(prop, [0.0], sigma=SIGMA, scale=SCALE, p_max=36)
    print(f"  series (disk_load_spectrum, fresh propeller): {t_series:.3f} s, rms Z / T = "
          f"{100 * S.rms_fraction[2]:.3f} %; twice the lines (p_max 18 -> 36) changes the rms by "
          f"{abs(np.sqrt(S2.variance[2] / var) - 1):.1e}")
    point_var = pr.point_load_spectrum(prop, [0.0], sigma=SIGMA, scale=SCALE).variance[2]

    t0 = time.process_time()                  # the Monte Carlo's clock: pilot and checks too
    # pilot: the scatter per mode and the control variate's coefficient
    n_pilot = 600                 # sizes the main run; its modes are kept in the estimate
    pilot = random_fourier_modes(n_pilot, sig, ell, K_MAX, np.random.default_rng(1))
    terms, control, kmag = mode_terms(prop, pilot, np.arange(n_pilot))
    # exact mean of the control: over the sphere E[(I - k k^T) / 2] = I / 3, and Y_v = Z_w
    mean_c = pilot.energy_fraction * point_var
    beta = np.cov(terms, control)[0, 1] / control.var(ddof=1)
    cv_plain = terms.std() / terms.mean()
    cv = (terms - beta * control).std() / terms.mean()
    # resolution error: every pilot mode with |k| >= 1 and 300 of the others, refined twice
    low = np.flatnonzero(kmag < BANDS[0][0])
    sub = np.concatenate([np.flatnonzero(kmag >= BANDS[0][0]), low[:300]])
    fine = mode_terms(prop, pilot, sub, refine=2)[0]
    diff = fine - terms[sub]
    w_sub = np.where(kmag[sub] >= BANDS[0][0], 1.0, low.size / 300)   # weight back to the pilot
    res = np.sum(w_sub * diff) / n_pilot / terms.mean()
    res_se = np.sqrt(np.sum((w_sub * diff) ** 2)) / n_pilot / terms.mean()
    # modes above K_MAX: energy share times the top band's response per unit energy
    band = _band_of(kmag)
    per_energy = [terms[band == b].mean() / terms.mean() if np.any(band == b) else np.nan
                  for b in range(len(BANDS))]
    trunc = (1 - pilot.energy_fraction) / pilot.energy_fraction * per_energy[-1]
    bias_rms = 0.5 * (trunc + abs(res) + Z95 * res_se)
    print(f"  Monte Carlo pilot, {n_pilot} modes: response per unit energy by band of |k| "
          f"(<1, 1-10, 10-{K_MAX:.0f} cycles/R) / mean: {np.round(per_energy, 4).tolist()}")
    print(f"    resolution doubled on {sub.size} modes: variance changes by {100 * res:+.4f} % "
          f"(s.e. {100 * res_se:.4f} %); energy above K_MAX {100 * (1 - pilot.energy_fraction):.3f}"
          f" %, times the top band's response: {100 * trunc:.4f} % of the variance; bias bound "
          f"{100 * bias_rms:.3f} % in rms")
    se_var_target = 2 * (RMS_TARGET - bias_rms) / Z95   # |bias| + 1.96 se_rms <= 1 % in rms
    n_need = max(n_pilot, int(np.ceil((cv / se_var_target) ** 2)))
    print(f"    one mode's relative scatter {cv_plain:.3f}, with the point-approximation control "
          f"variate {cv:.3f} (coefficient {beta:.3f}; the control's pilot mean / its exact mean "
          f"{control.mean() / mean_c:.3f}); the target needs a variance standard error "
          f"of {100 * se_var_target:.3f} %, i.e. {n_need} modes, the pilot's {n_pilot} included")

    # the main run; if its own standard error says the pilot's scatter was too low, more modes
    # are drawn from the same stream until the 95 % bound meets the target (the run is sized on
    # its standard error alone, never on its distance from the series)
    rng = np.random.default_rng(2)
    y = terms - beta * (control - mean_c)               # the pilot's modes are kept
    while True:
        if y.size < n_need:
            more = random_fourier_modes(n_need - y.size, sig, ell, K_MAX, rng)
            t_n, c_n, _ = mode_terms(prop, more, np.arange(more.wavevector.shape[0]))
            y = np.concatenate([y, t_n - beta * (c_n - more.energy_fraction * point_var)])
        mean, se = y.mean(), y.std() / math.sqrt(y.size)
        bound = bias_rms + Z95 * 0.5 * se / mean
        if bound <= RMS_TARGET:
            break
        n_need = max(y.size + 1, int(np.ceil(
            y.size * (Z95 * 0.5 * se / mean / (RMS_TARGET - bias_rms)) ** 2)))
    t_mc = time.process_time() - t0
    rms_err = math.sqrt(mean / var) - 1
    verdict = "within" if abs(rms_err) <= RMS_TARGET else "over"
    print(f"  Monte Carlo, {y.size} modes (pilot and resolution check included) in {t_mc:.2f} "
          f"s: rms Z = {1 + rms_err:.4f} x series; achieved error {100 * abs(rms_err):.2f} % "
          f"against the {100 * RMS_TARGET:.0f} % target ({verdict}"
          f"; {rms_err / (0.5 * se / mean):+.1f} standard errors); its 95 % bound with the bias "
          f"{100 * bound:.2f} %")
    print(f"  time ratio at {100 * RMS_TARGET:.0f} % in rms (95 %, bias included): "
          f"Monte Carlo / series = {t_mc / t_series:.1f}")

    # the costs the disk_load_spectrum docstring points to: per-line recomputes the disk
    # integrals at every frequency, the other modes once per propeller and set of lines
    f41 = np.linspace(0.0, 10.0, 41)
    line = {}
    for mode in ("none", "per-line"):
        fresh = pr.generic_three_blade(sears=mode)
        first, _ = _cpu(lambda p=fresh: pr.disk_load_spectrum(p, f41, sigma=SIGMA, scale=SCALE))
        again, _ = _cpu(lambda p=fresh: pr.disk_load_spectrum(p, f41, sigma=SIGMA, scale=SCALE))
        line[mode] = f"{first:.2f} s first call, {again:.2f} s repeated"
    print(f"disk_load_spectrum, 41 frequencies, CPU: quasi-static {line['none']}; per-line "
          f"{line['per-line']}")

    # corners(3) is timed for every explorer by benchmarks/run.py; here, a slider drag
    explorer = PropellerGustExplorer()
    drag = [{"J": float(j)} for j in np.linspace(0.3, 1.5, 25)]
    print(explorer_updates(explorer, drag).line(
        "PropellerGustExplorer update (compute + redraw), a drag of the advance-ratio slider"))
    t_lines, _ = best_of(lambda: pr.propeller_transfer_lines(prop, [0.05, 2.0, 0.0], 0.3))
    print(f"one wave's lines by the series, eq. (75): {1e3 * t_lines:.2f} ms (wall)")


if __name__ == "__main__":
    main()
