"""Every public function of flightlib refuses bad input at its boundary.

One table, ``TABLE``, holds for each public callable one *valid* call (keyword arguments)
and what its arguments are: which are physical quantities that must be positive or
non-negative, which arrays must have a given number of dimensions, which must match in
length, and so on. ``mutations`` then spoils one argument at a time:

* wrong types: a string, ``None`` (unless ``None`` is the documented default), a dict, a
  float where an int is wanted, a number where a string is wanted, a non-callable where a
  callable is wanted;
* wrong shapes: an array where a number is wanted, a number or a 2-D array where a 1-D
  array is wanted (and vice versa), a non-square matrix, arrays of mismatched lengths;
* NaN and inf (in a number, in one element of an array, returned by a callable);
* empty arrays;
* zero and negative values of the physical quantities that must be positive (negative only
  for the non-negative ones).

Each spoiled call must raise ``ValueError`` or ``TypeError`` whose message names the
argument (``pytest.raises(..., match=<name>)``): no other exception, no warning (pytest
runs with warnings as errors), and no result returned in silence. Each valid call must
return a finite result, so that the table cannot drift out of date unnoticed.

To add a module: put its name in ``VALIDATED_MODULES`` and append its entries with ``add``
below the last section (one section per module). ``test_table_is_complete`` fails when a
callable in a listed module's ``__all__`` has no entry, so new functions are not forgotten.
"""

from __future__ import annotations

import dataclasses
import importlib
import inspect
import math
import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path

import control
import numpy as np
import pytest
from matplotlib.figure import Figure

import flightlib
from flightlib import adjoint as ad
from flightlib import admittances as adm
from flightlib import aerodynamics as aero
from flightlib import (
    aircraft,
    answers,
    checks,
    explorers,
    level_crossings,
    mode_sensitivity,
    modes,
    plotting,
    routh,
    tables,
)
from flightlib import linear_systems as ls
from flightlib import propeller as pr
from flightlib import random_processes as rp
from flightlib import system_functions as sf
from flightlib import transforms as tr
from flightlib import turbulence as tb
from flightlib import variable_systems as vs
from flightlib import wind_models as wm
from flightlib import wind_synthesis as ws

#: Modules whose public callables must all be in the table.
VALIDATED_MODULES = [
    "flightlib.transforms",
    "flightlib.random_processes",
    "flightlib.turbulence",
    "flightlib.level_crossings",
    "flightlib.modes",
    "flightlib.mode_sensitivity",
    "flightlib.aircraft",
    "flightlib.checks",
    "flightlib.answers",
    "flightlib.tables",
    "flightlib.admittances",
    "flightlib.routh",
    "flightlib.linear_systems",
    "flightlib.system_functions",
    "flightlib.wind_models",
    "flightlib.wind_synthesis",
    "flightlib.adjoint",
    "flightlib.variable_systems",
    "flightlib.aerodynamics",
    "flightlib.propeller",
    "flightlib.plotting",
    "flightlib.explorers",
]


@dataclass(frozen=True)
class Entry:
    """One valid call of ``func`` and the facts about its arguments that the mutations use.

    ``valid`` maps argument names to valid values. The kind of each value decides its
    generic mutations: a Python int is an integer argument, a float a real number, a complex
    a complex number, an ndarray an array, a str a choice (or free text, if listed in
    ``text``), a bool a flag, a callable a function argument, a Mapping a dict argument;
    anything else (a derivative set, a control system) is an object whose type is checked.
    """

    id: str
    func: Callable
    valid: dict
    positive: tuple = ()       # physical: zero and negative refused
    nonnegative: tuple = ()    # physical: negative refused
    ndim: dict = field(default_factory=dict)     # array name -> allowed numbers of dimensions
    square: tuple = ()         # matrices that must be square
    matched: tuple = ()        # pairs (a, b): a must match b in length (or broadcast with it)
    text: tuple = ()           # str arguments that are free text, not a choice
    allow: dict = field(default_factory=dict)    # name -> mutation kinds legitimately accepted
    unchecked: tuple = ()      # arguments that accept any object (with a reason where listed)


TABLE: list[Entry] = []


def add(func, valid, *, id=None, **facts):
    """Append an entry; ``id`` defaults to the function's module and name."""
    name = id or f"{func.__module__.removeprefix('flightlib.')}.{func.__qualname__}"
    TABLE.append(Entry(name, func, valid, **facts))


#: Result containers in the listed modules' ``__all__``: frozen dataclasses the library
#: returns, which users read but do not build (their methods with arguments have entries).
RESULT_TYPES = {
    tr.FourierSeries, tr.PartialFraction, rp.Correlation, rp.Spectrum, rp.SpectralMoments,
    rp.ProcessRecord, tb.RandomFourierModes, modes.Mode, modes.ModeShape,
    mode_sensitivity.EigenvalueSensitivity, mode_sensitivity.RootSweep, checks.Check,
    answers.Verdict,
    adm.FrequencyResponse, ls.Eigensystem, ls.ModalProperties, ls.ChainFactors,
    ws.EnsembleStatistics, ws.Synthesis, ad.MonteCarloVariance, pr.BladeState,
    sf.WronskianGreenFunction, sf.StateSystemFunction, plotting.Block, plotting.Arrow,
    pr.TransferLines, pr.LoadSpectrum,
}

#: Public functions without parameters: nothing to validate (the meta-test checks that).
NO_ARGUMENTS = {
    explorers.all_explorers,
    explorers.Explorer,   # abstract: its subclasses are driven by tests/test_explorers.py
    tr.laplace_table, aircraft.b747_longitudinal, aircraft.b747_lateral,
    aircraft.vtol_hover_exercise_2_4, checks.ledger_dir, sf.table1, ws.appendix3_fit,
    plotting.show_book_figures,   # registers a formatter in IPython; outside it, nothing
}


# ======================================================================================
# flightlib.transforms
# ======================================================================================
_t_sym = np.linspace(-np.pi, np.pi, 33)
add(tr.fourier_series_coefficients, dict(x=np.cos(_t_sym), t=_t_sym, n_max=3),
    nonnegative=("n_max",), ndim={"t": (1,)}, matched=(("x", "t"),))
_t_ft = np.linspace(-10.0, 10.0, 201)
add(tr.fourier_transform, dict(x=np.exp(-_t_ft**2), t=_t_ft, omega=np.array([0.0, 1.0])),
    ndim={"t": (1,), "omega": (0, 1)}, matched=(("x", "t"),))
_w_ft = np.linspace(-20.0, 20.0, 401)
add(tr.inverse_fourier_transform,
    dict(X=np.sqrt(np.pi) * np.exp(-_w_ft**2 / 4), omega=_w_ft, t=np.array([0.0, 0.5])),
    ndim={"omega": (1,), "t": (0, 1)}, matched=(("X", "omega"),))
_t_lt = np.linspace(0.0, 20.0, 201)
add(tr.laplace_transform, dict(x=np.exp(-_t_lt), t=_t_lt, s=np.array([1.0, 2.0 + 1.0j])),
    ndim={"t": (1,), "s": (0, 1)}, matched=(("x", "t"),))
add(tr.unit_pulse, dict(t=np.linspace(0.0, 1.0, 11), T=0.2, eps=0.5, shape="triangle"),
    positive=("eps",), ndim={"t": (0, 1)})
add(tr.partial_fractions, dict(num=np.array([1.0]), den=np.array([1.0, 3.0, 2.0])),
    ndim={"num": (1,), "den": (1,)})
add(tr.heaviside_inverse,
    dict(num=np.array([1.0]), den=np.array([1.0, 3.0, 2.0]), t=np.linspace(0.0, 5.0, 11)),
    ndim={"num": (1,), "den": (1,), "t": (1,)})
add(tr.final_value, dict(num=np.array([1.0]), den=np.array([1.0, 3.0, 2.0, 0.0])),
    ndim={"num": (1,), "den": (1,)})
add(tr.initial_value, dict(num=np.array([1.0, 2.0]), den=np.array([1.0, 4.0, 3.0])),
    ndim={"num": (1,), "den": (1,)})
add(tr.spring_mass_damper_step, dict(zeta=0.5, omega_n=2.0, t=np.linspace(0.0, 5.0, 11)),
    positive=("omega_n",), nonnegative=("zeta",))
# Methods of the result containers that take input.
_series = tr.fourier_series_coefficients(np.cos(_t_sym), _t_sym, 3)
add(_series.evaluate, dict(t=np.array([0.0, 1.0])), id="transforms.FourierSeries.evaluate")
_fractions = tr.partial_fractions([1.0], [1.0, 2.0, 5.0])
add(_fractions.term_responses, dict(t=np.linspace(0.0, 1.0, 5)), ndim={"t": (1,)},
    id="transforms.PartialFraction.term_responses")
add(_fractions.real_terms, dict(t=np.linspace(0.0, 1.0, 5), tol=1e-9), ndim={"t": (1,)},
    positive=("tol",), id="transforms.PartialFraction.real_terms")


# ======================================================================================
# flightlib.random_processes
# ======================================================================================
_k = np.arange(64)
_x = np.sin(0.3 * _k) + 0.5 * np.cos(1.1 * _k)
_y = np.cos(0.3 * _k)
add(rp.time_average, dict(x=_x), ndim={"x": (1, 2)})
add(rp.ensemble_average, dict(x=np.stack([_x, _y])), ndim={"x": (2,)})
add(rp.autocorrelation, dict(x=_x, dt=0.1, max_lag=0.5, y=_y, demean=True),
    positive=("dt",), nonnegative=("max_lag",), ndim={"x": (1, 2), "y": (1, 2)},
    matched=(("y", "x"),))
add(rp.spectrum_function,
    dict(x=_x, dt=0.1, y=_y, nperseg=32, noverlap=16, window="hann", detrend="constant"),
    positive=("dt", "nperseg"), nonnegative=("noverlap",), ndim={"x": (1, 2), "y": (1, 2)},
    matched=(("y", "x"),))
add(rp.phi_from_onesided_hz, dict(f_hz=np.array([0.0, 1.0, 2.0]), G=np.array([1.0, 0.5, 0.2])),
    nonnegative=("f_hz",), matched=(("G", "f_hz"),))
add(rp.onesided_hz_from_phi, dict(omega=np.array([0.0, 1.0, 2.0]), Phi=np.array([1.0, 0.5, 0.2])),
    nonnegative=("omega",), matched=(("Phi", "omega"),))
_lags = np.array([-1.0, 0.0, 2.0])
_freqs = np.array([-1.0, 0.0, 3.0])
add(rp.exponential_correlation, dict(tau=_lags, sigma=2.0, tau_c=1.5),
    positive=("tau_c",), nonnegative=("sigma",))
add(rp.exponential_spectrum, dict(omega=_freqs, sigma=2.0, tau_c=1.5),
    positive=("tau_c",), nonnegative=("sigma",))
add(rp.gaussian_correlation, dict(tau=_lags, sigma=2.0, Omega=3.0),
    positive=("Omega",), nonnegative=("sigma",))
add(rp.gaussian_spectrum, dict(omega=_freqs, sigma=2.0, Omega=3.0),
    positive=("Omega",), nonnegative=("sigma",))
add(rp.second_order_spectrum, dict(omega=_freqs, sigma=2.0, omega_n=1.5, zeta=0.3),
    positive=("omega_n", "zeta"), nonnegative=("sigma",))
# spectral_moments takes a callable or samples: one entry for each form.
add(rp.spectral_moments,
    dict(spectrum=lambda w: rp.gaussian_spectrum(w, 1.0, 2.0), omega_max=40.0),
    positive=("omega_max",), allow={"omega_max": {"inf"}},  # the default is infinity
    id="random_processes.spectral_moments[callable]")
_grid = np.linspace(-30.0, 30.0, 301)
add(rp.spectral_moments, dict(spectrum=rp.gaussian_spectrum(_grid, 1.0, 2.0), omega=_grid),
    ndim={"spectrum": (1,), "omega": (1,)},
    matched=(("omega", "spectrum"),), id="random_processes.spectral_moments[samples]")
add(rp.gaussian_pdf, dict(v=_lags, sigma=2.0), positive=("sigma",))
add(rp.gaussian_cdf, dict(v=_lags, sigma=2.0), positive=("sigma",))
add(rp.normal_pdf, dict(v=np.array([[0.1, 0.2], [0.0, -1.0]]),
                        M=np.array([[1.0, 0.2], [0.2, 2.0]])),
    ndim={"M": (2,)}, square=("M",), matched=(("v", "M"),))
add(rp.bivariate_normal_pdf,
    dict(v1=_lags, v2=np.array([0.5, 0.0, -1.0]), sigma1=1.0, sigma2=2.0, sigma12=0.5),
    positive=("sigma1", "sigma2"), matched=(("v2", "v1"),))
add(rp.two_time_pdf, dict(v1=_lags, v2=np.array([0.5, 0.0, -1.0]), sigma=1.0, R=0.3),
    positive=("sigma",), matched=(("v2", "v1"),))
add(rp.slope_joint_pdf, dict(v=_lags, vdot=np.array([0.5, 0.0, -1.0]), sigma=1.0,
                             sigma_dot=2.0),
    positive=("sigma", "sigma_dot"), matched=(("vdot", "v"),))
add(rp.synthesis_correlation, dict(spectrum=lambda w: rp.gaussian_spectrum(w, 1.0, 2.0),
                                  duration=20.0, dt=0.25, lags=np.array([0.0, 1.0, 2.0])),
    positive=("duration", "dt"), ndim={"lags": (0, 1)})
add(rp.gaussian_process,
    dict(spectrum=lambda w: rp.gaussian_spectrum(w, 1.0, 2.0), duration=6.4, dt=0.1, rng=1,
         n_paths=2),
    positive=("duration", "dt", "n_paths"), allow={"rng": {"array"}})  # an int array seeds


# ======================================================================================
# flightlib.level_crossings
# ======================================================================================
_levels = np.array([0.0, 1.0, 2.5])
for _f in (level_crossings.crossing_rate, level_crossings.return_period,
           level_crossings.peak_distribution):
    _extra = {"direction": "both"} if _f is level_crossings.crossing_rate else {}
    add(_f, dict(level=_levels, sigma=1.0, sigma_dot=2.0, **_extra),
        positive=("sigma", "sigma_dot"))
add(level_crossings.failure_probability,
    dict(level=_levels, sigma=1.0, sigma_dot=2.0, duration=10.0, n_intervals=100),
    positive=("sigma", "sigma_dot", "n_intervals"), nonnegative=("duration",))
_tau = np.linspace(0.0, 10.0, 101)
add(level_crossings.characteristic_time, dict(tau=_tau, rho=np.exp(-_tau)),
    nonnegative=("tau",), ndim={"tau": (1,), "rho": (1,)}, matched=(("rho", "tau"),))
add(level_crossings.count_upcrossings, dict(x=_x, level=0.5), ndim={"x": (1, 2)})
add(level_crossings.sampled_peak_ratio, dict(rho_1=0.995, rho_2=0.981))   # rho_2 >= 2 rho_1^2 - 1
add(level_crossings.count_peaks, dict(x=_x, level=0.5), ndim={"x": (1, 2)},
    allow={"level": {"inf", "-inf"}})  # the default -inf counts every peak


# ======================================================================================
# flightlib.turbulence
# ======================================================================================
add(tb.effective_scale, dict(L=266.7, component="w", form="MIL-HDBK-1797"), positive=("L",))
for _f in (tb.dryden_spectrum, tb.von_karman_spectrum):
    add(_f, dict(frequency=np.array([0.0, 0.01, 0.1]), sigma=2.0, L=300.0, component="v",
                 V=50.0, form="MIL-F-8785C", onesided=False),
        positive=("L", "V"), nonnegative=("sigma",))
add(tb.noise_strength, dict(noise="unit"))
for _f in (tb.dryden_filter, tb.von_karman_filter):
    add(_f, dict(sigma=2.0, L=300.0, V=50.0, component="w", form="MIL-HDBK-1797",
                 noise="unit"),
        positive=("L", "V"), nonnegative=("sigma",))
_H = tb.dryden_filter(1.0, 300.0, 100.0, component="w")
add(tb.filter_variance, dict(system=_H, noise="MIL"))
add(tb.simulate_filter, dict(system=_H, duration=2.0, dt=0.1, rng=1, noise="MIL", n_records=2),
    positive=("duration", "dt", "n_records"), allow={"rng": {"array"}})  # an int array seeds


# ======================================================================================
# flightlib.modes
# ======================================================================================
_lon = dict(X_u=-0.02, X_w=0.05, Z_u=-0.2, Z_w=-0.5, M_u=0.002, M_w=-0.01, M_q=-2.0,
            U0=100.0, M_wdot=-0.001, Z_q=0.5, g=9.81, X_dE=0.1, Z_dE=-10.0, M_dE=-5.0,
            X_dth=2.0, Z_dth=-0.1, M_dth=0.01)
_lat = dict(Y_v=-0.1, L_beta=-5.0, L_p=-1.0, L_r=0.3, N_beta=1.0, N_p=-0.05, N_r=-0.2,
            U0=100.0, Y_p=0.1, Y_r=0.2, g=9.81, Ystar_dA=0.0, Ystar_dR=0.02, L_dA=2.0,
            L_dR=0.1, N_dA=-0.01, N_dR=-1.0)
add(modes.LongitudinalDerivatives, _lon, positive=("g",), nonnegative=("U0",))
add(modes.LateralDerivatives, _lat, positive=("U0", "g"))
_dlon = modes.LongitudinalDerivatives(**_lon)
_dlat = modes.LateralDerivatives(**_lat)
for _f in (modes.longitudinal_matrix, modes.longitudinal_input_matrix,
           modes.longitudinal_quartic, modes.short_period_approximation,
           modes.phugoid_approximation):
    add(_f, dict(derivatives=_dlon))
for _f in (modes.lateral_matrix, modes.lateral_input_matrix,
           modes.roll_subsidence_approximation, modes.dutch_roll_approximation):
    add(_f, dict(derivatives=_dlat))
add(modes.state_space, dict(derivatives=_dlon))
add(modes.state_matrix, dict(derivatives=_dlat))
_Alon = modes.longitudinal_matrix(_dlon)
_Alat = modes.lateral_matrix(_dlat)
add(modes.stability_quartic, dict(A=_Alon), ndim={"A": (2,)}, square=("A",))
add(modes.classify_longitudinal_modes, dict(A=_Alon), ndim={"A": (2,)}, square=("A",))
add(modes.classify_lateral_modes, dict(A=_Alat), ndim={"A": (2,)}, square=("A",))
add(modes.damping_and_frequency, dict(eigenvalues=np.array([-0.3 + 0.9j, -0.1 + 0.0j])))
add(modes.quadratic_roots, dict(zeta=0.3, omega_n=2.0), positive=("omega_n",))
add(modes.Mode.from_eigenvalue, dict(name="phugoid", eigenvalue=-0.0033 + 0.0672j),
    text=("name",), allow={"name": {"empty"}},  # a label; an empty one does no harm
    id="modes.Mode.from_eigenvalue")
_sp = complex(modes.classify_longitudinal_modes(_Alon)[-1].eigenvalues[0])
add(modes.mode_shape,
    dict(A=_Alon, eigenvalue=_sp, normalise_to=3, states=("u", "w", "q", "theta"),
         scale=np.array([100.0, 100.0, 1.0, 1.0])),
    positive=("scale",), nonnegative=("normalise_to",), ndim={"A": (2,), "scale": (1,)},
    square=("A",), matched=(("scale", "A"),))
add(modes.lanchester_phugoid, dict(U0=100.0, g=9.81), positive=("U0", "g"))
add(modes.free_response,
    dict(A=np.array([[-1.0, 1.0], [0.0, -2.0]]), x0=np.array([1.0, 0.0]),
         t=np.linspace(0.0, 1.0, 11)),
    ndim={"A": (2,), "x0": (1,), "t": (1,)}, square=("A",), matched=(("x0", "A"),))
add(modes.transfer_function,
    dict(sys=modes.state_space(_dlon), output="q", input="delta_E", rtol=1e-9),
    nonnegative=("rtol",))


# ======================================================================================
# flightlib.mode_sensitivity
# ======================================================================================
add(mode_sensitivity.eigenvalue_sensitivity, dict(A=_Alon), ndim={"A": (2,)}, square=("A",))
add(mode_sensitivity.derivative_sensitivity, dict(derivatives=_dlon, name="M_q"))
add(mode_sensitivity.root_sweep,
    dict(derivatives=_dlon, name="M_w", values=np.linspace(-0.02, 0.0, 4)),
    ndim={"values": (1,)})
add(mode_sensitivity.stability_boundary,
    dict(derivatives=aircraft.third_oscillatory_example(), name="M_w", low=0.0048,
         high=0.006))
add(mode_sensitivity.root_coalescences,
    dict(derivatives=aircraft.third_oscillatory_example(), name="M_w",
         values=np.linspace(0.004, 0.0048, 5)), ndim={"values": (1,)})


# ======================================================================================
# flightlib.aircraft
# ======================================================================================
add(aircraft.etkin_longitudinal_to_mclean,
    dict(dim=dict(aircraft.B747_LONGITUDINAL_DIMENSIONAL), mass=2.887e5, Iy=0.449e8,
         U0=235.9, g=9.81, controls={"Z_dE": -1.0e6}),
    positive=("mass", "Iy", "g"), nonnegative=("U0",))
add(aircraft.primed_lateral, dict(L=1.0, N=0.5, Ix=2.0, Iz=1.0, Izx=0.1),
    positive=("Ix", "Iz"))
add(aircraft.tuck_example, dict(M_u=-2.0e-3))
add(modes.quasi_static_phugoid, dict(A=modes.longitudinal_matrix(aircraft.b747_longitudinal()),
                                     g=9.81), square=("A",), positive=("g",))
add(aircraft.third_oscillatory_example, dict(M_w=0.0048))


# ======================================================================================
# flightlib.checks
# ======================================================================================
add(checks.for_chapter, dict(chapter="99-validation", record=False), text=("chapter",))
add(checks.read_ledger, dict(folder=Path(flightlib.__file__).parent),
    allow={"folder": {"str"}})  # a str is a path; "abc" is refused as a missing folder
# The checker a chapter makes: a mismatch of computed and expected is an AssertionError by
# design (a failed check), so those two take any value; label and tolerances are checked.
# A source check quotes the source's words that print its number and names where they are;
# a reconstruction names its reference, a cross-check its route.
_checker = checks.for_chapter("99-validation", record=False)
add(_checker,
    dict(label="a number", computed=1.0, expected=1.0, kind="source", quote="it is 1.0",
         reference="eq. (1)", rtol=1e-9, atol=0.0),
    text=("label", "quote", "reference"), nonnegative=("rtol", "atol"),
    unchecked=("computed", "expected"), id="checks.for_chapter.check")
add(_checker,
    dict(label="a number", computed=1.0, expected=1.0, kind="reconstruction",
         reference="restored as ln 2"),
    text=("label", "reference"), unchecked=("computed", "expected"),
    id="checks.for_chapter.check (reconstruction)")
add(_checker,
    dict(label="a number", computed=1.0, expected=1.0, kind="cross-check", route="closed form"),
    text=("label", "route"), unchecked=("computed", "expected"),
    id="checks.for_chapter.check (cross-check)")
add(checks.quote_numbers, dict(quote="(0.0489)"), text=("quote",))
add(checks.read_answers, dict(folder=Path(flightlib.__file__).parent),
    allow={"folder": {"str"}})  # a str is a path; "abc" is refused as a missing folder
add(_checker.answer, dict(exercise="99.1", value=1.5, rtol=0.005, atol=0.0, reason="0.5 %"),
    text=("reason",), nonnegative=("rtol", "atol"), id="checks.for_chapter.check.answer")
add(_checker.answer, dict(exercise="99.1", value=1.5, figures=3, reason="three figures"),
    text=("reason",), positive=("figures",), id="checks.for_chapter.check.answer (figures)")
_ANSWERS = {"2.1": {"value": 1.5, "rtol": 0.005, "atol": 0.0}}
add(answers.check_answer, dict(exercise="2.1", value=1.5, answers=_ANSWERS),
    unchecked=("answers",),  # a table or a path (load_answers refuses a missing file)
    allow={"value": {"none"}})  # None is "not answered yet", the handout's template
add(answers.load_answers, dict(path=Path(__file__).parent / "data" / "answers.json"),
    allow={"path": {"str"}})  # a str is a path; "abc" is refused as a missing file
add(answers.answer_text, dict(value=1.5))
add(answers.tolerance_text, dict(rtol=0.005, atol=0.0, figures=3), nonnegative=("rtol", "atol"),
    positive=("figures",))
add(checks.code_fingerprint, dict(chapter=Path(__file__).parent.parent / "chapters"
                                  / "01-transforms.md"),
    unchecked=("chapter",))  # a path; jupytext refuses what is not a readable chapter


# ======================================================================================
# flightlib.tables
# ======================================================================================
add(tables.Table, dict(rows=[["a", "b"]], header=["x", "y"], caption="c"),
    text=("caption",), unchecked=("rows", "header"))  # sequences of strings, checked by hand


# ======================================================================================
# flightlib.admittances
# ======================================================================================
_t_adm = np.array([-1.0, 0.0, 0.5, 2.0])   # negative times are allowed: the response is zero
for _f in (adm.first_order_impulse, adm.first_order_indicial):
    add(_f, dict(t=_t_adm, T=2.0), positive=("T",))
for _f in (adm.second_order_impulse, adm.second_order_indicial):
    add(_f, dict(t=_t_adm, zeta=0.3, omega_n=2.0), positive=("omega_n",))  # zeta < 0: unstable
_w_adm = np.array([0.0, 1.0, 3.0])
add(adm.first_order_frequency_response, dict(omega=_w_adm, T=2.0),
    positive=("T",), nonnegative=("omega",))
add(adm.second_order_frequency_response, dict(omega=_w_adm, zeta=0.2, omega_n=1.5),
    positive=("omega_n",), nonnegative=("omega",))
add(adm.resonance_peak, dict(zeta=0.2), positive=("zeta",))
add(adm.singularity_frequency_response,
    dict(omega=_w_adm, zeros=np.array([-2.0 + 0.0j]), poles=np.array([-1.0 + 1.0j, -1.0 - 1.0j]),
         gain=3.0),
    ndim={"omega": (1,), "zeros": (1,), "poles": (1,)},
    allow={"zeros": {"empty"}, "poles": {"empty"}})  # no zeros (or poles) is a valid system


# ======================================================================================
# flightlib.routh (a zero or negative leading coefficient is the "zero"/"negative" spoiling
# of the first element; the mutations spoil the last, c_0, which may be any real number)
# ======================================================================================
_cubic = np.array([1.0, 6.0, 11.0, 6.0])
for _f in (routh.routh_test_functions, routh.routh_array, routh.hurwitz_determinants,
           routh.etkin_conditions):
    add(_f, dict(coefficients=_cubic), ndim={"coefficients": (1,)})
add(routh.routh_discriminant, dict(coefficients=np.array([1.0, 2.0, 3.0, 4.0, 5.0])),
    ndim={"coefficients": (1,)})
add(routh.is_stable_polynomial, dict(coefficients=_cubic, method="test_functions"),
    ndim={"coefficients": (1,)})
add(routh.right_half_plane_count, dict(coefficients=np.array([1.0, -1.0, 2.0, 8.0]),
                                       epsilon=1e-9),
    ndim={"coefficients": (1,)}, positive=("epsilon",))


# ======================================================================================
# flightlib.linear_systems
# ======================================================================================
_A2 = np.array([[0.0, 1.0], [-2.0, -3.0]])       # eigenvalues -1, -2
_sq = {"A": (2,)}
add(ls.state_space, dict(A=_A2, C=np.array([0.0, 1.0]), output=np.array([[1.0, 0.0]]),
                         feedthrough=np.array([[0.0]])),
    ndim={"A": (2,), "C": (1, 2), "output": (2,), "feedthrough": (2,)}, square=("A",),
    matched=(("C", "A"), ("output", "A")))
add(ls.input_matrix, dict(C=np.array([[0.0], [1.0]]), A=_A2, name="C"),
    ndim={"C": (1, 2), "A": (2,)}, square=("A",), text=("name",), matched=(("C", "A"),))
add(ls.transfer_matrix, dict(A=_A2, C=np.array([0.0, 1.0]), s=np.array([1j, 2.0 + 1j])),
    ndim={"A": (2,), "C": (1, 2), "s": (0, 1)}, square=("A",), matched=(("C", "A"),))
for _f in (ls.characteristic_polynomial, ls.adjugate_polynomial, ls.modal_residues):
    add(_f, dict(A=_A2), ndim=_sq, square=("A",))
add(ls.adjugate, dict(M=np.array([[1.0, 2.0j], [3.0, 4.0]])), ndim={"M": (2,)}, square=("M",))
add(ls.characteristic_adjugate, dict(A=_A2, s=np.array([-1.0, 1j])),
    ndim={"A": (2,), "s": (0, 1)}, square=("A",))
add(ls.adjugate_eigenvectors, dict(A=_A2, eigenvalue=-1.0 + 0.0j, rtol=1e-7),
    ndim=_sq, square=("A",), positive=("rtol",))
add(ls.reciprocal_basis, dict(U=np.array([[1.0, 1.0], [0.0, 1.0]])), ndim={"U": (2,)},
    square=("U",))
add(ls.eigensystem, dict(A=_A2, rtol=1e-7), ndim=_sq, square=("A",), positive=("rtol",))
add(ls.eigensystem(_A2).diagonalised, dict(A=_A2), ndim=_sq, square=("A",),
    id="linear_systems.Eigensystem.diagonalised")
add(ls.autonomous_solution,
    dict(A=_A2, y0=np.array([1.0, 0.0]), t=np.linspace(0.0, 1.0, 5), method="expm"),
    ndim={"A": (2,), "y0": (1,), "t": (1,)}, square=("A",), matched=(("y0", "A"),))
add(ls.modal_properties, dict(eigenvalue=-0.1 + 2.0j))
add(ls.mode_time_history,
    dict(eigenvalue=-0.1 + 2.0j, eigenvector=np.array([1.0, -0.5 + 0.2j]),
         t=np.linspace(0.0, 1.0, 5)),
    ndim={"eigenvector": (1,), "t": (1,)})
_M2, _D2, _K2 = np.eye(2), np.array([[0.4, 0.0], [0.0, 0.1]]), np.array([[4.0, -1.0],
                                                                          [-1.0, 2.0]])
add(ls.second_order_system, dict(M=_M2, D=_D2, K=_K2, F=np.array([[1.0], [0.0]])),
    ndim={"M": (2,), "D": (2,), "K": (2,), "F": (1, 2)}, square=("M", "D", "K"),
    matched=(("D", "M"), ("K", "M"), ("F", "M")))
add(ls.natural_characteristic_matrix, dict(M=_M2, D=_D2, K=_K2, s=np.array([1j, 2j])),
    ndim={"M": (2,), "D": (2,), "K": (2,), "s": (0, 1)}, square=("M", "D", "K"),
    matched=(("D", "M"), ("K", "M")))
add(ls.chain_factors, dict(coefficients=np.array([1.0, 3.0, 4.0, 2.0]), imag_tol=1e-9),
    ndim={"coefficients": (1,)}, nonnegative=("imag_tol",))
_w_ls = np.linspace(-2.0, 2.0, 5)
_G_ls = 1.0 / (1.0 + 1j * _w_ls)
add(ls.output_spectrum, dict(G=_G_ls, Phi_in=np.full(5, 2.0)),
    ndim={"G": (1, 3), "Phi_in": (1, 3)}, matched=(("Phi_in", "G"),))
add(ls.output_spectrum, dict(G=_G_ls[None, None, :], Phi_in=np.full((1, 1, 5), 2.0)),
    ndim={"G": (1, 3), "Phi_in": (1, 3)}, matched=(("Phi_in", "G"),),
    id="linear_systems.output_spectrum[matrix]")
add(ls.spectral_mean_square, dict(omega=np.linspace(0.0, 1.0, 11), Phi=np.ones(11)),
    ndim={"omega": (1,)}, matched=(("Phi", "omega"),))
add(ls.white_noise_covariance, dict(A=_A2, C=np.array([0.0, 1.0]), Phi0=1.0),
    ndim={"A": (2,), "C": (1, 2)}, square=("A",), nonnegative=("Phi0",),
    matched=(("C", "A"),))


# ======================================================================================
# flightlib.system_functions (altitude [km], spatial frequency [rad/km])
# ======================================================================================
_truth = wm.truth_filter()
_w_sf = np.array([0.0, 0.1])
add(sf.frozen_transfer_function, dict(filt=_truth, omega=_w_sf, h=np.array([2.0, 8.0])),
    nonnegative=("omega",), ndim={"omega": (0, 1), "h": (0, 1)})
add(sf.frozen_spectrum, dict(filt=_truth, omega=_w_sf, h=np.array([8.0])),
    nonnegative=("omega",), ndim={"omega": (0, 1), "h": (0, 1)})
add(sf.frozen_variance, dict(filt=_truth, h=np.array([2.0, 8.0])), ndim={"h": (0, 1)})
add(sf.system_function,
    dict(filt=_truth, omega=np.array([0.1]), altitudes=np.linspace(2.0, 4.0, 3),
         initial="frozen", rtol=1e-6),
    nonnegative=("omega",), positive=("rtol",), ndim={"omega": (0, 1), "altitudes": (1,)})
add(sf.slowly_varying_system_function,
    dict(filt=_truth, omega=np.array([0.1, 1.0]), altitudes=np.linspace(2.0, 4.0, 5),
         n_corrections=2),
    nonnegative=("omega", "n_corrections"), ndim={"omega": (0, 1), "altitudes": (1,)})
add(sf.euler_system_function, dict(omega=np.array([2.0]), t=3.0, a=1.5, causal=True),
    positive=("omega", "t", "a"), ndim={"omega": (0, 1)})
# the differential equation also gives omega = 0 (H = t/(a + 1)); the closed form refuses it
add(sf.euler_system_function_numeric, dict(omega=np.array([2.0]), t=3.0, a=1.5, rtol=1e-8),
    positive=("t", "a", "rtol"), nonnegative=("omega",), ndim={"omega": (0, 1)})
_H_sf = (lambda s: (s + 2) / (s**2 + 0.5 * s + 3), lambda s: (2 * s + 1) / (s**2 + s + 2))
add(sf.table1_inverse,
    dict(H1=np.array([f(0.1j) for f in _H_sf]), H2=np.array([f(0.01j) for f in _H_sf]),
         omega1=0.1, omega2=0.01),
    positive=("omega1", "omega2"), ndim={"H1": (0, 1), "H2": (0, 1)}, matched=(("H2", "H1"),))
add(sf.wronskian_green_function,
    dict(filt=_truth, tau=2.0, h=np.array([2.0, 3.0]), rtol=1e-8, atol=1e-10),
    positive=("rtol", "atol"), nonnegative=("tau", "h"), ndim={"h": (0, 1)})  # in 0-20 km


def _A_cascade(t):                 # a one-state filter driving a one-state lag (times in s)
    return np.array([[-1.0, 0.0], [1.0, -2.0 - 0.1 * t]])


_cascade = ad.TimeVaryingSystem(_A_cascade, lambda t: np.array([1.0, 0.0]),
                                lambda t: np.array([0.5, 1.0]), 0.0, np.zeros((2, 2)))
add(sf.state_system_function,
    dict(system=_cascade, omega=np.array([0.0, 1.0]), t_end=1.0, initial="frozen", split=1,
         n_derivatives=1, rtol=1e-6, atol=1e-8, dense=True),
    positive=("t_end", "split", "rtol", "atol"), nonnegative=("omega", "n_derivatives"),
    ndim={"omega": (0, 1)})
_ssf = sf.state_system_function(_cascade, [0.5], 1.0, split=1, n_derivatives=1, rtol=1e-6)
for _f in (_ssf.states, _ssf.output, _ssf.rate, _ssf.derivatives):
    add(_f, dict(t=0.5), nonnegative=("t",),
        id=f"system_functions.StateSystemFunction.{_f.__name__}")
add(sf.taylor_remainder_moment,
    dict(system=_cascade, t1=1.0, tau=np.linspace(0.0, 1.0, 5), split=1, order=2, past=10.0,
         n_past=11, rtol=1e-8),
    positive=("t1", "split", "order", "past", "n_past", "rtol"), nonnegative=("tau",),
    ndim={"tau": (1,)})


# ======================================================================================
# flightlib.wind_models (altitude [km]; the coefficients a0, a1 may take either sign: the
# report's a1 is negative below 6 km; small grids keep the integrations and fits fast)
# ======================================================================================
_h_knots = np.linspace(0.0, 20.0, 6)
add(wm.ShapingFilter,
    dict(altitudes=_h_knots, a0=np.full(6, 0.3), a1=np.linspace(-0.1, 0.9, 6),
         b0=np.full(6, 2.0), b1=np.full(6, 3.0)),
    ndim={k: (1,) for k in ("altitudes", "a0", "a1", "b0", "b1")},
    matched=tuple((k, "altitudes") for k in ("a0", "a1", "b0", "b1")))
add(_truth.coefficients, dict(h=np.array([2.0, 8.0]), check=True),
    id="wind_models.ShapingFilter.coefficients")
add(_truth.matrices, dict(h=np.array([2.0, 8.0]), check=True),
    id="wind_models.ShapingFilter.matrices")
add(wm.truth_filter, dict(n_knots=21), positive=("n_knots",))
add(wm.as_shaping_filter, dict(filt=_truth, name="filt"), text=("name",))
add(wm.mean_wind_profile, dict(h=np.array([2.0, 11.5]), peak=25.0, h_peak=11.5, width=4.0),
    positive=("width",))   # h [km], peak wind and its altitude of either sign
_h_wm = np.linspace(0.0, 4.0, 5)
add(wm.filter_covariance, dict(filt=_truth, altitudes=_h_wm), ndim={"altitudes": (1,)})
add(wm.filter_variance, dict(filt=_truth, altitudes=_h_wm, state=True, rtol=1e-10),
    ndim={"altitudes": (1,)}, positive=("rtol",))
add(wm.step_transitions, dict(filt=_truth, altitudes=_h_wm, rtol=1e-8),
    ndim={"altitudes": (1,)}, positive=("rtol",))
add(wm.simulate_profiles, dict(filt=_truth, altitudes=_h_wm, n=3, rng=1, mean=np.ones(5)),
    ndim={"altitudes": (1,), "mean": (1,)}, positive=("n",), matched=(("mean", "altitudes"),),
    allow={"rng": {"array"}})  # an int array seeds

# ======================================================================================
# flightlib.wind_synthesis (from soundings to a filter; small grids keep the fits fast)
# ======================================================================================
_h_syn = np.linspace(0.0, 20.0, 21)
_y_syn = wm.simulate_profiles(_truth, _h_syn, 40, rng=1)
add(ws.ensemble_statistics, dict(profiles=_y_syn, altitudes=_h_syn),
    ndim={"profiles": (2,), "altitudes": (1,)}, matched=(("profiles", "altitudes"),))
_C_syn = wm.filter_covariance(_truth, _h_syn)
add(ws.smooth_covariance, dict(covariance=_C_syn, altitudes=_h_syn, window_km=3.0, polyorder=3),
    ndim={"covariance": (2,), "altitudes": (1,)}, square=("covariance",),
    positive=("window_km", "polyorder"), matched=(("covariance", "altitudes"),))
add(ws.synthesize_from_covariance,
    dict(covariance=_C_syn, altitudes=_h_syn, window_km=3.0, smooth_km=2.0, stable=True,
         iterate=True, denominator=(0.8, 0.2)),
    ndim={"covariance": (2,), "altitudes": (1,)}, square=("covariance",),
    positive=("window_km", "smooth_km"), matched=(("covariance", "altitudes"),))
add(ws.synthesize_shaping_filter,
    dict(profiles=_y_syn, altitudes=_h_syn, smooth_window_km=1.5, window_km=5.0, smooth_km=3.0,
         iterate=False),
    ndim={"profiles": (2,), "altitudes": (1,)},
    positive=("smooth_window_km", "window_km", "smooth_km"),
    matched=(("profiles", "altitudes"),))
add(ws.appendix3_functions,
    dict(t=np.array([0.0, 1000.0, 9500.0]), base=np.e, rate=0.2, period=19000.0, bracket=0.06),
    ndim={"t": (0, 1)}, positive=("base", "period"))   # t [m] and rate of either sign
add(ws.orthonormal_fit,
    dict(covariance=_C_syn, altitudes=_h_syn, h_range=np.array([4.0, 14.0]), step_km=2.0),
    ndim={"covariance": (2,), "altitudes": (1,), "h_range": (1,)}, square=("covariance",),
    positive=("step_km",), matched=(("covariance", "altitudes"),))


# ======================================================================================
# flightlib.adjoint (a one-state system keeps the integrations fast; times in s)
# ======================================================================================
def _A1(t):
    return np.array([[-1.0 - 0.1 * t]])


def _B1(t):
    return np.array([1.0])


def _c1(t):
    return np.array([2.0])


add(ad.TimeVaryingSystem, dict(A=_A1, B=_B1, c=_c1, t0=0.0, P0=np.array([[0.5]])),
    ndim={"P0": (2,)}, square=("P0",), nonnegative=("P0",))   # P0: a covariance
_sys1 = ad.TimeVaryingSystem(_A1, _B1, _c1, 0.0, np.array([[0.5]]))
add(ad.variance_forward, dict(system=_sys1, t=np.array([0.5, 1.0]), rtol=1e-8, state=True),
    positive=("t", "rtol"), ndim={"t": (0, 1)})
add(ad.adjoint_weighting_function,
    dict(system=_sys1, t1=1.0, t2=np.array([0.0, 0.5, 1.0]), rtol=1e-8),
    positive=("t1", "rtol"), nonnegative=("t2",), ndim={"t2": (0, 1)})
add(ad.forward_weighting_function,
    dict(system=_sys1, t2=0.0, t1=np.array([0.5, 1.0]), rtol=1e-8),
    positive=("t1", "rtol"), nonnegative=("t2",), ndim={"t1": (0, 1)})
add(ad.variance_adjoint, dict(system=_sys1, t1=1.0, rtol=1e-8), positive=("t1", "rtol"))
add(ad.variance_monte_carlo, dict(system=_sys1, t_end=1.0, n_paths=10, rng=1, dt=0.25),
    positive=("t_end", "n_paths", "dt"), allow={"rng": {"array"}})  # an int array seeds
add(ad.AscentTrajectory, dict(t_end=100.0, h_end=20.0, p=2.5, scale_height=8.5),
    positive=("t_end", "h_end", "p", "scale_height"))
_traj = ad.AscentTrajectory()
for _f in (_traj.altitude, _traj.climb_rate, _traj.speed, _traj.dynamic_pressure):
    add(_f, dict(t=np.array([0.0, 40.0, 80.0])), nonnegative=("t",),
        id=f"adjoint.AscentTrajectory.{_f.__name__}")
_vehicle_args = {f.name: getattr(ad.LaunchVehicle(), f.name)
                 for f in dataclasses.fields(ad.LaunchVehicle)}
add(ad.LaunchVehicle, _vehicle_args, positive=ad.LaunchVehicle._POSITIVE,
    nonnegative=ad.LaunchVehicle._NONNEGATIVE)   # the arms and gains may take either sign
add(ad.LaunchVehicle().coefficients, dict(t=40.0), nonnegative=("t",),
    id="adjoint.LaunchVehicle.coefficients")
add(ad.combined_system,
    dict(vehicle=ad.LaunchVehicle(), wind=_truth, t0=20.0, output="angle_of_attack"),
    positive=("t0",))
add(ad.mean_wind_response,
    dict(vehicle=ad.LaunchVehicle(), wind=_truth, mean_wind=wm.mean_wind_profile,
         t=np.array([30.0]), t0=20.0, output="wind", method="adjoint", rtol=1e-6),
    positive=("t", "t0", "rtol"), ndim={"t": (0, 1)})
add(ad.optimal_weighting_function,
    dict(autocorrelation=np.array([20.0, 1.0, 0.0]),
         cross_correlation=np.array([1.0, 0.5, 0.25]), dt=0.1),
    positive=("dt",), ndim={"autocorrelation": (1,), "cross_correlation": (1,)},
    matched=(("cross_correlation", "autocorrelation"),))


# ======================================================================================
# flightlib.variable_systems (kernel[k, j] = h(t_k, tau_j) on a periodic grid; frequencies in
# Hz of either sign)
# ======================================================================================
_kern = vs.modulated_filter_kernel(1.0, 0.5, 2 * np.pi, 0.25, 4, 12)
_w_vs = np.cos(2 * np.pi * np.arange(4) / 4)
add(vs.trapezoid_weights, dict(n_tau=3, dt=0.1), positive=("n_tau", "dt"))
add(vs.kernel_output, dict(kernel=_kern, w=_w_vs, dt=0.25), positive=("dt",),
    ndim={"kernel": (2,), "w": (1,)}, matched=(("w", "kernel"),))
add(vs.output_by_route, dict(kernel=_kern, w=_w_vs, dt=0.25, route="frequency"),
    positive=("dt",), ndim={"kernel": (2,), "w": (1,)}, matched=(("w", "kernel"),))
add(vs.time_varying_response, dict(kernel=_kern, dt=0.25, f_i=np.array([-1.0, 0.0, 2.0])),
    positive=("dt",), ndim={"kernel": (2,), "f_i": (0, 1)})
add(vs.impulse_response_spectrum, dict(kernel=_kern, dt=0.25, f_o=np.array([-1.0, 0.0, 2.0])),
    positive=("dt",), ndim={"kernel": (2,), "f_o": (0, 1)})
add(vs.frequency_response_lines,
    dict(kernel=_kern, dt=0.25, f_i=0.5, route="impulse-spectrum"),
    positive=("dt",), ndim={"kernel": (2,)})
add(vs.modulated_filter_kernel, dict(a=1.0, eps=0.5, Omega=2 * np.pi, dt=0.25, n_t=4, n_tau=3),
    positive=("a", "Omega", "dt", "n_t", "n_tau"))
add(vs.modulated_filter_time_varying_response,
    dict(a=1.0, eps=0.5, Omega=2.0, t=np.array([0.0, 0.5]), f_i=np.array([-1.0, 0.3])),
    positive=("a", "Omega"), ndim={"t": (0, 1), "f_i": (0, 1)})
add(vs.modulated_filter_impulse_spectrum,
    dict(a=1.0, eps=0.5, Omega=2.0, tbar=np.array([0.0, 0.5]), f_o=np.array([-1.0, 0.3])),
    positive=("a", "Omega"), ndim={"tbar": (0, 1), "f_o": (0, 1)})


# ======================================================================================
# flightlib.aerodynamics (reduced frequencies k = omega c / 2U; wave numbers in cycles/m)
# ======================================================================================
add(aero.theodorsen, dict(k=np.array([0.1, 0.5, 2.0])), positive=("k",))
add(aero.sears, dict(k=np.array([-1.0, 0.0, 0.5]), reference="leading-edge"))
add(aero.sears_liepmann, dict(k=np.array([-1.0, 0.0, 0.5])))
add(aero.wing_gust_lift,
    dict(k_x=np.array([0.0, 0.1, 0.2]), k_y=np.array([0.0, 0.05, -0.05]), chord=1.0,
         semispan=5.0, speed=50.0, rho=1.225),
    positive=("chord", "semispan", "speed", "rho"), matched=(("k_y", "k_x"),))


# ======================================================================================
# flightlib.propeller (dimensionless: wave numbers in cycles per radius, frequencies in shaft
# orders; few radial nodes and azimuths keep it fast, and the propeller caches its disk
# integrals, so the load spectrum is computed in full once)
# ======================================================================================
add(pr.blade_sum, dict(p=np.array([0.0, 1.0, 3.0, -3.0]), blades=3), positive=("blades",))
_eta = np.linspace(0.2, 1.0, 5)
add(pr.Propeller,
    dict(blades=3, radius=1.5, eta=_eta, chord=0.08 - 0.03 * (_eta - 0.2) / 0.8,
         twist=np.arctan(0.25 / _eta) + 0.07, lift_slope=5.6, drag=0.01, advance_ratio=0.25,
         alpha_T=0.1, tip_speed=200.0, sears="none", n_radial=8),
    positive=("blades", "radius", "eta", "chord", "lift_slope", "tip_speed", "n_radial"),
    nonnegative=("drag", "advance_ratio"), ndim={"eta": (1,), "chord": (1,), "twist": (1,)},
    matched=(("chord", "eta"), ("twist", "eta")))   # twist and alpha_T of either sign
add(pr.generic_three_blade, dict(blades=4, advance_ratio=0.3), positive=("blades",),
    nonnegative=("advance_ratio",))
_prop = pr.generic_three_blade(n_radial=8)
add(_prop.replace, dict(blades=2, drag=0.02), positive=("blades",), nonnegative=("drag",),
    id="propeller.Propeller.replace")
_state = pr.blade_state(_prop)
add(pr.blade_state, dict(prop=_prop))
add(pr.transform_T, dict(alpha_T=0.2))
add(pr.perturbation_matrix,
    dict(prop=_prop, theta=np.array([0.0, 1.0]), frame="hub", state=_state, part="lift"),
    ndim={"theta": (0, 1)})
add(pr.azimuth_harmonics, dict(prop=_prop, n_theta=16, state=_state, part="drag"),
    positive=("n_theta",))
add(pr.steady_loads, dict(prop=_prop, n_theta=16), positive=("n_theta",))
add(pr.point_lines, dict(prop=_prop, n_theta=16, f_eff=0.5), positive=("n_theta",))
_k_wave = np.array([0.1, 0.3, 0.0])
add(pr.propeller_transfer_lines,
    dict(prop=_prop, wavenumber=_k_wave, f_i=0.5, p_max=6, n_theta=16,
         harmonics=pr.azimuth_harmonics(_prop, n_theta=16)),
    nonnegative=("p_max",), positive=("n_theta",), ndim={"wavenumber": (1,)})
add(pr.simulate_gust_response,
    dict(prop=_prop, wavenumber=_k_wave, f_i=0.5, theta1=np.array([0.0, 1.0]), blade=2),
    positive=("blade",), ndim={"wavenumber": (1, 2), "theta1": (0, 1)})
add(pr.lines_from_simulation,
    dict(prop=_prop, wavenumber=_k_wave, f_i=0.5, n_samples=16, blade=1),
    positive=("n_samples", "blade"), ndim={"wavenumber": (1,)})
add(tb.energy_spectrum, dict(k=np.array([0.0, 0.01, 1.0]), sigma=1.0, L=10.0, model="dryden"),
    nonnegative=("k", "sigma"), positive=("L",))   # flightlib.turbulence, used by propeller
add(tb.random_fourier_modes, dict(n_modes=3, sigma=1.0, L=10.0, k_max=2.0, rng=1, model="dryden",
                                 n_grid=50),
    positive=("n_modes", "sigma", "L", "k_max", "n_grid"), allow={"rng": {"array"}})  # seeds
add(pr.load_spectrum,
    dict(prop=_prop, f=np.array([0.0, 3.0]), sigma=2.0, scale=300.0, model="von-karman",
         point=False, p_max=3),
    nonnegative=("sigma", "p_max"), positive=("scale",), ndim={"f": (0, 1)})
add(pr.disk_load_spectrum,
    dict(prop=_prop, f=np.array([0.0, 3.0]), sigma=2.0, scale=300.0, model="dryden", p_max=3),
    nonnegative=("sigma", "p_max"), positive=("scale",), ndim={"f": (0, 1)})
add(pr.point_load_spectrum,
    dict(prop=_prop.replace(sears="per-line"), f=np.array([0.0, 3.0]), sigma=2.0, scale=300.0,
         model="von-karman", decorrelation=0.05, nodes=16),
    nonnegative=("sigma", "decorrelation"), positive=("scale", "nodes"), ndim={"f": (0, 1)})

# ======================================================================================
# flightlib.plotting and flightlib.explorers
# ======================================================================================
_ax = Figure().subplots()
add(plotting.label, dict(ax=_ax, xlabel="t [s]", ylabel="x [m]", title="a title", grid=True),
    text=("xlabel", "ylabel", "title"), allow={"xlabel": {"empty"}, "ylabel": {"empty"},
                                                "title": {"empty"}})
add(plotting.splane, dict(ax=_ax, poles=np.array([-1 + 2j, -1 - 2j]), zeros=np.array([-3.0]),
                          pole_label="poles", zero_label="zeros", color="C0", axes_lines=True),
    ndim={"poles": (0, 1), "zeros": (0, 1)}, text=("pole_label", "zero_label"),
    allow={"poles": {"empty"}, "zeros": {"empty"}, "pole_label": {"empty"},
           "zero_label": {"empty"}})
add(plotting.stem_lines, dict(ax=_ax, x=np.array([1.0, 2.0]), y=np.array([0.5, 0.25]),
                              color="C1", baseline=0.0),
    ndim={"x": (1,), "y": (1,)}, matched=(("x", "y"),), allow={"x": {"empty"}, "y": {"empty"}})
add(plotting.mark_unstable_region, dict(ax=_ax, alpha=0.07), nonnegative=("alpha",))
add(plotting.line_cycle, dict(n=4), positive=("n",))
add(plotting.block, dict(ax=_ax, xy=np.array([1.0, 2.0]), text="S", width=2.0, height=0.8,
                         shape="circle", facecolor="white", fontsize=12.0, linewidth=1.3),
    ndim={"xy": (1,)}, text=("text",), positive=("width", "height", "fontsize"),
    nonnegative=("linewidth",), allow={"text": {"empty"}})   # an empty block is drawable
add(plotting.arrow,
    dict(ax=_ax, start=np.array([0.0, 0.0]), end=np.array([1.0, 0.0]), text="u",
         text_at="end", offset=np.array([0.0, 4.0]), ha="left", va="baseline", color="C1",
         linestyle="--", linewidth=1.4, head=True, curvature=0.2, fontsize=12.0),
    ndim={"start": (1,), "end": (1,), "offset": (1,)}, text=("text",),
    positive=("linewidth", "fontsize"), allow={"text": {"empty"}})   # empty: no label
add(plotting.drawn_text_sizes, dict(fig=_ax.figure))
add(plotting.text_px, dict(fig=_ax.figure, smallest_pt=9.0, shown_px=688.0, natural_px=670.0),
    positive=("smallest_pt", "shown_px", "natural_px"))
add(plotting.book_png, dict(fig=_ax.figure))
add(plotting.text_chunks, dict(fig=_ax.figure))
add(plotting.shown_text_px, dict(pt=9.0, dpi=100.0, natural_px=670.0, shown_px=688.0),
    positive=("pt", "dpi", "natural_px", "shown_px"))
add(plotting.panels, dict(n=3, ncols=2, height=2.6, width=6.7), positive=("n", "ncols", "height",
                                                                          "width"))
add(plotting.polyline_arrow,
    dict(ax=_ax, points=np.array([[0.0, 0.0], [0.0, 1.0], [1.0, 1.0]]), color="C2",
         linewidth=1.4, head=False),
    ndim={"points": (2,)}, positive=("linewidth",))
add(explorers.nice_limit, dict(value=0.37, floor=1e-3), positive=("floor",))
add(explorers.Control, dict(name="zeta", label="ζ [-]", value=0.5, low=0.0, high=2.0, step=0.01,
                            kind="float", options=()),
    text=("name", "label"), unchecked=("options",))



# ======================================================================================
# The mutations and the tests
# ======================================================================================
def _nan_callable(w):
    return np.full(np.shape(w), np.nan)


def _defaults_to_none(func, name) -> bool:
    try:
        parameter = inspect.signature(func).parameters[name]
    except (KeyError, ValueError):
        return False
    return parameter.default is None


def _other_ndims(arr: np.ndarray, allowed) -> list[tuple[str, np.ndarray]]:
    """Versions of ``arr`` with one dimension more and one fewer than allowed."""
    out = []
    low, high = min(allowed), max(allowed)
    if high + 1 not in allowed:
        out.append((f"ndim{high + 1}", np.stack([arr, arr]) if arr.ndim == high else
                    np.reshape(arr, (1,) * (high + 1 - arr.ndim) + arr.shape)))
    if low - 1 >= 0 and low - 1 not in allowed:
        out.append((f"ndim{low - 1}", arr[(0,) * (arr.ndim - low + 1)]))
    return out


def _spoiled(arr: np.ndarray, value) -> np.ndarray:
    out = np.array(arr, dtype=complex if np.iscomplexobj(arr) else float, copy=True)
    out.flat[-1] = value
    return out


def mutations(entry: Entry):
    """Yield (argument, kind, bad value, names the message may give) for one entry."""
    for name, value in entry.valid.items():
        if name in entry.unchecked:
            continue
        names = (name,)
        bad = []
        if isinstance(value, Mapping):
            bad += [("str", "abc"), ("list", [1.0])]
        elif name in entry.text:   # any str is fine text; the empty one is refused below
            bad += [("dict", {})]
        else:
            bad += [("str", "abc"), ("dict", {})]
        if not _defaults_to_none(entry.func, name):
            bad.append(("none", None))
        if isinstance(value, bool):
            bad += [("flag-str", "yes"), ("flag-number", 2.0)]
        elif isinstance(value, int):
            bad += [("float", 1.5), ("nan", math.nan), ("array", np.array([value, value]))]
        elif isinstance(value, (float, complex)):
            nan = complex(math.nan, 0.0) if isinstance(value, complex) else math.nan
            bad += [("nan", nan), ("inf", math.inf), ("-inf", -math.inf),
                    ("array", np.array([value, value]))]
        elif isinstance(value, str):
            bad += [("number", 1.0)]
            bad += [("empty", "")] if name in entry.text else [("choice", "no-such-option")]
        elif isinstance(value, np.ndarray):
            bad += [("nan", _spoiled(value, np.nan)), ("inf", _spoiled(value, np.inf)),
                    ("empty", np.zeros((0,) * max(value.ndim, 1)))]
            if name in entry.ndim:
                bad += _other_ndims(value, entry.ndim[name])
            if name in entry.square:
                bad.append(("nonsquare", value[:, :-1]))
        elif callable(value):
            bad += [("nan-callable", _nan_callable)]
        if name in entry.positive or name in entry.nonnegative:
            if isinstance(value, np.ndarray):
                if name in entry.positive:
                    bad.append(("zero", _spoiled(value, 0.0)))
                bad.append(("negative", _spoiled(value, -1.0)))
            else:
                if name in entry.positive:
                    bad.append(("zero", type(value)(0)))
                bad.append(("negative", -abs(value) if value else type(value)(-1)))
        allowed = entry.allow.get(name, set())
        for kind, spoilt in bad:
            if kind not in allowed:
                yield name, kind, spoilt, names
    for a, b in entry.matched:
        value = entry.valid[a]
        yield a, f"mismatch-{b}", np.array(value)[..., :-1], (a, b)


#: The spoiled calls of each entry, with their labels ``"<argument>-<kind>"``.
CASES = {entry.id: [(f"{name}-{kind}", name, value, names)
                    for name, kind, value, names in mutations(entry)] for entry in TABLE}


@pytest.fixture(autouse=True)
def _private_ledger(tmp_path, monkeypatch):
    """checks.for_chapter writes ledgers: keep any that a mutated call writes out of build/."""
    monkeypatch.setenv("FLIGHTLIB_LEDGER_DIR", str(tmp_path / "ledger"))


def _finite(result) -> bool:
    """True when every number in a result (arrays, tuples, dataclasses) is finite."""
    if dataclasses.is_dataclass(result) and not isinstance(result, type):
        return all(_finite(getattr(result, f.name)) for f in dataclasses.fields(result))
    if isinstance(result, (tuple, list)):
        return all(_finite(r) for r in result)
    if isinstance(result, (control.TransferFunction, control.StateSpace)):
        return all(np.all(np.isfinite(m)) for m in (result.poles(), result.dcgain()))
    if isinstance(result, (str, bytes, type(None))) or callable(result):
        return True
    arr = np.asarray(result)
    return arr.dtype.kind not in "fc" or bool(np.all(np.isfinite(arr)))


@pytest.mark.parametrize("entry", TABLE, ids=[e.id for e in TABLE])
def test_valid_call_gives_a_finite_result(entry):
    assert _finite(entry.func(**entry.valid)), f"{entry.id} returned NaN or inf on valid input"


def _refusal_problem(entry: Entry, name, value, names) -> str | None:
    """What is wrong with how ``entry`` treats its argument ``name`` spoilt to ``value``, or
    None if the call raised ValueError or TypeError naming the argument. A warning counts as
    wrong too: pytest makes it an exception, which is reported with its type."""
    pattern = "|".join(rf"(?<![A-Za-z0-9_]){re.escape(n)}(?![A-Za-z0-9_])" for n in names)
    call = f"{entry.id}({name}={value!r:.60})"
    try:
        result = entry.func(**{**entry.valid, name: value})
    except (ValueError, TypeError) as exc:
        if re.search(pattern, str(exc)):
            return None
        return f"{call} raised {type(exc).__name__} without naming {' or '.join(names)}: {exc}"
    except Exception as exc:                 # any other exception is the finding
        return f"{call} raised {type(exc).__name__} instead of ValueError or TypeError: {exc}"
    return f"{call} returned {result!r:.80} instead of raising ValueError or TypeError"


@pytest.mark.parametrize("entry", TABLE, ids=[e.id for e in TABLE])
def test_bad_argument_is_refused_by_name(entry):
    """Each spoiled call of the entry (one test per entry rather than one per call: pytest's
    own cost per test was most of the time of some 5 000 tests) is refused by name; every
    failing call is listed."""
    cases = CASES[entry.id]
    problems = [p for _, name, value, names in cases
                if (p := _refusal_problem(entry, name, value, names)) is not None]
    assert not problems, (f"{len(problems)} of {len(cases)} spoiled calls not refused by name:\n"
                          + "\n".join(problems))


def test_every_entry_has_spoiled_calls():
    """The grouping loses no case: each entry with a checked argument has its spoiled calls,
    under distinct labels."""
    for entry in TABLE:
        labels = [label for label, *_ in CASES[entry.id]]
        assert len(set(labels)) == len(labels), (entry.id, labels)
        if set(entry.valid) - set(entry.unchecked):
            assert labels, f"{entry.id}: no spoiled call"


def _public_callables(module_name):
    module = importlib.import_module(module_name)
    for public in module.__all__:
        obj = getattr(module, public)
        if callable(obj):
            yield public, obj


def test_table_is_complete():
    """Every callable in a listed module's __all__ has an entry or is a declared exception."""
    covered = {id(e.func) for e in TABLE}
    missing = [f"{m}.{public}" for m in VALIDATED_MODULES for public, obj in _public_callables(m)
               if id(obj) not in covered and obj not in RESULT_TYPES and obj not in NO_ARGUMENTS]
    assert not missing, f"no input-validation entry for {missing}: add one to TABLE"


def test_declared_exceptions_are_honest():
    """Result types are frozen dataclasses; NO_ARGUMENTS functions really take no arguments."""
    for cls in RESULT_TYPES:
        assert dataclasses.is_dataclass(cls) and cls.__dataclass_params__.frozen, cls
    for func in NO_ARGUMENTS:
        assert not inspect.signature(func).parameters, func


def test_every_argument_is_exercised():
    """Each parameter of each tabled callable is in the valid call of one of its entries, so
    every argument gets its mutations (``unchecked`` ones excepted, by declaration)."""
    given: dict[int, set] = {}
    for e in TABLE:
        given.setdefault(id(e.func), set()).update(e.valid)
    for e in TABLE:
        params = {n for n, p in inspect.signature(e.func).parameters.items()
                  if p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD)}
        assert params <= given[id(e.func)], (e.id, params - given[id(e.func)])


def test_entries_describe_their_own_arguments():
    """Every named fact refers to an argument of the valid call, every call binds, and the
    ids (the test names) are unique."""
    assert len({e.id for e in TABLE}) == len(TABLE)
    for e in TABLE:
        named = set(e.positive) | set(e.nonnegative) | set(e.ndim) | set(e.square) | \
            set(e.text) | set(e.allow) | set(e.unchecked) | {n for pair in e.matched for n in pair}
        assert named <= set(e.valid), (e.id, named - set(e.valid))
        inspect.signature(e.func).bind(**e.valid)

