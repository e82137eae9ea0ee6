"""Radial stress fields of normal piles and cones: the RSF ODE system, its solvers
(shooting, the OSL cone, collocation for IFE), the closed OSL form and the models the
paper compares with.
"""
