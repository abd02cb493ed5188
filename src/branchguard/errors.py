"""Errors a user can cause and fix; the CLI prints them as one line, without a traceback."""


class BranchguardError(ValueError):
    """A bad option, file or configuration, with a message that names the problem."""
