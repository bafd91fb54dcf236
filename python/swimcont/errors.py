"""The exceptions of the swimcont package (docs/python.md, "Errors").

The library's errors (core/errors.hpp) arrive as these classes: a SettingsError keeps every
violated field, in the library's names and in the keyword names of the call that raised it.
"""
from dataclasses import dataclass


class SwimcontError(RuntimeError):
    """Base of every error the library raises."""


class PluginError(SwimcontError):
    """A plugin could not be found or opened, or is not a swimcont model."""


class PluginInstanceError(PluginError):
    """A plugin that opened, but whose table or instance is invalid (the plugin's fault)."""


class ModelEvaluationError(SwimcontError):
    """The model failed or returned NaN/Inf; the message is the model's, with the call and state."""


class NumericalError(SwimcontError):
    """A numerical method failed (Newton divergence, a singular matrix, ...)."""


class StepBudgetExceeded(NumericalError):
    """The time integrator ran out of steps between two output times (integrator max_steps)."""


@dataclass(frozen=True)
class Violation:
    """One violated invariant: the field (library name), the problem, and its kind."""
    field: str
    problem: str
    kind: str  # "invalid_value" or "unknown_name"


class SettingsError(SwimcontError, ValueError):
    """Settings with violated invariants (every one in `violations`); also a ValueError."""

    def __init__(self, message, violations=()):
        super().__init__(message)
        self.violations = [v if isinstance(v, Violation) else Violation(*v) for v in violations]

    @property
    def field(self):
        """The first violated field ("" when none is known)."""
        return self.violations[0].field if self.violations else ""


class UnknownNameError(SettingsError, TypeError):
    """A name that does not exist (a keyword, an option, a parameter): also a TypeError."""


def settings_error(message, violations):
    """The exception for the library's SettingsError (called by the compiled module)."""
    violations = [Violation(*v) for v in violations]
    unknown = bool(violations) and violations[0].kind == "unknown_name"
    return (UnknownNameError if unknown else SettingsError)(message, violations)
