"""Study files: schema, safe YAML loading with line numbers, sweep expansion, validation.

The loading names are imported on first use (PEP 562), so that reading a constant such as
``runner.study.limits.DEFAULT_MAX_CASES`` (``cjoint --help``) does not import pydantic and numpy.
"""

from .problems import Problem, StudyError

_LOAD_NAMES = ("Study", "find_study_files", "load_studies", "load_study", "load_study_text", "parse_override")

__all__ = ["Problem", "StudyError", *_LOAD_NAMES]


def __getattr__(name: str):
    if name in _LOAD_NAMES:
        from . import load

        return getattr(load, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
