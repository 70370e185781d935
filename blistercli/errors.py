"""Errors that tell the user what went wrong and how to fix it."""


class BlisterError(Exception):
    """Base class of the package's own errors."""


class InputError(BlisterError, ValueError):
    """Bad user input: names the field and the fix. The CLI exits with code 2."""

    def __init__(self, field, problem, fix=None):
        self.field, self.problem, self.fix = field, problem, fix
        msg = f"{field}: {problem}"
        if fix:
            msg += f"; {fix}"
        super().__init__(msg)


class ConvergenceError(BlisterError, RuntimeError):
    """A numerical solver did not converge (never silent)."""
