"""Ms. Pac-Man agents: RL-PacMan (thesis chapter 6), tabular SARSA(lambda) on a 10-feature state.

- ``bots.pacman.graph``: the maze graph from the symbolic state's layout, all-pairs shortest paths.
- ``bots.pacman.state``: the 10 features (Sec. 6.3.1, Table 6.1) as a pure function of a View.
- ``bots.pacman.agent``: RL-PacMan (act / observe / greedy / save / load), Table 6.2's rewards.
- ``bots.pacman.play``: the protocol client and the socket play loop (lock-step and real time).
"""
