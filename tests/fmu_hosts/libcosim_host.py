"""libcosim (libcosimpy) as a host process, for tests. usage: libcosim_host.py no-numpy FMU

Creates a local slave of the FMU and, unlike libcosimpy 0.0.6's add_local_slave, checks the
pointer that cosim_local_slave_create returns (NULL when fmi2Instantiate failed) before
using it. Prints one JSON line.
"""

import json
import sys

from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimSlave import CosimLocalSlave


def main(fmu: str) -> dict:
    log_output_level(CosimLogLevel.ERROR)
    slave = CosimLocalSlave(fmu_path=fmu, instance_name="joint")
    return {"slave_created": bool(slave.ptr()), "alive_after": True}


if __name__ == "__main__":
    assert sys.argv[1] == "no-numpy"
    print(json.dumps(main(sys.argv[2])))
