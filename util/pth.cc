// SPDX-License-Identifier: Apache-2.0
#include "util/pth.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <map>
#include <memory>
#include <vector>

#include "util/errors.h"

namespace nbv {
namespace {

uint32_t U16(const std::string& b, size_t at) {
  return static_cast<uint8_t>(b[at]) | static_cast<uint32_t>(static_cast<uint8_t>(b[at + 1])) << 8;
}
uint32_t U32(const std::string& b, size_t at) { return U16(b, at) | U16(b, at + 2) << 16; }

// Name -> (data offset, size) of every stored entry, from the central directory.
std::map<std::string, std::pair<size_t, size_t>> ZipEntries(const std::string& b,
                                                            const std::string& where) {
  auto fail = [&](const std::string& what) {
    throw ParseError(where, "not a torch.save ZIP: " + what);
  };
  if (b.size() < 22) fail("shorter than a ZIP end record");
  size_t end = std::string::npos;
  const size_t lowest = b.size() > 22 + 65535 ? b.size() - 22 - 65535 : 0;
  for (size_t at = b.size() - 22 + 1; at-- > lowest;) {
    if (U32(b, at) == 0x06054b50) {
      end = at;
      break;
    }
  }
  if (end == std::string::npos) fail("no end of central directory");
  const uint32_t count = U16(b, end + 10);
  const uint32_t directory_size = U32(b, end + 12);
  size_t at = U32(b, end + 16);
  if (count == 0xFFFF || at == 0xFFFFFFFFu) fail("ZIP64 is not supported");
  if (at > end || directory_size > end - at) fail("central directory outside the file");
  std::map<std::string, std::pair<size_t, size_t>> entries;
  for (uint32_t i = 0; i < count; ++i) {
    if (at + 46 > end || U32(b, at) != 0x02014b50) fail("corrupt central directory entry");
    const uint32_t method = U16(b, at + 10);
    const size_t compressed = U32(b, at + 20), size = U32(b, at + 24);
    const size_t name_length = U16(b, at + 28), extra = U16(b, at + 30), comment = U16(b, at + 32);
    const size_t local = U32(b, at + 42);
    if (at + 46 + name_length > end) fail("central directory name outside the file");
    const std::string name = b.substr(at + 46, name_length);
    if (method != 0 || compressed != size) fail("entry " + name + " is compressed");
    if (local + 30 > b.size() || U32(b, local) != 0x04034b50) fail("bad local header of " + name);
    const size_t data = local + 30 + U16(b, local + 26) + U16(b, local + 28);
    if (data > b.size() || size > b.size() - data) fail("entry " + name + " outside the file");
    entries[name] = {data, size};
    at += 46 + name_length + extra + comment;
  }
  return entries;
}

struct Value {
  enum class Kind { kNone, kBool, kInt, kString, kGlobal, kTuple, kMark, kStorage, kTensor, kDict };
  Kind kind = Kind::kNone;
  int64_t integer = 0;
  std::string text;  // string, "module.name" of a global, storage key
  std::vector<Value> items;
  int64_t weight = 1;      // values inside, itself included: bounds what copying a memo costs
  std::string descriptor;  // storage dtype
  std::shared_ptr<const NpyArray> tensor;  // shared: the memo and the stack copy values
};

Value Of(Value::Kind kind) {
  Value v;
  v.kind = kind;
  return v;
}

struct StorageType {
  const char* global;
  const char* descriptor;
  size_t element_size;
};
constexpr StorageType kStorageTypes[] = {
    {"torch.FloatStorage", "<f4", 4},
    {"torch.DoubleStorage", "<f8", 8},
    {"torch.LongStorage", "<i8", 8},
    {"torch.IntStorage", "<i4", 4},
    {"torch.ShortStorage", "<i2", 2},
    {"torch.CharStorage", "|i1", 1},
    {"torch.ByteStorage", "|u1", 1},
    {"torch.BoolStorage", "|b1", 1},
};

class Unpickler {
 public:
  Unpickler(const std::string& bytes,
            const std::map<std::string, std::pair<size_t, size_t>>& entries,
            std::string prefix,
            std::string where)
      : b_(bytes), entries_(entries), prefix_(std::move(prefix)), where_(std::move(where)) {}

  NpyArray Run(size_t begin, size_t end) {
    pos_ = begin;
    end_ = end;
    while (true) {
      const uint8_t op = Byte();
      switch (op) {
        case 0x80:
          Byte();
          break;  // PROTO
        case 0x95:
          Take(8);
          break;     // FRAME
        case 'c': {  // GLOBAL
          Value v;
          v.kind = Value::Kind::kGlobal;
          const std::string module = Line();  // two statements: operands have no order
          v.text = module + "." + Line();
          Push(std::move(v));
          break;
        }
        case 'q':
          Memo(Byte());
          break;  // BINPUT
        case 'r':
          Memo(U32(Take(4), 0));
          break;  // LONG_BINPUT
        case 0x94:
          Memo(static_cast<uint32_t>(memo_.size()));
          break;  // MEMOIZE
        case 'h':
          Push(Recall(Byte()));
          break;  // BINGET
        case 'j':
          Push(Recall(U32(Take(4), 0)));
          break;  // LONG_BINGET
        case '(':
          Push(Of(Value::Kind::kMark));
          break;  // MARK
        case 't':
          PushTuple(PopToMark());
          break;  // TUPLE
        case ')':
          PushTuple({});
          break;  // EMPTY_TUPLE
        case 0x85:
        case 0x86:
        case 0x87: {  // TUPLE1..3
          const size_t n = op - 0x84u;
          Need(n);
          std::vector<Value> items(stack_.end() - n, stack_.end());
          stack_.resize(stack_.size() - n);
          PushTuple(std::move(items));
          break;
        }
        case 'K':
          PushInt(Byte());
          break;  // BININT1
        case 'M':
          PushInt(U16(Take(2), 0));
          break;  // BININT2
        case 'J':
          PushInt(static_cast<int32_t>(U32(Take(4), 0)));
          break;      // BININT
        case 0x8a: {  // LONG1
          const size_t n = Byte();
          if (n > 8) Fail("an integer of " + std::to_string(n) + " bytes");
          const std::string raw = Take(n);
          uint64_t u = 0;
          for (size_t i = 0; i < n; ++i)
            u |= static_cast<uint64_t>(static_cast<uint8_t>(raw[i])) << (8 * i);
          if (n > 0 && n < 8 && (raw[n - 1] & 0x80)) u |= ~uint64_t{0} << (8 * n);  // sign
          PushInt(static_cast<int64_t>(u));
          break;
        }
        case 'X':
          PushString(Take(U32(Take(4), 0)));
          break;  // BINUNICODE
        case 0x8c:
          PushString(Take(Byte()));
          break;  // SHORT_BINUNICODE
        case 0x88:
        case 0x89: {  // NEWTRUE, NEWFALSE
          Value v;
          v.kind = Value::Kind::kBool;
          v.integer = op == 0x88;
          Push(std::move(v));
          break;
        }
        case 'N':
          Push(Value{});
          break;  // NONE
        case '}':
          Push(Of(Value::Kind::kDict));
          break;  // EMPTY_DICT
        case 'Q':
          PersistentLoad();
          break;  // BINPERSID
        case 'R':
          Reduce();
          break;     // REDUCE
        case '.': {  // STOP
          Need(1);
          if (stack_.back().kind != Value::Kind::kTensor)
            Fail("the pickled object is not a tensor");
          return *stack_.back().tensor;
        }
        default: {
          char hex[8];
          std::snprintf(hex, sizeof(hex), "0x%02x", op);
          Fail(std::string("unsupported pickle opcode ") + hex + " at byte " +
               std::to_string(pos_ - 1));
        }
      }
    }
  }

 private:
  [[noreturn]] void Fail(const std::string& what) const {
    throw ParseError(where_, "not a tensor saved by torch.save: " + what);
  }
  uint8_t Byte() { return static_cast<uint8_t>(Take(1)[0]); }
  std::string Take(size_t n) {
    if (n > end_ - pos_) Fail("data.pkl ends early");
    pos_ += n;
    return b_.substr(pos_ - n, n);
  }
  std::string Line() {
    const size_t newline = b_.find('\n', pos_);
    if (newline == std::string::npos || newline >= end_) Fail("unterminated GLOBAL");
    std::string line = b_.substr(pos_, newline - pos_);
    pos_ = newline + 1;
    return line;
  }
  void Need(size_t n) const {
    if (stack_.size() < n) Fail("stack underflow");
  }
  void Push(Value v) {
    if (stack_.size() > 10000) Fail("pickle stack deeper than a tensor needs");
    stack_.push_back(std::move(v));
  }
  void PushInt(int64_t i) {
    Value v;
    v.kind = Value::Kind::kInt;
    v.integer = i;
    Push(std::move(v));
  }
  void PushString(std::string s) {
    Value v;
    v.kind = Value::Kind::kString;
    v.text = std::move(s);
    Push(std::move(v));
  }
  void PushTuple(std::vector<Value> items) {
    Value v;
    v.kind = Value::Kind::kTuple;
    for (const Value& item : items) v.weight += item.weight;
    // A tensor's arguments are a handful of values; a memo recalled into ever larger tuples
    // would make each copy cost more (a "billion laughs" of pickles).
    if (v.weight > 256) Fail("tuples larger than a tensor's arguments");
    v.items = std::move(items);
    Push(std::move(v));
  }
  std::vector<Value> PopToMark() {
    for (size_t i = stack_.size(); i-- > 0;) {
      if (stack_[i].kind == Value::Kind::kMark) {
        std::vector<Value> items(stack_.begin() + static_cast<std::ptrdiff_t>(i) + 1, stack_.end());
        stack_.resize(i);
        return items;
      }
    }
    Fail("TUPLE without MARK");
  }
  void Memo(uint32_t index) {
    Need(1);
    if (index > 100000) Fail("memo index " + std::to_string(index));
    memo_[index] = stack_.back();
  }
  Value Recall(uint32_t index) const {
    const auto it = memo_.find(index);
    if (it == memo_.end()) Fail("memo " + std::to_string(index) + " read before it was written");
    return it->second;
  }
  static bool IsInt(const Value& v) { return v.kind == Value::Kind::kInt; }

  void PersistentLoad() {
    Need(1);
    const Value pid = stack_.back();
    stack_.pop_back();
    if (pid.kind != Value::Kind::kTuple || pid.items.size() != 5 ||
        pid.items[0].kind != Value::Kind::kString || pid.items[0].text != "storage" ||
        pid.items[1].kind != Value::Kind::kGlobal || pid.items[2].kind != Value::Kind::kString ||
        pid.items[3].kind != Value::Kind::kString || !IsInt(pid.items[4]))
      Fail("a persistent id that is not ('storage', type, key, location, numel)");
    if (pid.items[3].text != "cpu") Fail("a storage on device '" + pid.items[3].text + "'");
    Value storage;
    storage.kind = Value::Kind::kStorage;
    for (const StorageType& type : kStorageTypes) {
      if (pid.items[1].text == type.global) storage.descriptor = type.descriptor;
    }
    if (storage.descriptor.empty()) Fail("storage type " + pid.items[1].text);
    storage.text = pid.items[2].text;
    storage.integer = pid.items[4].integer;
    if (storage.integer < 0) Fail("a negative storage size");
    Push(std::move(storage));
  }

  void Reduce() {
    Need(2);
    const Value args = stack_.back();
    stack_.pop_back();
    const Value callable = stack_.back();
    stack_.pop_back();
    if (callable.kind != Value::Kind::kGlobal || args.kind != Value::Kind::kTuple)
      Fail("REDUCE of something other than a global");
    if (callable.text == "collections.OrderedDict" && args.items.empty()) {
      Push(Of(Value::Kind::kDict));
      return;
    }
    if (callable.text != "torch._utils._rebuild_tensor_v2") Fail("a call of " + callable.text);
    const std::vector<Value>& a = args.items;
    if (a.size() < 4 || a[0].kind != Value::Kind::kStorage || !IsInt(a[1]) ||
        a[2].kind != Value::Kind::kTuple || a[3].kind != Value::Kind::kTuple ||
        a[2].items.size() != a[3].items.size())
      Fail("_rebuild_tensor_v2 arguments that are not (storage, offset, size, stride, ...)");
    Value v;
    v.kind = Value::Kind::kTensor;
    v.tensor =
        std::make_shared<const NpyArray>(Rebuild(a[0], a[1].integer, a[2].items, a[3].items));
    Push(std::move(v));
  }

  NpyArray Rebuild(const Value& storage,
                   int64_t offset,
                   const std::vector<Value>& size,
                   const std::vector<Value>& stride) const {
    size_t element = 0;
    for (const StorageType& type : kStorageTypes) {
      if (storage.descriptor == type.descriptor) element = type.element_size;
    }
    const auto entry = entries_.find(prefix_ + "data/" + storage.text);
    if (entry == entries_.end()) Fail("no ZIP entry for storage '" + storage.text + "'");
    const int64_t numel = storage.integer;
    if (static_cast<uint64_t>(numel) > entry->second.second / element)
      Fail("storage '" + storage.text + "' holds fewer bytes than its " + std::to_string(numel) +
           " elements");
    NpyArray out;
    out.descriptor = storage.descriptor;
    // No more elements than the storage holds: what a tensor allocates is bounded by the bytes
    // in the file (an expanded view, stride 0, is refused; torch.save of ATEK's tensors never
    // writes one).
    const int64_t kMaxElements = std::max<int64_t>(numel, 1);
    int64_t count = 1, last = offset;  // elements, and the furthest element index
    if (offset < 0) Fail("a negative storage offset");
    for (size_t d = 0; d < size.size(); ++d) {
      if (!IsInt(size[d]) || !IsInt(stride[d]) || size[d].integer < 0 || stride[d].integer < 0)
        Fail("a size or stride that is not a non-negative integer");
      const int64_t n = size[d].integer;
      out.shape.push_back(n);
      if (n > 0 && count > kMaxElements / n) Fail("more elements than its storage holds");
      count *= n;
    }
    // An empty tensor reads nothing, whatever its strides; otherwise every element it reads lies
    // inside the storage (checked dimension by dimension, so the sum cannot overflow).
    for (size_t d = 0; count > 0 && d < size.size(); ++d) {
      if (stride[d].integer > numel) Fail("a stride beyond its storage");
      last += (size[d].integer - 1) * stride[d].integer;
      if (last >= numel) Fail("elements outside its storage");
    }
    if (count > 0 && last >= numel) Fail("elements outside its storage");
    out.data.resize(static_cast<size_t>(count) * element);
    const char* base = b_.data() + entry->second.first;
    std::vector<int64_t> index(size.size(), 0);
    for (int64_t i = 0; i < count; ++i) {
      int64_t at = offset;
      for (size_t d = 0; d < index.size(); ++d) at += index[d] * stride[d].integer;
      std::memcpy(&out.data[static_cast<size_t>(i) * element], base + at * element, element);
      for (size_t d = index.size(); d-- > 0;) {
        if (++index[d] < size[d].integer) break;
        index[d] = 0;
      }
    }
    return out;
  }

  const std::string& b_;
  const std::map<std::string, std::pair<size_t, size_t>>& entries_;
  std::string prefix_, where_;
  size_t pos_ = 0, end_ = 0;
  std::vector<Value> stack_;
  std::map<uint32_t, Value> memo_;
};

}  // namespace

NpyArray ParsePth(const std::string& bytes, const std::string& where) {
  const auto entries = ZipEntries(bytes, where);
  const std::string kPickle = "data.pkl";
  std::string prefix;
  const std::pair<size_t, size_t>* pickle = nullptr;
  for (const auto& [name, range] : entries) {
    const size_t slash = name.find('/');
    if (slash != std::string::npos && name.substr(slash + 1) == kPickle) {
      if (pickle != nullptr) throw ParseError(where, "two data.pkl entries");
      prefix = name.substr(0, slash + 1);
      pickle = &range;
    }
  }
  if (pickle == nullptr) throw ParseError(where, "not a torch.save ZIP: no <archive>/data.pkl");
  const auto order = entries.find(prefix + "byteorder");
  if (order != entries.end() &&
      bytes.compare(order->second.first, order->second.second, "little") != 0)
    throw ParseError(where, "a big-endian torch.save file");
  return Unpickler(bytes, entries, prefix, where)
      .Run(pickle->first, pickle->first + pickle->second);
}

}  // namespace nbv
