"""The law block's variant for a law that is not the paper's: a compiled law called back from
inside the loop with its parameters, and the paper's errors recorded for any outside law.

Contract of a compiled law inside the loop: a C callback of :data:`SIGNATURE`,
``law(t, x_hat, eta_hat, wind_hat, eta_d, eta_d_dot, eta_d_ddot, f_cmd, params)``, the time (s),
pointers to the loop's signals (:class:`~airshipsim.sim.blocks.signals.Signals`: 6, 7, 3, 7, 7
and 7 values) and the address of the law's parameters, writing the 6 wrench values (N, N m) into
``f_cmd``.  The parameters (a named tuple of numbers, arrays and tuples of them: gains, an
integrator's state) reach the callback as words (:func:`pack_params`) from which
:func:`unpack_params` rebuilds the named tuple, its arrays the caller's own (a law's state
written in them persists).  :mod:`airshipsim.sim.stepper` makes the callback of a Numba
``law(t, m)`` or of a ``CompiledLaw``; a baseline brings its own, cached on disk.  The loop holds
the two addresses (integers), so that one compiled loop, cached on disk, serves every law: the
loop is the paper's own (:func:`airshipsim.sim.closed_loop.fly_steps`), with no reference counting
and no per-step call of the step with the loop's tuples (the cost the step API's loop pays).
"""

import math

import numba
import numpy as np
from llvmlite import ir
from numba import types
from numba.extending import intrinsic
from numba.np.arrayobj import populate_array

from airshipsim.control.airship_law import tracking_errors
from airshipsim.jit import block
from airshipsim.model.frames import earth_to_body

SIGNATURE = types.void(types.float64, *[types.CPointer(types.float64)] * 7, types.voidptr)
PAPER_LAW = 0  # the address that stands for no callback: the loop flies the paper's law
WORD = ir.IntType(64)


@intrinsic
def call_law(typingctx, address, params, t, x_hat, eta_hat, wind_hat, eta_d, eta_d_dot, eta_d_ddot, f_cmd):
    """Call the C function at ``address`` (:data:`SIGNATURE`) with ``t``, the data pointers of
    the seven float64 arrays (C-contiguous, as the loop's signals are) and the address ``params``."""
    arrays = (x_hat, eta_hat, wind_hat, eta_d, eta_d_dot, eta_d_ddot, f_cmd)
    if not isinstance(address, types.Integer) or not isinstance(params, types.Integer) or not all(
            isinstance(a, types.Array) and a.dtype == types.float64 and a.layout == "C" for a in arrays):
        return None

    def codegen(context, builder, signature, args):
        double, byte = ir.DoubleType(), ir.IntType(8)
        function = builder.inttoptr(args[0], ir.FunctionType(
            ir.VoidType(), [double] + [double.as_pointer()] * 7 + [byte.as_pointer()]).as_pointer())
        pointers = [context.make_array(kind)(context, builder, value).data for kind, value in zip(arrays, args[3:])]
        builder.call(function, [args[2], *pointers, builder.inttoptr(args[1], byte.as_pointer())])
        return context.get_dummy_value()

    return types.void(address, params, types.float64, *arrays), codegen


@intrinsic
def signal(typingctx, pointer, size):
    """The ``size`` (a constant) float64 at ``pointer`` (a callback's argument) as a C array, not
    counted: ``numba.carray`` without the reference counting that a kernel does not have."""
    if not isinstance(pointer, types.CPointer) or not isinstance(size, types.IntegerLiteral):
        return None
    kind = types.Array(pointer.dtype, 1, "C")

    def codegen(context, builder, signature, args):
        array = context.make_array(kind)(context, builder)
        itemsize = context.get_constant(types.intp, context.get_abi_sizeof(context.get_data_type(kind.dtype)))
        populate_array(array, data=args[0], shape=[context.get_constant(types.intp, size.literal_value)],
                       strides=[itemsize], itemsize=itemsize, meminfo=None)
        return array._getvalue()

    return kind(pointer, size), codegen


def _supported(kind) -> bool:
    """Whether a law's parameters of the Numba type ``kind`` can pass as words."""
    if isinstance(kind, types.BaseTuple):
        return all(_supported(item) for item in kind)
    return isinstance(kind, (types.Boolean, types.Integer, types.Float, types.Array))


def pack_params(params, kind=None) -> np.ndarray:
    """The words (int64) from which :func:`unpack_params` rebuilds ``params``, whose Numba type
    must be ``kind`` (default: its own): a number is one word (a float its IEEE bits), an array
    its data's address, shape and strides, a tuple its items'.  The arrays are borrowed: keep
    ``params`` alive while the words are used."""
    own = numba.typeof(params)
    if kind is not None and own != kind:
        raise TypeError(f"a law's parameters of type {own} where its callback reads {kind}")
    words = []
    _pack(params, own, "params", words)
    return np.array(words, dtype=np.int64)


def _pack(value, kind, where: str, words: list):
    if isinstance(kind, types.BaseTuple):
        names = getattr(value, "_fields", range(len(kind)))
        for item, item_kind, name in zip(value, kind, names):
            _pack(item, item_kind, f"{where}.{name}" if isinstance(name, str) else f"{where}[{name}]", words)
    elif isinstance(kind, types.Array):
        words.extend([value.ctypes.data, *value.shape, *value.strides])
    elif isinstance(kind, types.Float):
        words.append(int(np.float64(value).view(np.int64)))
    elif isinstance(kind, (types.Boolean, types.Integer)):
        words.append(int(value))
    else:
        raise TypeError(f"{where} is a {kind}: a law's parameters are numbers, arrays and tuples of them")


@intrinsic
def unpack_params(typingctx, address, kind):
    """The parameters of Numba type ``kind`` (a type given as a global) whose words
    (:func:`pack_params`) are at ``address``: the arrays are views of the caller's memory, not
    counted (no reference to release)."""
    if not isinstance(kind, types.TypeRef) or not _supported(kind.instance_type):
        return None
    params = kind.instance_type

    def codegen(context, builder, signature, args):
        words = (builder.inttoptr(args[0], WORD.as_pointer()) if isinstance(address, types.Integer)
                 else builder.bitcast(args[0], WORD.as_pointer()))
        return _unpacked(context, builder, params, words, 0)[0]

    return params(address, kind), codegen


def _unpacked(context, builder, kind, words, i: int):
    """The value of type ``kind`` from the words at ``words[i]``, and the index of the next."""
    def word(j):
        return builder.load(builder.gep(words, [ir.Constant(WORD, j)]))

    if isinstance(kind, types.BaseTuple):
        items = []
        for item in kind:
            value, i = _unpacked(context, builder, item, words, i)
            items.append(value)
        return context.make_tuple(builder, kind, items), i
    if isinstance(kind, types.Array):
        array = context.make_array(kind)(context, builder)
        data = builder.inttoptr(word(i), context.get_data_type(kind.dtype).as_pointer())
        itemsize = context.get_constant(types.intp, context.get_abi_sizeof(context.get_data_type(kind.dtype)))
        populate_array(array, data=data, shape=[word(i + 1 + d) for d in range(kind.ndim)],
                       strides=[word(i + 1 + kind.ndim + d) for d in range(kind.ndim)], itemsize=itemsize,
                       meminfo=None)
        return array._getvalue(), i + 1 + 2 * kind.ndim
    if isinstance(kind, types.Float):
        value = builder.bitcast(word(i), ir.DoubleType())
        return (value if kind.bitwidth == 64 else builder.fptrunc(value, ir.FloatType())), i + 1
    if isinstance(kind, types.Boolean):
        return builder.icmp_unsigned("!=", word(i), ir.Constant(WORD, 0)), i + 1
    value = word(i)
    return (value if kind.bitwidth == 64 else builder.trunc(value, ir.IntType(kind.bitwidth))), i + 1


@block
def errors_for_record(s):
    """``z1, z2, sigma`` of what the loop measured, for the record of a law that is not the
    paper's (eq. ``imple:1``-``imple:4``)."""
    bus, S = s.bus, s.LW.S
    earth_to_body(bus.eta_hat[3:7], S)
    tracking_errors(s.G, bus.x_hat, bus.eta_hat, bus.wind_hat, bus.eta_d, bus.eta_d_dot, S, bus.z1, bus.z1_dot,
                    bus.z2, bus.sigma)


@block
def own_law(s, address, params, t):
    """The law at ``address`` with its parameters at ``params`` on what the loop measured at time
    ``t`` (s): its wrench into ``bus.f_cmd`` and the paper's errors into the record's signals;
    returns whether the wrench is finite (a callback whose law raised leaves NaN)."""
    bus = s.bus
    call_law(address, params, t, bus.x_hat, bus.eta_hat, bus.wind_hat, bus.eta_d, bus.eta_d_dot, bus.eta_d_ddot, bus.f_cmd)
    for i in range(6):
        if not math.isfinite(bus.f_cmd[i]):
            return False
    errors_for_record(s)
    return True
