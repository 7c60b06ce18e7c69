"""The navigation techniques: the base class, the contexts a technique reads, the built-ins and the registry.

A technique is a subclass of ``Technique`` with a ``name``, a one-line ``summary`` and a ``repulsion``
("classic" or "modified", ``docs/model.md`` §2); it may override ``steer_force`` to replace the force a robot
steers by, as ``ModifiedEscape`` does. Register it with the ``register`` decorator, or, from another package,
announce it in the entry-point group ``robpath.techniques``::

    [project.entry-points."robpath.techniques"]
    straight-line = my_package.techniques:StraightLine

and ``robpath techniques``, ``robpath run --technique straight-line`` and the GUI's Techniques menu offer it.
A name already taken is an error (TechniqueError). ``docs/api.md`` has a worked example.

The classes live in ``robpath.engine.techniques``; this module is their public name.
"""

from robpath.engine.techniques import (
    ENTRY_POINT_GROUP,
    StepContext,
    Surroundings,
    Technique,
    TechniqueError,
    make_technique,
    register,
    technique_names,
    technique_summaries,
)
from robpath.engine.techniques.base import MODE_DESCENDING, MODE_NAMES, MODE_RANDOM_WALK, MODE_WALL_FOLLOWING
from robpath.engine.techniques.escape import ModifiedEscape
from robpath.engine.techniques.potential import Classic, Modified
from robpath.engine.techniques.wavefront import Wavefront

__all__ = ["Technique", "StepContext", "Surroundings", "Classic", "Modified", "ModifiedEscape", "Wavefront", "register",
           "make_technique",
           "technique_names", "technique_summaries", "TechniqueError", "ENTRY_POINT_GROUP", "MODE_NAMES",
           "MODE_DESCENDING", "MODE_WALL_FOLLOWING", "MODE_RANDOM_WALK"]
