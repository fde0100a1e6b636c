"""A compiled function called back at its C address from inside the compiled loop: the
arguments it is given and the parameters it reads.

The loop holds two integers per callback, the C function's address and the address of its
parameters' words, so that one compiled loop, cached on disk, serves every function a user adds
(a law, ``airshipsim.control.law_callback``; a sensor, ``airshipsim.sensors.registry``; a
navigation estimator, ``airshipsim.estimators.registry``).  The parameters (a named tuple of
numbers, arrays and tuples of them) reach the callback as words (``pack_params``) from which
``unpack_params`` rebuilds the named tuple, its arrays the caller's own (state written in them
persists).
"""

import numba
import numpy as np
from llvmlite import ir
from numba import types
from numba.extending import intrinsic
from numba.np.arrayobj import populate_array

WORD = ir.IntType(64)


def _is_argument(kind) -> bool:
    """Whether a value of Numba type ``kind`` can be given to a callback: a float64 (a double), an
    integer (an int64) or a C-contiguous float64 array (a pointer to its data)."""
    if isinstance(kind, types.Array):
        return kind.dtype == types.float64 and kind.layout == "C"
    return kind == types.float64 or isinstance(kind, types.Integer)


@intrinsic
def call_at(typingctx, address, params, arguments):
    """Call the C function at ``address`` with the items of the tuple ``arguments`` (a float64 as a
    double, an integer as an int64, a C-contiguous float64 array as the pointer to its data) and
    then the address ``params`` (a ``void *``)."""
    if not isinstance(address, types.Integer) or not isinstance(params, types.Integer) or not isinstance(
            arguments, types.BaseTuple) or not all(_is_argument(kind) for kind in arguments):
        return None

    def codegen(context, builder, signature, args):
        double, byte = ir.DoubleType(), ir.IntType(8)
        values, c_types = [], []
        for i, kind in enumerate(arguments):
            value = builder.extract_value(args[2], i)
            if isinstance(kind, types.Array):
                values.append(context.make_array(kind)(context, builder, value).data)
                c_types.append(double.as_pointer())
            elif kind == types.float64:
                values.append(value)
                c_types.append(double)
            else:
                values.append(builder.sext(value, WORD) if kind.bitwidth < 64 else value)
                c_types.append(WORD)
        function = builder.inttoptr(args[0], ir.FunctionType(ir.VoidType(), [*c_types, byte.as_pointer()]).as_pointer())
        builder.call(function, [*values, builder.inttoptr(args[1], byte.as_pointer())])
        return context.get_dummy_value()

    return types.void(address, params, arguments), codegen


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
    """Whether a callback's parameters of the Numba type ``kind`` can pass as words."""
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
        raise TypeError(f"parameters of type {own} where its callback reads {kind}")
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
        raise TypeError(f"{where} is a {kind}: a callback's parameters are numbers, arrays and tuples of them")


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
