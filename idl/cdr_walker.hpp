#pragma once
// Walks the CDR bytes of one sample without decoding them, for the wire checks idl/swap_idl.py
// generates: the 4-byte encapsulation (plain CDR, either byte order), then each member in turn,
// aligned as fastcdr aligns it (to its size, at most 8, from the end of the encapsulation). The
// first malformation ends the walk and names the member ("semantics[2].phase: ...").

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace swap::msgs {

/// One value on the wire, as fieldMap<T>() lists them (the hostile peer of the tests mutates them).
struct WireField {
  enum Kind : uint8_t { kInteger, kFloat, kBoolean, kEnum, kLength };
  Kind kind;
  uint32_t offset;  ///< of the first element, from the start of the payload
  uint8_t size;     ///< bytes per element
  uint32_t count;   ///< elements (a run of primitives, or 1)
};

class CdrWalker {
 public:
  CdrWalker(const uint8_t* data, std::size_t size, std::vector<WireField>* fields = nullptr)
      : data_(data), size_(size), fields_(fields) {}

  /// The encapsulation header: CDR_BE (00 00) or CDR_LE (00 01), two option bytes.
  bool encapsulation() {
    if (size_ < 4) return fail("", "payload of " + std::to_string(size_) + " bytes has no encapsulation header");
    if (data_[0] != 0 || data_[1] > 1)
      return fail("", "encapsulation " + hex(data_[0]) + hex(data_[1]) + " is not plain CDR (00 00 or 00 01)");
    little_ = data_[1] == 1;
    pos_ = origin_ = 4;
    return true;
  }

  bool primitive(std::size_t n, const char* field, WireField::Kind kind = WireField::kInteger) {
    return align(n, field) && note(kind, n, 1) && skip(n, field);
  }
  bool primitives(std::size_t n, uint64_t count, const char* field, WireField::Kind kind = WireField::kInteger) {
    return count == 0 || (align(n, field) && note(kind, n, count) && skip(n * count, field));
  }
  bool boolean(const char* field) {
    if (!note(WireField::kBoolean, 1, 1) || !skip(1, field)) return false;
    const uint8_t v = data_[pos_ - 1];
    return v <= 1 || fail(field, "boolean byte " + std::to_string(v) + " (expected 0 or 1)");
  }
  bool enumeration(uint32_t count, const char* field) {
    uint32_t v = 0;
    if (!u32(v, field, WireField::kEnum)) return false;
    return v < count || fail(field, "enum value " + std::to_string(v) + " is not one of the " + std::to_string(count) +
                                        " declared");
  }
  /// A string: its length (the terminating NUL included), then as many bytes of UTF-8.
  bool string(const char* field) {
    uint32_t n = 0;
    if (!u32(n, field, WireField::kLength)) return false;
    if (n == 0) return true;  // fastcdr reads a zero length as the empty string
    if (n > left()) return fail(field, "string of " + std::to_string(n) + " bytes, " + std::to_string(left()) + " left");
    const auto* s = data_ + pos_;
    if (s[n - 1] != 0) return fail(field, "string not NUL-terminated");
    if (!utf8(s, n - 1)) return fail(field, "string is not valid UTF-8");
    pos_ += n;
    return true;
  }
  /// A sequence's length, which must fit the bytes left at `min_element_bytes` an element.
  bool sequence(std::size_t min_element_bytes, uint32_t& count, const char* field) {
    if (!u32(count, field, WireField::kLength)) return false;
    if (uint64_t(count) * min_element_bytes > left())
      return fail(field, "sequence of " + std::to_string(count) + " elements, " + std::to_string(left()) +
                             " bytes left");
    return true;
  }
  bool primitiveSequence(std::size_t n, const char* field, WireField::Kind kind = WireField::kInteger) {
    uint32_t count = 0;
    return sequence(n, count, field) && primitives(n, count, field, kind);
  }

  /// Prefixes the member that holds a malformation: `ok` is the walk of its value.
  bool inside(const char* field, bool ok) {
    if (!ok) path_ = path_.empty() ? field : std::string(field) + "." + path_;
    return ok;
  }
  /// Marks the element of a sequence or array that holds a malformation ("holes[3].edges").
  bool at(uint32_t index, bool ok) {
    if (!ok) path_.insert(std::min(path_.find_first_of(".["), path_.size()), "[" + std::to_string(index) + "]");
    return ok;
  }

  /// "member.path: why" of the first malformation.
  std::string error() const { return path_.empty() ? why_ : path_ + ": " + why_; }
  std::size_t consumed() const { return pos_; }

 private:
  std::size_t left() const { return size_ - pos_; }
  bool align(std::size_t n, const char* field) {
    const std::size_t a = n > 8 ? 8 : n;
    const std::size_t pad = (a - (pos_ - origin_) % a) % a;
    return skip(pad, field);
  }
  bool skip(std::size_t n, const char* field) {
    if (n > left()) return fail(field, "needs " + std::to_string(n) + " bytes, " + std::to_string(left()) + " left");
    pos_ += n;
    return true;
  }
  bool note(WireField::Kind kind, std::size_t n, uint64_t count) {
    if (fields_) fields_->push_back({kind, uint32_t(pos_), uint8_t(n), uint32_t(count)});
    return true;
  }
  bool u32(uint32_t& v, const char* field, WireField::Kind kind) {
    if (!align(4, field) || !note(kind, 4, 1) || !skip(4, field)) return false;
    std::memcpy(&v, data_ + pos_ - 4, 4);
    if (!little_) v = __builtin_bswap32(v);
    return true;
  }
  bool fail(const char* field, std::string why) {
    path_ = field;
    why_ = std::move(why);
    return false;
  }
  static std::string hex(uint8_t b) {
    static const char* digits = "0123456789abcdef";
    return {digits[b >> 4], digits[b & 15]};
  }
  static bool utf8(const uint8_t* s, std::size_t n) {
    for (std::size_t i = 0; i < n;) {
      const uint8_t c = s[i];
      if (c < 0x80) {
        if (c == 0) return false;  // no NUL inside a string
        ++i;
        continue;
      }
      std::size_t len = 0;
      uint32_t cp = 0;
      if ((c & 0xE0) == 0xC0) len = 2, cp = c & 0x1F;
      else if ((c & 0xF0) == 0xE0) len = 3, cp = c & 0x0F;
      else if ((c & 0xF8) == 0xF0) len = 4, cp = c & 0x07;
      else return false;
      if (i + len > n) return false;
      for (std::size_t k = 1; k < len; ++k) {
        if ((s[i + k] & 0xC0) != 0x80) return false;
        cp = (cp << 6) | (s[i + k] & 0x3F);
      }
      // Overlong forms, surrogates and values beyond Unicode are not UTF-8.
      if ((len == 2 && cp < 0x80) || (len == 3 && cp < 0x800) || (len == 4 && cp < 0x10000) || cp > 0x10FFFF ||
          (cp >= 0xD800 && cp <= 0xDFFF))
        return false;
      i += len;
    }
    return true;
  }

  const uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0, origin_ = 0;
  bool little_ = true;
  std::vector<WireField>* fields_;
  std::string path_, why_;
};

}  // namespace swap::msgs
