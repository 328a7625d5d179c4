"""arena's reinforcement-learning library: the thesis' algorithms and benchmark domains.

Modules (each cites the thesis equations it implements):

- ``rl.core``: Domain / Agent protocols, Transition, ``run_episode``; BatchDomain and
  ``evaluate_batch`` (many episodes in lock-step under a batched policy).
- ``rl.domains``: mountain car (thesis and Gymnasium variants), inverted pendulum,
  Boyan's chain, puddle world, finite MDPs; the continuous two also step N states at once
  (``step_batch``), with the same formulas (``rl.domains.ops``).
- ``rl.features``: state aggregation, tile coding, Gaussian RBFs, state-action products.
- ``rl.gym_adapters``: Domain <-> Gymnasium env, the domains' ids (``DOMAIN_IDS``; registered by ``arena.envs``).
- ``rl.dp``: value iteration (Sec. 1.4.1's epsilon bound), policy iteration.
- ``rl.td``: TD(lambda), SARSA(lambda), Q-learning, Watkins' Q(lambda); tabular SARSA(lambda), alone
  or as N parallel learners on one table.
- ``rl.lstd``: LSTD, LSTD-Q, LSPI, online LSPI.
- ``rl.kernels``, ``rl.gptd``, ``rl.rvm``, ``rl.rvmtd``, ``rl.kernel_agents``: ALD
  sparsification, GPTD (Alg. 2.1), the fast RVM, RVMTD (Alg. 2.2) and their agents.
- ``rl.online_em``: model-based RL with online EM clustering (chapter 3).
- ``rl.bayes``: conjugate Bayesian multivariate linear regression (matrix-normal /
  inverse-Wishart, Eqs. 4.2.1-4.2.7): closed-form updates, the predictive Student-t,
  posterior sampling; the dynamics model of LBRL and CTBRL.
- ``rl.lbrl``: linear Bayesian RL (Alg. 4.1): Thompson-sampled per-action linear models,
  API with LSTD or FVI on the sampled MDP, offline and online.
- ``rl.gprl``: GP-RL (Sec. 5.3's baseline): per-action sparse GP dynamics (ALD dictionary,
  O(|D|^2) online updates), ADP (``rl.lbrl.plan``) on the mean model, offline and online.
- ``rl.cover_tree``: the explicit cover tree (Sec. 5.2.1) for any metric: insertion,
  nearest neighbour, the root-to-node path that CTBRL's context tree walks (one point or a batch).
- ``rl.ctbrl``: cover tree Bayesian RL (Alg. 5.1): per-action generalised context trees of
  local linear-Gaussian models (Eq. 5.2.1), Thompson-sampled piecewise-linear MDPs (Eq. 5.2.6)
  planned with LBRL's ADP, offline and online.

``rl`` imports none of the other arena packages.
"""

from arena.rl.core import Agent, Domain, EpisodeResult, Step, Transition, run_episode

__all__ = ["Agent", "Domain", "EpisodeResult", "Step", "Transition", "run_episode"]
