"""Numbers that several parts of the engine must agree on (``docs/model.md``)."""

#: W [steps]: a robot that has not moved farther than a small share of v_max·W·Δt for W steps makes no progress.
#: The progress anchor (``Simulation``), the stuck detector of the escape layer (§4.1) and the Petri net's T4'
#: swap of a blocked winner (§5.3) all count in this window.
PROGRESS_WINDOW = 60
