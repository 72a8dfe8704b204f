"""documentation/index.html of every joint FMU: the interface table with units and bounds, and a reference result.

The page is made from the FMU's own modelDescription.xml (FMI 2.0 or 3.0), so it shows
exactly what the FMU declares. The reference result is the FMU's default case (the thesis
pendulum released from 0.1 rad) solved by scipy's DOP853 at rtol 1e-12 on the Python
model (``fmu_src.fmu.joint``), independent of the C code: an FMU run with its defaults
should reproduce it to the RK4 error of ``internal_step``.
"""

from __future__ import annotations

import functools
import html
import xml.etree.ElementTree as ET

REFERENCE_TIMES = tuple(round(0.1 * k, 1) for k in range(11))


@functools.lru_cache(maxsize=1)
def reference_result() -> tuple[tuple[float, float, float], ...]:
    """(t, theta, omega) of the default case at REFERENCE_TIMES (DOP853, rtol 1e-12, atol 1e-14)."""
    import numpy as np
    from scipy.integrate import solve_ivp

    from fmu_src.fmu.interface import defaults
    from fmu_src.fmu.joint import JointOnPlate, PlateInputs

    values = defaults()
    model, inputs = JointOnPlate.from_values(values), PlateInputs()
    sol = solve_ivp(lambda t, y: model.rhs(t, y, inputs), (0.0, REFERENCE_TIMES[-1]),
                    np.array([values["initial_angle"], values["initial_velocity"]]), method="DOP853",
                    t_eval=np.array(REFERENCE_TIMES), rtol=1e-12, atol=1e-14)
    return tuple((float(t), float(th), float(om)) for t, th, om in zip(sol.t, sol.y[0], sol.y[1]))


def _variables(root: ET.Element) -> list[dict[str, str]]:
    rows = []
    if root.get("fmiVersion", "").startswith("2"):
        for sv in root.iter("ScalarVariable"):
            kind = next(iter(sv))
            rows.append({**sv.attrib, **kind.attrib, "type": kind.tag})
    else:
        for v in root.find("ModelVariables"):
            rows.append({**v.attrib, "type": v.tag})
    return rows


def documentation_html(model_description: bytes, files: list[str]) -> bytes:
    """The page for the FMU whose modelDescription.xml is ``model_description`` and whose zip holds ``files``."""
    root = ET.fromstring(model_description)
    name, version = root.get("modelName", ""), root.get("fmiVersion", "")
    interfaces = [tag for tag in ("ModelExchange", "CoSimulation") if root.find(tag) is not None]
    e = html.escape
    head = ["vr", "name", "causality", "type", "unit", "display unit", "start", "min", "max", "description"]
    body = []
    for v in _variables(root):
        cells = [v.get("valueReference", ""), v.get("name", ""), v.get("causality", "local"),
                 v.get("declaredType") or v["type"], v.get("unit", ""), v.get("displayUnit", ""),
                 v.get("start", ""), v.get("min", ""), v.get("max", ""), v.get("description", "")]
        body.append("<tr>" + "".join(f"<td>{e(c)}</td>" for c in cells) + "</tr>")
    enums = []
    for enum in root.iter("EnumerationType" if version.startswith("3") else "SimpleType"):
        items = ", ".join(f"{e(i.get('value'))} = {e(i.get('name'))} ({e(i.get('description', ''))})"
                          for i in enum.iter("Item"))
        if items:
            enums.append(f"<li><code>{e(enum.get('name'))}</code>: {items}</li>")
    reference = "".join(f"<tr><td>{t:.1f}</td><td>{th:.9f}</td><td>{om:.9f}</td></tr>"
                        for t, th, om in reference_result())
    platforms = sorted({f.split("/")[1] for f in files if f.startswith("binaries/")})
    page = f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{e(name)}</title>
<style>body{{font-family:sans-serif;max-width:70em;margin:auto}}table{{border-collapse:collapse}}
td,th{{border:1px solid #bbb;padding:2px 6px;text-align:left}}</style></head><body>
<h1>{e(name)}</h1>
<p>{e(root.get("description", ""))}. FMI {e(version)}, {e(" and ".join(interfaces))};
version {e(root.get("version", ""))}; {e(root.get("author", ""))}; licence {e(root.get("license", ""))}.
Binaries: {e(", ".join(platforms) or "none (compile sources/)")}.</p>
<pre>I th'' + B (th' - thb') + tau(th - thb) + G(th) = T_ext + T cos(w_f t + phi)
thb  = input_angle    + X sin(w_b t)
thb' = input_velocity + X w_b cos(w_b t)</pre>
<p>Inputs are held over a communication step (zero-order hold). In co-simulation each step is split
into equal RK4 steps no longer than <code>internal_step</code>; in model exchange the importer's solver
integrates the states theta and omega (der(theta) = omega, der(omega) = alpha). Parameters outside
their bounds, or not finite, are refused at the end of initialization with a message naming the
variable. Values are SI; the display units are what the model description offers a tool.</p>
<h2>Variables</h2>
<table><tr>{"".join(f"<th>{h}</th>" for h in head)}</tr>
{chr(10).join(body)}
</table>
<h2>Enumerations</h2><ul>{"".join(enums)}</ul>
<h2>Reference result</h2>
<p>The default parameters (the thesis pendulum, tau1, exact gravity, released from 0.1 rad at rest),
solved by DOP853 at rtol 1e-12 on the Python model. The FMU with its defaults (internal_step 1e-4 s)
agrees to about 1e-8 rad.</p>
<table><tr><th>t [s]</th><th>theta [rad]</th><th>omega [rad/s]</th></tr>{reference}</table>
</body></html>
"""
    return page.encode()


def ensure_documentation(fmu_path) -> None:
    """Add documentation/index.html to a built FMU that has none (the pythonfmu FMU), reproducibly."""
    import zipfile
    from pathlib import Path

    from .common import write_zip

    with zipfile.ZipFile(fmu_path) as zf:
        entries = {n: zf.read(n) for n in zf.namelist() if not n.endswith("/")}
    if "documentation/index.html" in entries:
        return
    entries["documentation/index.html"] = documentation_html(entries["modelDescription.xml"],
                                                             sorted([*entries, "documentation/index.html"]))
    write_zip(Path(fmu_path), entries)
