"""RobPath: navigate many mobile robots with potential fields.

Importing this package has no side effects and does not import Qt.
"""

__version__ = "0.1.0"
