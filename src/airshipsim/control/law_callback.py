"""The C side of the law contract: a compiled law called back from inside the compiled loop.

Contract of a compiled law inside the loop: a C callback of ``SIGNATURE``,
``law(t, x_hat, eta_hat, wind_hat, eta_d, eta_d_dot, eta_d_ddot, f_cmd, params)``, the time (s),
pointers to the loop's signals (6, 7, 3, 7, 7 and 7 values, ``Measurement``)
and the address of the law's parameters, writing the 6 wrench values (N, N m) into ``f_cmd``.
The parameters (a named tuple of numbers, arrays and tuples of them: gains, an integrator's
state) reach the callback as words (``pack_params``) from which ``unpack_params``
rebuilds the named tuple, its arrays the caller's own (a law's state written in them persists).
``law_callback`` makes the callback of a Numba ``law(t, m)`` or of a ``CompiledLaw``; a
baseline brings its own, cached on disk, whose body is ``baseline_step``.  The loop holds the
two addresses (integers), so that one compiled loop, cached on disk, serves every law.
"""

import numba
import numpy as np
from llvmlite import ir
from numba import types
from numba.extending import intrinsic
from numba.np.arrayobj import populate_array

from airshipsim.control.law_contract import CompiledLaw, LawCallback, Measurement
from airshipsim.jit import block

SIGNATURE = types.void(types.float64, *[types.CPointer(types.float64)] * 7, types.voidptr)
WORD = ir.IntType(64)



@intrinsic
def call_law(typingctx, address, params, t, x_hat, eta_hat, wind_hat, eta_d, eta_d_dot, eta_d_ddot, f_cmd):
    """Call the C function at ``address`` (``SIGNATURE``) with ``t``, the data pointers of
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
    """The words (int64) from which ``unpack_params`` rebuilds ``params``, whose Numba type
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
    (``pack_params``) are at ``address``: the arrays are views of the caller's memory, not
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


_CALLBACKS = {}  # (function, parameters' Numba type) -> LawCallback, compiled once per process


def law_callback(law: CompiledLaw) -> LawCallback:
    """The C callback of ``law``: its own (a baseline's, cached on disk), or one that calls
    ``law.function`` with the measurement and the parameters it unpacks and writes its 6 values;
    a law that raises leaves NaN (the exception is not lost: the step API calls the law
    again from Python at that step).  Compiled once per function, parameters' type and process
    (not cached on disk: the cache's index would name the user's module)."""
    if law.callback is not None:
        return law.callback
    kind = numba.typeof(law.params)
    key = (law.function, kind)
    if key not in _CALLBACKS:
        _CALLBACKS[key] = LawCallback(_compile_callback(law.function, kind), kind)
    return _CALLBACKS[key]


def _compile_callback(function, kind):
    @numba.cfunc(SIGNATURE)
    def callback(t, x_hat, eta_hat, wind_hat, eta_d, eta_d_dot, eta_d_ddot, f_cmd, params):
        signal(f_cmd, 6)[:] = np.nan
        try:
            wrench = function(t, measured(t, x_hat, eta_hat, wind_hat, eta_d, eta_d_dot, eta_d_ddot),
                              unpack_params(params, kind))
        except Exception:  # noqa: BLE001 - the NaN tells the loop; the step API raises it again
            return
        give_wrench(wrench, f_cmd)

    return callback


@block
def measured(t, x_hat, eta_hat, wind_hat, eta_d, eta_d_dot, eta_d_ddot):
    """The ``Measurement`` at time ``t`` (s) of a law's C callback, from the pointers to the
    loop's signals it is given (``SIGNATURE``)."""
    return Measurement(t, signal(x_hat, 6), signal(eta_hat, 7), signal(wind_hat, 3), signal(eta_d, 7),
                       signal(eta_d_dot, 7), signal(eta_d_ddot, 7))


@block
def give_wrench(wrench, f_cmd):
    """The 6 values of ``wrench`` into the callback's ``f_cmd`` pointer."""
    f = signal(f_cmd, 6)
    for i in range(6):
        f[i] = wrench[i]


@block
def baseline_step(into, kind, t, x_hat, eta_hat, wind_hat, eta_d, eta_d_dot, eta_d_ddot, f_cmd, params):
    """The body of a baseline's C callback: ``into(m, p)`` writes the wrench of the measurement
    into ``p.out``, ``p`` the parameters of Numba type ``kind`` at ``params``."""
    p = unpack_params(params, kind)
    into(measured(t, x_hat, eta_hat, wind_hat, eta_d, eta_d_dot, eta_d_ddot), p)
    give_wrench(p.out, f_cmd)
