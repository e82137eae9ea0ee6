"""Constitutive relations: the material, the closures (IFE, BCC, FPA, OSL), the secondary
closures of cones (D1, D2, D3), linear media and how a characteristic splits between two
media.
"""
