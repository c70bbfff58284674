"""The settings of the paper's studies (section 4), in one place: ``reproduce`` draws the
figures with them natively and ``ssp.cases`` turns the time responses into SSP systems.

The paper's text gives no durations; every response lasts 5 s with the step at 0.5 s.
"""

SCALES = (1.0, 0.5, 0.1, 0.01, 0.001, 0.0001)       # Table 3, x baseline perturbation
AZIMUTH_STEPS_DEG = (5.0, 3.0, 1.0, 0.5, 0.2)        # section 4.2
TABLE4_MU = 0.05                                     # Table 4, Figures 9-10
CYCLIC_MUS = (0.1, 0.3)                              # Figures 11 and 12
TURN_MU = 0.2                                        # Figures 13 and 14
TURN_RATE_DEG_S = 23.4
TURN_STEP_DEG = 5.0                                  # lateral cyclic step of the recovery
STEP_DEG = 1.0                                       # size of the 1 deg control steps
STEP_TIME = 0.5                                      # s
DURATION = 5.0                                       # s
AZIMUTH_STEP_DEG = 0.5                               # the paper's choice after section 4.2
COMPARED_INFLOWS = ("updated_drees", "dynamic")         # Figures 11-14
