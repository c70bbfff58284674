"""Handling qualities: frequency responses, ADS-33E-PRF metrics and their boundaries.

Pure functions in SI units (rad, rad/s, s, m/s); degrees and decibels only in the
``*_deg`` / ``*_db`` views and in reports. See docs/handling-qualities.md.
"""

from .bandwidth import ATTITUDE, RATE, BandwidthResult, attitude_bandwidth  # noqa: F401
from .frequency import (FrequencyResponse, linear_frequency_response,  # noqa: F401
                        log_grid, response_function)
from .boundaries import NOT_ASSESSED, assess, load_boundaries  # noqa: F401
from .heave import HeaveFit, fit_heave  # noqa: F401
from .sweep import Chirp, spectral_response  # noqa: F401
