"""Fig. 3.2: online EM against LSTD (policy evaluation) and online LSPI (control) on Boyan's
chains of 13 and 98 states (Sec. 3.3).

Protocol (Sec. 3.3.1): LSTD and online LSPI use one RBF of width 1 per state; online EM may
make as many clusters (one per state: initial cluster width 0.1, narrower than the state
spacing, the part-1 setting with which ``rl.online_em`` equals the empirical chain) and
uses the thesis' printed winner rule, argmax z (Eq. 3.1.8); "allowed to construct the same
number of clusters as LSTD and LSPI" is, in control, a cap of 2 N clusters (LSPI's N RBFs per
action; without it the posterior winner makes 700-800 on the 98 chain, 4 x slower). In
evaluation no cap: the clusters come out about N (98-104 on the 98 chain), and a cap of N
leaves a state without its own cluster (RMSE 21 instead of 0.4). Evaluation: the uniform policy,
the RMSE of V over states 1..N-1 after each episode (both methods see the same episodes).
Control: epsilon-greedy (0.1, decaying) for both, the mean return of the last 100 episodes;
gamma 1, 30 trials.

The claims (Sec. 3.3.2): "online EM approximates the value function much more accurately
than LSTD"; in control "both methodologies discover the optimal policies, with online EM
converging at a higher rate than online LSPI". With a full-rank basis on the chain, LSTD
is the empirical chain's exact solution too, so online EM can equal it but not beat it:
the claim line says so.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from arena.experiments import Claim
from arena.experiments.chart import Panel
from arena.experiments.runner import Unit
from arena.rl.core import run_episode, uniform_policy
from arena.rl.domains import BoyanChain
from arena.rl.features import RBFGrid, StateAction
from arena.rl.lstd import OnlineLSPI, OnlineLSPIConfig, lstd_system, solve
from arena.rl.online_em import OnlineEMAgent, OnlineEMConfig

NAME = "fig3.2"
TITLE = "Fig. 3.2: online EM, LSTD and online LSPI on Boyan's chains"
EVALUATION, CONTROL = ("online EM", "LSTD"), ("online EM", "online LSPI")


@dataclass(frozen=True)
class Protocol:
    runs: int
    chains: tuple[int, ...]
    evaluation_episodes: int
    control_episodes: int
    window: int = 100  # control: the mean return of the last ``window`` episodes
    epsilon: float = 0.1
    epsilon_decay: float = 0.99  # per episode
    initial_var: float = 0.1
    winner: str = "posterior"
    within: float = 0.05  # "reached the optimum": the mean curve within this share of the optimal return


PROTOCOLS = {
    "paper": Protocol(runs=30, chains=(13, 98), evaluation_episodes=1000, control_episodes=1000),
    "smoke": Protocol(runs=2, chains=(13, 98), evaluation_episodes=60, control_episodes=80),
}


def panel_names(n: int) -> tuple[str, str]:
    return f"{n} states, evaluation", f"{n} states, control"


def units(p: Protocol, seed: int) -> list[Unit]:
    out = []
    for n in p.chains:
        ev, co = panel_names(n)
        out += [Unit(NAME, ev, m, "", r, seed) for m in EVALUATION for r in range(p.runs)]
        out += [Unit(NAME, co, m, "", r, seed) for m in CONTROL for r in range(p.runs)]
    return out


def em_config(p: Protocol, **kw) -> OnlineEMConfig:
    return OnlineEMConfig(
        gamma=1.0,
        initial_var=p.initial_var,
        min_var=0.01,
        reg=1e-8,
        winner=p.winner,
        epsilon=p.epsilon,
        epsilon_decay=p.epsilon_decay,
        **kw,
    )


def state_rbf(n: int) -> RBFGrid:
    """One RBF of width 1 per state (Sec. 3.3.1)."""
    return RBFGrid(np.arange(n, dtype=float)[:, None], 1.0)


def evaluation_curve(p: Protocol, n: int, method: str, unit: Unit) -> tuple[list, dict]:
    chain = BoyanChain(n)
    truth = chain.true_values()[1:]
    policy = uniform_policy(2, seed=unit.data_seed)
    out = []
    if method == "online EM":
        agent = OnlineEMAgent(1, 2, em_config(p, solve_every=10**9), policy=policy, seed=unit.agent_seed)
        for k in range(p.evaluation_episodes):
            run_episode(chain, agent)
            agent.solve()
            v = np.array([agent.value(s) for s in range(1, n)])
            out.append((k + 1, float(np.sqrt(np.mean((v - truth) ** 2)))))
        return out, {"clusters": agent.mixture.size}
    rbf = state_rbf(n)
    phi_all = np.array([rbf(s) for s in range(n)])
    A, b = np.zeros((n, n)), np.zeros(n)
    for k in range(p.evaluation_episodes):  # LSTD's A and b (Eqs. 1.3.8-1.3.9) summed episode by episode
        s, states, nexts, rewards = chain.reset(), [], [], []
        while True:
            step = chain.step(policy(s))
            states.append(s)
            nexts.append(step.state)
            rewards.append(step.reward)
            s = step.state
            if step.terminated or step.truncated:
                break
        live = np.array([t != 0 for t in nexts], float)[:, None]
        dA, db = lstd_system(phi_all[states], phi_all[nexts] * live, np.array(rewards), 1.0)
        A, b = A + dA, b + db
        v = phi_all[1:] @ solve(A, b)
        out.append((k + 1, float(np.sqrt(np.mean((v - truth) ** 2)))))
    return out, {}


def trailing_mean(values: list[float], window: int) -> list[float]:
    c = np.concatenate([[0.0], np.cumsum(values)])
    k = np.arange(1, len(values) + 1)
    lo = np.maximum(0, k - window)
    return list((c[k] - c[lo]) / (k - lo))


def control_curve(p: Protocol, n: int, method: str, unit: Unit) -> tuple[list, dict]:
    chain = BoyanChain(n, max_steps=10 * n)
    chain.reset(seed=unit.data_seed)
    agent: OnlineEMAgent | OnlineLSPI
    if method == "online EM":
        agent = OnlineEMAgent(1, 2, em_config(p, solve_every=5, max_clusters=2 * n), seed=unit.agent_seed)
    else:
        config = OnlineLSPIConfig(gamma=1.0, epsilon0=p.epsilon, epsilon_decay=p.epsilon_decay, improve_every=5)
        agent = OnlineLSPI(StateAction(state_rbf(n), 2), config, seed=unit.agent_seed)
    returns = [run_episode(chain, agent).total_reward for _ in range(p.control_episodes)]
    greedy = run_episode(chain, agent, learn=False).total_reward
    extra = {"greedy_return": greedy}
    if isinstance(agent, OnlineEMAgent):
        extra["clusters"] = agent.mixture.size
    return list(zip(range(1, p.control_episodes + 1), trailing_mean(returns, p.window))), extra


def run_unit(p: Protocol, unit: Unit):
    n = int(unit.panel.split()[0])
    if unit.panel.endswith("evaluation"):
        return evaluation_curve(p, n, unit.method, unit)
    return control_curve(p, n, unit.method, unit)


def optimal_return(n: int) -> float:
    """The optimal policy's return from state N-1 (value iteration on the chain, gamma 1)."""
    chain, v = BoyanChain(n), np.zeros(n)
    for _ in range(n + 1):
        v = np.array([0.0] + [max(r + v[s2] for s2, r in (chain.successor(s, a) for a in (0, 1))) for s in range(1, n)])
    return float(v[n - 1])


def panels(curves, p: Protocol) -> list[Panel]:
    out = []
    for n in p.chains:
        ev, co = panel_names(n)
        out.append(Panel(ev, "episode", "RMSE of V", [curves[ev, m] for m in EVALUATION if (ev, m) in curves]))
        out.append(
            Panel(
                co,
                "episode",
                f"return, last {p.window} episodes",
                [curves[co, m] for m in CONTROL if (co, m) in curves],
            )
        )
    return out


def first_within(series, target: float, within: float) -> int | None:
    """The first episode from which the mean curve stays within ``within`` |target| of ``target``."""
    ok = np.abs(series.means() - target) <= within * abs(target)
    bad = np.flatnonzero(~ok)
    if not ok[-1]:
        return None
    return int(series.x[bad[-1] + 1]) if len(bad) else int(series.x[0])


def claims(curves, results, p: Protocol) -> list[Claim]:
    out = []
    for n in p.chains:
        ev, co = panel_names(n)
        em, ls = curves[ev, "online EM"].last, curves[ev, "LSTD"].last
        out.append(
            Claim(
                f"{n} states: online EM evaluates the policy more accurately than LSTD",
                em.mean < ls.mean - 1e-6,
                f"RMSE after {p.evaluation_episodes} episodes: online EM {em.mean:.3f} +- {em.half_width:.3f}, "
                f"LSTD {ls.mean:.3f} +- {ls.half_width:.3f} (one RBF per state is a full-rank basis: LSTD "
                "is then the empirical chain's exact solution, which online EM can equal but not beat)",
            )
        )
        best = optimal_return(n)
        greedy = {
            m: [r.extra["greedy_return"] for r in results if r.unit.panel == co and r.unit.method == m] for m in CONTROL
        }
        share = {m: float(np.mean(np.isclose(g, best))) for m, g in greedy.items()}
        reach = {m: first_within(curves[co, m], best, p.within) for m in CONTROL}
        out.append(
            Claim(
                f"{n} states, control: both reach the optimum",
                all(s >= 0.9 for s in share.values()),
                f"optimal return {best:g}; greedy policy optimal at the end in "
                + ", ".join(f"{m} {100 * s:.0f} %" for m, s in share.items())
                + " of runs",
            )
        )
        em_t, ls_t = reach["online EM"], reach["online LSPI"]
        out.append(
            Claim(
                f"{n} states, control: online EM converges faster than online LSPI",
                em_t is not None and (ls_t is None or em_t < ls_t),
                f"first episode from which the mean return of the last {p.window} stays within "
                f"{100 * p.within:g} % of the optimum: online EM {em_t or 'never'}, online LSPI {ls_t or 'never'}",
            )
        )
    return out
