"""AngryBER, the thesis' chapter 7 agent: the scene tree (Sec. 7.3.1), its node features
(Sec. 7.3.2) and the nodes' feasibility as targets (Sec. 7.3.3)."""
