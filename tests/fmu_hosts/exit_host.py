"""One short host process for the exit test: load the FMU, step it 20 x 1 ms, free it, exit.

usage: exit_host.py fmpy|libcosim FMU. Prints theta at 20 ms; the test looks at the exit code
(a heap corruption at exit shows as SIGABRT/SIGSEGV, a negative return code).
"""

import shutil
import sys


def with_fmpy(fmu: str) -> float:
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    md = read_model_description(fmu)
    folder = extract(fmu)
    slave = FMU2Slave(guid=md.guid, unzipDirectory=folder, modelIdentifier=md.coSimulation.modelIdentifier,
                      instanceName="exit")
    slave.instantiate(loggingOn=True)
    slave.setupExperiment(startTime=0.0)
    slave.enterInitializationMode()
    slave.exitInitializationMode()
    for k in range(20):
        slave.doStep(k * 1e-3, 1e-3)
    theta = slave.getReal([26])[0]
    slave.terminate()
    slave.freeInstance()
    shutil.rmtree(folder, ignore_errors=True)
    return theta


def with_libcosim(fmu: str) -> float:
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    log_output_level(CosimLogLevel.ERROR)
    execution = CosimExecution.from_step_size(1_000_000)
    local = CosimLocalSlave(fmu_path=fmu, instance_name="exit")
    assert local.ptr(), "the FMU did not instantiate"
    slave = execution.add_local_slave(local)
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    for _ in range(20):
        assert execution.step()
    return observer.last_real_values(slave, [26])[0]


if __name__ == "__main__":
    print(repr({"fmpy": with_fmpy, "libcosim": with_libcosim}[sys.argv[1]](sys.argv[2])))
