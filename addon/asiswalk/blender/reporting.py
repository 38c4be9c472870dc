"""One way for operators to turn an exception into a report line."""
import traceback

from ..core.errors import AsiswalkError


def report_failure(operator, action, exc):
    """Reports ``exc`` on ``operator`` in one line and returns ``{'CANCELLED'}``.

    asiswalk's own errors (a bad file, an unreachable goal) are shown as they are; anything
    else is a bug: one line naming ``action``, the traceback in the system console.
    """
    if isinstance(exc, AsiswalkError):
        operator.report({"ERROR"}, str(exc))
    else:
        traceback.print_exc()
        operator.report({"ERROR"}, "%s failed unexpectedly (%s: %s); the system console has "
                        "the details" % (action, type(exc).__name__, exc))
    return {"CANCELLED"}
