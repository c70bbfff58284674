"""The solvers over the physics: integrators (RK4, Euler, the periodic loop), the inner
loop, trim (Newton-Raphson), linearisation (8-state and rotor-state), control inputs and
the non-linear time response. Each takes a model: anything with ``params`` (KernelParams)
and ``inflow`` (an inflow registry entry)."""
