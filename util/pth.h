// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

#include "util/npy.h"

namespace nbv {

// Reads one tensor written by PyTorch's torch.save (the zip serialisation of torch >= 1.6: a ZIP
// of stored entries `<archive>/data.pkl`, `<archive>/data/<storage key>`, `<archive>/version`)
// without LibTorch: the ZIP's central directory and a restricted unpickler that accepts exactly
// what torch.save of one CPU tensor writes (torch._utils._rebuild_tensor_v2 of a typed storage,
// pickle protocol 2, also 4's framing). Offsets and strides are honoured; the result is C-order
// and little-endian, as an NpyArray ("<f4", "<f8", "<i8", "<i4", "<i2", "|i1", "|u1", "|b1"), so
// NpyValues<T> reads it with its dtype checked. Outside data: every size, offset and stride is
// checked against the bytes present; anything else (another pickled object, a compressed entry,
// ZIP64, big-endian data, an unknown opcode) is a ParseError naming `where` and what is wrong.
NpyArray ParsePth(const std::string& bytes, const std::string& where);

}  // namespace nbv
