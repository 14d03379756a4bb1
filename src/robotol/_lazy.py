"""Package attributes resolved on first use, so that importing a package does not import all its modules."""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping
from typing import Any


def lazy_attributes(
    namespace: dict[str, Any], names: Mapping[str, str]
) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """The ``__getattr__`` and ``__dir__`` of a package whose public ``names`` live in other modules.

    Parameters
    ----------
    namespace : dict
        The package's ``globals()``; a resolved name is stored there, so it is looked up once.
    names : mapping of str to str
        Public name -> the module that defines it; a name mapped to ``<package>.<name>`` is that submodule.
    """
    package = namespace["__name__"]

    def resolve(name: str) -> Any:
        module_name = names.get(name)
        if module_name is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        module = importlib.import_module(module_name)
        value = module if module_name == f"{package}.{name}" else getattr(module, name)
        namespace[name] = value
        return value

    def names_listed() -> list[str]:
        return sorted(set(namespace) | set(names))

    return resolve, names_listed
