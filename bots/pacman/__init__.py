"""Ms. Pac-Man agents: RL-PacMan (thesis chapter 6), tabular SARSA(lambda) on a 10-feature state,
and the extension the thesis proposes (Sec. 6.3.3): MCTS for the target, a tactic ensemble.

- ``bots.pacman.contract``: what every agent is (level_started / act / observe), as bots/agent.py for Angry Birds.
- ``bots.pacman.graph``: the maze graph from the symbolic state's layout, all-pairs shortest paths.
- ``bots.pacman.state``: the 10 features (Sec. 6.3.1, Table 6.1) as a pure function of a View.
- ``bots.pacman.agent``: RL-PacMan (learning or playing; save / load), Table 6.2's rewards.
- ``bots.pacman.play``: the protocol client and the socket play loop (lock-step and real time).
- ``bots.pacman.forward``: the agent's own forward model of the game on the maze graph (from a View).
- ``bots.pacman.mcts``: MCTS choosing s5's target over junction paths (Sec. 6.3.3's extension).
- ``bots.pacman.ensemble``: RL-PacMan tables trained with different tactics, UCB1 choosing one per life.
- ``bots.pacman.baselines``: a random and a corridor-following agent.
"""
