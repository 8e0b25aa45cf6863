"""Variable-parameter systems: Barlow (1970), Part II, §4.2.

The four system functions of a linear variable-parameter system on sampled kernels (below).
The aerodynamic transfer functions of §5 (Sears, Theodorsen, the strip wing of eq. (29)) are
in `flightlib.aerodynamics`.

A linear system whose parameters change with time is described by a kernel of two time
arguments. Barlow's Fig. 1 lists four equivalent descriptions, each a Fourier relative of the
others:

=========================  ======================  =====================================
name                        symbol                  meaning
=========================  ======================  =====================================
impulse response            h(t, tau)               output at t from an impulse tau earlier
time-varying freq. resp.    H(t, f_i), eq. (7)      output e^{j2 pi f_i t} H(t, f_i) for input
                                                    e^{j2 pi f_i t}
impulse-response spectrum   h(f_o, tbar), eq. (8)   output spectrum for an impulse at tbar is
                                                    h(f_o, tbar) e^{-j2 pi f_o tbar}
frequency response          H(f_o, f_i), (11)-(12)  output spectrum for a unit input line at f_i
=========================  ======================  =====================================

Sampled form used here
----------------------
The kernel is sampled as ``kernel[k, j] = h(t_k, tau_j)`` with ``t_k = k dt`` and
``tau_j = j dt``. Time runs over a **periodic grid** of ``N = kernel.shape[0]`` samples
(period ``T = N dt``): the system is periodic with period T (or LTI, ``N = 1`` meaning "same
kernel at every t"). The integrals over tau use the trapezoidal weights ``c_0 = dt/2``,
``c_j = dt`` (j >= 1), so a kernel with a jump at tau = 0 (a causal exponential) converges as
dt**2. Every function below uses the same weights, so the four routes of Fig. 1 agree with one
another to rounding error on the grid, and each agrees with its continuous closed form to the
quadrature error.

For a periodic system the frequency response is a set of lines,
``H(f_o, f_i) = sum_p W_p(f_i) delta(f_o - f_i - p/T)`` (Barlow eqs. (11)-(12)); the functions
here return the weights ``W_p`` with ``p`` in FFT order (``numpy.fft.fftfreq(N, 1/N)``).
"""

from __future__ import annotations

import numpy as np

from ._validation import as_array, as_choice, as_int, as_scalar

__all__ = [
    "trapezoid_weights",
    "kernel_output",
    "time_varying_response",
    "impulse_response_spectrum",
    "frequency_response_lines",
    "output_by_route",
    "modulated_filter_kernel",
    "modulated_filter_time_varying_response",
    "modulated_filter_impulse_spectrum",
]

ROUTES = ("impulse", "time-varying", "impulse-spectrum", "frequency")


def _kernel(kernel) -> np.ndarray:
    h = as_array(kernel, "kernel", ndim=2, complex_ok=True)
    return h


def trapezoid_weights(n_tau: int, dt: float) -> np.ndarray:
    """Trapezoidal weights for the tau integral from 0 to (n_tau - 1) dt [s].

    The last weight is ``dt`` as well (not ``dt/2``): the kernel is assumed to have decayed to
    rounding level at the end of its window, so the rule is the one-sided trapezoid on
    [0, infinity), exact to O(dt**2) for smooth kernels that jump at tau = 0.

    Examples
    --------
    >>> trapezoid_weights(3, 0.1)
    array([0.05, 0.1 , 0.1 ])
    """
    n_tau = as_int(n_tau, "n_tau", low=1)
    dt = as_scalar(dt, "dt", positive=True)
    c = np.full(n_tau, dt)
    c[0] = 0.5 * dt
    return c


def kernel_output(kernel, w, dt) -> np.ndarray:
    """Output z(t_k) of a sampled kernel driven by a periodic input, Barlow eq. (5).

    ``z(t_k) = sum_j c_j h(t_k, tau_j) w(t_k - tau_j)``, the input taken as periodic on the
    grid (index ``k - j`` modulo N).

    Parameters
    ----------
    kernel : array_like, shape (N, M) or (1, M)
        ``h(t_k, tau_j)``; one row means a constant-parameter (LTI) system.
    w : array_like, shape (N,)
        Input samples w(t_k) over one period (real or complex).
    dt : float
        Sampling step [s].

    Returns
    -------
    ndarray, shape (N,)
        Output samples z(t_k).

    See Also
    --------
    output_by_route : the same output by any of the four routes of Fig. 1.

    Examples
    --------
    >>> import numpy as np
    >>> z = kernel_output(np.ones((1, 2)), np.array([1.0, 2.0, 3.0]), 1.0)
    >>> z.real.tolist()   # 0.5 w(t_k) + w(t_{k-1})
    [3.5, 2.0, 3.5]
    """
    h = _kernel(kernel)
    x = as_array(w, "w", ndim=1, complex_ok=True)
    step = as_scalar(dt, "dt", positive=True)
    n = x.size
    if h.shape[0] not in (1, n):
        raise ValueError(f"kernel must have 1 or len(w) = {n} rows, got shape {h.shape}")
    c = trapezoid_weights(h.shape[1], step)
    k = np.arange(n)[:, None]
    j = np.arange(h.shape[1])[None, :]
    delayed = x[(k - j) % n]
    return np.sum(c * h * delayed, axis=1)


def time_varying_response(kernel, dt, f_i) -> np.ndarray:
    """Time-varying frequency response H(t_k, f_i), Barlow eq. (7).

    ``H(t, f_i) = integral h(t, tau) exp(-j 2 pi f_i tau) d tau``, by the trapezoidal rule.

    Parameters
    ----------
    kernel : array_like, shape (N, M)
        ``h(t_k, tau_j)`` [output units per input unit per s].
    dt : float
        Sampling step [s].
    f_i : array_like
        Input frequencies [Hz].

    Returns
    -------
    ndarray, shape (N, len(f_i))
        Complex H(t_k, f_i); for an LTI kernel all rows are equal.

    See Also
    --------
    impulse_response_spectrum : the other middle function of Fig. 1, eq. (8).
    modulated_filter_time_varying_response : the closed form for the example system.

    Examples
    --------
    >>> import numpy as np
    >>> dt = 1e-3
    >>> h = np.exp(-2.0 * dt * np.arange(20000))[None, :]     # e^{-2 tau}
    >>> H = time_varying_response(h, dt, [0.0])
    >>> round(float(H[0, 0].real), 6)                         # 1/a = 0.5
    0.5
    """
    h = _kernel(kernel)
    step = as_scalar(dt, "dt", positive=True)
    f = np.atleast_1d(as_array(f_i, "f_i", ndim=(0, 1)))
    tau = step * np.arange(h.shape[1])
    c = trapezoid_weights(h.shape[1], step)[:, None]
    theta = 2 * np.pi * np.outer(tau, f)
    if np.iscomplexobj(h):
        return h @ ((np.cos(theta) - 1j * np.sin(theta)) * c)
    # a real kernel: two real products instead of one complex one (half the arithmetic, and
    # no complex copy of h)
    return h @ (np.cos(theta) * c) - 1j * (h @ (np.sin(theta) * c))


def impulse_response_spectrum(kernel, dt, f_o) -> np.ndarray:
    """Impulse-response spectrum h(f_o, tbar_k), Barlow eq. (8).

    ``h(f_o, tbar) = integral htilde(tau, tbar) exp(-j 2 pi f_o tau) d tau``, where
    ``htilde(tau, tbar) = h(tbar + tau, tau)`` is the response at tbar + tau to an impulse at
    tbar. On the periodic grid ``t = (k + j) dt`` wraps modulo the period.

    Parameters
    ----------
    kernel : array_like, shape (N, M)
        ``h(t_k, tau_j)``.
    dt : float
        Sampling step [s].
    f_o : array_like
        Output frequencies [Hz].

    Returns
    -------
    ndarray, shape (N, len(f_o))
        Complex h(f_o, tbar_k) for impulse times tbar_k = k dt.

    See Also
    --------
    time_varying_response : the other middle function of Fig. 1, eq. (7).
    modulated_filter_impulse_spectrum : the closed form for the example system.

    Examples
    --------
    >>> import numpy as np
    >>> h = np.exp(-2.0 * 1e-3 * np.arange(20000))[None, :]
    >>> hs = impulse_response_spectrum(h, 1e-3, [0.0])        # LTI: same as H(t, f)
    >>> round(float(hs[0, 0].real), 6)
    0.5
    """
    h = _kernel(kernel)
    step = as_scalar(dt, "dt", positive=True)
    f = np.atleast_1d(as_array(f_o, "f_o", ndim=(0, 1)))
    n, m = h.shape
    k = np.arange(n)[:, None]
    j = np.arange(m)[None, :]
    shifted = h[(k + j) % n, j] if n > 1 else h
    tau = step * np.arange(m)
    c = trapezoid_weights(m, step)
    phase = np.exp(-2j * np.pi * np.outer(tau, f)) * c[:, None]
    return shifted @ phase


def frequency_response_lines(kernel, dt, f_i, *, route: str = "time-varying"):
    """Line weights of the bi-frequency response H(f_o, f_i), Barlow eqs. (11) and (12).

    For a system periodic with period T = N dt,
    ``H(f_o, f_i) = sum_p W_p(f_i) delta(f_o - f_i - p/T)``.

    * ``route="time-varying"``: eq. (11), W_p(f_i) is the p-th Fourier coefficient of
      H(t, f_i) over one period.
    * ``route="impulse-spectrum"``: eq. (12), W_p(f_i) is the p-th Fourier coefficient (in
      tbar) of h(f_o, tbar) taken at f_o = f_i + p/T.

    The two are equal identically on the grid (the shift t = tbar + tau cancels the phase
    p tau / T); the tests use this.

    Parameters
    ----------
    kernel : array_like, shape (N, M)
    dt : float
        Sampling step [s].
    f_i : float
        Input frequency [Hz].
    route : {"time-varying", "impulse-spectrum"}

    Returns
    -------
    p : ndarray of int, shape (N,)
        Harmonic numbers (FFT order); output line p sits at f_o = f_i + p/T [Hz].
    W : ndarray of complex, shape (N,)
        Line weights.

    Examples
    --------
    >>> import numpy as np
    >>> h = np.exp(-2.0 * 1e-3 * np.arange(8000))[None, :].repeat(4, axis=0)
    >>> p, W = frequency_response_lines(h, 1e-3, 0.0)
    >>> np.round(np.abs(W), 6).tolist()       # LTI: only the p = 0 line
    [0.5, 0.0, 0.0, 0.0]
    """
    h = _kernel(kernel)
    step = as_scalar(dt, "dt", positive=True)
    f = as_scalar(f_i, "f_i")
    which = as_choice(route, "route", ("time-varying", "impulse-spectrum"))
    n = h.shape[0]
    p = np.rint(np.fft.fftfreq(n, 1.0 / n)).astype(int)
    period = n * step
    if which == "time-varying":
        H = time_varying_response(h, step, [f])[:, 0]
        return p, np.fft.fft(H) / n
    hs = impulse_response_spectrum(h, step, f + p / period)          # shape (N, N): tbar, p
    k = np.arange(n)
    coeff = np.exp(-2j * np.pi * np.outer(k, p) / n) * hs            # e^{-j 2 pi p tbar / T}
    return p, coeff.sum(axis=0) / n


def output_by_route(kernel, w, dt, *, route: str) -> np.ndarray:
    """Output z(t_k) for a periodic input by one of the four routes of Barlow Fig. 1.

    * ``"impulse"``: eq. (5), convolution with h(t, tau).
    * ``"time-varying"``: eq. (6), ``z = sum_q S_q H(t, f_q) e^{j 2 pi f_q t}``.
    * ``"impulse-spectrum"``: eq. (9), ``S_z(f_o) = sum_tbar h(f_o, tbar) e^{-j2 pi f_o tbar}
      w(tbar)``, then back to time.
    * ``"frequency"``: eq. (10), ``S_z(f_o) = sum_i W_{o-i}(f_i) S_w(f_i)``, then back.

    Here S_q are the discrete Fourier coefficients of w on the period (f_q = q/T).

    Parameters
    ----------
    kernel : array_like, shape (N, M) or (1, M)
    w : array_like, shape (N,)
        Input over one period.
    dt : float
        Sampling step [s].
    route : {"impulse", "time-varying", "impulse-spectrum", "frequency"}

    Returns
    -------
    ndarray, shape (N,)
        Complex output samples.

    See Also
    --------
    kernel_output : the convolution route, eq. (5), alone.

    Examples
    --------
    >>> import numpy as np
    >>> h = np.exp(-np.arange(50) * 0.1)[None, :].repeat(8, axis=0)
    >>> w = np.cos(2 * np.pi * np.arange(8) / 8)
    >>> a = output_by_route(h, w, 0.1, route="impulse")
    >>> b = output_by_route(h, w, 0.1, route="frequency")
    >>> bool(np.allclose(a, b))
    True
    """
    which = as_choice(route, "route", ROUTES)
    h = _kernel(kernel)
    x = as_array(w, "w", ndim=1, complex_ok=True)
    step = as_scalar(dt, "dt", positive=True)
    n = x.size
    if h.shape[0] not in (1, n):
        raise ValueError(f"kernel must have 1 or len(w) = {n} rows, got shape {h.shape}")
    if which == "impulse":
        return kernel_output(h, x, step)
    full = np.repeat(h, n, axis=0) if h.shape[0] == 1 else h
    q = np.rint(np.fft.fftfreq(n, 1.0 / n)).astype(int)
    period = n * step
    f_q = q / period
    S = np.fft.fft(x) / n                                   # w_k = sum_q S_q e^{j2pi q k/N}
    t = step * np.arange(n)
    if which == "time-varying":
        H = time_varying_response(full, step, f_q)          # (N, N): t_k, q
        return (H * np.exp(2j * np.pi * np.outer(t, f_q))) @ S
    if which == "impulse-spectrum":
        hs = impulse_response_spectrum(full, step, f_q)      # (N, N): tbar_k, q
        Z = (np.exp(-2j * np.pi * np.outer(t, f_q)) * hs * x[:, None]).sum(axis=0) / n
        return np.fft.ifft(Z) * n
    # "frequency": output line r collects input line q through harmonic p = r - q
    Z = np.zeros(n, dtype=complex)
    for iq in range(n):
        p, W = frequency_response_lines(full, step, f_q[iq])
        Z[(q[iq] + p) % n] += W * S[iq]
    return np.fft.ifft(Z) * n


# -- an analytic periodic example (modulate, then filter) -----------------------------------

def modulated_filter_kernel(a, eps, Omega, dt, n_t, n_tau) -> np.ndarray:
    """Sampled kernel of "modulate by (1 + eps cos Omega t), then filter by e^{-a tau}".

    ``z(t) = integral e^{-a (t - s)} (1 + eps cos Omega s) w(s) ds`` gives
    ``h(t, tau) = e^{-a tau} (1 + eps cos Omega (t - tau))``, a system periodic with period
    2 pi / Omega: the smallest example of Barlow's Fig. 3 point that a rotating body is a
    periodic system.

    Parameters
    ----------
    a : float
        Filter rate [1/s], > 0.
    eps : float
        Modulation depth [-].
    Omega : float
        Modulation frequency [rad/s], > 0.
    dt : float
        Step [s]; ``n_t * dt`` should be one period 2 pi / Omega for periodic-grid use.
    n_t, n_tau : int
        Numbers of t and tau samples.

    Returns
    -------
    ndarray, shape (n_t, n_tau)

    Examples
    --------
    >>> h = modulated_filter_kernel(1.0, 0.5, 6.283185307179586, 0.25, 4, 3)
    >>> round(float(h[0, 0]), 6)
    1.5
    """
    a = as_scalar(a, "a", positive=True)
    eps = as_scalar(eps, "eps")
    Om = as_scalar(Omega, "Omega", positive=True)
    step = as_scalar(dt, "dt", positive=True)
    t = step * np.arange(as_int(n_t, "n_t", low=1))[:, None]
    tau = step * np.arange(as_int(n_tau, "n_tau", low=1))[None, :]
    return np.exp(-a * tau) * (1.0 + eps * np.cos(Om * (t - tau)))


def modulated_filter_time_varying_response(a, eps, Omega, t, f_i) -> np.ndarray:
    """Closed-form H(t, f_i) of `modulated_filter_kernel` (continuous time).

    ``H = 1/(a + j w) + (eps/2) [e^{j Omega t}/(a + j(w + Omega)) + e^{-j Omega t}/(a + j(w -
    Omega))]`` with ``w = 2 pi f_i``.

    Returns
    -------
    ndarray, shape (len(t), len(f_i))

    See Also
    --------
    time_varying_response : the same function from a sampled kernel.

    Examples
    --------
    >>> H = modulated_filter_time_varying_response(1.0, 0.0, 1.0, [0.0], [0.0])
    >>> complex(H[0, 0])
    (1+0j)
    """
    a = as_scalar(a, "a", positive=True)
    eps = as_scalar(eps, "eps")
    Om = as_scalar(Omega, "Omega", positive=True)
    tt = np.atleast_1d(as_array(t, "t", ndim=(0, 1)))[:, None]
    w = 2 * np.pi * np.atleast_1d(as_array(f_i, "f_i", ndim=(0, 1)))[None, :]
    return (1.0 / (a + 1j * w) + 0.5 * eps * (np.exp(1j * Om * tt) / (a + 1j * (w + Om))
                                             + np.exp(-1j * Om * tt) / (a + 1j * (w - Om))))


def modulated_filter_impulse_spectrum(a, eps, Omega, tbar, f_o) -> np.ndarray:
    """Closed-form h(f_o, tbar) of `modulated_filter_kernel`: (1 + eps cos Omega tbar)/(a + j w).

    Returns
    -------
    ndarray, shape (len(tbar), len(f_o))

    See Also
    --------
    impulse_response_spectrum : the same function from a sampled kernel.

    Examples
    --------
    >>> complex(modulated_filter_impulse_spectrum(1.0, 1.0, 1.0, [0.0], [0.0])[0, 0])
    (2+0j)
    """
    a = as_scalar(a, "a", positive=True)
    eps = as_scalar(eps, "eps")
    Om = as_scalar(Omega, "Omega", positive=True)
    tb = np.atleast_1d(as_array(tbar, "tbar", ndim=(0, 1)))[:, None]
    w = 2 * np.pi * np.atleast_1d(as_array(f_o, "f_o", ndim=(0, 1)))[None, :]
    return (1.0 + eps * np.cos(Om * tb)) / (a + 1j * w)
