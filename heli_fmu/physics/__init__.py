"""The physics: state layout and names (conventions), vector helpers, the compile switch
(jit), kernel parameters, the rotor (blade sections, flapping, multi-blade coordinates,
tail rotor), the inflow models with their registry, the airframe, the rigid body, and
dynamics.derivatives, the one place that assembles them into x' = f(x, u).

Imports numpy, numba and heli_fmu.data only; nothing here imports a solver or an
interface."""
