"""Studies built from bodies: the steepest stable face and tilted repose (Sec. 4), the
inner repose of a crater, and tunnel loads over construction histories.
"""
