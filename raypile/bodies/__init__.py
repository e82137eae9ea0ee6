"""Bodies: a 2D pile (:class:`Pile`) and a cone (:class:`Cone`), each a polygon with the
fabric that built it, its supports and rho g; they hand the work to the engines below.
"""
