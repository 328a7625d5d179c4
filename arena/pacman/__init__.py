"""The Ms. Pac-Man uses of arena: episodes and the two-phase training of RL-PacMan, the
thesis' Tables 6.3 and 6.4, the search and ensemble policies, and the learning curves."""
