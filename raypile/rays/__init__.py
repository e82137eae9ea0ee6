"""The exact ray engine: Green functions of point weights, ray tables of each family, the
engine that integrates the weight of every element along its rays, and a slow reference.
"""
