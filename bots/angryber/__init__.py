"""AngryBER, the thesis' chapter 7 agent: the scene tree (Sec. 7.3.1, ``tree``), its node
features (Sec. 7.3.2, ``features``), the nodes' feasibility as targets (Sec. 7.3.3,
``feasibility``), a Bayesian ensemble of linear regressors with UCB target selection and
online learning (Secs. 7.3.4 and 7.3.6, ``basis``, ``ensemble``) and tap timing
(Sec. 7.3.5, ``tap``)."""
