"""The FEM reference engine: explicit one-point hexahedra (ELFORM 1) in sphrun's own time loop.

:mod:`.hex8` holds the jitted element kernels (geometry, strain rates, bulk viscosity, forces,
Flanagan–Belytschko hourglass control, element time step, nodal assembly); :mod:`.solid` holds
:class:`~sphrun.fem.solid.FEMBody`, the body (protocol of :mod:`sphrun.solver.body`) whose stages
the integrator :mod:`sphrun.solver.integrator` calls for the solid parts of a model (same materials,
constraints, writers and termination as the SPH body). Equations and sources are in the module docstrings and docs/fem.md.
"""
