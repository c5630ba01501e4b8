#include "host/replay/recorder.hpp"

#include "hal/replay/byte_io.hpp"
#include "hal/replay/frame_codec.hpp"
#include "hal/replay/header_codec.hpp"
#include "host/replay/command_codec.hpp"
#include "host/replay/option_table.hpp"

namespace magellan::host::replay {

using hal::replay::ByteWriter;
using hal::replay::RecordKind;

namespace {
// A tick record without its commands: kind, tick, the largest sensor frame, the command
// frame, the state hash, the command count.
constexpr std::size_t kTickBytes = 1 + 8 + (8 + 4 + 16 * 4 + 2 + 16 * 4 + 2 + 2 + hal::kMaxLaserRays * 4 + 5 * 8 + 4) +
                                   (8 + 3 * 8 + 1 + 4 * 8) + 8 + 2;

std::size_t max_payload(const controller::core::Controller& c) {
  return kTickBytes + static_cast<std::size_t>(c.options().inbox_capacity) * kMaxCommandBytes;
}
}  // namespace

Recorder::Recorder(const std::string& path, RecordInfo info, const controller::core::Controller& controller)
    : writer_(path, max_payload(controller)), info_(std::move(info)), controller_(controller) {
  record_.reserve(max_payload(controller));
  commands_.reserve(max_payload(controller) - kTickBytes);
}

Recorder::~Recorder() {
  try {
    if (!closed_) close();
  } catch (...) {
    // A destructor must not throw; the log stays as it was (replayable up to its last record).
  }
}

void Recorder::write_header() {
  const controller::core::Controller& controller = controller_;
  hal::replay::LogHeader h;
  h.program_version = MAGELLAN_VERSION;
  h.command = info_.command;
  h.world = info_.world;
  h.world_hash = info_.world_hash;
  h.seed = info_.seed;
  h.options = option_table(controller.options());
  h.options_hash = hal::replay::options_hash(h.options);
  const controller::map::WorldMap& m = controller.map();
  const bool loaded = m.room_count() > 0 || m.place_count() > 0;
  h.map_hash = loaded ? m.state_hash() : 0;
  h.map_database = loaded ? info_.map_database : "";
  std::vector<std::uint8_t> bytes;
  ByteWriter w(bytes);
  encode(w, h);
  writer_.write(bytes);
  header_written_ = true;
}

void Recorder::before_tick(const hal::SensorFrame& frame, const controller::core::Controller& controller) {
  if (!header_written_) write_header();
  frame_ = frame;
  commands_.clear();
  ByteWriter w(commands_);
  const auto& inbox = controller.inbox();
  for (std::size_t i = 0; i < inbox.size(); ++i) encode(w, inbox[i]);
  command_count_ = static_cast<std::uint16_t>(inbox.size());
}

void Recorder::after_tick(const hal::CommandFrame& command, const controller::core::Controller& controller) {
  record_.clear();
  ByteWriter w(record_);
  w.u8(static_cast<std::uint8_t>(RecordKind::kTick));
  w.u64(ticks_);
  encode(w, frame_);
  encode(w, command);
  w.u64(controller.state_hash());
  w.u16(command_count_);
  w.bytes(commands_.data(), commands_.size());
  writer_.write(record_);
  ++ticks_;
}

void Recorder::close() {
  if (closed_) return;
  closed_ = true;
  if (!header_written_) write_header();
  record_.clear();
  ByteWriter w(record_);
  w.u8(static_cast<std::uint8_t>(RecordKind::kEnd));
  w.u64(ticks_);
  writer_.write(record_);
  writer_.close();
}

}  // namespace magellan::host::replay
