// DbcParser.hpp — a small DBC reader written for the tests, independent of firmware/protocol, so the codec
// can be checked against config/can/auv.dbc (the single source of truth) instead of against itself.
// Reads BO_, SG_, BA_ "GenMsgCycleTime"/"VFrameFormat" and VAL_ lines; generic Intel/Motorola-free
// bit extraction (the project's DBC is little-endian only, which a test asserts). Test code: uses the STL.
#pragma once

#include <cmath>
#include <cstdint>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace auv::test {

struct DbcSignal {
  std::string name;
  int start = 0;   //!< Intel: bit number of the LSB (byte·8 + bit)
  int length = 0;  //!< [bit]
  bool little_endian = true;
  bool is_signed = false;
  double factor = 1.0;
  double offset = 0.0;
  double minimum = 0.0;
  double maximum = 0.0;
  std::string unit;

  /// Smallest/largest raw value whose physical value lies in [minimum, maximum].
  [[nodiscard]] std::int64_t rawMin() const {
    return static_cast<std::int64_t>(std::ceil((minimum - offset) / factor - 1e-6));
  }
  [[nodiscard]] std::int64_t rawMax() const {
    return static_cast<std::int64_t>(std::floor((maximum - offset) / factor + 1e-6));
  }
  /// Representable raw range of the bit field.
  [[nodiscard]] std::int64_t fieldMin() const { return is_signed ? -(std::int64_t{1} << (length - 1)) : 0; }
  [[nodiscard]] std::int64_t fieldMax() const {
    return is_signed ? (std::int64_t{1} << (length - 1)) - 1 : (std::int64_t{1} << length) - 1;
  }
};

struct DbcMessage {
  std::uint32_t id = 0;
  std::string name;
  int length = 0;  //!< [bytes]
  std::string transmitter;
  std::vector<DbcSignal> signals;
  int cycle_time_ms = -1;
  int frame_format = -1;  //!< VFrameFormat index: 0 StandardCAN, 14 StandardCAN_FD
  std::map<std::string, std::map<std::int64_t, std::string>> value_tables;

  [[nodiscard]] const DbcSignal* signal(const std::string& n) const {
    for (const DbcSignal& s : signals) {
      if (s.name == n) {
        return &s;
      }
    }
    return nullptr;
  }
};

struct Dbc {
  std::vector<DbcMessage> messages;
  std::vector<std::string> nodes;
  int baudrate = -1;
  int baudrate_fd = -1;

  [[nodiscard]] const DbcMessage* message(std::uint32_t id) const {
    for (const DbcMessage& m : messages) {
      if (m.id == id) {
        return &m;
      }
    }
    return nullptr;
  }
  DbcMessage* messageMut(std::uint32_t id) { return const_cast<DbcMessage*>(message(id)); }

  /// Parse a file; returns an empty optional with `error` set on any malformed BO_/SG_ line.
  static std::optional<Dbc> load(const std::string& path, std::string& error) {
    std::ifstream in(path);
    if (!in) {
      error = "cannot open " + path;
      return std::nullopt;
    }
    static const std::regex kBo(R"(^BO_\s+(\d+)\s+(\w+)\s*:\s*(\d+)\s+(\w+)\s*$)");
    static const std::regex kSg(
        R"re(^\s+SG_\s+(\w+)\s*:\s*(\d+)\|(\d+)@([01])([+-])\s*\(([^,]+),([^)]+)\)\s*\[([^|]+)\|([^\]]+)\]\s*"([^"]*)"\s*(.*)$)re");
    static const std::regex kCycle(R"(^BA_\s+"GenMsgCycleTime"\s+BO_\s+(\d+)\s+(\d+)\s*;)");
    static const std::regex kFormat(R"(^BA_\s+"VFrameFormat"\s+BO_\s+(\d+)\s+(\d+)\s*;)");
    static const std::regex kBaud(R"(^BA_\s+"Baudrate"\s+(\d+)\s*;)");
    static const std::regex kBaudFd(R"(^BA_\s+"BaudrateCANFD"\s+(\d+)\s*;)");
    static const std::regex kVal(R"(^VAL_\s+(\d+)\s+(\w+)\s+(.*);\s*$)");
    static const std::regex kValPair(R"re((-?\d+)\s+"([^"]*)")re");
    Dbc dbc;
    std::string line;
    DbcMessage* current = nullptr;
    int line_no = 0;
    while (std::getline(in, line)) {
      ++line_no;
      std::smatch m;
      if (line.rfind("BO_ ", 0) == 0) {
        if (!std::regex_match(line, m, kBo)) {
          error = "line " + std::to_string(line_no) + ": bad BO_";
          return std::nullopt;
        }
        DbcMessage msg;
        msg.id = static_cast<std::uint32_t>(std::stoul(m[1]));
        msg.name = m[2];
        msg.length = std::stoi(m[3]);
        msg.transmitter = m[4];
        dbc.messages.push_back(msg);
        current = &dbc.messages.back();
      } else if (line.rfind(" SG_ ", 0) == 0) {
        if (current == nullptr || !std::regex_match(line, m, kSg)) {
          error = "line " + std::to_string(line_no) + ": bad SG_";
          return std::nullopt;
        }
        DbcSignal s;
        s.name = m[1];
        s.start = std::stoi(m[2]);
        s.length = std::stoi(m[3]);
        s.little_endian = m[4] == "1";
        s.is_signed = m[5] == "-";
        s.factor = std::stod(m[6]);
        s.offset = std::stod(m[7]);
        s.minimum = std::stod(m[8]);
        s.maximum = std::stod(m[9]);
        s.unit = m[10];
        current->signals.push_back(s);
      } else if (line.rfind("BU_:", 0) == 0) {
        std::istringstream ss(line.substr(4));
        std::string n;
        while (ss >> n) {
          dbc.nodes.push_back(n);
        }
      } else if (std::regex_search(line, m, kCycle)) {
        if (DbcMessage* msg = dbc.messageMut(static_cast<std::uint32_t>(std::stoul(m[1])))) {
          msg->cycle_time_ms = std::stoi(m[2]);
        }
      } else if (std::regex_search(line, m, kFormat)) {
        if (DbcMessage* msg = dbc.messageMut(static_cast<std::uint32_t>(std::stoul(m[1])))) {
          msg->frame_format = std::stoi(m[2]);
        }
      } else if (std::regex_search(line, m, kBaud)) {
        dbc.baudrate = std::stoi(m[1]);
      } else if (std::regex_search(line, m, kBaudFd)) {
        dbc.baudrate_fd = std::stoi(m[1]);
      } else if (std::regex_match(line, m, kVal)) {
        if (DbcMessage* msg = dbc.messageMut(static_cast<std::uint32_t>(std::stoul(m[1])))) {
          const std::string body = m[3];
          auto& table = msg->value_tables[m[2]];
          for (std::sregex_iterator it(body.begin(), body.end(), kValPair), end; it != end; ++it) {
            table[std::stoll((*it)[1])] = (*it)[2];
          }
        }
      } else if (line.empty() || line[0] != ' ') {
        current = nullptr;  // a signal line must follow its BO_ directly
      }
    }
    return dbc;
  }
};

/// Generic little-endian (Intel) extraction: bit k of the field is payload bit start + k, payload bit b is
/// bit b % 8 of byte b / 8. Sign-extended for signed signals.
inline std::int64_t dbcRawGet(const std::uint8_t* data, const DbcSignal& s) {
  std::uint64_t raw = 0;
  for (int k = 0; k < s.length; ++k) {
    const int b = s.start + k;
    const std::uint64_t bit = (data[b / 8] >> (b % 8)) & 1U;
    raw |= bit << k;
  }
  if (s.is_signed && ((raw >> (s.length - 1)) & 1U) != 0U) {
    raw |= ~std::uint64_t{0} << s.length;
  }
  return static_cast<std::int64_t>(raw);
}

inline void dbcRawSet(std::uint8_t* data, const DbcSignal& s, std::int64_t value) {
  const auto raw = static_cast<std::uint64_t>(value);
  for (int k = 0; k < s.length; ++k) {
    const int b = s.start + k;
    const auto mask = static_cast<std::uint8_t>(1U << (b % 8));
    if (((raw >> k) & 1U) != 0U) {
      data[b / 8] = static_cast<std::uint8_t>(data[b / 8] | mask);
    } else {
      data[b / 8] = static_cast<std::uint8_t>(data[b / 8] & ~mask);
    }
  }
}

inline double dbcPhysical(std::int64_t raw, const DbcSignal& s) {
  return static_cast<double>(raw) * s.factor + s.offset;
}

/// Reference CRC-8/SAE-J1850, written independently of firmware/protocol (bit-serial, polynomial long
/// division on a 9-bit register), for the E2E rule in the DBC comment: [ID & 0xFF, ID >> 8, bytes 1..len-1].
inline std::uint8_t referenceCrc8J1850(const std::vector<std::uint8_t>& bytes) {
  unsigned reg = 0xFFU;
  for (std::uint8_t byte : bytes) {
    for (int i = 7; i >= 0; --i) {
      const unsigned in = (static_cast<unsigned>(byte) >> i) & 1U;
      const unsigned top = (reg >> 7) & 1U;
      reg = (reg << 1) & 0xFFU;
      if ((top ^ in) != 0U) {
        reg ^= 0x1DU;
      }
    }
  }
  return static_cast<std::uint8_t>(reg ^ 0xFFU);
}

inline std::uint8_t referenceE2eCrc(std::uint32_t id, const std::uint8_t* data, int len) {
  std::vector<std::uint8_t> in{static_cast<std::uint8_t>(id & 0xFFU), static_cast<std::uint8_t>(id >> 8)};
  for (int i = 1; i < len; ++i) {
    in.push_back(data[i]);
  }
  return referenceCrc8J1850(in);
}

}  // namespace auv::test
