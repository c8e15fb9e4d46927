"""spherebody's exceptions, each also the standard one it is a kind of, so code that catches
``KeyError``, ``OSError`` or ``ValueError`` catches ours too. The core raises these classes
(``crates/spherebody-py/src/errors.rs``); ``spherebody._core`` re-exports them. This module
imports nothing of spherebody: the core loads it while the package itself is loading."""


class Error(Exception):
    """Base class of every spherebody error."""


class ModelError(Error, ValueError):
    """A model that is structurally wrong (the message names the JSON path)."""


class ParseError(Error, ValueError):
    """A file or text that is not in the expected format (file:line:column or JSON path)."""


class UnknownNameError(Error, KeyError):
    """A segment, joint or level name that is not in the model; lists the valid names."""

    __str__ = Exception.__str__  # the message as written, not KeyError's quoted repr


class PoseError(Error, ValueError):
    """A pose that cannot be resolved."""


class ArgumentError(Error, ValueError):
    """An argument of the wrong shape or value."""


class FileError(Error, OSError):
    """A file that could not be read or written."""


for _cls in (Error, ModelError, ParseError, UnknownNameError, PoseError, ArgumentError, FileError):
    _cls.__module__ = "spherebody"  # as users name them (and as they pickle)
