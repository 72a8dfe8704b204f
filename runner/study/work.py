"""How much work a validated case asks for, and the data files it reads, checked before anything runs.

Each kind's estimate is the number of integration steps (fixed RK4 steps times the cases
a batch advances together: directions of a sweep, the initial conditions of a basin grid)
or, for kinds without a time integration, the equivalent count of model evaluations. A
case whose estimate passes the loader's step cap (``--max-steps``, default
``limits.DEFAULT_MAX_STEPS``) is refused at validation with the count and the fields to
lower. The estimates are upper bounds (an adaptive settle may stop early); the kinds that
integrate with ``simulation`` (free_vibration, base_excitation, sea_dynamics time series)
are bounded by ``SimulationSpec`` itself.

The estimates live here, keyed by kind name, so that the kinds' modules stay as they are.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
import re
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np

from ..units import NAME_UNIT_HEADER


@dataclass(frozen=True)
class Work:
    steps: float  # integration steps (or equivalent evaluations) the case takes at most
    where: tuple[str, ...]  # the section the error is reported at
    lower: str  # the fields that set the count


def _forced_response(c) -> Work:
    i = c.integration
    periods = i.transient_periods + i.window_periods + 2 * i.lyapunov_periods  # the variational run: state + tangent
    return Work(periods * i.steps_per_period, ("integration",),
                "integration.transient_periods, window_periods, lyapunov_periods or steps_per_period")


def _amplitude_sweep(c) -> Work:
    i = c.integration
    periods = i.initial_settle_periods + c.amplitudes.num * (i.settle_periods + i.record_periods)
    return Work(2 * periods * i.steps_per_period, ("integration",),  # up and down
                "amplitudes.num, integration.settle_periods, record_periods, initial_settle_periods or "
                "steps_per_period")


def _basin_map(c) -> Work:
    i = c.integration
    lanes = c.grid.theta.num * c.grid.omega.num
    return Work(lanes * (i.transient_periods + i.window_periods) * i.steps_per_period, ("grid",),
                "grid.theta.num, grid.omega.num, integration.transient_periods, window_periods or steps_per_period")


def _regime_map(c) -> Work:
    # every grid point from every initial state, plus the named points, is a lane; per lane the transient and
    # window, then the longer of Benettin's run (state + tangent) and the Floquet monodromy (state + 2 tangents)
    i = c.integration
    lanes = c.grid.x.num * c.grid.y.num * len(c.initial.theta) + (len(c.points.name) if c.points else 0)
    periods = i.transient_periods + i.window_periods + max(2 * i.lyapunov_periods, 3 * i.max_period)
    return Work(lanes * periods * i.steps_per_period, ("grid",),
                "grid.x.num, grid.y.num, the initial states, integration.transient_periods, window_periods, "
                "lyapunov_periods or steps_per_period")


def _frequency_sweep(c) -> Work:
    i = c.integration
    periods = i.initial_settle_periods + c.frequencies.num * (i.settle_periods + i.measure_periods)
    return Work(2 * periods * i.steps_per_period, ("integration",),
                "frequencies.num, integration.settle_periods, measure_periods, initial_settle_periods or "
                "steps_per_period")


def _hbm_vs_time(c) -> Work:
    i = c.integration
    transient = i.transient_periods if i.transient_periods is not None else i.max_periods
    periods = transient + i.chunk_periods + i.measure_periods + c.thesis_window_periods
    return Work(periods * i.steps_per_period, ("integration",),
                "integration.max_periods (or transient_periods), measure_periods or steps_per_period")


def _backbone(c) -> Work:
    # harmonic balance: per amplitude a Newton solve on 2H+1 unknowns, collocated at 4H+1 phases (~20 iterations)
    h = c.harmonics
    return Work(c.amplitude.num * 20 * (2 * h + 1) * (4 * h + 1), ("amplitude",), "amplitude.num or harmonics")


def _actuator_power(c) -> Work:
    a = c.analysis
    return Work(2 * (a.settle_cycles + a.cycles) * a.samples_per_cycle, ("analysis",),  # SEA and PEA
                "analysis.cycles, settle_cycles or samples_per_cycle")


def _torque_fit(c) -> Work:
    return Work(float(c.fit.points), ("fit",), "fit.points")


def _sea_dynamics(c) -> Work | None:
    f = c.frequency_response
    if c.analysis != "frequency_response" or f is None or not f.integrate:
        return None  # the time series is bounded by SimulationSpec; the one-term curve is closed form
    return Work(2 * f.integrate_points * (f.settle_periods + f.measure_periods) * f.steps_per_period,
                ("frequency_response",),
                "frequency_response.integrate_points, settle_periods, measure_periods or steps_per_period")


def _damping_identification(c) -> Work:
    # least squares: each Jacobian is 1 + p simulations over the record; ~100 of them at most in practice
    params = 1 + (2 if c.fit.parameters == "B_a_y" else 0) + (1 if c.fit.fit_initial_angle else 0)
    return Work(100 * (1 + params) * record_rows(c.data), ("data",),
                "the number of rows of the data file (a shorter record)")


def _simulation(c) -> Work | None:
    sim = getattr(c, "simulation", None)
    steps = sim.internal_steps() if sim is not None else None
    return None if steps is None else Work(steps, ("simulation",), "simulation.step or dt")


ESTIMATES: dict[str, Callable[[Any], Work | None]] = {
    "forced_response": _forced_response, "amplitude_sweep": _amplitude_sweep, "basin_map": _basin_map,
    "regime_map": _regime_map,
    "frequency_sweep": _frequency_sweep, "hbm_vs_time": _hbm_vs_time, "backbone": _backbone,
    "actuator_power": _actuator_power, "torque_fit": _torque_fit, "sea_dynamics": _sea_dynamics,
    "damping_identification": _damping_identification,
    "free_vibration": _simulation, "base_excitation": _simulation,
}


def estimate(case: Any) -> Work | None:
    """The work ``case`` (a validated study model) asks for; None where nothing bounds it but its time limit.

    A kind missing from ESTIMATES is estimated by its ``simulation`` section, if it has one."""
    fn = ESTIMATES.get(getattr(case, "kind", ""), _simulation)
    return fn(case)


def excess(case: Any, max_steps: float) -> tuple[Work, str] | None:
    """(work, message) when ``case`` asks for more than ``max_steps``; None otherwise."""
    work = estimate(case)
    if work is None or work.steps <= max_steps:
        return None
    return work, (f"this case takes about {_count(work.steps)} integration steps, more than the limit of "
                  f"{_count(max_steps)}; lower {work.lower}, or raise the limit with --max-steps")


def _count(n: float) -> str:
    return f"{n:,.0f}" if n < 1e7 else f"{n:.3g}"


# --- data files a study names --------------------------------------------------------------

MAX_RECORD_BYTES = 200 * 1024 * 1024  # a measured record larger than this is refused unread


def check_angle_record(path: Path) -> int:
    """Read a measured (time, theta) record the way the kind will, and check it; returns its rows.

    Raises ValueError naming the file: unreadable, too big, a needed column missing, too few
    rows, a value that is not finite, or time that does not increase strictly.
    """
    path = Path(path)
    try:
        stat = path.stat()
    except OSError as exc:
        raise ValueError(f"data file {str(path)!r} cannot be read ({exc.strerror})") from None
    if stat.st_size > MAX_RECORD_BYTES:
        raise ValueError(f"data file {str(path)!r} is {stat.st_size / 2**20:.0f} MiB, more than "
                         f"{MAX_RECORD_BYTES / 2**20:.0f} MiB")
    return _checked_rows(str(path), stat.st_mtime_ns, stat.st_size)


@lru_cache(maxsize=32)
def _checked_rows(path: str, mtime_ns: int, size: int) -> int:  # keyed by mtime and size: an edit re-checks
    try:
        time, theta = read_record(path)
    except (ValueError, KeyError, OSError, UnicodeDecodeError, ArithmeticError) as exc:
        raise ValueError(f"data file {path!r}: {_short(exc, path)}") from None
    except Exception as exc:  # noqa: BLE001 - a parser's or unit library's own error type: still the file's fault
        raise ValueError(f"data file {path!r} cannot be read ({type(exc).__name__}: {_short(exc)})") from None
    if time.size < 3:
        raise ValueError(f"data file {path!r} has {time.size} rows; a fit needs at least 3")
    for name, values in (("time", time), ("theta", theta)):
        bad = np.flatnonzero(~np.isfinite(values))
        if bad.size:
            raise ValueError(f"data file {path!r}: column {name!r} has {bad.size} missing or non-finite values "
                             f"(first at data row {bad[0] + 1})")
    step = np.diff(time)
    if np.any(step <= 0):
        row = int(np.flatnonzero(step <= 0)[0]) + 2
        raise ValueError(f"data file {path!r}: time does not increase strictly (data row {row})")
    return int(time.size)


def read_record(path: str) -> tuple[np.ndarray, np.ndarray]:
    """(time [s], theta [rad]) of a record as the kind reads it (``identification.read_angle_record``).

    A plain record is read here without pandas (~0.7 s of `cjoint validate` to import): a UTF-8 CSV of ASCII
    numbers, ``#`` comment lines, a header of distinct ``name`` or ``name [unit]`` cells naming time and theta,
    every row as long as the header, every value finite; or a Parquet file whose time and theta are float or
    integer columns without nulls. Anything else — and so every file that has something to complain about but
    its units, row count or order of time — is read by read_angle_record itself, which says what is wrong.
    """
    plain = _plain_csv(path) if path.lower().endswith(".csv") else _plain_parquet(path)
    if plain is None:
        from ..analysis.identification import read_angle_record

        return read_angle_record(path)
    from ..units import to_si

    columns, units = plain
    # in SI as read_angle_record converts them: the factor to_si gives, times the column (SI when no unit)
    return tuple(columns[name] * (to_si(f"1 {units[name]}", si) if units[name] else 1.0)  # type: ignore[return-value]
                 for name, si in (("time", "s"), ("theta", "rad")))


_CSV_TEXT = re.compile(r"[\x20-\x7e\n]*")  # printable ASCII and newlines: no quotes' or encodings' subtleties left
_CSV_NUMBER = r" *[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)? *"
# an integer of more digits than pandas is sure to read as int64 (then as the same float as here)
_LONG_INTEGER = re.compile(r"(?<![\d.eE])\d{16,}(?![\d.eE])")


def _plain_csv(path: str) -> tuple[dict[str, np.ndarray], dict[str, str]] | None:
    """Columns time and theta and their units of a plain CSV record; None when it is not plain."""
    try:
        text = Path(path).read_bytes().decode("utf-8").replace("\r\n", "\n")
    except (OSError, UnicodeDecodeError):
        return None
    if not _CSV_TEXT.fullmatch(text) or '"' in text:
        return None
    lines = [line for line in text.split("\n") if not line.startswith("#")]
    if lines and lines[-1] == "":
        lines.pop()  # the newline ending the last line
    if not lines or any(not line.strip() or "#" in line for line in lines):
        return None  # blank lines and comments after values: pandas's rules, not restated here
    cells = [cell.lstrip(" ") for cell in lines[0].split(",")]
    names, units = [], {}
    for cell in cells:
        m = NAME_UNIT_HEADER.fullmatch(cell)
        name, unit = (m["name"], m["unit"].strip()) if m else (cell.strip(), "")
        names.append(name)
        units[name] = unit
    if len(set(names)) != len(names) or len(set(cells)) != len(cells) or not {"time", "theta"} <= set(names):
        return None
    row = re.compile(",".join([_CSV_NUMBER] * len(names)))
    rows = lines[1:]
    if not all(row.fullmatch(line) and len(line) < 64 * len(names) for line in rows):
        return None
    body = "\n".join(rows)
    if _LONG_INTEGER.search(body):
        return None
    values = np.array(body.replace(",", " ").split(), dtype=float).reshape(len(rows), len(names))
    if not np.all(np.isfinite(values)):
        return None
    return {name: values[:, names.index(name)] for name in ("time", "theta")}, units


def _plain_parquet(path: str) -> tuple[dict[str, np.ndarray], dict[str, str]] | None:
    """Columns time and theta (float or integer, no nulls) and their field units of a Parquet record, or None."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    try:
        schema = pq.read_schema(path)
        names = schema.names
        if len(set(names)) != len(names) or not {"time", "theta"} <= set(names):
            return None
        fields = {name: schema.field(name) for name in ("time", "theta")}
        if not all(pa.types.is_floating(f.type) or pa.types.is_integer(f.type) for f in fields.values()):
            return None
        table = pq.read_table(path)  # every column, as the kind reads it: a broken one is read_angle_record's to report
    except (OSError, ValueError, pa.ArrowException):
        return None
    if any(table.column(name).null_count for name in fields):
        return None
    columns = {name: table.column(name).to_numpy().astype(float) for name in fields}
    if any(np.abs(c).max(initial=0) >= 2**53 for name, c in columns.items() if pa.types.is_integer(fields[name].type)):
        return None
    return columns, {name: (f.metadata or {}).get(b"unit", b"").decode() for name, f in fields.items()}


def record_rows(value: str) -> int:
    """Rows of the (already checked) record a damping_identification ``data`` value names."""
    from ..kinds.damping_identification import data_path

    return check_angle_record(data_path(value))


def _short(exc: BaseException, path: str = "") -> str:
    text = " ".join(str(exc).split())
    text = text.removeprefix(f"{path}: ") if path else text
    return text if len(text) <= 200 else text[:197] + "..."
