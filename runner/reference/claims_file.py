"""Reference claims: what the thesis (or a user, or Adams) says about a study, as data.

A claims file lives in ``results/reference/<file>.yaml`` and is named by a study's
``reference:`` field. Each claim says which result it is about and what is expected;
``runner.report`` verdicts each one (pass / fail / not comparable) against the stored
results. Formats are documented in docs/reference-data.md. Loaded with the safe YAML
loader and validated by pydantic, like study files.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any, Literal, Union

from pydantic import BaseModel, ConfigDict, Field, TypeAdapter, ValidationError, model_validator

from ..study.problems import Problem, StudyError
from ..study.yaml_source import line_of, load_yaml

from ..paths import REFERENCE_DIR  # re-exported


class _Claim(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)

    id: str = Field(pattern=r"^[A-Za-z0-9_.-]+$")
    source: str = Field(description="where the claim is made, e.g. 'thesis Table 4.2' or 'thesis Fig. 4.7 text'")
    quote: str = Field("", description="the source's own words, for qualitative claims")
    where: dict[str, Any] = Field(default_factory=dict, description="manifest parameter values that select the case(s)")
    note: str = Field("", description="why the claim may not hold, e.g. a known error in the source")
    study: str | None = Field(None, description="the study the claim is about, when the file covers several")


class ScalarClaim(_Claim):
    """A number: |computed - value| <= atol + rtol*|value| (assert_allclose semantics)."""

    type: Literal["scalar"]
    quantity: str = Field(description="a manifest column (derived scalar or parameter)")
    value: float
    unit: str = ""
    rtol: float = Field(0.0, ge=0)
    atol: float = Field(0.0, ge=0)


class QualitativeClaim(_Claim):
    """A category: 'period-2', 'chaos', 'jump', 'hardening', ... against the software's own classification."""

    type: Literal["qualitative"]
    quantity: str = Field(description="a manifest column holding the software's classification")
    expected: str | bool | int | float


class OrderingClaim(_Claim):
    """One quantity larger than another, e.g. PEA peak power > SEA peak power."""

    type: Literal["ordering"]
    greater: str = Field(description="manifest column expected to be larger")
    smaller: str = Field(description="manifest column expected to be smaller")


class TrendClaim(_Claim):
    """A quantity rises or falls along a parameter across the selected cases."""

    type: Literal["trend"]
    quantity: str
    along: str = Field(description="manifest column to order the cases by")
    expected: Literal["increasing", "decreasing"]


class SeriesClaim(_Claim):
    """A time series (CSV or Parquet under results/reference/) compared inside a tolerance tube."""

    type: Literal["series"]
    file: str = Field(description="file under results/reference/ with columns x and y (units in the header or metadata)")
    x: str = "time"
    y: str = "theta"
    column: str | None = Field(None, description="result column to compare (default: y)")
    xtol: float = Field(0.0, ge=0, description="half-width of the tube in x (units of x)")
    atol: float = Field(0.0, ge=0, description="absolute half-height of the tube (units of y)")
    rtol: float = Field(0.0, ge=0, description="half-height relative to the reference's range")

    @model_validator(mode="after")
    def _has_height(self) -> "SeriesClaim":
        if self.atol == 0 and self.rtol == 0:
            raise ValueError("a series claim needs atol or rtol > 0 (a zero-height tube asks for equality)")
        return self


Claim = Annotated[Union[ScalarClaim, QualitativeClaim, OrderingClaim, TrendClaim, SeriesClaim], Field(discriminator="type")]


class ClaimsFile(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)

    title: str = ""
    study: str | list[str] = Field(description="the study name(s) these claims are about")
    source: str = Field(description="the document, e.g. 'E. N. Paul, master's thesis, Aalborg University, 2020'")
    claims: list[Claim] = Field(min_length=1)

    @property
    def studies(self) -> list[str]:
        return [self.study] if isinstance(self.study, str) else list(self.study)

    def claims_for(self, study: str) -> list:
        """The claims about ``study``: those naming it, and those naming no study."""
        return [c for c in self.claims if c.study in (None, study)]


_adapter = TypeAdapter(ClaimsFile)


def resolve(name: str, base: Path = REFERENCE_DIR) -> Path:
    """The path of a reference file named by a study; it must stay inside the reference folder."""
    path = (base / name).resolve()
    if base.resolve() not in path.parents:
        raise StudyError([Problem(name, None, "reference", "reference files must lie under results/reference/")])
    return path


def load_claims(path: Path) -> ClaimsFile:
    """Read and validate a claims file; problems (file, line, field) raise ``StudyError``."""
    raw, lines = load_yaml(path)
    try:
        claims = _adapter.validate_python(raw)
    except ValidationError as exc:
        problems = []
        for err in exc.errors(include_url=False):
            loc = tuple(x for x in err["loc"] if x not in ("scalar", "qualitative", "ordering", "trend", "series"))
            problems.append(Problem(path, line_of(lines, loc), ".".join(map(str, loc)), err["msg"]))
        raise StudyError(problems) from None
    problems = []
    seen: set[str] = set()
    for n, claim in enumerate(claims.claims):
        if claim.id in seen:
            problems.append(Problem(path, line_of(lines, ("claims", n, "id")), f"claims.{n}.id",
                                    f"duplicate claim id {claim.id!r}"))
        seen.add(claim.id)
        if claim.study is not None and claim.study not in claims.studies:
            problems.append(Problem(path, line_of(lines, ("claims", n, "study")), f"claims.{n}.study",
                                    f"{claim.study!r} is not one of the file's studies {claims.studies}"))
    if problems:
        raise StudyError(problems)
    return claims


def claims_of_study(study: str, reference: str, base: Path = REFERENCE_DIR, named_by: str | None = None) -> list:
    """The claims of the file a study names (``reference:``), checked to be about that study.

    ``named_by`` is where the study names the file (``study.yaml:7``): each problem then names
    both the claims file and line and the study file, so a user knows which of the two to fix."""
    try:
        path = resolve(reference, base)
        if not path.exists():
            raise StudyError([Problem(path, None, "reference", f"claims file {reference!r} not found in {base}")])
        claims = load_claims(path)
        if study not in claims.studies:
            raise StudyError([Problem(path, line_of_key(path, "study"), "study",
                                      f"the claims are about {claims.studies}, not {study!r}")])
    except StudyError as exc:
        if named_by is None:
            raise
        raise StudyError([Problem(p.file, p.line, p.field, f"{p.message} (claims file named by {named_by})")
                          for p in exc.problems]) from None
    return claims.claims_for(study)


def line_of_key(path: Path, key: str) -> int | None:
    """The line of a top-level key in a YAML file (None when it is not written as ``key:``)."""
    import re

    pattern = re.compile(rf"^{re.escape(key)}\s*:")
    try:
        lines = Path(path).read_text(encoding="utf-8").splitlines()
    except (OSError, UnicodeDecodeError):
        return None
    return next((n for n, text in enumerate(lines, 1) if pattern.match(text)), None)
