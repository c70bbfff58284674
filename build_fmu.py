"""Build dist/Helicopter.fmu, dist/osp/Helicopter.fmu, dist/ControlInputs.fmu and the SSP
archives dist/*.ssp (see heli_fmu/fmu/build.py and heli_fmu/ssp/build.py)."""
import sys

from heli_fmu.fmu.build import main

sys.exit(main())
