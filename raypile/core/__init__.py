"""Core: errors and warnings, input validation, and the stress result type.

Imports nothing else of raypile: every other layer builds on it.
"""
