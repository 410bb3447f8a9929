"""Fault estimation: system identification (eqs 2-17, 2-18) and inverse models (eqs 2-19 … 2-21).

``sensitivity.build_model(plant, faults, spec, outputs)``
    f, ∂f/∂x, ∂f/∂f_c (symbolic for ``ode`` specs); the RK4 ``integrate``
    (``integrate_states`` + ``state_sensitivities``) of the state with its
    forward sensitivities.
``identify.identify(plant, model, table, IdentifyOptions(window=…|trigger=…, baseline, fit_onset, segments, …))``
    bounded TRF least squares from seeded starts (the window opened by a
    noise-normalised trigger, the initial state estimated, optionally the
    onset) → ``Identification`` with intervals and ``adequacy``.
``uncertainty``
    baseline noise level, Newey–West covariance, Ljung–Box and the adequacy verdict
    (the input-noise term is ``sensitivity.input_noise_gain``).
``invert.invert(plant, table, InvertOptions(faults, measure, method, starts, seed))``
    structural check and Newton solve of a network's fault model from seeded
    starts (distinct roots flagged, least-norm reported) → ``Inversion`` with the
    adequacy of its residual equations.
``results``
    the typed results both return (``to_dict()`` is the command's ``--json`` document); their
    ``faults`` are :class:`~fddcli.estimate.results.EstimatedFault`, ranked by degree
    (:func:`fddcli.priority.rank_faults`).
"""
