"""modelDescription.xml (FMI 2.0 and 3.0) and the C header of the joint FMUs, from ``fmu_src.fmu.interface``.

One writer per FMI version, both from the one table, so the three FMUs declare the same
variables, units, bounds, enumerations and dependencies. Start values, bounds and display
factors are written with repr() so that they round-trip to the same double.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

from fmu_src.fmu import interface
from fmu_src.fmu.interface import (BY_NAME, DEPENDENCIES, DERIVATIVE_OF, DISPLAY_UNITS, ENUMERATIONS, OUTPUTS, UNITS,
                                   VARIABLES, Variable)

AUTHOR = "compliant-joint developers (model: Aalborg University master's thesis)"
LICENSE = "MIT"
COPYRIGHT = "Copyright (c) the compliant-joint developers, MIT licence"
#: value reference of the independent variable ``time`` in FMI 3.0 (after the interface's variables)
TIME_VR = len(VARIABLES)
LOG_CATEGORIES = (("logStatusError", "Errors: invalid parameters, refused calls, failed steps (on by default)"),
                  ("logStatusWarning", "Warnings (on by default)"),
                  ("logInfo", "Information: the parameter set taken at initialisation (on with loggingOn)"),
                  ("logAll", "All of the above (pythonfmu files its other messages here)"))


def _num(value: float | int, kind: str) -> str:
    return repr(float(value)) if kind == "Real" else str(int(value))


def _header_attrs(model_identifier: str, description: str, version: str, generation_tool: str) -> dict[str, str]:
    return {"modelName": model_identifier, "description": description, "author": AUTHOR, "version": version,
            "copyright": COPYRIGHT, "license": LICENSE, "generationTool": generation_tool,
            "variableNamingConvention": "flat"}


def _units(root: ET.Element) -> None:
    units = ET.SubElement(root, "UnitDefinitions")
    for name in sorted({v.unit for v in VARIABLES if v.unit} | {"s"}):
        unit = ET.SubElement(units, "Unit", {"name": name})
        ET.SubElement(unit, "BaseUnit", {k: str(e) for k, e in UNITS[name].items()})
        if name in DISPLAY_UNITS:
            shown, factor = DISPLAY_UNITS[name]
            ET.SubElement(unit, "DisplayUnit", {"name": shown, "factor": repr(factor)})


def _log_categories(root: ET.Element) -> None:
    cats = ET.SubElement(root, "LogCategories")
    for cat, text in LOG_CATEGORIES:
        ET.SubElement(cats, "Category", {"name": cat, "description": text})


def _bounds(v: Variable, as_enumeration: bool) -> dict[str, str]:
    if as_enumeration:
        return {}  # the enumeration type's items are the range
    out = {}
    if v.minimum is not None:
        out["min"] = _num(v.minimum, v.type)
    if v.maximum is not None:
        out["max"] = _num(v.maximum, v.type)
    return out


def fmi2(model_identifier: str, *, description: str, generation_tool: str, version: str,
         cosimulation: dict[str, str], model_exchange: dict[str, str] | None = None,
         source_files: list[str] | None = None, guid_digest: str = "", enumerations: bool = False) -> bytes:
    """FMI 2.0 modelDescription.xml; ``model_exchange`` (capability flags) adds the ME interface.

    ``gravity_mode`` and ``torque_law`` are Integer with min/max here unless ``enumerations``:
    libcosim (libcosimpy 0.0.6) cannot set an FMI 2.0 Enumeration variable at all
    ("Variable type not supported"), so an FMI 2.0 Enumeration would lock the torque law in
    OSP tools. The FMI 3.0 description declares them as Enumeration types.
    """
    root = ET.Element("fmiModelDescription", {
        "fmiVersion": "2.0", "guid": interface.guid(model_identifier, guid_digest),
        **_header_attrs(model_identifier, description, version, generation_tool), "numberOfEventIndicators": "0"})
    for tag, flags in (("ModelExchange", model_exchange), ("CoSimulation", cosimulation)):
        if flags is None:
            continue
        element = ET.SubElement(root, tag, {"modelIdentifier": model_identifier, **flags})
        if source_files:
            files = ET.SubElement(element, "SourceFiles")
            for name in source_files:
                ET.SubElement(files, "File", {"name": name})
    _units(root)
    if enumerations:
        types = ET.SubElement(root, "TypeDefinitions")
        for name, (text, items) in ENUMERATIONS.items():
            enum = ET.SubElement(ET.SubElement(types, "SimpleType", {"name": name, "description": text}),
                                 "Enumeration")
            for item, code, item_text in items:
                ET.SubElement(enum, "Item", {"name": item, "value": str(code), "description": item_text})
    _log_categories(root)
    ET.SubElement(root, "DefaultExperiment", {"startTime": "0", "stopTime": "2", "stepSize": "0.001"})
    mv = ET.SubElement(root, "ModelVariables")
    for v in VARIABLES:
        attrs = {"name": v.name, "valueReference": str(v.vr), "description": v.description,
                 "causality": v.causality, "variability": v.variability}
        if v.causality == "parameter":
            attrs["initial"] = "exact"
        sv = ET.SubElement(mv, "ScalarVariable", attrs)
        as_enum = enumerations and v.enumeration is not None
        type_attrs = {"declaredType": v.enumeration} if as_enum else {}
        if v.unit:
            type_attrs["unit"] = v.unit
        if v.display_unit:
            type_attrs["displayUnit"] = v.display_unit
        type_attrs.update(_bounds(v, as_enum))
        if v.start is not None:
            type_attrs["start"] = _num(v.start, v.type)
        if v.name in DERIVATIVE_OF:
            type_attrs["derivative"] = str(BY_NAME[DERIVATIVE_OF[v.name]].vr + 1)
        ET.SubElement(sv, "Enumeration" if as_enum else v.type, type_attrs)
    ms = ET.SubElement(root, "ModelStructure")
    index = {v.name: str(v.vr + 1) for v in VARIABLES}  # ModelStructure indices are 1-based
    outs, ders, init = (ET.SubElement(ms, tag) for tag in ("Outputs", "Derivatives", "InitialUnknowns"))
    for v in OUTPUTS:
        deps = " ".join(index[n] for n in DEPENDENCIES[v.name])
        ET.SubElement(outs, "Unknown", {"index": index[v.name], "dependencies": deps})
        ET.SubElement(init, "Unknown", {"index": index[v.name]})
    for name in DERIVATIVE_OF:
        ET.SubElement(ders, "Unknown", {"index": index[name],
                                        "dependencies": " ".join(index[n] for n in DEPENDENCIES[name])})
    ET.indent(root)
    return ET.tostring(root, encoding="UTF-8", xml_declaration=True) + b"\n"


def fmi3(model_identifier: str, *, description: str, generation_tool: str, version: str,
         cosimulation: dict[str, str], model_exchange: dict[str, str], guid_digest: str = "") -> bytes:
    """FMI 3.0 modelDescription.xml (Float64/Int32/Enumeration; ``time`` is value reference TIME_VR)."""
    root = ET.Element("fmiModelDescription", {
        "fmiVersion": "3.0", **_header_attrs(model_identifier, description, version, generation_tool),
        "instantiationToken": interface.guid(model_identifier, guid_digest)})
    # attribute order of the schema: modelName first
    root.attrib = {k: root.attrib[k] for k in ("fmiVersion", "modelName", "instantiationToken", "description",
                                               "author", "version", "copyright", "license", "generationTool",
                                               "variableNamingConvention")}
    ET.SubElement(root, "ModelExchange", {"modelIdentifier": model_identifier, **model_exchange})
    ET.SubElement(root, "CoSimulation", {"modelIdentifier": model_identifier, **cosimulation})
    _units(root)
    types = ET.SubElement(root, "TypeDefinitions")
    for name, (text, items) in ENUMERATIONS.items():
        enum = ET.SubElement(types, "EnumerationType", {"name": name, "description": text})
        for item, code, item_text in items:
            ET.SubElement(enum, "Item", {"name": item, "value": str(code), "description": item_text})
    _log_categories(root)
    ET.SubElement(root, "DefaultExperiment", {"startTime": "0", "stopTime": "2", "stepSize": "0.001"})
    mv = ET.SubElement(root, "ModelVariables")
    ET.SubElement(mv, "Float64", {"name": "time", "valueReference": str(TIME_VR), "description": "Simulation time",
                                  "causality": "independent", "variability": "continuous", "unit": "s"})
    for v in VARIABLES:
        tag = "Enumeration" if v.enumeration else {"Real": "Float64", "Integer": "Int32"}[v.type]
        attrs = {"name": v.name, "valueReference": str(v.vr), "description": v.description,
                 "causality": v.causality, "variability": v.variability}
        if v.enumeration:
            attrs["declaredType"] = v.enumeration
        if v.causality == "parameter":
            attrs["initial"] = "exact"
        if v.start is not None:
            attrs["start"] = _num(v.start, v.type)
        if v.unit:
            attrs["unit"] = v.unit
        if v.display_unit:
            attrs["displayUnit"] = v.display_unit
        attrs.update(_bounds(v, v.enumeration is not None))
        if v.name in DERIVATIVE_OF:
            attrs["derivative"] = str(BY_NAME[DERIVATIVE_OF[v.name]].vr)
        ET.SubElement(mv, tag, attrs)
    ms = ET.SubElement(root, "ModelStructure")
    vr = {v.name: str(v.vr) for v in VARIABLES}
    for v in OUTPUTS:
        ET.SubElement(ms, "Output", {"valueReference": vr[v.name],
                                     "dependencies": " ".join(vr[n] for n in DEPENDENCIES[v.name])})
    for name in DERIVATIVE_OF:
        ET.SubElement(ms, "ContinuousStateDerivative", {"valueReference": vr[name],
                                                        "dependencies": " ".join(vr[n] for n in DEPENDENCIES[name])})
    for v in OUTPUTS:
        ET.SubElement(ms, "InitialUnknown", {"valueReference": vr[v.name]})
    ET.indent(root)
    return ET.tostring(root, encoding="UTF-8", xml_declaration=True) + b"\n"


def build_description(model_identifier: str, sources: list[str]) -> bytes:
    """sources/buildDescription.xml of an FMI 3.0 source FMU: one C99 source file set."""
    root = ET.Element("fmiBuildDescription", {"fmiVersion": "3.0"})
    conf = ET.SubElement(root, "BuildConfiguration", {"modelIdentifier": model_identifier})
    files = ET.SubElement(conf, "SourceFileSet", {"language": "C99"})
    for name in sources:
        ET.SubElement(files, "SourceFile", {"name": name})
    ET.SubElement(conf, "Library", {"name": "m", "description": "the C maths library (libm; built into MSVC)"})
    ET.indent(root)
    return ET.tostring(root, encoding="UTF-8", xml_declaration=True) + b"\n"


def c_header(model_identifier: str, guid_digest: str) -> str:
    """cj_interface.h: value references, types, causalities, start values and bounds for the C FMUs."""
    n = len(VARIABLES)

    def table(values: list[str]) -> str:
        return "{\n    " + ",\n    ".join(values) + "\n}"

    def bound(value, fallback: str) -> str:
        return repr(float(value)) if value is not None else fallback

    enum = ",\n".join(f"    CJ_VR_{v.name.upper()} = {v.vr}" for v in VARIABLES)
    real_start = [repr(float(v.start)) if v.type == "Real" and v.start is not None else "0.0" for v in VARIABLES]
    int_start = [str(int(v.start)) if v.type == "Integer" else "0" for v in VARIABLES]
    kinds = ["CJ_ENUMERATION" if v.enumeration else f"CJ_{v.type.upper()}" for v in VARIABLES]
    causes = [f"CJ_{v.causality.upper()}" for v in VARIABLES]
    names = [f'"{v.name}"' for v in VARIABLES]
    units = [f'"{v.unit or ""}"' for v in VARIABLES]
    lows = [bound(v.minimum, "-DBL_MAX") for v in VARIABLES]
    highs = [bound(v.maximum, "DBL_MAX") for v in VARIABLES]
    opens = [f"{int(v.minimum_open) | (2 * int(v.maximum_open))}" for v in VARIABLES]
    texts = [f'"{v.bound_text()}"' for v in VARIABLES]
    codes = "\n".join(f"#define CJ_{prefix}_{item.upper()} {code}"
                      for prefix, enum_name in (("GRAVITY", "GravityMode"), ("LAW", "TorqueLaw"))
                      for item, code, _ in ENUMERATIONS[enum_name][1])
    return f"""/* Generated by fmu_src/build/model_description.py from the interface table: do not edit. */
#ifndef CJ_INTERFACE_H
#define CJ_INTERFACE_H

#include <float.h>

#define CJ_MODEL_IDENTIFIER "{model_identifier}"
#define CJ_GUID "{interface.guid(model_identifier, guid_digest)}"
#define CJ_INTERFACE_HASH "{interface.interface_hash()}"
#define CJ_N_VARS {n}
#define CJ_VR_TIME {TIME_VR} /* FMI 3.0 only: the independent variable */

enum cj_vr {{
{enum}
}};

/* bit masks, so that a getter can accept several kinds (FMI 2.0 reads enumerations as Integer) */
enum cj_type {{ CJ_REAL = 1, CJ_INTEGER = 2, CJ_ENUMERATION = 4 }};
enum cj_causality {{ CJ_PARAMETER, CJ_INPUT, CJ_OUTPUT }};

static const int cj_var_type[CJ_N_VARS] = {table(kinds)};
static const int cj_var_causality[CJ_N_VARS] = {table(causes)};
static const double cj_real_start[CJ_N_VARS] = {table(real_start)};
static const int cj_integer_start[CJ_N_VARS] = {table(int_start)};
static const char *const cj_var_name[CJ_N_VARS] = {table(names)};
static const char *const cj_var_unit[CJ_N_VARS] = {table(units)};
/* bounds of the parameters (the model description's min/max); cj_bound_open: 1 min refused, 2 max refused */
static const double cj_bound_min[CJ_N_VARS] = {table(lows)};
static const double cj_bound_max[CJ_N_VARS] = {table(highs)};
static const int cj_bound_open[CJ_N_VARS] = {table(opens)};
static const char *const cj_bound_text[CJ_N_VARS] = {table(texts)};

{codes}

#endif
"""
