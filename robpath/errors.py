"""The error classes: one base, so the CLI and the GUI can catch user mistakes at one boundary."""


class RobpathError(Exception):
    """Base of every error RobPath raises for a user's mistake or an unavailable resource."""


class ScenarioError(RobpathError, ValueError):
    """A scenario file or scenario value is invalid.

    ``str(err)`` is the full one-line message (``file:line: path: expected ..., got ...``);
    the parts are kept for programs that want them.
    """

    def __init__(self, message: str, *, file: str | None = None, line: int | None = None,
                 path: str | None = None):
        self.file = file
        self.line = line
        self.path = path
        self.message = message
        super().__init__(self.format())

    def format(self) -> str:
        where = ""
        if self.file:
            where = f"{self.file}:{self.line}: " if self.line else f"{self.file}: "
        elif self.line:
            where = f"line {self.line}: "
        field = f"{self.path}: " if self.path else ""
        return f"{where}{field}{self.message}"


class HardwareError(RobpathError):
    """A real-robot link could not be opened or used."""
