"""Structure-of-arrays arithmetic shared by the batched (numpy) and the scalar (``math``) paths.

The kinematics and dynamics of :mod:`irobotics.robots.ra605` are written once, component by
component (a 3-vector is a tuple of three numbers or three ``(N,)`` arrays), against a small backend
namespace: numpy for batches, the ``math`` module for one configuration inside a 1 kHz control loop
(Python floats are ~20x cheaper than 1-element numpy arrays there). Constants that are exactly 0.0 or
+-1.0 (the DH twists of the RA605 are 0 and +-90 degrees) are folded at the Python level, so no time is
spent multiplying by zero; folding is exact because every input is checked finite before it gets here.
"""

from __future__ import annotations

import math

import numpy as np


class NumpyBackend:
    sin = staticmethod(np.sin)
    cos = staticmethod(np.cos)
    atan2 = staticmethod(np.arctan2)
    acos = staticmethod(np.arccos)
    sqrt = staticmethod(np.sqrt)
    abs = staticmethod(np.abs)
    where = staticmethod(np.where)
    any = staticmethod(np.any)

    @staticmethod
    def clip(x, lo, hi):
        return np.clip(x, lo, hi)


class ScalarBackend:
    sin = staticmethod(math.sin)
    cos = staticmethod(math.cos)
    atan2 = staticmethod(math.atan2)
    acos = staticmethod(math.acos)
    sqrt = staticmethod(math.sqrt)
    abs = staticmethod(abs)
    any = staticmethod(bool)

    @staticmethod
    def where(c, a, b):
        return a if c else b

    @staticmethod
    def clip(x, lo, hi):
        return lo if x < lo else hi if x > hi else x


def _is_const(x, value: float) -> bool:
    return isinstance(x, (float, int)) and not isinstance(x, bool) and x == value


def mul(a, b):
    if _is_const(a, 0.0) or _is_const(b, 0.0):
        return 0.0
    if _is_const(a, 1.0):
        return b
    if _is_const(b, 1.0):
        return a
    if _is_const(a, -1.0):
        return -b
    if _is_const(b, -1.0):
        return -a
    return a * b


def add(*xs):
    out = 0.0
    for x in xs:
        if _is_const(x, 0.0):
            continue
        out = x if _is_const(out, 0.0) else out + x
    return out


def sub(a, b):
    if _is_const(b, 0.0):
        return a
    if _is_const(a, 0.0):
        return -b
    return a - b


def neg(a):
    return 0.0 if _is_const(a, 0.0) else -a


def vadd(*vs):
    return tuple(add(*c) for c in zip(*vs))


def vscale(s, v):
    return tuple(mul(s, c) for c in v)


def cross(u, v):
    return (sub(mul(u[1], v[2]), mul(u[2], v[1])),
            sub(mul(u[2], v[0]), mul(u[0], v[2])),
            sub(mul(u[0], v[1]), mul(u[1], v[0])))


def dot(u, v):
    return add(mul(u[0], v[0]), mul(u[1], v[1]), mul(u[2], v[2]))


def matvec(m, v):
    """``m`` a 3x3 nested tuple of constants or arrays."""
    return tuple(dot(row, v) for row in m)


def rotx(ca: float, sa: float, v):
    """Rx(alpha) v for constant cos/sin of the twist."""
    return (v[0], sub(mul(ca, v[1]), mul(sa, v[2])), add(mul(sa, v[1]), mul(ca, v[2])))


def rotx_t(ca: float, sa: float, v):
    """Rx(alpha)^T v."""
    return (v[0], add(mul(ca, v[1]), mul(sa, v[2])), sub(mul(ca, v[2]), mul(sa, v[1])))


def rotz(c, s, v):
    return (sub(mul(c, v[0]), mul(s, v[1])), add(mul(s, v[0]), mul(c, v[1])), v[2])


def rotz_t(c, s, v):
    return (add(mul(c, v[0]), mul(s, v[1])), sub(mul(c, v[1]), mul(s, v[0])), v[2])


# -- plain (unfolded) versions for Python floats: folding costs more than it saves there -------------
def p_mul(a, b):
    return a * b


def p_add(*xs):
    return sum(xs)


def p_sub(a, b):
    return a - b


def p_vadd(*vs):
    return tuple(map(sum, zip(*vs)))


def p_vscale(s, v):
    return (s * v[0], s * v[1], s * v[2])


def p_cross(u, v):
    return (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])


def p_dot(u, v):
    return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]


def p_matvec(m, v):
    return (p_dot(m[0], v), p_dot(m[1], v), p_dot(m[2], v))


def p_rotx(ca, sa, v):
    return (v[0], ca * v[1] - sa * v[2], sa * v[1] + ca * v[2])


def p_rotx_t(ca, sa, v):
    return (v[0], ca * v[1] + sa * v[2], ca * v[2] - sa * v[1])


def p_rotz(c, s, v):
    return (c * v[0] - s * v[1], s * v[0] + c * v[1], v[2])


def p_rotz_t(c, s, v):
    return (c * v[0] + s * v[1], c * v[1] - s * v[0], v[2])


_FOLDED = dict(mul=mul, add=add, sub=sub, vadd=vadd, vscale=vscale, cross=cross, dot=dot, matvec=matvec,
               rotx=rotx, rotx_t=rotx_t, rotz=rotz, rotz_t=rotz_t)
_PLAIN = dict(mul=p_mul, add=p_add, sub=p_sub, vadd=p_vadd, vscale=p_vscale, cross=p_cross, dot=p_dot,
              matvec=p_matvec, rotx=p_rotx, rotx_t=p_rotx_t, rotz=p_rotz, rotz_t=p_rotz_t)
for _k, _f in _FOLDED.items():
    setattr(NumpyBackend, _k, staticmethod(_f))
for _k, _f in _PLAIN.items():
    setattr(ScalarBackend, _k, staticmethod(_f))
