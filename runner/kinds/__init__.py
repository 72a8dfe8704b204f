"""Study kinds: a registry, filled by the modules of this package.

A kind owns its study schema (a ``StudyBase`` subclass with a ``kind`` literal), the
backends it can run on (``backends``, checked by ``check_backend`` before anything runs)
and how one case runs (``run_case``; ``BatchedKind`` for kinds that advance many cases as
one batch). A kind computes only: its figures are drawn from stored results by
``runner.plotting``, so that a plot change leaves every case key as it was. New kinds are
new modules here (and, for figures, a function in runner.plotting); nothing else changes.
"""

from __future__ import annotations

import importlib
import pkgutil
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Annotated, Any, ClassVar, Iterable, Union

from pydantic import BaseModel, Field, TypeAdapter


@dataclass
class Scalars:
    """Derived scalars of a case, each with its unit given where its value is made (``put``)."""

    values: dict[str, Any] = field(default_factory=dict)
    units: dict[str, str] = field(default_factory=dict)

    def put(self, name: str, value: Any, unit: str | None = None) -> Any:
        """Record ``name`` = ``value`` [``unit``]; no unit for counts, flags and labels. Returns value."""
        self.values[name] = value
        if unit is not None:
            self.units[name] = unit
        return value


@dataclass
class CaseResult:
    """What one case yields: a time series (or None) and derived scalars with units."""

    trajectory: Any  # runner.backends.Trajectory | None
    scalars: dict[str, Any] = field(default_factory=dict)
    scalar_units: dict[str, str] = field(default_factory=dict)

    @classmethod
    def of(cls, trajectory: Any, scalars: Scalars) -> CaseResult:
        return cls(trajectory, scalars.values, scalars.units)


NATIVE = frozenset({"native"})  # the model core in this process (kinds with their own integrator or none)
TIME_DOMAIN = frozenset({"native", "fmu", "fmu_py"})  # one time series per case: any simulating backend


class UnsupportedBackend(ValueError):
    """A study asks for a backend its kind cannot run on."""


class Kind:
    """Base class of study kinds (subclass; set ``name``, ``Study``, ``backends``; decorate with ``register_kind``)."""

    name: ClassVar[str]
    Study: ClassVar[type[BaseModel]]
    backends: ClassVar[frozenset[str]] = NATIVE  # backends whose results this kind can compute
    batchable: ClassVar[bool] = False  # True when run_batch advances many cases together
    # manifest scalars that hold lists: name -> Arrow item type ("int64", "double"), so that a study whose every
    # list is empty still writes a typed column (list<int64>), not list<null>
    list_scalars: ClassVar[dict[str, str]] = {}

    def run_case(self, case: BaseModel, backend: str | None = None) -> CaseResult:
        raise NotImplementedError

    def run_batch(self, cases: list[BaseModel], backend: str | None = None) -> list[CaseResult | Exception]:
        """Run several cases; a case's exception is returned in its place, not raised."""
        out: list[CaseResult | Exception] = []
        for case in cases:
            try:
                out.append(self.run_case(case, backend))
            except Exception as exc:
                out.append(exc)
        return out

    def input_digest(self, case: BaseModel) -> str | None:
        """Digest of the files a case reads (e.g. a measured series), so that editing them reruns it."""
        return None


class BatchedKind(Kind):
    """A kind whose cases advance together: it implements ``run_batch``; one case is a batch of one."""

    batchable = True

    def run_case(self, case: BaseModel, backend: str | None = None) -> CaseResult:
        result = self.run_batch([case], backend)[0]
        if isinstance(result, Exception):
            raise result
        return result

    def run_batch(self, cases: list[BaseModel], backend: str | None = None) -> list[CaseResult | Exception]:
        raise NotImplementedError

    def run_each(self, cases: list[BaseModel], backend: str | None = None) -> list[CaseResult | Exception]:
        """Each case as its own batch: for cases that cannot share one (other settings, unstackable models)."""
        return Kind.run_batch(self, cases, backend)


def check_backend(kind: Kind | str, backend: str | None) -> None:
    """Raise UnsupportedBackend unless ``kind`` runs on ``backend`` (None: the kind's own choice)."""
    k = get_kind(kind) if isinstance(kind, str) else kind
    if backend is not None and backend not in k.backends:
        raise UnsupportedBackend(f"study kind {k.name!r} runs on {sorted(k.backends)}, not on backend {backend!r}")


def check_backends(studies: Iterable[Any], backend: str | None) -> None:
    """Check every case of ``studies`` (runner.study.Study) before anything runs: the ``--backend``
    override, or else each case's own ``simulation.backend``."""
    for study in studies:
        kind = get_kind(study.kind)
        for case in study.cases:
            own = getattr(getattr(case, "simulation", None), "backend", None)
            try:
                check_backend(kind, backend or own)
            except UnsupportedBackend as exc:
                raise UnsupportedBackend(f"{study.name}: {exc}") from None


KINDS: dict[str, Kind] = {}


def register_kind(cls: type[Kind]) -> type[Kind]:
    KINDS[cls.name] = cls()
    return cls


@lru_cache(maxsize=1)
def load_kinds() -> dict[str, Kind]:
    """Import every module of this package once, so that each registers its kind."""
    for info in pkgutil.iter_modules(__path__):
        if not info.name.startswith("_"):
            importlib.import_module(f"{__name__}.{info.name}")
    return KINDS


def get_kind(name: str) -> Kind:
    kinds = load_kinds()
    if name not in kinds:
        raise KeyError(f"unknown study kind {name!r}; known: {sorted(kinds)}")
    return kinds[name]


@lru_cache(maxsize=1)
def study_adapter() -> TypeAdapter:
    """A validator for any study file: the union of the kinds' schemas, chosen by ``kind``."""
    models = tuple(k.Study for k in load_kinds().values())
    if len(models) == 1:
        return TypeAdapter(models[0])
    return TypeAdapter(Annotated[Union[models], Field(discriminator="kind")])  # type: ignore[valid-type]


def json_schema() -> dict[str, Any]:
    schema = study_adapter().json_schema()
    schema["title"] = "cjoint study file"
    schema["$comment"] = "Numbers are SI; strings such as '22 N*mm*s/rad' are converted on load."
    return schema
