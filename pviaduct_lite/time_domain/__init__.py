"""The whole coupled problem in the time domain: a finite viaduct integrated step by step.

An independent check of the periodic (Floquet/Fourier) route that shares with it only
the element matrices and the spring table; chapter 8 is the story.  Nothing is
re-exported here; import the modules by name, e.g.
``from pviaduct_lite.time_domain.driver import Column, simulate``.  Its modules:

:mod:`.viaduct`
    The finite viaduct: its matrices (Zener elements at E_inf, springs, mass,
    absorbing end zones), its band numbering, the contact vectors under the vehicle,
    and its steady state in the frequency domain.
:mod:`.solvers`
    Factorizations of the step's effective matrix: banded Cholesky (banded LU if it
    is not positive definite) and SuperLU, the first version's.
:mod:`.integrator`
    Newmark's average-acceleration rule, the Zener solid's internal variables by the
    trapezoidal rule, the ramped base motion, and the structure's step.
:mod:`.vehicle`
    The moving mass and the MSS: their own dofs and their condensation on the
    contact spring.
:mod:`.contact` (:mod:`pviaduct_lite.time_domain.contact`)
    The vehicle's track along the viaduct, the coupled solve (Sherman-Morrison), the
    bilateral and unilateral contact laws and the joint event.
:mod:`.driver`
    :func:`~.driver.simulate`: a batch of columns integrated together, and its
    histories.
:mod:`.comparison`
    The time domain against the periodic method: the check of chapter 8.
:mod:`.benchmark`
    The cost of the time step, side by side with the solver it replaced.
"""
