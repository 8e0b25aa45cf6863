"""flightlib: the shared library of the interactive companion to flight in a turbulent atmosphere.

One module per concept of the sources (the architecture is in the repository's
``CONTRIBUTING.md``):

``transforms``        Fourier series, integral and transform; Laplace transform (Etkin 2.3-2.5)
``random_processes``  averages, correlation, spectra, densities, sample paths (Etkin 2.6)
``level_crossings``   extremes: Rice's crossing rate, peaks, failure probability (Etkin 2.6)
``turbulence``        Dryden and von Karman gust spectra, shaping filters, the isotropic
                      energy spectrum (an extension beyond Etkin ch. 2)
``linear_systems``    state, transfer matrix, eigenvectors, modes, random input (Etkin ch. 3),
                      with ``routh`` (stability test functions) and ``admittances``
                      (first- and second-order responses, frequency response)
``modes``, ``aircraft``, ``mode_sensitivity``
                      aircraft longitudinal and lateral modes, data sets, eigenvalue
                      sensitivity and root loci (McLean ch. 2-3)
``propeller``, ``variable_systems``, ``aerodynamics``
                      propeller gust transfer functions; system functions of variable-
                      parameter systems; Theodorsen's and Sears's unsteady functions
                      (Barlow 1970)
``wind_models``, ``wind_synthesis``, ``system_functions``, ``adjoint``
                      nonstationary wind shaping filters and their statistics; a filter
                      identified from soundings (methods 1 and 2); Zadeh's system function;
                      the adjoint method for launch-vehicle loads (NASA/Hayes)
``checks``            the chapters' check cells and the reproduction ledger
``tables``            tables of formatted results, HTML in a notebook and text for nbval
``plotting``          figure helpers; ``explorers`` the ipywidgets apps (one per chapter),
                      installed with the ``explorers`` extra (ipywidgets, Pillow, IPython)

Conventions: SI units and radians; frequencies carry their unit in their name (``omega``
[rad/s], ``f_hz`` [Hz]); time or frequency runs along the last axis of an array; Etkin's
spectrum function is two-sided in omega (mean square = integral over (-inf, inf)).
"""

__version__ = "0.1.0"
