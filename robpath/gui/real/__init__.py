"""Real-robots mode: the live run stepped by real robots through a ``robpath.hardware`` link."""
