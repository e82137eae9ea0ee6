"""Geometry: polygons as the engines read them, the shapes carved from a normal pile, and
rigid supports.
"""
