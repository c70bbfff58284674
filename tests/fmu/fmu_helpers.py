"""Test helpers: an fmpy FMU2Slave with its log captured, and the C host's runner (no
heli_fmu import here, so the probes run in a fresh process use the FMU's bundled copy)."""

from __future__ import annotations

import os
import subprocess
import zipfile
from pathlib import Path

from ctypes import byref

from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException, calloc, free
from fmpy.fmi2 import (FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                       fmi2CallbackFunctions, fmi2CallbackLoggerTYPE)
from fmpy.logging import addLoggerProxy

LABELS = ("OK", "WARNING", "DISCARD", "ERROR", "FATAL", "PENDING")


class Slave:
    """One instance; .vr by name, .log [(status, message)], .categories [(status,
    category)] of the same messages, .call() -> status or None."""

    def __init__(self, fmu_path, name="inst", guid=None):
        self.md = read_model_description(str(fmu_path))
        self.dir = extract(str(fmu_path))
        self.log = []
        self.categories = []

        def logger(_env, _name, status, category, message):
            self.log.append((LABELS[status], message.decode("utf-8", "replace")))
            self.categories.append((LABELS[status], (category or b"").decode("utf-8",
                                                                             "replace")))

        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = fmi2CallbackLoggerTYPE(logger)
        self.callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        self.callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        addLoggerProxy(byref(self.callbacks))
        self.fmu = FMU2Slave(guid=guid or self.md.guid, unzipDirectory=self.dir,
                             modelIdentifier=self.md.coSimulation.modelIdentifier,
                             instanceName=name)
        self.fmu.instantiate(callbacks=self.callbacks, loggingOn=True)
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}

    def call(self, fn, *args):
        """None if the call returned OK, else the FMI status number."""
        try:
            getattr(self.fmu, fn)(*args)
            return None
        except FMICallException as exc:
            return exc.status

    def set(self, **values):
        for name, value in values.items():
            if isinstance(value, bool):
                self.fmu.setBoolean([self.vr[name]], [value])
            elif isinstance(value, int):
                self.fmu.setInteger([self.vr[name]], [value])
            else:
                self.fmu.setReal([self.vr[name]], [float(value)])

    def get(self, *names):
        return self.fmu.getReal([self.vr[n] for n in names])

    def init(self, **values):
        self.fmu.setupExperiment(startTime=0.0)
        self.set(**values)
        self.fmu.enterInitializationMode()
        return self.call("exitInitializationMode")

    def messages(self, status=None):
        return [m for s, m in self.log if status is None or s == status]


def extract_fmu(fmu, dest) -> dict:
    """Unzip an FMU; its folder, model identifier, GUID and value references."""
    with zipfile.ZipFile(fmu) as z:
        z.extractall(dest)
    md = read_model_description(str(fmu))
    return {"dir": Path(dest), "id": md.coSimulation.modelIdentifier, "guid": md.guid,
            "vr": {v.name: v.valueReference for v in md.modelVariables}}


def run_c_host(host, fmu: dict, instances=1, steps=5, h=0.01, extra=(), env=None):
    """(exit status, stdout lines, stderr) of tests/fmu/c_host in a bare environment
    (env -i with only PATH=/usr/bin:/bin, HOME and ``env``)."""
    base = {"PATH": "/usr/bin:/bin", "HOME": os.environ.get("HOME", "/tmp")}
    args = [str(host), str(fmu["dir"]), fmu["id"], fmu["guid"], str(instances), str(steps),
            repr(h), *extra]
    p = subprocess.run(["env", "-i", *(f"{k}={v}" for k, v in {**base, **(env or {})}.items()),
                        *args], capture_output=True, text=True, timeout=600)
    return p.returncode, p.stdout.splitlines(), p.stderr
