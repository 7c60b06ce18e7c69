"""The potential-field engine: NumPy only, no Qt.

``Simulation`` (in ``robpath.engine.simulation``) owns the state arrays and steps them; the other modules are
pure kernels it calls.
"""
