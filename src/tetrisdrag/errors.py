"""The base of every error the package raises, and the invalid-parameter error.

They live below everything else (the model and the shapes raise them);
:mod:`tetrisdrag.model` re-exports both.
"""


class TetrisError(Exception):
    """Base of the errors this package raises on purpose."""


class InvalidParameters(TetrisError, ValueError):
    """A parameter or a combination of parameters is outside MODEL.md section 3."""
