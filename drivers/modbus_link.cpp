// modbus_link.cpp: the libmodbus calls of the Modbus driver.
#include "drivers/modbus_link.hpp"

#include <algorithm>
#include <cerrno>
#include <utility>

#include <modbus.h>

namespace spmscan::modbus {
namespace {

constexpr const char* kTableNames[2] = {"holding", "input"};

}  // namespace

const char* exception_meaning(int code) {
  switch (code) {
    case 1:
      return "illegal function";
    case 2:
      return "illegal data address";
    case 3:
      return "illegal data value";
    case 4:
      return "server device failure";
    case 5:
      return "acknowledge";
    case 6:
      return "server device busy";
    case 8:
      return "memory parity error";
    case 10:
      return "gateway path unavailable";
    case 11:
      return "gateway target device failed to respond";
    default:
      return "unknown exception";
  }
}

Link::Link(const Config& c) : c_(c) {
  // The run of registers when the mapped channels are contiguous in some order.
  std::array<const ChannelMap*, kChannels> m{};
  int n = 0;
  for (const ChannelMap& ch : c_.channels)
    if (ch.mapped) m[n++] = &ch;
  for (int i = 1; i < n; ++i)  // insertion sort by address (at most three)
    for (int j = i; j > 0 && m[j]->address < m[j - 1]->address; --j)
      std::swap(m[j], m[j - 1]);
  contiguous_ = true;
  for (int i = 1; i < n; ++i)
    contiguous_ = contiguous_ && m[i]->address == m[i - 1]->address + m[i - 1]->words;
  first_ = m[0]->address;
  count_ = static_cast<int>(m[n - 1]->address + m[n - 1]->words - first_);
}

Link::~Link() {
  close();
}

std::string Link::where() const {
  const std::string at = c_.transport == Transport::kTcp
                             ? c_.host + ":" + std::to_string(c_.port)
                             : c_.device + " at " + std::to_string(c_.baud) + " baud";
  return at + ", slave " + std::to_string(c_.slave);
}

bool Link::connect(LinkError* e) {
  close();
  ctx_ = c_.transport == Transport::kTcp
             ? modbus_new_tcp(c_.host.c_str(), c_.port)
             : modbus_new_rtu(c_.device.c_str(), c_.baud, c_.parity, c_.data_bits, c_.stop_bits);
  if (ctx_ == nullptr) {
    *e = {0, "cannot create a Modbus context for " + where() + ": " + modbus_strerror(errno)};
    return false;
  }
  modbus_set_slave(ctx_, c_.slave);
  const auto us = static_cast<std::uint32_t>(c_.response_timeout_s * 1e6);
  modbus_set_response_timeout(ctx_, us / 1000000, us % 1000000);
  if (modbus_connect(ctx_) < 0) {
    *e = {0, "cannot connect to " + where() + ": " + modbus_strerror(errno)};
    close();
    return false;
  }
  return true;
}

void Link::close() {
  if (ctx_ == nullptr) return;
  modbus_close(ctx_);
  modbus_free(ctx_);
  ctx_ = nullptr;
}

bool Link::fail(const char* what, std::uint32_t first, int count, LinkError* e) const {
  const int err = errno;
  const std::string regs = std::to_string(first) + " … " + std::to_string(first + count - 1);
  std::string text = std::string(what) + " registers " + regs + " (" + where() + "): ";
  if (err > MODBUS_ENOBASE && err <= EMBXGTAR) {
    const int code = err - MODBUS_ENOBASE;
    *e = {code,
          text + "Modbus exception " + exception_meaning(code) + " (" + std::to_string(code) + ")"};
  } else {
    *e = {0, text + modbus_strerror(err)};
  }
  return false;
}

bool Link::write(const std::array<double, kChannels>& volts, LinkError* e) {
  std::uint16_t words[2 * kChannels];
  if (contiguous_) {
    for (int k = 0; k < kChannels; ++k) {
      const ChannelMap& m = c_.channels[k];
      if (m.mapped) to_words(m, to_counts(m, volts[k]), &words[m.address - first_]);
    }
    if (modbus_write_registers(ctx_, static_cast<int>(first_), count_, words) != count_)
      return fail("write of holding", first_, count_, e);
    return true;
  }
  for (int k = 0; k < kChannels; ++k) {
    const ChannelMap& m = c_.channels[k];
    if (!m.mapped) continue;
    to_words(m, to_counts(m, volts[k]), words);
    if (modbus_write_registers(ctx_, static_cast<int>(m.address), m.words, words) != m.words)
      return fail("write of holding", m.address, m.words, e);
  }
  return true;
}

bool Link::read_setpoints(std::array<double, kChannels>* volts, LinkError* e) {
  std::uint16_t words[2];
  for (int k = 0; k < kChannels; ++k) {
    const ChannelMap& m = c_.channels[k];
    (*volts)[k] = m.park_V;
    if (!m.mapped) continue;
    if (modbus_read_registers(ctx_, static_cast<int>(m.address), m.words, words) != m.words)
      return fail("read of holding", m.address, m.words, e);
    (*volts)[k] = to_volts(m, from_words(m, words));
  }
  return true;
}

bool Link::read_status(std::array<int, kStatusKinds>* bits, LinkError* e) {
  for (int k = 0; k < kStatusKinds; ++k) {
    const StatusBit& s = c_.status[k];
    (*bits)[k] = 1 - s.fault_when;
    if (!s.used) continue;
    std::uint16_t w = 0;
    const int a = static_cast<int>(s.address);
    const int got = s.table == Table::kHolding ? modbus_read_registers(ctx_, a, 1, &w)
                                               : modbus_read_input_registers(ctx_, a, 1, &w);
    if (got != 1) {
      const std::string what = std::string("read of ") + kTableNames[static_cast<int>(s.table)];
      return fail(what.c_str(), s.address, 1, e);
    }
    (*bits)[k] = (w >> s.bit) & 1;
  }
  return true;
}

}  // namespace spmscan::modbus
