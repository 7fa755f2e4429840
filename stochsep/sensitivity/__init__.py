"""Model-agnostic global sensitivity analysis.

Two families of variance-based (Sobol') sensitivity indices are provided, both
working on any model that maps an :class:`xarray.Dataset` of input samples
(dimension ``sample``, one variable per uncertain parameter) to an
:class:`xarray.Dataset` of outputs on the same ``sample`` dimension:

* :func:`sobol` -- Monte Carlo / quasi Monte Carlo estimation with the Saltelli
  cross-sampling design and the Saltelli (2010) first-order / Jansen total-order
  estimators as implemented in SALib, with bootstrap confidence intervals.
  Split into :func:`sobol_design` and :func:`sobol_analyze` for chunked or
  distributed evaluation.
* :func:`pce` -- a polynomial chaos surrogate fitted by least squares (chaospy);
  indices follow analytically from the coefficients (Sudret 2008) and accuracy is
  reported as the leave-one-out error (Blatman & Sudret 2010).  Split into
  :func:`pce_design` and :func:`pce_fit`.

Inputs are independent, univariate random variables given either as chaospy
distributions or as mapping specs from a YAML config (see
:func:`parse_distribution`).

Modules: :mod:`~stochsep.sensitivity.distributions` (specs to chaospy, independence),
:mod:`~stochsep.sensitivity.checks` (argument checks, aligning designs with outputs),
:mod:`~stochsep.sensitivity.saltelli` (:func:`sobol` and its design and analysis) and
:mod:`~stochsep.sensitivity.chaos` (:func:`pce` and its design and fit). Every public name
is importable from ``stochsep.sensitivity`` itself.

References
----------
.. [Saltelli2010] Saltelli, A., Annoni, P., Azzini, I., Campolongo, F., Ratto, M.,
   Tarantola, S. (2010). Variance based sensitivity analysis of model output.
   Design and estimator for the total sensitivity index. Computer Physics
   Communications 181(2), 259-270. doi:10.1016/j.cpc.2009.09.018
.. [Saltelli2002] Saltelli, A. (2002). Making best use of model evaluations to
   compute sensitivity indices. Computer Physics Communications 145(2), 280-297.
.. [Sudret2008] Sudret, B. (2008). Global sensitivity analysis using polynomial
   chaos expansions. Reliability Engineering & System Safety 93(7), 964-979.
   doi:10.1016/j.ress.2007.04.002
.. [Blatman2010] Blatman, G., Sudret, B. (2010). An adaptive algorithm to build up
   sparse polynomial chaos expansions for stochastic finite element analysis.
   Probabilistic Engineering Mechanics 25(2), 183-197.
   doi:10.1016/j.probengmech.2009.10.003
"""

from stochsep.sensitivity.chaos import (
    PCE_METHOD,
    PCE_RULES,
    n_pce_terms,
    pce,
    pce_design,
    pce_fit,
)
from stochsep.sensitivity.chaos import (  # not public; the tests check it against chaospy
    _multi_indices as _multi_indices,
)
from stochsep.sensitivity.checks import Model
from stochsep.sensitivity.distributions import (
    DISTRIBUTION_FIELDS,
    ParameterSpecs,
    parse_distribution,
)
from stochsep.sensitivity.saltelli import SOBOL_METHOD, sobol, sobol_analyze, sobol_design

__all__ = [
    "DISTRIBUTION_FIELDS",
    "PCE_METHOD",
    "PCE_RULES",
    "SOBOL_METHOD",
    "Model",
    "ParameterSpecs",
    "n_pce_terms",
    "parse_distribution",
    "pce",
    "pce_design",
    "pce_fit",
    "sobol",
    "sobol_analyze",
    "sobol_design",
]
