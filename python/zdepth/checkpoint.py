"""The C++ checkpoint format (src/nn/checkpoint.h, src/nn/checkpoint.cpp), read and written
directly, and the mapping between its sections and the torch modules of model.py.

File layout (checkpoint.h:4-10, SaveCheckpoint checkpoint.cpp:93-120), little-endian:
    "ZDCHKPT\\0"  u32 version (2)  str metadata  u32 section count
    per section:  str name, str architecture, u32 tensor count,
                  per tensor: str name, u32 rank, u32 dims[rank];  u32 has_adam, i64 adam step
    per section:  float32 values[total]; if has_adam: float32 m[total], float32 v[total]
    u64 FNV-1a (64-bit) hash of every preceding byte
    (str = u32 byte length + the bytes, no terminator; checkpoint.cpp:33-36)
The C++ writer puts the host's byte order (checkpoint.cpp:29-32 appends the raw bytes of each
value); the header says little-endian, and every machine the project runs on is. This module
always reads and writes little-endian explicitly ("<" in struct, "<f4" in numpy).

A trainer checkpoint (src/trainer/trainer.cpp:185-190) has exactly two sections, "depthnet"
then "confidencenet", each with Adam state, and a metadata text that is the training-run
record (src/training/run_state.h:8-13, run_state.cpp:24-36): "key=value" lines,
"format=zdepth-training-run 1", "state.*" (step, loader position, ...) and "option.<name>"
for every run-defining option (src/training/training_options.cpp:105-135), among them
option.net (paper/half/quarter/tiny), option.input_width, option.input_height and
option.train_confidence. The architecture strings (DepthNetConfig::Describe()) are in the
section headers, not in the metadata.

Only numpy is needed to read and write; the torch side (load_into, state_dicts_from,
checkpoint_from's torch tensors, network_size_of) imports torch through model.py.
"""

from __future__ import annotations

import copy
import math
import os
import re
import struct
import warnings
from collections import OrderedDict
from typing import Dict, Iterable, List, NamedTuple, Optional, Tuple

import numpy as np

__all__ = [
    "MAGIC",
    "VERSION",
    "RUN_RECORD_FORMAT",
    "CheckpointError",
    "TensorInfo",
    "Section",
    "Checkpoint",
    "fnv1a64",
    "parse_metadata",
    "parse_checkpoint",
    "read_checkpoint",
    "checkpoint_bytes",
    "write_checkpoint",
    "network_size_of",
    "check_run_record",
    "check_trainer_layout",
    "load_into",
    "state_dicts_from",
    "checkpoint_from",
]

MAGIC = b"ZDCHKPT\x00"  # checkpoint.cpp:16
VERSION = 2  # checkpoint.h:34 kCheckpointVersion
RUN_RECORD_FORMAT = "zdepth-training-run 1"  # run_state.cpp:14 kFormat
MAX_RANK = 8  # checkpoint.cpp:204
_U32_MAX = (1 << 32) - 1
_I64_MIN, _I64_MAX = -(1 << 63), (1 << 63) - 1

# state_dicts_from / checkpoint_from key <-> section name (trainer.cpp:187-188).
_STATE_DICT_KEYS = OrderedDict((("depth_net", "depthnet"), ("confidence_net", "confidencenet")))


class CheckpointError(ValueError):
    """Every problem with a checkpoint's bytes or its fit to a network (C++: CheckpointError,
    checkpoint.h:29-32). A ValueError, so callers may catch either."""


# --------------------------------------------------------------------------- FNV-1a

# checkpoint.cpp:19 writes 1469598103934665603, one digit short of the standard FNV-1a offset
# 14695981039346656037; the format is defined by what the C++ writes, so that value it is.
_FNV_OFFSET = 1469598103934665603
_FNV_PRIME = 0x100000001B3  # 1099511628211, checkpoint.cpp:22
_MASK64 = (1 << 64) - 1
_CHUNK = 1 << 20


def fnv1a64_reference(data) -> int:
    """checkpoint.cpp:18-25 written as the loop: h ^= byte; h *= prime (mod 2^64)."""
    h = _FNV_OFFSET
    for c in bytes(data):
        h = ((h ^ c) * _FNV_PRIME) & _MASK64
    return h


_powers: Dict[int, np.ndarray] = {}


def _prime_powers(n: int) -> np.ndarray:
    """pw[j] = prime^(j + 1) mod 2^64 for j = 0 .. n-1 (numpy's uint64 products wrap)."""
    pw = _powers.get(n)
    if pw is None:
        pw = np.multiply.accumulate(np.full(n, _FNV_PRIME, dtype=np.uint64))
        _powers[n] = pw
    return pw


def _low_bytes(c: np.ndarray, s0: int) -> np.ndarray:
    """s[n] = the low byte of the FNV state before byte n of c, given s[0] = s0.

    The low byte evolves on its own: s[n+1] = ((s[n] ^ c[n]) * 179) mod 256 (179 = prime mod
    256). Bit k of x * 179 is x_k XOR bit k of ((x mod 2^k) * 179) (179 is odd, and adding
    x_k 2^k * 179 to a number leaves its bits below k alone and flips bit k), so with the bits
    below k known for every n, bit k of the sequence is a prefix XOR:
        s[n+1]_k = s[n]_k ^ e[n],  e[n] = c[n]_k ^ bit_k(((s[n] ^ c[n]) mod 2^k) * 179).
    Eight vectorised passes instead of one Python step per byte."""
    n = c.size
    s = np.zeros(n, dtype=np.uint8)
    bits = np.empty(n, dtype=np.uint8)
    for k in range(8):
        kk = np.uint8(k)
        low = (s ^ c) & np.uint8((1 << k) - 1)  # s holds bits 0..k-1 so far
        e = ((low * np.uint8(179)) ^ c) >> kk  # uint8 products wrap mod 256: bit k survives
        e &= np.uint8(1)
        prefix = np.bitwise_xor.accumulate(e)  # prefix[n] = e[0] ^ ... ^ e[n]
        bits[0] = (s0 >> k) & 1
        if n > 1:
            np.bitwise_xor(prefix[:-1], bits[0], out=bits[1:])
        s |= bits << kk
    return s


def _fnv1a64_numpy(data, chunk: int = _CHUNK) -> int:
    """The same hash, vectorised. With s the low byte of the state and x = s ^ c, the XOR
    changes only the low byte: h ^ c = h + d with d = x - s, so over a chunk of L bytes
        h_end = h_start * P^L + sum_i d_i * P^(L - i)   (mod 2^64),
    and d comes from _low_bytes."""
    view = memoryview(data).cast("B")  # raw bytes whatever the buffer's item format
    h = _FNV_OFFSET
    if view.nbytes == 0:  # (np.frombuffer of an empty buffer is not needed)
        return h
    buf = np.frombuffer(view, dtype=np.uint8)
    pw = _prime_powers(chunk)
    for start in range(0, buf.size, chunk):
        c = buf[start:start + chunk]
        length = c.size
        s = _low_bytes(c, h & 0xFF)
        d = (s ^ c).astype(np.int64) - s.astype(np.int64)  # in [-255, 255]
        weights = pw[length - 1::-1]  # P^L, P^(L-1), ..., P^1
        total = int(np.multiply(d.view(np.uint64), weights).sum(dtype=np.uint64))
        h = (h * int(pw[length - 1]) + total) & _MASK64
    return h


_fast_hash_ok: Optional[bool] = None


def _fast_hash_works() -> bool:
    """Checks the vectorised hash against the plain loop once per process, on a few KiB of
    pseudo-random and constant bytes, with small chunks so that the carry between chunks is
    exercised; a mismatch (or any error) falls back to the plain loop, slower but certain."""
    global _fast_hash_ok
    if _fast_hash_ok is None:
        x, sample = 0x9E3779B97F4A7C15, bytearray(range(256))
        for _ in range(3000):
            x = (x * 6364136223846793005 + 1442695040888963407) & _MASK64
            sample.append(x >> 56)
        sample += b"\x00" * 300 + b"\xff" * 300
        sample = bytes(sample)
        try:
            ok = all(_fnv1a64_numpy(sample[:n], chunk=ch) == fnv1a64_reference(sample[:n])
                     for n, ch in ((0, 7), (1, 7), (2, 7), (7, 7), (8, 7), (1000, 97), (len(sample), 257),
                                   (len(sample), _CHUNK)))
        except Exception:  # noqa: BLE001 - any failure means: do not trust the fast path
            ok = False
        if not ok:
            warnings.warn("zdepth.checkpoint: the vectorised FNV-1a disagrees with the reference loop; "
                          "using the (slow) reference loop", RuntimeWarning)
        _fast_hash_ok = ok
    return _fast_hash_ok


def fnv1a64(data) -> int:
    """64-bit FNV-1a of a bytes-like object, as checkpoint.cpp:18-25."""
    if _fast_hash_works():
        return _fnv1a64_numpy(data)
    return fnv1a64_reference(data)


# ------------------------------------------------------------------------- objects


def _decode(b: bytes) -> str:
    # C++ strings are bytes; surrogateescape maps any non-UTF-8 byte to a lone surrogate and
    # back, so decode -> encode returns the same bytes.
    return b.decode("utf-8", "surrogateescape")


def _encode(s: str) -> bytes:
    return s.encode("utf-8", "surrogateescape")


def _shape_string(shape) -> str:
    # checkpoint.cpp:83-89: "(32, 3, 7, 7)", "(32)", "()".
    return "(" + ", ".join(str(int(d)) for d in shape) + ")"


class TensorInfo(NamedTuple):
    """One entry of a section's tensor table (a C++ ParameterEntry's name and shape)."""

    name: str
    shape: Tuple[int, ...]

    @property
    def count(self) -> int:
        # parameter_set.cpp:16-17: the product of the dims (1 for rank 0).
        return math.prod(self.shape)


class Section:
    """One network of a checkpoint.

    values: the ParameterSet's flat float32 buffer (parameter_set.h:4-6): the tensors of
    `tensors` one after another, in that order, each row-major; a conv weight is
    (out, in, kh, kw) exactly as torch's. adam: None or (m, v), Adam's first and second
    moments, flat buffers parallel to values (adam.h:4-5). step: the Adam step stored with
    it. adam_flag: the raw u32 stored for has_adam (the C++ writes 0 or 1 and reads any
    non-zero as true, checkpoint.cpp:110, 211), kept so that a rewrite is bit-identical.
    Dictionary-style access works too: section["values"], section["adam"], section["step"].
    """

    _KEYS = ("name", "architecture", "tensors", "values", "adam", "step", "adam_flag")

    def __init__(self, name: str, architecture: str, tensors: Iterable[TensorInfo], values: np.ndarray,
                 adam: Optional[Tuple[np.ndarray, np.ndarray]] = None, step: int = 0,
                 adam_flag: Optional[int] = None):
        self.name = name
        self.architecture = architecture
        self.tensors = [TensorInfo(t[0], tuple(int(d) for d in t[1])) for t in tensors]
        self.values = values
        self.adam = adam
        self.step = int(step)
        self.adam_flag = adam_flag

    @property
    def has_adam(self) -> bool:
        return self.adam is not None

    @property
    def count(self) -> int:
        """The number of floats of the section's values (C++ ParameterSet::size())."""
        return sum(t.count for t in self.tensors)

    def layout(self) -> List[Tuple[TensorInfo, int]]:
        """(tensor, offset into values) for every tensor, in order (parameter_set.cpp:15-20)."""
        out, offset = [], 0
        for t in self.tensors:
            out.append((t, offset))
            offset += t.count
        return out

    def tensor(self, name: str) -> np.ndarray:
        """A reshaped view of one tensor's values."""
        for t, offset in self.layout():
            if t.name == name:
                return np.asarray(self.values)[offset:offset + t.count].reshape(t.shape)
        raise KeyError(f"section '{self.name}' has no tensor '{name}'")

    def tensor_dict(self) -> "OrderedDict[str, np.ndarray]":
        """name -> reshaped view of its values, in the C++ order."""
        values = np.asarray(self.values)
        return OrderedDict((t.name, values[o:o + t.count].reshape(t.shape)) for t, o in self.layout())

    def __getitem__(self, key: str):
        if key not in self._KEYS:
            raise KeyError(key)
        return getattr(self, key)

    def __repr__(self) -> str:
        return (f"Section({self.name!r}, {self.architecture!r}, {len(self.tensors)} tensors, "
                f"{self.count} values, adam={'yes' if self.has_adam else 'no'}, step={self.step})")


def parse_metadata(text: str) -> Optional[Dict[str, str]]:
    """The metadata as key=value lines, split as src/training/run_state.cpp:38-49 does
    (std::getline on '\\n'; a line needs an '=' that is not its first character; a later key
    replaces an earlier one). None if some line is not key=value; {} for an empty text."""
    lines = text.split("\n")
    if lines and lines[-1] == "":  # getline yields no line after a final '\n'
        lines.pop()
    keys: Dict[str, str] = {}
    for line in lines:
        eq = line.find("=")
        if eq <= 0:
            return None
        keys[line[:eq]] = line[eq + 1:]
    return keys


class Checkpoint:
    """A checkpoint file's content. sections: an insertion-ordered dict name -> Section, in
    the file's order. metadata: the free text (str). The bytes it was read from are not kept:
    every byte of the format is a function of these fields (no padding, no free choices), so
    write_checkpoint of an unmodified object reproduces the file exactly."""

    def __init__(self, metadata: str = "", sections: Optional[Dict[str, Section]] = None,
                 version: int = VERSION, path: Optional[str] = None):
        self.metadata = metadata
        if isinstance(sections, (list, tuple)):  # a list of Sections: keyed by their names
            sections = [(s.name, s) for s in sections]
        self.sections: "OrderedDict[str, Section]" = OrderedDict(sections or ())
        self.version = version
        self.path = path  # where it was read from (for messages), or None

    @property
    def source(self) -> str:
        return self.path if self.path is not None else "<memory>"

    @property
    def metadata_dict(self) -> Optional[Dict[str, str]]:
        """parse_metadata(self.metadata): a dict if the metadata is key=value lines, else None."""
        return parse_metadata(self.metadata)

    @property
    def run_record(self) -> Optional[Dict[str, str]]:
        """The metadata dict if it is a training-run record (format=zdepth-training-run 1,
        run_state.cpp:50), else None."""
        keys = self.metadata_dict
        if keys is None or keys.get("format") != RUN_RECORD_FORMAT:
            return None
        return keys

    def run_options(self) -> Dict[str, str]:
        """option.<name> -> value of the run record ({} without one; run_state.cpp:77-78)."""
        keys = self.run_record or {}
        return {k[len("option."):]: v for k, v in keys.items() if k.startswith("option.")}

    def run_state(self) -> Dict[str, str]:
        """state.<name> -> value of the run record (step, epoch, batch, ...)."""
        keys = self.run_record or {}
        return {k[len("state."):]: v for k, v in keys.items() if k.startswith("state.")}

    def input_size(self) -> Optional[Tuple[int, int]]:
        """(height, width) the run trained at (option.input_height / input_width), or None."""
        o = self.run_options()
        try:
            return int(o["input_height"]), int(o["input_width"])
        except (KeyError, ValueError):
            return None

    def network_size(self) -> Optional[str]:
        return network_size_of(self)

    def copy(self) -> "Checkpoint":
        """A deep copy (the arrays too)."""
        return copy.deepcopy(self)

    def __repr__(self) -> str:
        return f"Checkpoint({self.source!r}, sections={list(self.sections.values())!r})"


# -------------------------------------------------------------------------- reading


class _Reader:
    """checkpoint.cpp:44-81: reads up to `end` (the start of the hash), every read checked."""

    def __init__(self, data: bytes, end: int, path: str):
        self.data, self.end, self.path, self.pos = data, end, path, 0

    def need(self, n: int, what: str) -> None:
        if n > self.end - self.pos:  # checkpoint.cpp:73-76
            raise CheckpointError(f"checkpoint '{self.path}' is truncated: it ends inside {what}")

    def skip(self, n: int, what: str) -> None:
        self.need(n, what)
        self.pos += n

    def u32(self, what: str) -> int:
        self.need(4, what)
        (v,) = struct.unpack_from("<I", self.data, self.pos)
        self.pos += 4
        return v

    def i64(self, what: str) -> int:
        self.need(8, what)
        (v,) = struct.unpack_from("<q", self.data, self.pos)
        self.pos += 8
        return v

    def string(self, what: str) -> str:
        n = self.u32(what)  # checkpoint.cpp:55-61: the length, then the bytes, same `what`
        self.need(n, what)
        b = self.data[self.pos:self.pos + n]
        self.pos += n
        return _decode(bytes(b))

    def floats(self, n: int, what: str) -> np.ndarray:
        self.need(4 * n, what)
        if n == 0:
            out = np.zeros(0, dtype=np.float32)
        else:
            # A copy (writable, owning its memory); '<f4' -> native float32 keeps every bit.
            out = np.frombuffer(self.data, dtype="<f4", count=n, offset=self.pos).astype(np.float32)
        self.pos += 4 * n
        return out


def parse_checkpoint(data: bytes, path: str = "<bytes>", verify_hash: bool = True) -> Checkpoint:
    """A checkpoint from its bytes, with every check of the C++ reader that does not need a
    network (checkpoint.cpp:142-162 ReadValidated and :174-230 LoadCheckpoint), in its order:
    magic, size, version, hash, then the structure (every read bounded: "truncated: it ends
    inside ..."), tensor ranks <= 8, and no bytes between the data and the hash. The checks
    against a network (section names and count, architecture, tensor names and shapes,
    optimizer state) are load_into's / check_trainer_layout's. One check is Python's own: two
    sections of one name (the C++ format allows it, no C++ caller writes it) are an error,
    since sections are looked up by name. verify_hash=False skips only the hash."""
    if not isinstance(data, bytes):
        data = bytes(data)
    size = len(data)
    if size < len(MAGIC) or data[:len(MAGIC)] != MAGIC:  # checkpoint.cpp:146-147
        raise CheckpointError(f"'{path}' is not a zdepth checkpoint (bad magic number)")
    if size < len(MAGIC) + 8:  # checkpoint.cpp:148-149
        raise CheckpointError(f"checkpoint '{path}' is truncated")
    body = size - 8  # checkpoint.cpp:150
    r = _Reader(data, body, path)
    r.skip(len(MAGIC), "the magic number")
    version = r.u32("the format version")
    if version != VERSION:  # checkpoint.cpp:154-156
        raise CheckpointError(f"checkpoint '{path}' has format version {version}, "
                              f"this build reads version {VERSION}")
    (stored_hash,) = struct.unpack_from("<Q", data, body)
    if verify_hash and stored_hash != fnv1a64(memoryview(data)[:body]):  # checkpoint.cpp:157-160
        raise CheckpointError(f"checkpoint '{path}' is corrupt or truncated (content hash mismatch)")

    metadata = r.string("the metadata")
    count = r.u32("the section count")
    headers = []
    names = set()
    for _ in range(count):  # checkpoint.cpp:186-218
        name = r.string("a section name")
        architecture = r.string("an architecture")
        ntensors = r.u32("a tensor count")
        tensors = []
        for _ in range(ntensors):
            tname = r.string("a tensor name")
            rank = r.u32("a tensor rank")
            if rank > MAX_RANK:
                raise CheckpointError(f"checkpoint '{path}': tensor '{tname}' has rank {rank}")
            shape = tuple(r.u32("a tensor size") for _ in range(rank))
            tensors.append(TensorInfo(tname, shape))
        flag = r.u32("the optimizer flag")
        step = r.i64("the optimizer step")
        if name in names:
            raise CheckpointError(f"checkpoint '{path}' has two sections named '{name}'")
        names.add(name)
        headers.append((name, architecture, tensors, flag, step))

    sections: "OrderedDict[str, Section]" = OrderedDict()
    for name, architecture, tensors, flag, step in headers:  # checkpoint.cpp:219-227
        n = sum(t.count for t in tensors)
        values = r.floats(n, "the parameter values")
        adam = None
        if flag != 0:
            m = r.floats(n, "the optimizer moments")
            v = r.floats(n, "the optimizer moments")
            adam = (m, v)
        sections[name] = Section(name, architecture, tensors, values, adam, step, flag)
    if r.pos != body:  # checkpoint.cpp:228-230
        raise CheckpointError(f"checkpoint '{path}' has {body - r.pos} unexpected bytes after the data")
    return Checkpoint(metadata, sections, version, path)


def read_checkpoint(path, verify_hash: bool = True) -> Checkpoint:
    """Reads and validates a checkpoint file (see parse_checkpoint)."""
    path = os.fspath(path)
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError as e:  # checkpoint.cpp:144
        raise CheckpointError(f"cannot open checkpoint '{path}': {e.strerror or e}") from e
    return parse_checkpoint(data, path, verify_hash)


# -------------------------------------------------------------------------- writing


def _u32(value: int, what: str) -> bytes:
    value = int(value)
    if not 0 <= value <= _U32_MAX:
        raise CheckpointError(f"{what} = {value} does not fit the format's u32")
    return struct.pack("<I", value)


def _str(s: str, what: str) -> bytes:
    if not isinstance(s, str):
        raise CheckpointError(f"{what} must be a str, got {type(s).__name__}")
    b = _encode(s)
    return _u32(len(b), f"the length of {what}") + b


def _floats(a, n: int, what: str) -> bytes:
    arr = np.asarray(a)
    if arr.size != n:
        raise CheckpointError(f"{what} has {arr.size} floats, the section's tensors need {n}")
    # Float32 input is written bit for bit; anything else is rounded to float32.
    return np.ascontiguousarray(arr.reshape(-1), dtype="<f4").tobytes()


def checkpoint_bytes(ckpt: Checkpoint) -> bytes:
    """The file's bytes, as SaveCheckpoint (checkpoint.cpp:93-120) lays them out."""
    if ckpt.version != VERSION:
        raise CheckpointError(f"cannot write format version {ckpt.version}: the C++ reads version {VERSION}")
    parts: List[bytes] = [MAGIC, struct.pack("<I", VERSION), _str(ckpt.metadata, "the metadata"),
                          _u32(len(ckpt.sections), "the section count")]
    for key, sec in ckpt.sections.items():
        if key != sec.name:
            raise CheckpointError(f"section stored under '{key}' is named '{sec.name}'")
        parts.append(_str(sec.name, "a section name"))
        parts.append(_str(sec.architecture, f"the architecture of {sec.name}"))
        parts.append(_u32(len(sec.tensors), f"the tensor count of {sec.name}"))
        for t in sec.tensors:
            if len(t.shape) > MAX_RANK:
                raise CheckpointError(f"{sec.name}: tensor '{t.name}' has rank {len(t.shape)}, "
                                      f"the C++ reads at most {MAX_RANK}")
            parts.append(_str(t.name, "a tensor name"))
            parts.append(_u32(len(t.shape), f"the rank of {t.name}"))
            parts.extend(_u32(d, f"a size of {t.name}") for d in t.shape)
        if sec.adam is None:
            flag = 0
        else:
            flag = int(sec.adam_flag) if sec.adam_flag else 1
        if not _I64_MIN <= int(sec.step) <= _I64_MAX:
            raise CheckpointError(f"{sec.name}: step {sec.step} does not fit the format's i64")
        # C++ writes step 0 when there is no optimizer (checkpoint.cpp:111); a section read
        # from a file keeps the step the file had, so that the rewrite is bit-identical.
        parts.append(_u32(flag, f"the optimizer flag of {sec.name}"))
        parts.append(struct.pack("<q", int(sec.step)))
    for sec in ckpt.sections.values():  # checkpoint.cpp:113-119
        n = sec.count
        parts.append(_floats(sec.values, n, f"{sec.name} values"))
        if sec.adam is not None:
            if len(sec.adam) != 2:
                raise CheckpointError(f"{sec.name}: adam must be (m, v)")
            parts.append(_floats(sec.adam[0], n, f"{sec.name} Adam first moment"))
            parts.append(_floats(sec.adam[1], n, f"{sec.name} Adam second moment"))
    body = b"".join(parts)
    return body + struct.pack("<Q", fnv1a64(body))  # checkpoint.cpp:120


def write_checkpoint(path, ckpt: Checkpoint) -> None:
    """Writes ckpt to path as the C++ does (checkpoint.cpp:122-136): into <path>.tmp.<pid>,
    flushed and fsync'ed, then renamed over path, so no half-written file ever has the name."""
    path = os.fspath(path)
    data = checkpoint_bytes(ckpt)
    tmp = f"{path}.tmp.{os.getpid()}"
    try:
        with open(tmp, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except OSError as e:
        try:
            os.remove(tmp)
        except OSError:
            pass
        raise CheckpointError(f"writing checkpoint '{path}' failed: {e.strerror or e}") from e


# --------------------------------------------------------------- network size / layout


def network_size_of(ckpt: Checkpoint) -> Optional[str]:
    """Which --net size ('paper', 'half', 'quarter', 'tiny') a checkpoint holds.

    Two sources, both checked: the architecture strings of its "depthnet" / "confidencenet"
    sections (compared with DepthNetConfig/ConfidenceNetConfig.describe() of every size, the
    comparison C++ LoadCheckpoint makes, checkpoint.cpp:192-195) and the run record's
    option.net (what src/inference/predictor.cpp:24-30 builds its nets from). Raises
    CheckpointError if they disagree, if option.net names no size, or if a known section's
    architecture is none of the four sizes; None if neither source exists."""
    from . import model  # torch

    where = ckpt.source
    present = {name: sec.architecture for name, sec in ckpt.sections.items()
               if name in (model.DEPTH_SECTION, model.CONFIDENCE_SECTION)}
    by_arch = None
    if present:
        matches = [size for size in model.SIZES
                   if all(arch == model.describe_for(size)[name] for name, arch in present.items())]
        if not matches:
            raise CheckpointError(f"checkpoint '{where}': its architectures match no network size "
                                  f"({'; '.join(f'{n}: {a!r}' for n, a in present.items())})")
        by_arch = matches[0]
    by_record = ckpt.run_options().get("net")
    if by_record is not None and by_record not in model.SIZES:
        raise CheckpointError(f"checkpoint '{where}': its run record names an unknown --net '{by_record}'")
    if by_arch is not None and by_record is not None and by_arch != by_record:
        raise CheckpointError(f"checkpoint '{where}': its run record says --net {by_record}, "
                              f"its sections hold {by_arch} networks")
    return by_arch if by_arch is not None else by_record


_RECORD_INTEGERS = ("state.step", "state.epoch", "state.batch", "state.skipped_steps",
                    "state.consecutive_skipped", "state.best_step")


def check_run_record(record: Dict[str, str], where: str) -> None:
    """The checks of C++ DecodeRunRecord (src/training/run_state.cpp:38-81) after the format:
    the integer state keys present and integers (strtoll, the whole text), best_val_loss a
    number (strtod: 'inf' is one, which a run without validation stores)."""
    for key in _RECORD_INTEGERS:
        if key not in record:
            raise CheckpointError(f"checkpoint '{where}': metadata key '{key}' is missing")
        text = record[key]
        # strtoll base 10 over the whole text: leading white space, a sign, digits, in range.
        match = re.fullmatch(r"[ \t\n\v\f\r]*([+-]?[0-9]+)", text)
        if match is None or not _I64_MIN <= int(match.group(1)) <= _I64_MAX:
            raise CheckpointError(f"checkpoint '{where}': metadata key '{key}' = '{text}' is not an integer")
    best = record.get("state.best_val_loss", "")
    try:
        # strtod over the whole text (the C++ writes %.17g, or inf before any validation);
        # Python's float() also takes '_' separators and trailing white space, strtod not.
        float(best)
        ok = best != "" and "_" not in best and best.rstrip() == best
    except ValueError:
        ok = False
    if not ok:
        raise CheckpointError(f"checkpoint '{where}': metadata key 'state.best_val_loss' = '{best}' "
                              "is not a number")


def check_trainer_layout(ckpt: Checkpoint, need_adam: bool = True) -> str:
    """Checks what the C++ Trainer::Load (src/trainer/trainer.cpp:192-196 with
    checkpoint.cpp:181-217) and `train --resume` (src/training/training_run.cpp:98-121, which
    first decodes the run record) would require: a training-run record, exactly the sections
    depthnet then confidencenet, the architectures and tensor tables of one size, and (for
    resuming) Adam state in both. Returns the size."""
    from . import model

    where = ckpt.source
    record = ckpt.run_record
    if record is None:
        raise CheckpointError(f"checkpoint '{where}' holds no training-run record "
                              f"(metadata format must be '{RUN_RECORD_FORMAT}')")
    check_run_record(record, where)
    names = list(ckpt.sections)
    expected = [model.DEPTH_SECTION, model.CONFIDENCE_SECTION]
    if len(names) != len(expected):
        raise CheckpointError(f"checkpoint '{where}' holds {len(names)} networks, expected {len(expected)}")
    for k, (name, want) in enumerate(zip(names, expected)):
        if name != want:
            raise CheckpointError(f"checkpoint '{where}': section {k} is '{name}', expected '{want}'")
    size = network_size_of(ckpt)
    if size is None:
        raise CheckpointError(f"checkpoint '{where}': cannot tell its network size")
    for name, entries in model.entries_for(size).items():
        _check_section(ckpt, name, model.describe_for(size)[name], entries)
        if need_adam and not ckpt.sections[name].has_adam:
            raise CheckpointError(f"checkpoint '{where}': {name} has no optimizer state to resume from")
    return size


def _check_section(ckpt: Checkpoint, name: str, architecture: str,
                   entries: List[Tuple[str, Tuple[int, ...]]]) -> Section:
    """The per-network checks of C++ LoadCheckpoint (checkpoint.cpp:188-217), same wording."""
    where = ckpt.source
    sec = ckpt.sections.get(name)
    if sec is None:
        raise CheckpointError(f"checkpoint '{where}' has no section '{name}' "
                              f"(it holds: {', '.join(ckpt.sections) or 'none'})")
    if sec.architecture != architecture:
        raise CheckpointError(f"checkpoint '{where}': {name} architecture mismatch: file has "
                              f"'{sec.architecture}', the network is '{architecture}'")
    if len(sec.tensors) != len(entries):
        raise CheckpointError(f"checkpoint '{where}': {name} has {len(sec.tensors)} tensors, "
                              f"the network {len(entries)}")
    for t, (ename, eshape) in zip(sec.tensors, entries):
        if t.name != ename or tuple(t.shape) != tuple(eshape):
            raise CheckpointError(f"checkpoint '{where}': tensor '{t.name}' {_shape_string(t.shape)} does not "
                                  f"match the network's '{ename}' {_shape_string(eshape)}")
    n = sec.count
    if np.asarray(sec.values).size != n:
        raise CheckpointError(f"checkpoint '{where}': {name} has {np.asarray(sec.values).size} values, "
                              f"its tensors {n}")
    if sec.adam is not None and any(np.asarray(a).size != n for a in sec.adam):
        raise CheckpointError(f"optimizer for {name} has {[np.asarray(a).size for a in sec.adam]} moments, "
                              f"the network {n} parameters")
    return sec


# ------------------------------------------------------------------- torch <-> ckpt


def _modules(networks) -> list:
    if isinstance(networks, dict):
        return list(networks.values())
    if isinstance(networks, (list, tuple)):
        return list(networks)
    return [networks]


def load_into(networks, ckpt: Checkpoint) -> None:
    """Copies the checkpoint's parameter values into DepthNet / ConfidenceNet modules.

    networks: one module, a (depth_net, confidence_net) tuple/list, or a dict of them. Each
    module reads the section named module.SECTION ("depthnet" / "confidencenet"). As the C++
    LoadCheckpoint (checkpoint.h:15-17), everything is checked before any module is touched:
    the checkpoint's network size (network_size_of) against module.size where both are known,
    the architecture string against module.config.describe(), and the tensor table against
    the module's parameters, name by name and shape by shape in the C++ order (which
    named_parameters() follows, model.py). Then the flat buffer is cut in that order: tensor
    i is values[offset_i : offset_i + count_i] reshaped row-major to its shape
    (parameter_set.cpp:10-23), which is torch's layout for a conv weight (out, in, kh, kw) and
    a bias (out). A float64 module receives the float32 values widened exactly."""
    import torch

    modules = _modules(networks)
    # The size check needs a module that knows its size (make_networks sets it); a module
    # built from a custom config (size None) is checked by its architecture string alone.
    size = network_size_of(ckpt) if any(getattr(m, "size", None) is not None for m in modules) else None
    plans = []
    for module in modules:
        section = getattr(module, "SECTION", None)
        if section is None or not hasattr(module, "cpp_entries"):
            raise TypeError(f"load_into: {type(module).__name__} is not a zdepth DepthNet or ConfidenceNet")
        module_size = getattr(module, "size", None)
        if size is not None and module_size is not None and size != module_size:
            raise CheckpointError(f"checkpoint '{ckpt.source}' holds {size} networks, the module "
                                  f"{type(module).__name__} is {module_size}")
        entries = module.cpp_entries()
        sec = _check_section(ckpt, section, module.config.describe(), entries)
        params = list(module.named_parameters())
        if [(n, tuple(p.shape)) for n, p in params] != [(n, tuple(s)) for n, s in entries]:
            raise AssertionError(f"{type(module).__name__}: parameters out of the C++ order")
        plans.append((sec, params))
    with torch.no_grad():
        for sec, params in plans:
            values = np.asarray(sec.values, dtype=np.float32).reshape(-1)
            offset = 0
            for _, p in params:
                count = p.numel()
                chunk = values[offset:offset + count].reshape(tuple(p.shape)).copy()
                p.copy_(torch.from_numpy(chunk))
                offset += count


def state_dicts_from(ckpt: Checkpoint, size: Optional[str] = None) -> Dict[str, "OrderedDict"]:
    """{'depth_net': state_dict, 'confidence_net': state_dict} of float32 torch tensors, keyed
    by the C++ names (= the keys of model.DepthNet / ConfidenceNet state_dict()), checked like
    load_into. size: the expected network size; None takes the checkpoint's own."""
    import torch
    from . import model

    found = network_size_of(ckpt)
    if size is None:
        size = found
        if size is None:
            raise CheckpointError(f"checkpoint '{ckpt.source}': cannot tell its network size")
    elif size not in model.SIZES:
        raise ValueError(f"unknown network size '{size}'")
    elif found is not None and found != size:
        raise CheckpointError(f"checkpoint '{ckpt.source}' holds {found} networks, not {size}")
    out: Dict[str, OrderedDict] = OrderedDict()
    describe, entries = model.describe_for(size), model.entries_for(size)
    for key, section in _STATE_DICT_KEYS.items():
        sec = _check_section(ckpt, section, describe[section], entries[section])
        out[key] = OrderedDict((name, torch.from_numpy(np.array(view, dtype=np.float32, copy=True)))
                               for name, view in sec.tensor_dict().items())
    return out


def _as_float32_array(value, name: str) -> np.ndarray:
    if hasattr(value, "detach"):  # a torch tensor: to CPU float32 (rounds float64)
        value = value.detach().cpu().float().contiguous().numpy()
    return np.asarray(value, dtype=np.float32)


def checkpoint_from(state_dicts: Dict[str, Dict[str, object]], template: Checkpoint) -> Checkpoint:
    """A new checkpoint: the template's metadata, sections, architectures, tensor tables,
    Adam moments, Adam steps and raw flags, with the parameter values of the given state
    dicts. state_dicts: {'depth_net': sd, 'confidence_net': sd} (or keyed by the section
    names 'depthnet' / 'confidencenet'); a section without a state dict keeps the template's
    values. Each state dict must have exactly the section's tensor names (the C++ names, as
    model.py's state_dict() keys) with the same shapes. Values are stored as float32 (a
    float64 tensor is rounded). An unmodified state dict (from state_dicts_from(template) or
    from modules load_into'd from it) gives a checkpoint whose bytes equal the template's."""
    given: Dict[str, Dict[str, object]] = {}
    sections = set(template.sections)
    for key, sd in state_dicts.items():
        section = _STATE_DICT_KEYS.get(key, key)
        if section not in sections:
            raise CheckpointError(f"state dict '{key}' has no section in the template '{template.source}' "
                                  f"(it holds: {', '.join(template.sections) or 'none'})")
        if section in given:
            raise CheckpointError(f"two state dicts for section '{section}'")
        given[section] = sd
    out = Checkpoint(template.metadata, None, template.version, None)
    for name, tsec in template.sections.items():
        if name in given:
            sd = given[name]
            expected = [t.name for t in tsec.tensors]
            missing = [n for n in expected if n not in sd]
            unexpected = [k for k in sd if k not in set(expected)]
            if missing or unexpected:
                raise CheckpointError(f"state dict for {name}: missing keys {missing}, unexpected keys {unexpected}")
            arrays = []
            for t in tsec.tensors:
                a = _as_float32_array(sd[t.name], t.name)
                if tuple(a.shape) != tuple(t.shape):
                    raise CheckpointError(f"state dict for {name}: '{t.name}' has shape {_shape_string(a.shape)}, "
                                          f"the template {_shape_string(t.shape)}")
                arrays.append(a.reshape(-1))
            values = np.concatenate(arrays) if arrays else np.zeros(0, dtype=np.float32)
        else:
            values = np.array(tsec.values, dtype=np.float32, copy=True)
        adam = None if tsec.adam is None else (np.array(tsec.adam[0], copy=True), np.array(tsec.adam[1], copy=True))
        out.sections[name] = Section(name, tsec.architecture, list(tsec.tensors), values, adam, tsec.step,
                                     tsec.adam_flag)
    return out
