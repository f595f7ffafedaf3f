// A MAVLink message as its XML definition gives it: the fields in XML order, each with its type,
// name, array length and whether it comes after <extensions/>. Everything the wire needs is
// derived from that list, at compile time, the way the MAVLink 2 specification says:
//   - base fields are sent ordered by the size of their element type, largest first, stable
//     (fields of one size keep their XML order); extension fields follow in XML order;
//   - CRC_EXTRA is the X.25 CRC of "NAME " and, per base field in wire order, "type name " (and
//     the array length as one byte for arrays), folded to 8 bits; extensions are not in it.
// So a message is added by transcribing its <field> lines, never by copying generated code.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "insd/mavlink/x25_crc.hpp"

namespace insd::mavlink {

enum class FieldType : std::uint8_t { kUint8, kInt8, kUint16, kInt16, kUint32, kInt32, kUint64, kInt64, kFloat, kDouble, kChar };

constexpr std::size_t size_of(FieldType t) {
  switch (t) {
    case FieldType::kUint8: case FieldType::kInt8: case FieldType::kChar: return 1;
    case FieldType::kUint16: case FieldType::kInt16: return 2;
    case FieldType::kUint32: case FieldType::kInt32: case FieldType::kFloat: return 4;
    default: return 8;
  }
}

// The type's name as the XML spells it (what CRC_EXTRA hashes). `uint8_t_mavlink_version` is
// hashed as "uint8_t", so it needs no type of its own.
constexpr std::string_view type_name(FieldType t) {
  switch (t) {
    case FieldType::kUint8: return "uint8_t";
    case FieldType::kInt8: return "int8_t";
    case FieldType::kUint16: return "uint16_t";
    case FieldType::kInt16: return "int16_t";
    case FieldType::kUint32: return "uint32_t";
    case FieldType::kInt32: return "int32_t";
    case FieldType::kUint64: return "uint64_t";
    case FieldType::kInt64: return "int64_t";
    case FieldType::kFloat: return "float";
    case FieldType::kDouble: return "double";
    case FieldType::kChar: return "char";
  }
  return "";
}

struct FieldDef {
  FieldType type;
  std::string_view name;
  std::uint8_t array_length = 0;  // 0 = a scalar
  bool extension = false;         // after <extensions/> in the XML
  constexpr std::size_t bytes() const { return size_of(type) * (array_length == 0 ? 1u : array_length); }
};

template <std::size_t N>
struct MessageDef {
  std::uint32_t id;
  std::string_view name;
  std::array<FieldDef, N> fields;  // XML order

  // Field indices in wire order.
  constexpr std::array<std::size_t, N> wire_order() const {
    std::array<std::size_t, N> order{};
    std::size_t k = 0;
    for (std::size_t size : {8u, 4u, 2u, 1u})
      for (std::size_t i = 0; i < N; ++i)
        if (!fields[i].extension && size_of(fields[i].type) == size) order[k++] = i;
    for (std::size_t i = 0; i < N; ++i)
      if (fields[i].extension) order[k++] = i;
    return order;
  }

  // Byte offset of a field in the payload. consteval: found while compiling (a misspelt name does
  // not compile), so the encoder does no name look-up at run time.
  consteval std::size_t offset_of(std::string_view field) const {
    std::size_t offset = 0;
    for (std::size_t i : wire_order()) {
      if (fields[i].name == field) return offset;
      offset += fields[i].bytes();
    }
    throw "no such field";
  }

  constexpr std::size_t max_payload_length() const {
    std::size_t n = 0;
    for (const FieldDef& f : fields) n += f.bytes();
    return n;
  }

  constexpr std::uint8_t crc_extra() const {
    X25Crc crc;
    crc.add(name);
    crc.add(' ');
    for (std::size_t i : wire_order()) {
      const FieldDef& f = fields[i];
      if (f.extension) continue;
      crc.add(type_name(f.type));
      crc.add(' ');
      crc.add(f.name);
      crc.add(' ');
      if (f.array_length != 0) crc.add(static_cast<char>(f.array_length));
    }
    return static_cast<std::uint8_t>((crc.value() & 0xFFu) ^ (crc.value() >> 8));
  }
};

template <std::size_t N>
MessageDef(std::uint32_t, std::string_view, std::array<FieldDef, N>) -> MessageDef<N>;

}  // namespace insd::mavlink
