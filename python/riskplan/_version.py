"""What ``riskplan --version`` prints: the package version and, when known, the ``git describe``
of the source tree the extension was built from (recorded at build time in ``_build_info``)."""

from __future__ import annotations

from typing import Optional


def package_version() -> str:
    """The installed distribution's version (pyproject.toml), else the package's ``__version__``."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("riskplan")
    except PackageNotFoundError:  # run from the source tree without installing
        pass
    from riskplan import __version__

    return __version__


def git_describe() -> Optional[str]:
    """``git describe --tags --always --dirty`` at build time, or None (built outside a git checkout)."""
    try:
        from riskplan import _build_info
    except ImportError:
        return None
    return _build_info.GIT_DESCRIBE or None


def version_line() -> str:
    """``riskplan 0.1.0 (git bc863d2)``, or ``riskplan 0.1.0`` when the git describe is unknown."""
    describe = git_describe()
    return f"riskplan {package_version()}" + (f" (git {describe})" if describe else "")
