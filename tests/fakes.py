"""Files that look like something they are not, shared by the tests of bad input."""

from __future__ import annotations

import zipfile
from pathlib import Path

#: the model description of an FMU that is not the Helicopter (one output, no inputs)
OTHER_MODEL_DESCRIPTION = """<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Other" guid="{0a0a0a0a-0000-0000-0000-000000000000}">
  <CoSimulation modelIdentifier="Other"/>
  <ModelVariables>
    <ScalarVariable name="x" valueReference="0" causality="output" variability="continuous"
                    initial="exact"><Real start="0"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure><Outputs><Unknown index="1"/></Outputs></ModelStructure>
</fmiModelDescription>
"""


def zip_of(path: Path, members: dict) -> Path:
    """A zip archive at path with these members (name -> text or bytes)."""
    with zipfile.ZipFile(path, "w") as z:
        for name, data in members.items():
            z.writestr(name, data)
    return path


def other_fmu(path: Path) -> Path:
    """A well-formed FMU archive of another model (not the Helicopter FMU)."""
    return zip_of(path, {"modelDescription.xml": OTHER_MODEL_DESCRIPTION})
