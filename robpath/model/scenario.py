"""The scenario: everything one file describes, as one frozen value."""

from __future__ import annotations

from dataclasses import dataclass, replace
from dataclasses import field as _field
from typing import Union

from robpath.model.entities import RobotGroup, RobotSpec, Target
from robpath.model.obstacles import Obstacle
from robpath.model.params import ConflictParams, FieldParams, RobotDefaults, SimParams, World

FORMAT_VERSION = 1
DEFAULT_TECHNIQUE = "modified-escape"

RobotEntry = Union[RobotSpec, RobotGroup]


@dataclass(frozen=True)
class Scenario:
    """A world with its obstacles, robots and targets, the technique and its parameters.

    ``robots`` keeps groups as written; ``robpath.model.placement.expand_robots`` turns them into robots.
    ``hardware`` is the optional real-robot section (a mapping, interpreted by ``robpath.hardware``).
    """

    world: World = _field(default_factory=World)
    name: str = ""
    description: str = ""
    technique: str = DEFAULT_TECHNIQUE
    field: FieldParams = _field(default_factory=FieldParams)
    sim: SimParams = _field(default_factory=SimParams)
    conflicts: ConflictParams = _field(default_factory=ConflictParams)
    robot_defaults: RobotDefaults = _field(default_factory=RobotDefaults)
    obstacles: tuple[Obstacle, ...] = ()
    robots: tuple[RobotEntry, ...] = ()
    targets: tuple[Target, ...] = ()
    hardware: object | None = None
    version: int = FORMAT_VERSION

    def with_(self, **changes) -> "Scenario":
        """A copy with some fields replaced (``dataclasses.replace``).

        Parameters
        ----------
        **changes
            Field names and their new values.

        Returns
        -------
        Scenario

        Examples
        --------
        >>> Scenario(name="yard").with_(technique="classic").technique
        'classic'
        """
        return replace(self, **changes)

    def target_by_id(self, target_id: str) -> Target:
        """The target named ``target_id``; KeyError when there is none.

        Parameters
        ----------
        target_id : str

        Returns
        -------
        Target

        Examples
        --------
        >>> Scenario(targets=(Target("t", (9.0, 9.0)),)).target_by_id("t").position
        (9.0, 9.0)
        """
        for target in self.targets:
            if target.id == target_id:
                return target
        raise KeyError(target_id)
