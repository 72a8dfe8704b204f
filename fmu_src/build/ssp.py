"""``SeriesElasticJoint.ssp``: the series elastic actuator of thesis Ch. 6.3 as an SSP 1.0 package.

Two instances of the C joint FMU (``resources/CompliantJoint.fmu``, one file, two
components) connected as in docs/fmu.md, "The SEA by coupling two instances":

- ``motor``: the joint FMU whose body is the motor: ``inertia`` I_m, the joint law and
  damping B, gravity off, the motor torque T_m cos(w t) as its internal harmonic; its input
  plate is the pendulum;
- ``pendulum``: the joint FMU reduced to a free inertia I_p with gravity (no joint law, no
  damping); its ``external_torque`` input receives the motor side's ``joint_torque``.

Connections: pendulum.theta -> motor.input_angle, pendulum.omega -> motor.input_velocity,
motor.joint_torque -> pendulum.external_torque. Parameters are bound inline to each
component (one ``ssv:ParameterSet`` named ``sea`` per component: ecos applies a set only
when it is named on its command line, libcosim applies the first one it finds). The case is
the one the FMPy and libcosim couplings are checked on: the Ch. 6 motor (I_m = 0.554 kg mm^2)
and pendulum (I_p = 746.4011 kg mm^2, exact gravity), B = 22 N mm s/rad, tau1 of Table 4.2,
T_m = 0.005 cos(10 t) N m, from rest. The motor is stiff (I_m / B = 25 us), so its internal
RK4 step is 10 us. The package is reproducible (fixed zip timestamps, sorted entries).
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

from fmu_src.fmu import interface

from .common import write_zip

SSP_NAME = "SeriesElasticJoint.ssp"
PARAMETER_SET = "sea"
NS = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
      "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
      "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues"}

#: The thesis Ch. 6 actuator in SI (model.md: I_p = 746.4011 kg mm^2, I_m = 0.554 kg mm^2; B of
#: Ch. 5.1, tau1 of Table 4.2, the Table 3.1 pendulum), driven from rest.
MOTOR_INERTIA, PENDULUM_INERTIA, DAMPING = 0.554e-6, 746.4011e-6, 22e-3
POLY_A, POLY_Y = 1.3734157, 1.9261543
MASS, LENGTH, G = 0.05138, 0.0932, 9.81
MOTOR_TORQUE_AMPLITUDE, MOTOR_TORQUE_FREQUENCY = 0.005, 10.0
INTERNAL_STEP = 1e-5
STOP_TIME = 0.5

#: Parameter values of the two components (the rest keep the FMU's start values).
COMPONENTS: dict[str, dict[str, float | int]] = {
    "motor": {"inertia": MOTOR_INERTIA, "damping": DAMPING, "gravity_mode": 0, "mass": 0.0, "length": 0.0,
              "torque_law": 0, "poly_a": POLY_A, "poly_y": POLY_Y, "forcing_amplitude": MOTOR_TORQUE_AMPLITUDE,
              "forcing_frequency": MOTOR_TORQUE_FREQUENCY, "forcing_phase": 0.0, "initial_angle": 0.0,
              "initial_velocity": 0.0, "internal_step": INTERNAL_STEP},
    "pendulum": {"inertia": PENDULUM_INERTIA, "damping": 0.0, "gravity_mode": 1, "mass": MASS, "length": LENGTH,
                 "g": G, "torque_law": 0, "poly_a": 0.0, "poly_y": 0.0, "forcing_amplitude": 0.0,
                 "initial_angle": 0.0, "initial_velocity": 0.0, "internal_step": INTERNAL_STEP},
}

#: (start component, output) -> (end component, input)
CONNECTIONS = ((("pendulum", "theta"), ("motor", "input_angle")),
               (("pendulum", "omega"), ("motor", "input_velocity")),
               (("motor", "joint_torque"), ("pendulum", "external_torque")))


def _q(prefix: str, tag: str) -> str:
    return f"{{{NS[prefix]}}}{tag}"


def _value_text(name: str, value: float | int) -> tuple[str, str]:
    """Reals as ssv:Real (exact repr), integers and enumerations as ssv:Integer: both hosts set
    them with fmi2SetInteger, as FMI 2.0 does for either."""
    if interface.BY_NAME[name].type == "Real":
        return "Real", repr(float(value))
    return "Integer", str(int(value))


def system_structure(fmu_name: str = "CompliantJoint.fmu") -> bytes:
    """The SystemStructure.ssd of the package (UTF-8 XML)."""
    for prefix, uri in NS.items():
        ET.register_namespace(prefix, uri)
    root = ET.Element(_q("ssd", "SystemStructureDescription"),
                      {"name": "SeriesElasticJoint", "version": "1.0", "generationTool": "compliant-joint"})
    system = ET.SubElement(root, _q("ssd", "System"), {
        "name": "SeriesElasticActuator",
        "description": "Series elastic actuator (thesis Eq. 6.2): motor and pendulum on the compliant joint"})
    elements = ET.SubElement(system, _q("ssd", "Elements"))
    used = {(c, v) for pair in CONNECTIONS for c, v in pair}
    for comp_name, values in COMPONENTS.items():
        comp = ET.SubElement(elements, _q("ssd", "Component"), {
            "name": comp_name, "type": "application/x-fmu-sharedlibrary", "source": f"resources/{fmu_name}"})
        connectors = ET.SubElement(comp, _q("ssd", "Connectors"))
        for var in interface.VARIABLES:
            if (comp_name, var.name) in used or var.causality == "output":
                kind = "output" if var.causality == "output" else "input"
                conn = ET.SubElement(connectors, _q("ssd", "Connector"), {"name": var.name, "kind": kind})
                ET.SubElement(conn, _q("ssc", var.type))
        binding = ET.SubElement(ET.SubElement(comp, _q("ssd", "ParameterBindings")), _q("ssd", "ParameterBinding"))
        pset = ET.SubElement(ET.SubElement(binding, _q("ssd", "ParameterValues")), _q("ssv", "ParameterSet"),
                             {"version": "1.0", "name": PARAMETER_SET})
        params = ET.SubElement(pset, _q("ssv", "Parameters"))
        for name, value in values.items():
            kind, text = _value_text(name, value)
            ET.SubElement(ET.SubElement(params, _q("ssv", "Parameter"), {"name": name}), _q("ssv", kind),
                          {"value": text})
    connections = ET.SubElement(system, _q("ssd", "Connections"))
    for (start, output), (end, input_) in CONNECTIONS:
        ET.SubElement(connections, _q("ssd", "Connection"), {
            "startElement": start, "startConnector": output, "endElement": end, "endConnector": input_})
    ET.SubElement(root, _q("ssd", "DefaultExperiment"), {"startTime": "0.0", "stopTime": repr(STOP_TIME)})
    ET.indent(root)
    return ET.tostring(root, encoding="UTF-8", xml_declaration=True) + b"\n"


def build_ssp(out_dir: Path, fmu: Path) -> Path:
    """Write ``SeriesElasticJoint.ssp`` (SystemStructure.ssd + resources/<fmu>) into ``out_dir``."""
    fmu = Path(fmu)
    dest = Path(out_dir) / SSP_NAME
    write_zip(dest, {"SystemStructure.ssd": system_structure(fmu.name), f"resources/{fmu.name}": fmu.read_bytes()})
    return dest
