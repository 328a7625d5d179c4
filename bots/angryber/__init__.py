"""AngryBER, the thesis' chapter 7 agent: scene tree, features, feasibility, a Bayesian
ensemble of linear regressors with UCB target selection, and online learning."""
