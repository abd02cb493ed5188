"""C constant arrays as the exporter writes them: int8 data as string literals, other
integers as lists, weight rows packed to whole words for the PULP kernels."""

from __future__ import annotations

import numpy as np

from branchguard.errors import BranchguardError

# Weights (int8) are written as string literals of their two's-complement bytes: a C array of
# signed char may be initialised by a string literal (C99 6.7.8p14; with the array's exact
# length no terminating zero is stored), and compilers parse a string in a fraction of the
# time that a list of two million integer constants takes (7 s -> 1 s with gcc for the shipped
# model). ISO C99 asks a compiler to support only 4,095 characters in one literal, which
# -pedantic warns about (-Woverlength-strings); gcc and clang take any length.
STRING_DATA_PRAGMA = ('#if defined(__GNUC__)\n#pragma GCC diagnostic ignored '
                      '"-Woverlength-strings"\n#endif\n')
ESCAPES = np.array([list(f"\\x{b:02x}".encode()) for b in range(256)], np.uint8)  # b -> \xhh


def c_array(ctype: str, name: str, values, words: bool = False) -> str:
    """``words``: the array starts on a word boundary (the PULP kernels load weights a word at
    a time)."""
    flat = np.asarray(values).reshape(-1)
    if ctype == "int8_t" and flat.size:
        if flat.min() < -128 or flat.max() > 127:
            raise BranchguardError(f"{name}: a value outside int8 cannot be an int8_t constant")
        hexed = ESCAPES[flat.astype(np.int8).view(np.uint8)].tobytes().decode("ascii")
        lines = [hexed[i:i + 128] for i in range(0, len(hexed), 128)]  # 32 bytes a line
        aligned = " __attribute__((aligned(4)))" if words else ""
        return (f"static const int8_t {name}[{flat.size}]{aligned} =\n"
                + "\n".join(f'  "{line}"' for line in lines) + ";\n")
    vals = [str(int(v)) for v in flat]
    lines = [", ".join(vals[i:i + 24]) for i in range(0, len(vals), 24)]
    return f"static const {ctype} {name}[{len(vals)}] = {{\n  " + ",\n  ".join(lines) + "\n};\n"


def packed_rows(weight: np.ndarray) -> np.ndarray:
    """Each output's weights (one row of K bytes) padded with zeros to a multiple of 4: the
    layout of pulp/bg_pulp.c, whose dot products read whole words."""
    rows = np.asarray(weight).reshape(weight.shape[0], -1)
    k = rows.shape[1]
    out = np.zeros((rows.shape[0], -(-k // 4) * 4), np.int8)
    out[:, :k] = rows
    return out
