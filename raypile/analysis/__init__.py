"""Analysis over any body: its stability (the Coulomb yield function over it) and the
response to external loads. These functions know bodies only through their methods.
"""
