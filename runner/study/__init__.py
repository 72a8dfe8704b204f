"""Study files: schema, safe YAML loading with line numbers, sweep expansion, validation."""

from .problems import Problem, StudyError
from .load import Study, find_study_files, load_studies, load_study, load_study_text, parse_override

__all__ = ["Problem", "Study", "StudyError", "find_study_files", "load_studies", "load_study",
           "load_study_text", "parse_override"]
