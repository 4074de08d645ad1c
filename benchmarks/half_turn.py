"""Angle differences modulo a half turn: theta and theta + 180 deg are the same axis."""
import math


def wrap_half_turn(d):
    """d degrees, wrapped into (-90, 90]."""
    d = math.fmod(d, 180.0)
    if d > 90.0:
        d -= 180.0
    if d <= -90.0:
        d += 180.0
    return d
