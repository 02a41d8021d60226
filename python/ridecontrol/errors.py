"""Exceptions of ridecontrol.

:class:`InputError` is a :class:`ValueError` for bad input: the message is the one the
``ridecontrol`` CLI prints (it names the file, the field and the accepted range) and
``field`` holds the dotted field path (``"sea.hs_m"``) when there is one.
:class:`RunError` is a :class:`RuntimeError` for a computation that failed on valid input
(a diverged simulation, a failed plant fit) and for an internal error of the Rust core.
Both pickle, so they travel back from process-pool and Dask workers unchanged.
"""


class InputError(ValueError):
    """Bad input: an unknown field, a wrong unit, an out-of-range value, an unreadable file."""

    def __init__(self, message, field=None):
        super().__init__(message)
        self.field = field

    def __reduce__(self):
        return (type(self), (str(self), self.field))


class RunError(RuntimeError):
    """A computation that failed on valid input, or an internal error of the Rust core."""

    def __reduce__(self):
        return (type(self), (str(self),))
