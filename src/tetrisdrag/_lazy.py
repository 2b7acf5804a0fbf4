"""Names of a package imported when first used (PEP 562)."""

import importlib


def lazy_exports(package: str, exports: dict):
    """``(__getattr__, __dir__)`` of the package ``package`` whose public names are
    ``exports``, ``{name: submodule}``: a name is imported from its submodule when
    first read, then kept in the package's namespace."""
    namespace = importlib.import_module(package).__dict__

    def __getattr__(name):
        module = exports.get(name)
        if module is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(f".{module}", package), name)
        namespace[name] = value
        return value

    def __dir__():
        return sorted([*namespace, *exports])

    return __getattr__, __dir__
