"""Scalar functions written so that the loops calling them run in vector lanes.

LLVM runs a loop in vector lanes (four or eight particles an instruction)
only if every call in it has a vector form. ``max`` of two floats in numba
is a compare and select that it will not sum in lanes without assuming that
no value is a NaN, and ``x ** (1/3)`` is a call of ``pow`` from the C
library, one particle at a time. The functions here replace them in the
hot loops:

- :func:`maximum`: LLVM's own ``maximum``, which propagates NaNs;
- :func:`cube_root`: a cube root from the bits of the float and three
  Halley steps, within an ulp of the C library's ``cbrt`` (``pow(x, 1/3)``
  is up to 12 ulps off it, since 1/3 is not a float). In a loop that stays
  scalar (the move's Manning term) it is still faster than ``pow``: 6.6
  against 10.7 ns a call, measured.

An intrinsic is inlined by nature; :func:`cube_root` is ``inline="always"`` (see
:mod:`landlab_debris.physics`).
"""

from llvmlite import ir
from numba import njit
from numba.core import cgutils, types
from numba.extending import intrinsic

#: The exponent bits of a float divided by three, re-biased: ``bits(x) / 3 +
#: CUBE_ROOT_BIAS`` read as a float is the cube root of ``x`` within 3.2 %
#: (the constant of W. Kahan's initial value in the fdlibm C library, whose
#: cube root divides the upper 32 bits; here the whole 64).
CUBE_ROOT_BIAS = 715094163 << 32
#: Halley steps after that initial value: the error goes 3e-2, 3e-5, 3e-14,
#: round-off.
CUBE_ROOT_STEPS = 3


@intrinsic
def maximum(typingctx, a, b):
    """``llvm.maximum`` of two floats: the larger, or a NaN if either is one.

    The one maximum that LLVM takes in vector lanes (a running maximum
    over a loop, say) without assuming that no value is a NaN.
    """
    if not (a == types.float64 and b == types.float64):
        return None

    def codegen(context, builder, signature, args):
        double = args[0].type
        function = cgutils.get_or_insert_function(
            builder.module, ir.FunctionType(double, [double, double]), "llvm.maximum.f64")
        return builder.call(function, args)

    return types.float64(types.float64, types.float64), codegen


@intrinsic
def _float_bits(typingctx, x):
    """The 64 bits of a float, as an integer."""
    if x != types.float64:
        return None

    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], ir.IntType(64))

    return types.int64(types.float64), codegen


@intrinsic
def _bits_float(typingctx, bits):
    """The float of 64 bits given as an integer."""
    if bits != types.int64:
        return None

    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], ir.DoubleType())

    return types.float64(types.int64), codegen


@njit(cache=True, inline="always")
def cube_root(a):
    """The cube root of a positive, finite float, without a call to the C library.

    The initial value divides the float's bits by three (in floating point,
    which has a vector form on this hardware where 64-bit integer division
    has none); each Halley step ``y - y (y**3 - a) / (2 y**3 + a)`` then
    triples the correct digits, in a form whose rounding is that of the
    small correction. For normal floats up to 5e307 (``2 y**3 + a`` must
    not overflow); not for 0, a subnormal or negative number, an infinity
    or a NaN: their result is not defined (callers select it out, or, as
    the Manning term's ``R_h`` of a film of no depth, multiply it by 0).

    Examples
    --------
    >>> cube_root(27.0), cube_root(0.125)
    (3.0, 0.5)
    >>> import numpy as np
    >>> x = np.geomspace(1e-300, 1e300, 10001)
    >>> bool(max(abs(cube_root(v) / np.cbrt(v) - 1) for v in x) <= 2.3e-16)
    True
    """
    y = _bits_float(int(_float_bits(a) * (1.0 / 3.0)) + CUBE_ROOT_BIAS)
    for _ in range(CUBE_ROOT_STEPS):
        y3 = y * y * y
        # the relative correction first: ``y (y**3 - a)`` itself would
        # underflow below a = 1e-290 and overflow above 1e290
        y = y - y * ((y3 - a) / (2.0 * y3 + a))
    return y
