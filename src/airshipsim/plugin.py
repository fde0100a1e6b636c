"""A user's function named ``module:function`` (a sweep's law, a tuning study's cost, a
registered controller's factory), imported when it is first needed."""

from importlib import import_module


def import_named(reference: str):
    """The attribute ``function`` of the module ``module`` named by ``reference``
    (``module:function``); a ``ValueError`` saying why if it cannot be had."""
    module, colon, name = reference.partition(":")
    if not colon or not module or not name:
        raise ValueError(f"{reference!r}: expected module:function")
    try:
        function = getattr(import_module(module), name)
    except (ImportError, AttributeError) as exc:
        raise ValueError(f"{reference!r}: cannot import it ({exc})") from None
    return function
