"""Keyword arguments onto the library's settings structs (docs/python.md, "Keywords").

Each settings struct of the C++ library is bound field by field; a keyword sets the field of a
default-constructed struct, so every default is the C++ one. An unknown keyword raises
UnknownNameError (a TypeError) with the library's "did you mean"; a value of the wrong type
raises TypeError naming the keyword; an invalid value is refused by the library's own
validate() as a SettingsError (a ValueError) naming the keyword.
"""
from . import _swimcont
from .errors import SettingsError, UnknownNameError, Violation


def unknown_keyword(function, name, candidates):
    hint = _swimcont.did_you_mean(name, sorted(candidates))
    message = f"{function}() got an unexpected keyword argument '{name}'{hint}"
    return UnknownNameError(message, [Violation(name, message, "unknown_name")])


def set_field(function, settings, field, value, keyword=None):
    keyword = keyword or field
    try:
        setattr(settings, field, value)
    except TypeError as e:
        current = getattr(settings, field)
        raise TypeError(f"{function}(): keyword '{keyword}' takes {type(current).__name__} "
                        f"(like {current!r}), not {type(value).__name__} {value!r}") from e


def apply(function, settings, values, prefix="", nested=None):
    """Sets `values` (a dict) on the struct `settings`; `nested` maps a field to its own struct."""
    nested = nested or {}
    fields = type(settings)._fields
    for name, value in values.items():
        if name not in fields:
            raise unknown_keyword(function, prefix + name, [prefix + f for f in fields])
        if name in nested and isinstance(value, dict):
            inner = getattr(settings, name)
            apply(function, inner, value, prefix + name + ".")
            setattr(settings, name, inner)
        else:
            set_field(function, settings, name, value, prefix + name)
    return settings


def renamed(error, keyword_of):
    """The SettingsError `error` with its fields in the caller's keyword names."""
    violations = [Violation(keyword_of(v.field), v.problem, v.kind) for v in error.violations]
    if not violations:
        return error
    first = violations[0]
    message = f"{first.field}: {first.problem}"
    return type(error)(message, violations)
