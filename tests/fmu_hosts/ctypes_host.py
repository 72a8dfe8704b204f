"""A minimal FMI 2.0 co-simulation host on ctypes alone (no numpy, no FMPy), for tests.

usage: ctypes_host.py FMU LOGGING_ON. Extracts the FMU, calls fmi2Instantiate and prints one
JSON line: the component (None if NULL), the logged (status, message) pairs, whether numpy
is importable here, and that the host is still alive afterwards.
"""

import ctypes
import json
import shutil
import sys
import tempfile
import zipfile
import xml.etree.ElementTree as ET
from pathlib import Path

LOGGER = ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_char_p)


class Callbacks(ctypes.Structure):
    _fields_ = [("logger", LOGGER), ("allocateMemory", ctypes.c_void_p), ("freeMemory", ctypes.c_void_p),
                ("stepFinished", ctypes.c_void_p), ("componentEnvironment", ctypes.c_void_p)]


def main(fmu: str, logging_on: int) -> dict:
    try:
        import numpy  # noqa: F401

        numpy_importable = True
    except ImportError:
        numpy_importable = False
    folder = Path(tempfile.mkdtemp(prefix="ctypes-host-"))
    try:
        with zipfile.ZipFile(fmu) as zf:
            zf.extractall(folder)
        root = ET.parse(folder / "modelDescription.xml").getroot()
        ident = root.find("CoSimulation").get("modelIdentifier")
        lib = ctypes.CDLL(str(folder / "binaries" / "linux64" / f"{ident}.so"))
        messages = []

        @LOGGER
        def logger(env, name, status, category, message):  # no varargs formatting: the FMUs pass plain text
            messages.append((status, (message or b"").decode(errors="replace")))

        callbacks = Callbacks(logger, None, None, None, None)
        lib.fmi2Instantiate.restype = ctypes.c_void_p
        lib.fmi2Instantiate.argtypes = [ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_char_p,
                                        ctypes.c_void_p, ctypes.c_int, ctypes.c_int]
        component = lib.fmi2Instantiate(b"host", 1, root.get("guid").encode(), (folder / "resources").as_uri().encode(),
                                        ctypes.byref(callbacks), 0, logging_on)
        return {"component": component, "messages": messages, "numpy_importable": numpy_importable,
                "alive_after": True}
    finally:
        shutil.rmtree(folder, ignore_errors=True)


if __name__ == "__main__":
    print(json.dumps(main(sys.argv[1], int(sys.argv[2]))))
